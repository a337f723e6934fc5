"""bench_peers' harness: the problems and the firmware's own cost and collision checks that
the peers run on (libamr_peer_cost.so through ctypes, bench/peers/peer_cost.c).

A problem is a scenario file's first robot (maps/scenarios/NAME.yaml) with its
L* from amrtools.refpath; the library is built by bench/peers/CMakeLists.txt
(make bench-peers) or, for the tests, compiled here with amr_core's C flags.
"""
from __future__ import annotations

import ctypes
import math
import os
import re
import subprocess
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import yaml

from amrtools.paths import REPO

PAPER_K = 6                 # amr_sim plan --paper: K = 6 waypoints
POP, ITERS = 50, 100        # the paper's budget

# Sources of the ctypes library when it is compiled here (tests), as
# bench/peers/CMakeLists.txt builds it: the firmware core but mission.c (the
# one file that needs the LCM message types), amr_sim's map loaders (YAML with
# PGM or PNG images, MovingAI), the shim.
def _loader_sources() -> tuple[str, ...]:
    """The loaders' C files, from the one list the CMake builds use."""
    with open(os.path.join(REPO, "sim_host", "loader_sources.cmake")) as f:
        names = re.findall(r"CMAKE_CURRENT_LIST_DIR\}/([a-z_]+\.c)", f.read())
    return tuple("sim_host/" + n for n in names)


LIB_HOST_SOURCES = _loader_sources() + ("bench/peers/peer_cost.c",)


def lib_sources() -> list[str]:
    """Absolute paths of the library's C sources."""
    fw = os.path.join(REPO, "firmware", "src")
    hal_layer = ("robot_model.c", "drive.c", "peers.c", "aside.c")  # and mission*.c: hal.h
    core = sorted(os.path.join(fw, f) for f in os.listdir(fw)
                  if f.endswith(".c") and not f.startswith("mission") and f not in hal_layer)
    return core + [os.path.join(REPO, s) for s in LIB_HOST_SOURCES]
# The C flags of amr_core (CMakeLists.txt, amr_strict; host-release -O2).
LIB_CFLAGS = ("-std=c99", "-O2", "-DNDEBUG", "-ffp-contract=off", "-fno-fast-math",
              "-D_POSIX_C_SOURCE=200809L", "-fPIC", "-shared")


class BenchError(Exception):
    """A one-line message for the user (bad input, a tool that failed)."""


# --------------------------------------------------------------------------
# The C cost through ctypes

class PeerLib:
    """libamr_peer_cost.so: the firmware's amr_path_cost and exact collision checks."""

    def __init__(self, path: str) -> None:
        try:
            lib = ctypes.CDLL(os.path.abspath(path))
        except OSError as e:
            raise BenchError(f"{path}: cannot load the cost library ({e})") from e
        f32, u16, u32 = ctypes.c_float, ctypes.c_uint16, ctypes.c_uint32
        fp = ctypes.POINTER(ctypes.c_float)
        dp = ctypes.POINTER(ctypes.c_double)
        lib.peer_open.restype = ctypes.c_void_p
        lib.peer_open.argtypes = [ctypes.c_char_p, f32, f32, f32, f32, f32, u16,
                                  ctypes.c_char_p, ctypes.c_size_t]
        lib.peer_close.argtypes = [ctypes.c_void_p]
        lib.peer_bounds.argtypes = [ctypes.c_void_p, fp, fp]
        lib.peer_extent.argtypes = [ctypes.c_void_p, fp]
        lib.peer_cost.restype = f32
        lib.peer_cost.argtypes = [ctypes.c_void_p, fp, fp, ctypes.POINTER(u32), ctypes.POINTER(u32)]
        lib.peer_cost_batch.argtypes = [ctypes.c_void_p, dp, u32, dp]
        for name in ("peer_point_free",):
            getattr(lib, name).restype = ctypes.c_int
            getattr(lib, name).argtypes = [ctypes.c_void_p, f32, f32]
        lib.peer_segment_free.restype = ctypes.c_int
        lib.peer_segment_free.argtypes = [ctypes.c_void_p, f32, f32, f32, f32]
        lib.peer_polyline_free.restype = ctypes.c_int
        lib.peer_polyline_free.argtypes = [ctypes.c_void_p, fp, u32]
        lib.peer_evaluations.restype = ctypes.c_uint64
        lib.peer_evaluations.argtypes = [ctypes.c_void_p]
        self.lib = lib
        self.path = path

    def open(self, map_yaml: str, start: Sequence[float], goal: Sequence[float],
             clearance: float, waypoints: int) -> "PeerProblem":
        """Loads the map with amr_sim's loader and sets up the problem."""
        msg = ctypes.create_string_buffer(512)
        h = self.lib.peer_open(map_yaml.encode(), start[0], start[1], goal[0], goal[1],
                               clearance, waypoints, msg, len(msg))
        if not h:
            raise BenchError(msg.value.decode(errors="replace") or f"{map_yaml}: cannot open")
        return PeerProblem(self, h, waypoints)


