"""Load AMR LCM logs into per-robot, per-channel message lists (shared by the LCM tools).

Channels are namespaced by robot (DESIGN.md section 4): ``AMR0/PATH``,
``AMR0/CONVERGENCE``, ``AMR0/TRAJ``, ``AMR0/WHEEL_CMD``, ``AMR0/STATE``, ``AMR0/EVENT``,
``AMR1/...``. A channel ``PREFIX/TOPIC`` belongs to robot ``PREFIX``; a channel
without ``/`` to the robot ``""``.

Messages are decoded with the Python classes that lcm-gen generates at build
time into ``build/host-release/lcmtypes`` (package ``amr_msgs``). Each event is
decoded by the 8-byte LCM fingerprint at the start of its payload, not by its
channel name, so a stale build (a type changed since the log was written) shows
up as undecoded events instead of garbage. ``amr_msgs`` is imported from, in
order: ``--lcmtypes DIR`` (the ``lcmtypes`` argument), ``$AMR_LCMTYPES``,
an ``amr_msgs`` already importable (``PYTHONPATH``), and last the host build's
output directory ``<repo>/build/host-release/lcmtypes`` (``paths.DEFAULT_LCMTYPES``).
A directory is loaded from as it is named (importlib), without adding it to
``sys.path``.

A log may hold several runs (e.g. several ``amr_sim run`` logs concatenated):
a robot's messages are split into runs where the simulated time (``utime``)
goes backwards, or where a new goal (EVENT to PLAN) follows an ARRIVED or
FAULTED mission. Timestamps: ``utime`` is the simulated time in microseconds;
the log's event timestamp is the simulated time for logs written by
``amr_sim --log`` and wall-clock time for logs written by ``lcm-logger``.

Use as a library::

    from amrtools import amrlog
    log = amrlog.load("out.lcm")
    run = log.robots["AMR0"].runs[-1]
    st = run.arrays("STATE")          # {"utime": int64[n], "x": float64[n], ...}
    paths = run.msgs("PATH")          # decoded amr_msgs.path_t objects

or from the command line, ``amr-log LOG`` (``python -m amrtools.amrlog LOG``)
prints a summary of a log.
"""
from __future__ import annotations

import argparse
import importlib
import importlib.util
import os
import re
import sys
from collections import Counter
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any, Iterable, Sequence

import numpy as np

from amrtools.paths import DEFAULT_LCMTYPES

MSG_PACKAGE = "amr_msgs"
EXPECTED_TYPES = ("path_t", "convergence_t", "wheel_cmd_t", "state_t", "event_t", "traj_t")
#: amr_sim's default live URL (sim_host/lcm_out.h): loopback-only multicast, ttl 0.
DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"
#: event_t.IDLE .. FAULTED, for printing mission_state / event.state.
MISSION_STATES = {0: "IDLE", 1: "PLAN", 2: "TRACK", 3: "ARRIVED", 4: "FAULTED"}
EVENT_KINDS = {1: "STATE_CHANGE", 2: "FAULT", 3: "REPLAN", 4: "PEER_REJECTED"}
EVENT_STATE_CHANGE = 1
STATE_PLAN = 1
TERMINAL_STATES = (3, 4)  # ARRIVED, FAULTED
_INT_TYPES = {"int8_t", "int16_t", "int32_t", "int64_t", "byte"}
_FLOAT_TYPES = {"float", "double"}


class AmrLogError(Exception):
    """A one-line, user-facing error (missing types, unreadable log)."""


# --------------------------------------------------------------------------- types


def add_lcmtypes_argument(parser: argparse.ArgumentParser) -> None:
    """Add the shared ``--lcmtypes DIR`` option to a tool's argument parser."""
    parser.add_argument(
        "--lcmtypes", metavar="DIR", default=None,
        help="directory holding the generated Python package amr_msgs (default: "
             "$AMR_LCMTYPES, else PYTHONPATH, else <repo>/build/host-release/lcmtypes)")


def _import_lcm() -> ModuleType:
    """Import the official lcm bindings or raise AmrLogError."""
    try:
        return importlib.import_module("lcm")
    except ImportError as exc:
        raise AmrLogError(f"cannot import the lcm Python bindings ({exc}); "
                          "install them with 'pip install lcm==1.5.3' (make venv)") from exc


def _has_package(directory: str) -> bool:
    return os.path.isfile(os.path.join(directory, MSG_PACKAGE, "__init__.py"))


