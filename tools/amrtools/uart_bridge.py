"""Bridge the firmware's UART telemetry into LCM: an LCM log and/or live.

The firmware (hal/ports/cortex_m) frames every LCM-encoded message it sends
(firmware/include/amr/frame.h): sync 0xA5 0x5A, version 1, channel length,
payload length (LE16), utime (LE64, the target's clock in microseconds),
channel (printable ASCII), payload, CRC-16/CCITT-FALSE (LE) of everything
after the sync.
This tool reads such a byte stream -- a file QEMU wrote with
``-serial file:FILE``, a pipe (``-serial stdio`` | this tool), or a serial
device (put in raw mode at ``--baud``) -- decodes it with the same rule as the C decoder (a frame is taken
where a complete frame with a good checksum starts, otherwise one byte is
skipped), and

* ``--log OUT.lcm`` writes every frame as an LCM log event (the frame's
  utime as the event time), readable by lcm-logplayer, amr_plot,
  amr_log2csv and amr_monitor like a log of ``amr_sim run``;
* ``--lcm-url URL`` republishes every frame live on LCM.

It prints a one-line JSON summary (frames, bytes skipped, checksum errors,
frames per channel) on stdout. Exit status: 0 done, 1 bad input (cannot
open a file, bad option) or an output that could not be written whole (the
log or stdout: "uart_bridge: write to PATH: REASON"), 2 the stream held no
frame at all.

Examples::

    qemu-system-arm ... -serial file:uart.bin
    python -m amrtools.uart_bridge uart.bin --log target.lcm
    qemu-system-arm ... -serial stdio | python -m amrtools.uart_bridge - --lcm-url udpm://239.255.76.67:7667?ttl=0
"""
from __future__ import annotations

import argparse
import binascii
import errno
import json
import os
import struct
import sys
from collections import Counter
from dataclasses import dataclass
from typing import BinaryIO, Callable, Iterator, Sequence

from amrtools.outputs import print_stdout

PROG = "uart_bridge"

SYNC = b"\xa5\x5a"
VERSION = 1
HEADER = 14
TRAILER = 2
MAX_CHANNEL = 32     # AMR_FRAME_MAX_CHANNEL
MAX_PAYLOAD = 1024   # AMR_FRAME_MAX_PAYLOAD


@dataclass
class Frame:
    """One decoded frame."""

    utime: int
    channel: str
    payload: bytes


def crc16(data: bytes) -> int:
    """CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF), as amr_crc16."""
    return binascii.crc_hqx(data, 0xFFFF)


def encode(utime: int, channel: str, payload: bytes) -> bytes:
    """One frame (the firmware's amr_frame_encode)."""
    ch = channel.encode("ascii")
    if not 1 <= len(ch) <= MAX_CHANNEL or len(payload) > MAX_PAYLOAD:
        raise ValueError("channel or payload too long for a frame")
    if any(not 0x21 <= c <= 0x7E for c in ch):
        raise ValueError(f"channel {channel!r}: printable ASCII without spaces only")
    body = struct.pack("<BBHq", VERSION, len(ch), len(payload), utime) + ch + payload
    return SYNC + body + struct.pack("<H", crc16(body))


class Decoder:
    """Streaming frame decoder with the C decoder's resynchronisation rule."""

    def __init__(self) -> None:
        self.buf = bytearray()
        self.frames = 0
        self.skipped = 0
        self.crc_errors = 0

    def _candidate_bad(self) -> bool:
        b = self.buf
        n = len(b)
        return (b[0] != SYNC[0] or (n >= 2 and b[1] != SYNC[1]) or (n >= 3 and b[2] != VERSION)
                or (n >= 4 and not 1 <= b[3] <= MAX_CHANNEL)
                or (n >= 6 and (b[4] | (b[5] << 8)) > MAX_PAYLOAD))

    def feed(self, data: bytes) -> Iterator[Frame]:
        """Feed bytes; yields every frame completed by them, in order."""
        for byte in data:
            self.buf.append(byte)
            yield from self._process()

    def flush(self) -> Iterator[Frame]:
        """The stream has ended: skip the incomplete candidate, deliver what follows it."""
        while self.buf:
            self.skipped += 1
            del self.buf[0]
            yield from self._process()

    def _process(self) -> Iterator[Frame]:
        while self.buf:
            if self._candidate_bad():
                self.skipped += 1
                del self.buf[0]
                continue
            if len(self.buf) < HEADER:
                return
            cl = self.buf[3]
            pl = self.buf[4] | (self.buf[5] << 8)
            total = HEADER + cl + pl + TRAILER
            if len(self.buf) < total:
                return
            if any(not 0x21 <= c <= 0x7E for c in self.buf[HEADER:HEADER + cl]):
                self.skipped += 1
                del self.buf[0]
                continue
            body = bytes(self.buf[2:total - 2])
            if struct.unpack_from("<H", self.buf, total - 2)[0] != crc16(body):
                self.crc_errors += 1
                self.skipped += 1
                del self.buf[0]
                continue
            utime = struct.unpack_from("<q", self.buf, 6)[0]
            channel = bytes(self.buf[HEADER:HEADER + cl]).decode("latin-1")
            payload = bytes(self.buf[HEADER + cl:HEADER + cl + pl])
            del self.buf[:total]
            self.frames += 1
            yield Frame(utime, channel, payload)


LOG_MAGIC = 0xEDA1DA01


class OutputError(Exception):
    """A write to an output failed; str(exc) is the message after "uart_bridge: "."""


