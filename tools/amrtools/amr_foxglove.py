"""A live bridge from LCM to Foxglove (issue 20, item 2).

``amr-foxglove --lcm-url URL [--map MAP.yaml | --scenario S.yaml] [--port 8765]`` subscribes
to the robots' LCM channels (``AMR[0-9]+/.*``) and serves the topics of ``amr-log2mcap``
(:mod:`amrtools.foxglove_conv`, the same conversion) over the Foxglove WebSocket protocol
(``foxglove-sdk``) on ``--host`` (default 127.0.0.1, this machine only). In Foxglove: Open
connection -> Foxglove WebSocket -> ``ws://127.0.0.1:8765``, and import the layout
``tools/foxglove/amr_layout.json``.

Times: a robot's first message fixes the offset between its utime (simulated time) and the
wall clock, so that its messages are stamped in wall time (Foxglove's live timeline); a
robot whose utime goes backwards (a new ``amr_sim`` run) gets a new offset and the map is
sent again as the map file has it (a scenario's events are applied anew). The map and the
last path and reference of each robot are sent again every ``--latch-period`` seconds, for
the clients that connect late. Runs until SIGINT or SIGTERM (exit 0). With ``--port 0`` the
system picks the port; the first line on stdout says where the server listens.
"""
from __future__ import annotations

import argparse
import re
import select
import signal
import sys
import time
from types import FrameType
from typing import Any, Sequence

import foxglove

from amrtools import amrlog
from amrtools.foxglove_conv import Converter, ConvError, Message, load_world, message_time_ns
from amrtools.outputs import print_stdout

PROG = "amr_foxglove"
DEFAULT_CHANNELS = "AMR[0-9]+/.*"


class Bridge:
    """LCM messages in, Foxglove channels of one SDK context out."""

    def __init__(self, conv: Converter, ctx: foxglove.Context, decoder: amrlog.Decoder) -> None:
        self.conv = conv
        self.ctx = ctx
        self.decoder = decoder
        self.channels: dict[str, foxglove.Channel] = {}
        self.offsets: dict[str, int] = {}
        self.last_utime: dict[str, int] = {}
        self.received = 0
        self.undecoded = 0

    def send(self, m: Message, log_time: int | None = None) -> None:
        ch = self.channels.get(m.topic)
        if ch is None:
            schema = foxglove.Schema(name=m.schema.name, encoding=m.schema.encoding, data=m.schema.data)
            ch = self.channels[m.topic] = foxglove.Channel(
                m.topic, schema=schema, message_encoding=m.encoding, context=self.ctx)
        ch.log(m.data, log_time=m.log_time if log_time is None else log_time)

    def start_map(self) -> None:
        """The map as the file has it, at time 0 of the simulation = now."""
        now = time.time_ns()
        for m in self.conv.map_updates(now, offset_ns=now):
            self.send(m)

    def offset(self, robot: str, t_ns: int) -> int:
        """utime -> wall time offset of a robot; a new one when its utime goes backwards."""
        if robot not in self.offsets or t_ns < self.last_utime.get(robot, t_ns):
            fresh = robot in self.offsets
            self.offsets[robot] = time.time_ns() - t_ns
            if fresh:
                self.conv.reset_map()
        self.last_utime[robot] = t_ns
        return self.offsets[robot]

    def handle(self, channel: str, data: bytes) -> None:
        """LCM callback: decode, convert, send."""
        self.received += 1
        msg = self.decoder.decode(data)
        if msg is None:
            self.undecoded += 1
            return
        robot, _topic = amrlog.split_channel(channel)
        now_us = time.time_ns() // 1000
        off = self.offset(robot, message_time_ns(msg, now_us))
        for m in self.conv.convert(channel, msg, now_us, offset_ns=off):
            self.send(m)

    def relatch(self) -> None:
        """Send the map and the last SceneUpdates again, stamped now."""
        now = time.time_ns()
        for m in list(self.conv.latched.values()):
            self.send(m, log_time=now)


