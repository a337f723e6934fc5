"""Convert an AMR LCM log into an MCAP file for Foxglove (issue 20).

``amr-log2mcap LOG.lcm -o OUT.mcap [--map MAP.yaml | --scenario S.yaml]`` writes, for every
robot prefix and channel found in the log, the topics of :mod:`amrtools.foxglove_conv`:
each LCM channel ``C`` as ``/C`` (JSON with a JSON schema per LCM type: every field plots),
the poses (STATE, TRUTH) as foxglove.FrameTransform (``map`` -> ``AMR<id>/base_link``) and
foxglove.PoseInFrame, the planned paths (PATH) and the shared references (TRAJ) as
foxglove.SceneUpdate line strips, the EVENTs as foxglove.Log, and the map of --map or of
the scenario (--scenario) as foxglove.Grid on ``/map``, again after each of the scenario's
timed events. Log and publish times are the messages' utime (simulated time).

Each MCAP channel's metadata names the LCM channel it comes from (``lcm_channel``) and its
LCM type (``lcm_type``). Open the file in Foxglove (Open local file) with the layout
``tools/foxglove/amr_layout.json`` (Layout -> Import from file).
"""
from __future__ import annotations

import argparse
import sys
from collections import Counter
from typing import Sequence

from mcap.writer import Writer

from amrtools import amrlog
from amrtools.foxglove_conv import Converter, ConvError, Message, load_world, message_time_ns
from amrtools.outputs import print_stdout

PROG = "amr_log2mcap"
LIBRARY = "amrtools amr_log2mcap"


class McapOut:
    """An MCAP writer that registers each schema and topic on first use."""

    def __init__(self, writer: Writer) -> None:
        self.writer = writer
        self.schemas: dict[tuple[str, str, bytes], int] = {}
        self.channels: dict[str, int] = {}
        self.counts: Counter = Counter()

    def add(self, m: Message, metadata: dict[str, str]) -> None:
        cid = self.channels.get(m.topic)
        if cid is None:
            key = (m.schema.name, m.schema.encoding, m.schema.data)
            sid = self.schemas.get(key)
            if sid is None:
                sid = self.schemas[key] = self.writer.register_schema(*key)
            cid = self.channels[m.topic] = self.writer.register_channel(
                m.topic, m.encoding, sid, metadata)
        self.writer.add_message(cid, m.log_time, m.data, m.publish_time, self.counts[m.topic])
        self.counts[m.topic] += 1


def amrlog_time_ns(rec: amrlog.Record) -> int:
    """A record's time as the converter stamps it, ns."""
    return message_time_ns(rec.msg, rec.timestamp)


def convert(log: amrlog.AmrLog, conv: Converter, out: McapOut, map_source: str) -> None:
    """Every decoded record of the log, in log order, then the map updates still due."""
    map_meta = {"source": map_source}
    for rec in log.records:
        meta = {"lcm_channel": rec.channel,
                "lcm_type": f"{amrlog.MSG_PACKAGE}.{amrlog.type_name(rec.msg)}"}
        for m in conv.convert(rec.channel, rec.msg, rec.timestamp):
            out.add(m, map_meta if m.topic == "/map" else meta)
    t_end = max((amrlog_time_ns(r) for r in log.records), default=0)
    for m in conv.map_updates(t_end, final=True):
        out.add(m, map_meta)


def write_mcap(log: amrlog.AmrLog, conv: Converter, path: str, map_source: str) -> McapOut:
    """Write the MCAP file; OSError names the file."""
    try:
        with open(path, "wb") as f:
            writer = Writer(f)
            writer.start(profile="", library=LIBRARY)
            out = McapOut(writer)
            convert(log, conv, out, map_source)
            writer.finish()
    except OSError as exc:  # a write, the summary or the close (disk full, file too large)
        raise OSError(exc.errno, exc.strerror, path) from None
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """CLI: convert LOG into OUT and print the topics written with their message counts."""
    ap = argparse.ArgumentParser(
        description="Convert an AMR LCM log into an MCAP file for Foxglove: per robot prefix "
                    "AMR<id> and channel found in the log, the LCM messages as JSON (a JSON "
                    "schema per LCM type), poses as foxglove.FrameTransform (map -> "
                    "AMR<id>/base_link) and foxglove.PoseInFrame, PATH and TRAJ as "
                    "foxglove.SceneUpdate lines, EVENT as foxglove.Log, and the map as "
                    "foxglove.Grid on /map (updated at the scenario's timed events).",
        epilog="Times are the messages' utime (simulated time). Open OUT in Foxglove (Open "
               "local file) and import the layout tools/foxglove/amr_layout.json.")
    ap.add_argument("log", help="LCM log file (amr_sim run --log, or lcm-logger)")
    ap.add_argument("-o", "--out", required=True, metavar="OUT.mcap", help="the MCAP file to write")
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--map", metavar="MAP.yaml", help="the map to show (ROS map_server YAML)")
    src.add_argument("--scenario", metavar="S.yaml",
                     help="a scenario file: its map, and its timed events as map updates")
    amrlog.add_lcmtypes_argument(ap)
    args = ap.parse_args(argv)
    try:
        world = load_world(args.map, args.scenario)
        log = amrlog.load(args.log, args.lcmtypes)
    except (ConvError, amrlog.AmrLogError) as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 1
    amrlog.warn_undecoded(log, PROG)
    if not log.records:
        print(f"{PROG}: error: {args.log}: no amr_msgs messages", file=sys.stderr)
        return 1
    try:
        out = write_mcap(log, Converter(world), args.out, args.scenario or args.map or "")
    except OSError as exc:
        print(f"{PROG}: error: -o: write to {exc.filename or args.out}: {exc.strerror}",
              file=sys.stderr)
        return 1
    lines = [f"{args.out}: {sum(out.counts.values())} messages on {len(out.counts)} topics"]
    lines += [f"  {t}\t{n}" for t, n in sorted(out.counts.items())]
    return print_stdout(PROG, "\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