class LogWriter:
    """An LCM log file in liblcm's eventlog format (per event, big-endian:
    magic, event number, utime, channel length, data length; then channel
    and data), written through Python's own file: every failed write, flush
    or close raises. lcm.EventLog's close reports nothing, so its last
    buffered events could be lost without a word."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.f = open(path, "wb")
        self.n = 0

    def _failed(self, exc: OSError) -> OutputError:
        return OutputError(f"write to {self.path}: {exc.strerror or exc}")

    def write_event(self, utime: int, channel: str, data: bytes) -> None:
        ch = channel.encode("latin-1")
        head = struct.pack(">IqqII", LOG_MAGIC, self.n, utime, len(ch), len(data))
        try:
            self.f.write(head + ch + data)
        except OSError as exc:
            raise self._failed(exc) from None
        self.n += 1

    def close(self) -> None:
        """Flushes and closes (again: nothing); OutputError when that fails."""
        try:
            self.f.close()
        except OSError as exc:
            raise self._failed(exc) from None


def set_raw(fd: int, baud: int) -> None:
    """Raw 8N1 at baud, no flow control or line discipline (a serial device)."""
    import termios
    import tty
    speed = getattr(termios, f"B{baud}", None)
    if speed is None:
        raise ValueError(f"{baud} is not a standard line speed")
    tty.setraw(fd)
    attrs = termios.tcgetattr(fd)
    attrs[0] &= ~(termios.IXON | termios.IXOFF | termios.IXANY)
    attrs[2] = (attrs[2] & ~(termios.CSIZE | termios.PARENB | termios.CSTOPB | termios.CRTSCTS)) \
        | termios.CS8 | termios.CREAD | termios.CLOCAL
    attrs[4] = attrs[5] = speed
    termios.tcsetattr(fd, termios.TCSANOW, attrs)


def bridge(stream: BinaryIO, sinks: Sequence[Callable[[Frame], None]], chunk: int = 4096) -> dict:
    """Decode a whole stream into the sinks; returns the summary."""
    channels: Counter[str] = Counter()
    dec = Decoder()
    read = stream.read1 if hasattr(stream, "read1") else stream.read
    while True:
        try:
            data = read(chunk)
        except OSError as exc:
            if exc.errno == errno.EIO:  # a serial line or pty whose other end hung up
                break
            raise
        if not data:
            break
        for frame in dec.feed(data):
            channels[frame.channel] += 1
            for sink in sinks:
                sink(frame)
    for frame in dec.flush():
        channels[frame.channel] += 1
        for sink in sinks:
            sink(frame)
    return {"frames": dec.frames, "bytes_skipped": dec.skipped,
            "crc_errors": dec.crc_errors, "channels": dict(sorted(channels.items()))}


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Decode the firmware's framed UART telemetry into an "
                                 "LCM log and/or republish it on LCM.")
    ap.add_argument("input", help="byte stream: a file, a serial device, or '-' for stdin")
    ap.add_argument("--log", metavar="OUT.lcm", help="write an LCM log file")
    ap.add_argument("--lcm-url", metavar="URL", help="republish live on LCM at URL")
    ap.add_argument("--baud", type=int, default=115200,
                    help="for a serial device: the line speed (default 115200); the device is "
                         "put in raw mode (8N1, no flow control, no line editing)")
    args = ap.parse_args(argv)
    sinks: list[Callable[[Frame], None]] = []
    closers: list[Callable[[], None]] = []
    if args.log or args.lcm_url:
        if args.log:
            try:
                log = LogWriter(args.log)
            except OSError as exc:
                print(f"uart_bridge: --log: cannot write '{args.log}': {exc.strerror or exc}",
                      file=sys.stderr)
                return 1
            sinks.append(lambda f: log.write_event(f.utime, f.channel, f.payload))
            closers.append(log.close)
        if args.lcm_url:
            try:
                import lcm  # the official bindings (tools/requirements.txt)
            except ImportError as exc:
                print(f"uart_bridge: the lcm Python package is missing ({exc})", file=sys.stderr)
                return 1
            try:
                lc = lcm.LCM(args.lcm_url)
            except (RuntimeError, OSError) as exc:
                print(f"uart_bridge: --lcm-url: '{args.lcm_url}': {exc}", file=sys.stderr)
                return 1
            sinks.append(lambda f: lc.publish(f.channel, f.payload))
    try:
        stream = sys.stdin.buffer if args.input == "-" else open(args.input, "rb", buffering=0)
    except OSError as exc:
        print(f"uart_bridge: cannot open '{args.input}': {exc.strerror}", file=sys.stderr)
        return 1
    if args.input != "-" and os.isatty(stream.fileno()):
        try:
            set_raw(stream.fileno(), args.baud)
        except (OSError, ValueError) as exc:
            stream.close()
            print(f"uart_bridge: --baud: cannot set '{args.input}' to raw {args.baud} baud: {exc}",
                  file=sys.stderr)
            return 1
    try:
        summary = bridge(stream, sinks)
        for close in closers:
            close()
    except OutputError as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 1
    finally:
        if stream is not sys.stdin.buffer:
            stream.close()
        for close in closers:  # after a failure: closed already, or closing quietly
            try:
                close()
            except OutputError:
                pass
    if print_stdout(PROG, json.dumps(summary)) != 0:
        return 1
    return 0 if summary["frames"] > 0 else 2


if __name__ == "__main__":
    sys.exit(main())