def _load_from(directory: str) -> ModuleType:
    """Import ``amr_msgs`` from DIRECTORY/amr_msgs, registered under its own name
    (its modules import each other relatively), without changing sys.path."""
    pkg_dir = os.path.join(directory, MSG_PACKAGE)
    spec = importlib.util.spec_from_file_location(
        MSG_PACKAGE, os.path.join(pkg_dir, "__init__.py"), submodule_search_locations=[pkg_dir])
    if spec is None or spec.loader is None:
        raise ImportError(f"no {MSG_PACKAGE} package in '{directory}'")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[MSG_PACKAGE] = mod
    try:
        spec.loader.exec_module(mod)
    except BaseException:
        del sys.modules[MSG_PACKAGE]
        raise
    return mod


def _drop_loaded() -> None:
    """Forget an ``amr_msgs`` imported from elsewhere."""
    for name in [m for m in sys.modules if m == MSG_PACKAGE or m.startswith(MSG_PACKAGE + ".")]:
        del sys.modules[name]


def import_msgs(lcmtypes: str | None = None) -> ModuleType:
    """Import and return the generated ``amr_msgs`` package.

    ``lcmtypes`` (or ``$AMR_LCMTYPES``) names the directory that holds the
    package; when given, the package must be there. Otherwise ``PYTHONPATH`` is
    tried, then the host build's ``<repo>/build/host-release/lcmtypes``. A named
    directory is loaded from directly (sys.path is left as it is). Raises
    AmrLogError with a one-line message when the package cannot be imported.
    """
    _import_lcm()
    explicit = lcmtypes or os.environ.get("AMR_LCMTYPES") or None
    source = "--lcmtypes" if lcmtypes else "$AMR_LCMTYPES"
    if explicit:
        directory = os.path.abspath(explicit)
        if not _has_package(directory):
            raise AmrLogError(f"cannot import {MSG_PACKAGE}: no {MSG_PACKAGE}/__init__.py in "
                              f"'{explicit}' ({source}); run 'make build' to generate it")
        loaded = sys.modules.get(MSG_PACKAGE)
        if loaded is not None and os.path.dirname(os.path.dirname(
                os.path.abspath(getattr(loaded, "__file__", "") or ""))) == directory:
            mod = loaded
        else:
            _drop_loaded()
            try:
                mod = _load_from(directory)
            except ImportError:
                raise AmrLogError(f"cannot import the generated LCM types {MSG_PACKAGE} from "
                                  f"'{explicit}'; run 'make build', or pass --lcmtypes DIR / "
                                  "set AMR_LCMTYPES") from None
    else:
        try:
            mod = importlib.import_module(MSG_PACKAGE)
        except ImportError:
            if not _has_package(DEFAULT_LCMTYPES):
                raise AmrLogError(f"cannot import the generated LCM types {MSG_PACKAGE} from "
                                  f"PYTHONPATH or '{DEFAULT_LCMTYPES}'; run 'make build', or pass "
                                  "--lcmtypes DIR / set AMR_LCMTYPES") from None
            try:
                mod = _load_from(DEFAULT_LCMTYPES)
            except ImportError as exc:
                raise AmrLogError(f"cannot import {MSG_PACKAGE} from '{DEFAULT_LCMTYPES}': {exc}") from None
    missing = [t for t in EXPECTED_TYPES if not hasattr(mod, t)]
    if missing:
        raise AmrLogError(f"{MSG_PACKAGE} at '{os.path.dirname(mod.__file__ or '')}' lacks "
                          f"{', '.join(missing)}; rebuild the types (make build)")
    return mod


def message_classes(msgs: ModuleType) -> list[type]:
    """Every generated LCM class in the package (objects with a packed fingerprint)."""
    out = []
    for name in sorted(dir(msgs)):
        obj = getattr(msgs, name)
        if isinstance(obj, type) and hasattr(obj, "_get_packed_fingerprint") and hasattr(obj, "__slots__"):
            out.append(obj)
    return out


class Decoder:
    """Decode LCM payloads by fingerprint into ``amr_msgs`` objects."""

    def __init__(self, msgs: ModuleType) -> None:
        self.msgs = msgs
        self.by_fingerprint: dict[bytes, type] = {
            cls._get_packed_fingerprint(): cls for cls in message_classes(msgs)}

    def decode(self, data: bytes) -> Any | None:
        """The decoded message, or None when no type has this fingerprint or decoding fails."""
        cls = self.by_fingerprint.get(bytes(data[:8]))
        if cls is None:
            return None
        try:
            return cls.decode(data)
        except Exception:  # noqa: BLE001 - a truncated or corrupt payload
            return None


def fields_of(cls_or_msg: Any) -> list[tuple[str, str, list | None]]:
    """(name, lcm type name, dimensions or None) of each field, in the message's order."""
    cls = cls_or_msg if isinstance(cls_or_msg, type) else type(cls_or_msg)
    return list(zip(cls.__slots__, cls.__typenames__, cls.__dimensions__))


