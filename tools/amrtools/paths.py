"""Where things are: the repository this package sits in, its build outputs, its reports.

The package is installed editable (`make venv`), so its files stay in the
checkout, tools/amrtools/, and the repository is two folders up. The tools
read the repository's maps/ and write its reports; they are not meant to be
used from a copy installed elsewhere.
"""
from __future__ import annotations

import os
import sys

#: the checkout: tools/amrtools/paths.py -> the repository root
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
#: the host build of `make build` (CMakePresets.json, preset host-release)
HOST_BUILD = os.path.join(REPO, "build", "host-release")
#: the amr_sim binary of that build
DEFAULT_AMR_SIM = os.path.join(HOST_BUILD, "sim_host", "amr_sim")
#: the Python LCM types lcm-gen writes at build time (package amr_msgs)
DEFAULT_LCMTYPES = os.path.join(HOST_BUILD, "lcmtypes")
#: the reports make generates (docs/ itself holds what people write)
REPORTS = os.path.join(REPO, "docs", "reports")


def repo_path(*parts: str) -> str:
    """A path inside the repository."""
    return os.path.join(REPO, *parts)


def write_atomic(path: str, text: str, encoding: str = "ascii") -> None:
    """TEXT into PATH whole or not at all (a temporary file beside it, then renamed): a build
    that stops half-way never leaves a truncated generated source."""
    tmp = path + ".tmp"
    with open(tmp, "w", encoding=encoding) as f:
        f.write(text)
    os.replace(tmp, path)


def write_output(path: str, text: str) -> None:
    """A report: to PATH, or to stdout for '-'."""
    if path == "-":
        sys.stdout.write(text)
        return
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
