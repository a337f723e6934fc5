"""Outputs that cannot lie: a write that fails (disk full, file too large, a
closed pipe) ends a tool with one line on stderr and exit 1, never with a
traceback and never with exit 0 (DESIGN.md 3, as amr_sim does).

Python keeps what it could not write in the stream's buffer and tries again
at exit, which prints "Exception ignored ..." and exits 120; after a failed
write to stdout :func:`stdout_failed` points file descriptor 1 at /dev/null
so that the exit is quiet and the status is the tool's.
"""
from __future__ import annotations

import os
import sys


def stdout_failed(prog: str, exc: OSError) -> int:
    """One line "PROG: write to stdout: REASON" on stderr; 1."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):
        pass
    print(f"{prog}: write to stdout: {exc.strerror or exc}", file=sys.stderr)
    return 1


def print_stdout(prog: str, text: str) -> int:
    """TEXT and a newline on stdout, flushed: 0, or 1 after stdout_failed."""
    try:
        sys.stdout.write(text + "\n")
        sys.stdout.flush()
    except OSError as exc:
        return stdout_failed(prog, exc)
    return 0