class PeerProblem:
    """One map + start/goal/clearance/K, with the firmware's cost and checks."""

    def __init__(self, lib: PeerLib, handle: int, waypoints: int) -> None:
        self._lib = lib.lib
        self._h = ctypes.c_void_p(handle)
        self.k = waypoints
        self.dim = 2 * waypoints
        self._one = np.zeros(1, dtype=np.float64)

    def close(self) -> None:
        """Frees the map."""
        if self._h:
            self._lib.peer_close(self._h)
            self._h = ctypes.c_void_p(0)

    def __enter__(self) -> "PeerProblem":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Per-coordinate bounds of the optimizers (the map shrunk by the clearance)."""
        lo = np.zeros(self.dim, dtype=np.float32)
        hi = np.zeros(self.dim, dtype=np.float32)
        fp = ctypes.POINTER(ctypes.c_float)
        self._lib.peer_bounds(self._h, lo.ctypes.data_as(fp), hi.ctypes.data_as(fp))
        return lo.astype(np.float64), hi.astype(np.float64)

    def extent(self) -> tuple[float, float, float, float, float]:
        """(origin x, origin y, width m, height m, resolution)."""
        out = np.zeros(5, dtype=np.float32)
        self._lib.peer_extent(self._h, out.ctypes.data_as(ctypes.POINTER(ctypes.c_float)))
        return tuple(float(v) for v in out)  # type: ignore[return-value]

    def cost_terms(self, wp: Sequence[float]) -> tuple[float, float, int, int]:
        """(cost, length, bad segments, violations) of start -> wp (2K floats) -> goal."""
        a = np.ascontiguousarray(np.asarray(wp, dtype=np.float64).reshape(-1), dtype=np.float32)
        if a.size != self.dim:
            raise BenchError(f"path has {a.size} coordinates, expected {self.dim}")
        ln, bad, viol = ctypes.c_float(), ctypes.c_uint32(), ctypes.c_uint32()
        c = self._lib.peer_cost(self._h, a.ctypes.data_as(ctypes.POINTER(ctypes.c_float)),
                                ctypes.byref(ln), ctypes.byref(bad), ctypes.byref(viol))
        return float(c), float(ln.value), int(bad.value), int(viol.value)

    def cost(self, x: np.ndarray) -> float:
        """Cost of one solution vector (2K, float64, rounded to float as the firmware holds it)."""
        a = np.ascontiguousarray(x, dtype=np.float64)
        dp = ctypes.POINTER(ctypes.c_double)
        self._lib.peer_cost_batch(self._h, a.ctypes.data_as(dp), 1, self._one.ctypes.data_as(dp))
        return float(self._one[0])

    def cost_batch(self, x: np.ndarray) -> np.ndarray:
        """Costs of n solution vectors (n, 2K)."""
        a = np.ascontiguousarray(x, dtype=np.float64)
        n = a.shape[0]
        out = np.empty(n, dtype=np.float64)
        dp = ctypes.POINTER(ctypes.c_double)
        self._lib.peer_cost_batch(self._h, a.ctypes.data_as(dp), n, out.ctypes.data_as(dp))
        return out

    def point_free(self, x: float, y: float) -> bool:
        """amr_point_free at the problem's clearance."""
        return bool(self._lib.peer_point_free(self._h, x, y))

    def segment_free(self, ax: float, ay: float, bx: float, by: float) -> bool:
        """amr_segment_free at the problem's clearance."""
        return bool(self._lib.peer_segment_free(self._h, ax, ay, bx, by))

    def polyline_free(self, pts: Sequence[Sequence[float]]) -> bool:
        """amr_polyline_free of the points at the problem's clearance."""
        a = np.ascontiguousarray(np.asarray(pts, dtype=np.float64).reshape(-1), dtype=np.float32)
        return bool(self._lib.peer_polyline_free(
            self._h, a.ctypes.data_as(ctypes.POINTER(ctypes.c_float)), a.size // 2))

    def evaluations(self) -> int:
        """Cost evaluations since the problem was opened."""
        return int(self._lib.peer_evaluations(self._h))


def compile_peer_lib(out_dir: str, cc: str = "cc") -> str:
    """Compiles libamr_peer_cost.so from the repository's sources with amr_core's C flags."""
    out = os.path.join(out_dir, "libamr_peer_cost.so")
    cmd = [cc, *LIB_CFLAGS, "-I" + os.path.join(REPO, "firmware", "include"),
           "-I" + os.path.join(REPO, "sim_host"),
           *lib_sources(), "-lyaml", "-lpng", "-lz", "-lm", "-o", out]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise BenchError(f"{cc}: building {out} failed: {r.stderr.strip().splitlines()[-1:]}")
    return out


# --------------------------------------------------------------------------
# Problems

@dataclass
class Problem:
    """One benchmark problem: a scenario file's first robot."""

    name: str
    scenario: str
    map_yaml: str
    start: tuple[float, float]
    goal: tuple[float, float]
    clearance: float
    lstar: float = math.nan
    lstar_lower: float = math.nan
    cells: tuple[int, int] = (0, 0)

    def sim_args(self) -> list[str]:
        """The amr_sim plan options of this problem."""
        return ["--map", os.path.join(REPO, self.map_yaml), "--start", f"{self.start[0]!r},{self.start[1]!r}",
                "--goal", f"{self.goal[0]!r},{self.goal[1]!r}", "--clearance", repr(self.clearance)]


def load_problem(name: str) -> Problem:
    """maps/scenarios/NAME.yaml: its map, clearance and the first robot's start and goal."""
    path = os.path.join(REPO, "maps", "scenarios", f"{name}.yaml")
    if not os.path.isfile(path):
        raise BenchError(f"--problems: value '{name}': no scenario file {os.path.relpath(path, REPO)}")
    with open(path, "r", encoding="utf-8") as f:
        d = yaml.safe_load(f)
    try:
        robot = d["robots"][0]
        map_yaml = os.path.normpath(os.path.join(os.path.dirname(path), str(d["map"])))
        p = Problem(name=name, scenario=os.path.relpath(path, REPO),
                    map_yaml=os.path.relpath(map_yaml, REPO),
                    start=(float(robot["start"][0]), float(robot["start"][1])),
                    goal=(float(robot["goal"][0]), float(robot["goal"][1])),
                    clearance=float(d.get("clearance", 0.15)))
    except (KeyError, IndexError, TypeError, ValueError) as e:
        raise BenchError(f"{path}: field {e}: missing or malformed") from e
    return p


def add_lstar(p: Problem) -> None:
    """L* (and its lower bound) from tools/amrtools/refpath.py, the independent exact shortest path."""
    from amrtools import amrmap, refpath
    m = amrmap.load_map(os.path.join(REPO, p.map_yaml))
    r = refpath.reference_path(m.occ, m.resolution, m.origin, p.clearance, p.start, p.goal)
    if r.length is None:
        raise BenchError(f"{p.scenario}: refpath finds no path ({r.info.get('reason', '')})")
    p.lstar, p.lstar_lower = float(r.length), float(r.lower)
    p.cells = (int(m.occ.shape[1]), int(m.occ.shape[0]))