def type_name(cls_or_msg: Any) -> str:
    """The LCM struct name, e.g. 'state_t'."""
    cls = cls_or_msg if isinstance(cls_or_msg, type) else type(cls_or_msg)
    return cls.__name__


# --------------------------------------------------------------------------- channels


def split_channel(channel: str) -> tuple[str, str]:
    """'AMR1/STATE' -> ('AMR1', 'STATE'); a channel without '/' -> ('', channel)."""
    robot, sep, topic = channel.partition("/")
    return (robot, topic) if sep else ("", channel)


def robot_sort_key(name: str) -> tuple:
    """Natural order: AMR2 before AMR10."""
    return tuple(int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name))


# --------------------------------------------------------------------------- log model


@dataclass
class Record:
    """One decoded event: the log's timestamp, its channel and the message."""

    timestamp: int
    channel: str
    msg: Any


def _column(values: list, lcm_type: str) -> np.ndarray:
    if lcm_type in _FLOAT_TYPES:
        return np.asarray(values, dtype=np.float64)
    if lcm_type in _INT_TYPES:
        return np.asarray(values, dtype=np.int64)
    if lcm_type == "boolean":
        return np.asarray(values, dtype=bool)
    return np.asarray(values, dtype=object)


def records_to_arrays(records: Sequence[Record]) -> dict[str, np.ndarray]:
    """Columns of the messages: field -> array (n,) or (n, dim) for fixed arrays.

    Numbers become float64 / int64 / bool arrays, strings object arrays; the
    log's event timestamps are under ``"log_timestamp"``. Empty input gives {}.
    """
    if not records:
        return {}
    out: dict[str, np.ndarray] = {"log_timestamp": np.asarray([r.timestamp for r in records],
                                                               dtype=np.int64)}
    for name, lcm_type, _dims in fields_of(records[0].msg):
        out[name] = _column([getattr(r.msg, name) for r in records], lcm_type)
    return out


@dataclass
class Run:
    """One run of one robot: topic -> records, in log order."""

    robot: str
    index: int
    channels: dict[str, list[Record]] = field(default_factory=dict)

    def msgs(self, topic: str) -> list[Any]:
        """The decoded messages of a topic ('STATE', 'PATH', ...); [] when absent."""
        return [r.msg for r in self.channels.get(topic, [])]

    def arrays(self, topic: str) -> dict[str, np.ndarray]:
        """Numpy columns of a topic (see records_to_arrays); {} when absent."""
        return records_to_arrays(self.channels.get(topic, []))

    def count(self, topic: str) -> int:
        """Number of messages on a topic."""
        return len(self.channels.get(topic, []))

    def algorithm(self) -> str:
        """The algorithm of the run's (last) PATH, else of its CONVERGENCE, else ''."""
        for topic in ("PATH", "CONVERGENCE"):
            ms = self.msgs(topic)
            if ms:
                return str(ms[-1].algorithm)
        return ""


@dataclass
class RobotLog:
    """Every message of one robot: per topic in log order, and split into runs."""

    name: str
    channels: dict[str, list[Record]] = field(default_factory=dict)
    runs: list[Run] = field(default_factory=list)

    def msgs(self, topic: str) -> list[Any]:
        """All decoded messages of a topic over every run."""
        return [r.msg for r in self.channels.get(topic, [])]

    def arrays(self, topic: str) -> dict[str, np.ndarray]:
        """Numpy columns of a topic over every run."""
        return records_to_arrays(self.channels.get(topic, []))


@dataclass
class AmrLog:
    """A loaded log: robots by prefix, plus per-channel counts and what could not be decoded."""

    path: str
    robots: dict[str, RobotLog] = field(default_factory=dict)
    channel_counts: Counter = field(default_factory=Counter)
    channel_types: dict[str, str] = field(default_factory=dict)
    undecoded: Counter = field(default_factory=Counter)
    records: list[Record] = field(default_factory=list)

    def robot_names(self) -> list[str]:
        """Robot prefixes in natural order (AMR0, AMR1, ...)."""
        return sorted(self.robots, key=robot_sort_key)

    def channels(self) -> list[str]:
        """Decoded channel names, in order of first appearance."""
        return list(self.channel_types)

    def channel_records(self, channel: str) -> list[Record]:
        """The decoded records of one full channel name, in log order."""
        robot, topic = split_channel(channel)
        rl = self.robots.get(robot)
        return list(rl.channels.get(topic, [])) if rl else []


