"""Export an AMR LCM log to CSV: one file per channel, header row of field names.

File names come from the channel: ``AMR0/STATE`` -> ``AMR0_STATE.csv`` (every
character outside ``[A-Za-z0-9_.-]`` becomes ``_``).

Layout:

- Messages with scalar fields only (STATE, WHEEL_CMD, CONVERGENCE, EVENT): one
  row per message, the columns exactly the message's fields in the order of its
  ``.lcm`` definition, e.g. ``AMR0_STATE.csv``:
  ``utime,x,y,theta,v,w,ref_x,ref_y,ref_theta,t_ref,mission_state``.
- Messages with fixed-size array fields (PATH: ``x[34]``, ``y[34]``): one row
  per array element ("point"), with two leading columns: ``msg`` (0-based
  number of the message on its channel, so several PATHs in one log stay
  apart) and ``point`` (0-based element index), then the message's fields in
  order; array fields hold the element of that row, scalar fields repeat on
  every row. When the message has an ``n_points`` field only the first
  ``n_points`` elements are written (the rest are padding), else every element.
  ``AMR0_PATH.csv``:
  ``msg,point,utime,n_points,x,y,length,clearance,algorithm,seed,...``.

Values: float fields with ``%.9g`` (round-trips float32), doubles with
``%.17g``, integers as integers, booleans as 1/0, strings as text (quoted by
the csv module when needed). With ``--log-time`` every file gets a last column
``log_timestamp``: the log's event timestamp (us; simulated time for amr_sim
logs, wall-clock for lcm-logger logs).
"""
from __future__ import annotations

import argparse
import csv
import os
import re
import sys
from typing import Any, Sequence

from amrtools import amrlog
from amrtools.outputs import print_stdout

PROG = "amr_log2csv"
COUNT_FIELD = "n_points"


def csv_name(channel: str) -> str:
    """'AMR0/STATE' -> 'AMR0_STATE.csv'."""
    return re.sub(r"[^A-Za-z0-9_.-]", "_", channel) + ".csv"


def fmt(value: Any, lcm_type: str) -> str:
    """One cell: floats %.9g, doubles %.17g, booleans 1/0, the rest str()."""
    if lcm_type == "float":
        return format(float(value), ".9g")
    if lcm_type == "double":
        return format(float(value), ".17g")
    if lcm_type == "boolean":
        return "1" if value else "0"
    return str(value)


def header_for(cls: type, log_time: bool) -> list[str]:
    """The CSV header of a message type (see the module docstring)."""
    fields = amrlog.fields_of(cls)
    names = [n for n, _t, _d in fields]
    if any(d for _n, _t, d in fields):
        names = ["msg", "point"] + names
    return names + (["log_timestamp"] if log_time else [])


def rows_for(records: Sequence[amrlog.Record], log_time: bool) -> list[list[str]]:
    """The CSV rows of one channel's records."""
    rows: list[list[str]] = []
    for k, rec in enumerate(records):
        msg = rec.msg
        fields = amrlog.fields_of(msg)
        tail = [str(rec.timestamp)] if log_time else []
        arrays = [(n, d) for n, _t, d in fields if d]
        if not arrays:
            rows.append([fmt(getattr(msg, n), t) for n, t, _d in fields] + tail)
            continue
        n_el = min(len(getattr(msg, n)) for n, _d in arrays)
        if hasattr(msg, COUNT_FIELD):
            n_el = max(0, min(n_el, int(getattr(msg, COUNT_FIELD))))
        for i in range(n_el):
            row = [str(k), str(i)]
            for n, t, d in fields:
                v = getattr(msg, n)
                row.append(fmt(v[i], t) if d else fmt(v, t))
            rows.append(row + tail)
    return rows


def export(log: amrlog.AmrLog, out_dir: str, log_time: bool = False) -> list[tuple[str, int]]:
    """Write one CSV per decoded channel; returns (path, data rows) per file."""
    os.makedirs(out_dir, exist_ok=True)
    written: list[tuple[str, int]] = []
    used: dict[str, str] = {}
    for channel in log.channels():
        recs = log.channel_records(channel)
        name = csv_name(channel)
        if name in used and used[name] != channel:
            name = name[:-4] + f"_{len(used)}.csv"
        used[name] = channel
        path = os.path.join(out_dir, name)
        # one type per channel is the LCM convention; keep the records of the first type
        cls = type(recs[0].msg)
        same = [r for r in recs if type(r.msg) is cls]
        if len(same) != len(recs):
            print(f"{PROG}: warning: {channel}: {len(recs) - len(same)} message(s) of another "
                  f"type than {cls.__name__} skipped", file=sys.stderr)
        rows = rows_for(same, log_time)
        try:
            with open(path, "w", newline="", encoding="utf-8") as f:
                w = csv.writer(f, lineterminator="\n")
                w.writerow(header_for(cls, log_time))
                w.writerows(rows)
        except OSError as exc:  # a write or the close (disk full, file too large): name the file
            raise OSError(exc.errno, exc.strerror, path) from None
        written.append((path, len(rows)))
    return written


def main(argv: Sequence[str] | None = None) -> int:
    """CLI: export every channel of a log to CSV and print the files with their row counts."""
    ap = argparse.ArgumentParser(
        description="Export an AMR LCM log to CSV, one file per channel (AMR0/STATE -> "
                    "AMR0_STATE.csv) with a header row of field names in the message's field "
                    "order. Scalar messages: one row per message. Messages with fixed arrays "
                    "(PATH x[], y[]): one row per point, with leading columns msg (message "
                    "number on the channel, 0-based) and point (0-based), only the first "
                    "n_points points, scalar fields repeated on every row.",
        epilog="Floats are written with %.9g (float32 round-trips), booleans as 1/0. "
               "Prints each file written and its number of data rows.")
    ap.add_argument("log", help="LCM log file (amr_sim run --log, or lcm-logger)")
    ap.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    ap.add_argument("--channels", metavar="REGEX", default=None,
                    help="export only channels matching this Python regular expression "
                         "(full match), e.g. 'AMR1/.*'")
    ap.add_argument("--log-time", action="store_true",
                    help="add a last column log_timestamp: the log's event timestamp in us")
    amrlog.add_lcmtypes_argument(ap)
    args = ap.parse_args(argv)
    try:
        if args.channels:
            re.compile(args.channels)
    except re.error as exc:
        print(f"{PROG}: error: --channels: bad regular expression '{args.channels}': {exc}",
              file=sys.stderr)
        return 1
    try:
        log = amrlog.load(args.log, args.lcmtypes, args.channels)
    except amrlog.AmrLogError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 1
    amrlog.warn_undecoded(log, PROG)
    if not log.channels():
        print(f"{PROG}: error: {args.log}: no amr_msgs messages"
              + (f" on channels matching '{args.channels}'" if args.channels else ""),
              file=sys.stderr)
        return 1
    try:
        written = export(log, args.out, args.log_time)
    except OSError as exc:
        print(f"{PROG}: error: --out: write to {exc.filename or args.out}: {exc.strerror}",
              file=sys.stderr)
        return 1
    return print_stdout(PROG, "\n".join(f"{path}\t{n} rows" for path, n in written))


if __name__ == "__main__":
    sys.exit(main())