def serve(args: argparse.Namespace, conv: Converter, decoder: amrlog.Decoder, lcm: Any) -> int:
    """Run the bridge until SIGINT or SIGTERM."""
    try:
        lc = lcm.LCM(args.lcm_url)
    except (RuntimeError, OSError, ValueError) as exc:
        print(f"{PROG}: error: --lcm-url {args.lcm_url}: {exc}", file=sys.stderr)
        return 1
    ctx = foxglove.Context()
    try:
        server = foxglove.start_server(name="amr-planner", host=args.host, port=args.port, context=ctx)
    except Exception as exc:  # noqa: BLE001 - the SDK raises its own error types (port in use, ...)
        print(f"{PROG}: error: cannot serve on {args.host}:{args.port}: {exc}", file=sys.stderr)
        return 1
    bridge = Bridge(conv, ctx, decoder)
    lc.subscribe(args.channels, bridge.handle)
    stop: list[int] = []

    def on_signal(signum: int, _frame: FrameType | None) -> None:
        stop.append(signum)

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    rc = print_stdout(PROG, f"{PROG}: serving ws://{args.host}:{server.port} (Foxglove WebSocket), "
                            f"LCM {args.lcm_url} channels {args.channels}")
    bridge.start_map()
    next_latch = time.monotonic() + args.latch_period
    try:
        while not stop and rc == 0:
            # select, not lc.handle_timeout: a signal during the wait is not an LCM error
            readable, _w, _x = select.select([lc.fileno()], [], [], 0.1)
            if readable and not stop:
                try:
                    lc.handle()
                except OSError as exc:
                    print(f"{PROG}: error: LCM: {exc}", file=sys.stderr)
                    rc = 1
            if time.monotonic() >= next_latch:
                bridge.relatch()
                next_latch = time.monotonic() + args.latch_period
    finally:
        server.stop()
    return rc


def main(argv: Sequence[str] | None = None) -> int:
    """CLI: bridge LCM to Foxglove until interrupted."""
    ap = argparse.ArgumentParser(
        description="Serve the AMR LCM channels live over the Foxglove WebSocket protocol: the "
                    "topics of amr-log2mcap (poses, paths, references, events, the LCM "
                    "messages as JSON, the map as foxglove.Grid).",
        epilog="In Foxglove: Open connection -> Foxglove WebSocket -> ws://127.0.0.1:PORT, then "
               "import the layout tools/foxglove/amr_layout.json. Stops on SIGINT/SIGTERM.")
    ap.add_argument("--lcm-url", default=amrlog.DEFAULT_URL,
                    help=f"LCM URL to listen on (default {amrlog.DEFAULT_URL}, amr_sim's)")
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--map", metavar="MAP.yaml", help="the map to show (ROS map_server YAML)")
    src.add_argument("--scenario", metavar="S.yaml",
                     help="a scenario file: its map, and its timed events as map updates")
    ap.add_argument("--host", default="127.0.0.1", help="address to serve on (default 127.0.0.1)")
    ap.add_argument("--port", type=int, default=8765, help="TCP port (default 8765; 0: any free one)")
    ap.add_argument("--channels", metavar="REGEX", default=DEFAULT_CHANNELS,
                    help=f"LCM channels to subscribe to (LCM regex, default '{DEFAULT_CHANNELS}')")
    ap.add_argument("--latch-period", type=float, default=1.0, metavar="S",
                    help="seconds between re-sends of the map and the last paths (default 1)")
    amrlog.add_lcmtypes_argument(ap)
    args = ap.parse_args(argv)
    if not 0 <= args.port <= 65535:
        print(f"{PROG}: error: --port {args.port}: want 0..65535", file=sys.stderr)
        return 1
    if not args.latch_period > 0:
        print(f"{PROG}: error: --latch-period {args.latch_period}: want > 0", file=sys.stderr)
        return 1
    try:
        re.compile(args.channels)
        world = load_world(args.map, args.scenario)
        lcm = amrlog._import_lcm()
        decoder = amrlog.Decoder(amrlog.import_msgs(args.lcmtypes))
    except re.error as exc:
        print(f"{PROG}: error: --channels: bad regular expression '{args.channels}': {exc}",
              file=sys.stderr)
        return 1
    except (ConvError, amrlog.AmrLogError) as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 1
    return serve(args, Converter(world), decoder, lcm)


if __name__ == "__main__":
    sys.exit(main())