def _split_runs(robot: str, recs: Iterable[Record]) -> list[Run]:
    """Split one robot's records (log order) into runs.

    A new run starts where ``utime`` goes backwards (logs concatenated, each
    starting at simulated time 0), or at an EVENT that changes the mission
    state to PLAN after the current run reached ARRIVED or FAULTED (a new goal
    after the previous mission ended; a replan inside a mission stays in its run).
    """
    runs: list[Run] = []
    cur: Run | None = None
    last_utime: int | None = None
    ended = False
    for rec in recs:
        msg = rec.msg
        utime = int(getattr(msg, "utime", 0))
        name = type_name(msg)
        new_goal = (name == "event_t" and int(msg.kind) == EVENT_STATE_CHANGE
                    and int(msg.state) == STATE_PLAN and ended)
        if cur is None or (last_utime is not None and utime < last_utime) or new_goal:
            cur = Run(robot=robot, index=len(runs))
            runs.append(cur)
            ended = False
        cur.channels.setdefault(split_channel(rec.channel)[1], []).append(rec)
        last_utime = utime
        if name == "event_t" and int(msg.state) in TERMINAL_STATES:
            ended = True
        elif name == "state_t" and int(msg.mission_state) in TERMINAL_STATES:
            ended = True
    return runs


def load(path: str, lcmtypes: str | None = None, channel_regex: str | None = None) -> AmrLog:
    """Read an LCM log file with lcm.EventLog and decode every event of amr_msgs.

    ``channel_regex`` (Python ``re.fullmatch``) keeps only matching channels.
    Raises AmrLogError for a missing or unreadable file or missing types.
    """
    lcm = _import_lcm()
    msgs = import_msgs(lcmtypes)
    dec = Decoder(msgs)
    if not os.path.isfile(path):
        raise AmrLogError(f"{path}: no such log file")
    try:
        log = lcm.EventLog(path, "r")
    except (IOError, OSError, ValueError) as exc:
        raise AmrLogError(f"{path}: cannot open as an LCM log: {exc}") from None
    out = AmrLog(path=path)
    pat = re.compile(channel_regex) if channel_regex else None
    try:
        per_robot: dict[str, list[Record]] = {}
        while True:
            try:
                ev = log.read_next_event()
            except StopIteration:
                break
            except (IOError, OSError, ValueError) as exc:
                raise AmrLogError(f"{path}: corrupt LCM log: {exc}") from None
            if ev is None:
                break
            channel = ev.channel
            if pat is not None and not pat.fullmatch(channel):
                continue
            msg = dec.decode(ev.data)
            if msg is None:
                out.undecoded[channel] += 1
                continue
            rec = Record(timestamp=int(ev.timestamp), channel=channel, msg=msg)
            out.records.append(rec)
            out.channel_counts[channel] += 1
            out.channel_types.setdefault(channel, type_name(msg))
            robot, topic = split_channel(channel)
            rl = out.robots.setdefault(robot, RobotLog(name=robot))
            rl.channels.setdefault(topic, []).append(rec)
            per_robot.setdefault(robot, []).append(rec)
    finally:
        log.close()
    for robot, recs in per_robot.items():
        out.robots[robot].runs = _split_runs(robot, recs)
    return out


def warn_undecoded(log: AmrLog, prog: str) -> None:
    """Print one stderr line per channel whose events matched no amr_msgs type."""
    for channel, n in sorted(log.undecoded.items()):
        print(f"{prog}: warning: {channel}: {n} event(s) match no {MSG_PACKAGE} type "
              "(other types, or lcmtypes older than the log); skipped", file=sys.stderr)


# --------------------------------------------------------------------------- CLI


def summary_lines(log: AmrLog) -> list[str]:
    """Human-readable summary: robots, runs, channels with counts and types."""
    lines = [f"{log.path}: {sum(log.channel_counts.values())} decoded events, "
             f"{len(log.robots)} robot(s)"]
    for name in log.robot_names():
        rl = log.robots[name]
        lines.append(f"  {name or '(no prefix)'}: {len(rl.runs)} run(s)")
        for run in rl.runs:
            parts = [f"{t} {len(recs)}" for t, recs in run.channels.items()]
            algo = run.algorithm()
            lines.append(f"    run {run.index}{' (' + algo + ')' if algo else ''}: " + ", ".join(parts))
    for channel, n in sorted(log.undecoded.items()):
        lines.append(f"  {channel}: {n} undecoded event(s)")
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    """CLI: print a summary of an LCM log (robots, runs, messages per channel)."""
    ap = argparse.ArgumentParser(
        description="Summarise an AMR LCM log: robots (channel prefixes), runs and "
                    "messages per channel, decoded with the generated amr_msgs types.")
    ap.add_argument("log", help="LCM log file (amr_sim --log, or lcm-logger)")
    add_lcmtypes_argument(ap)
    args = ap.parse_args(argv)
    try:
        log = load(args.log, args.lcmtypes)
    except AmrLogError as exc:
        print(f"amrlog: error: {exc}", file=sys.stderr)
        return 1
    print("\n".join(summary_lines(log)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
