"""The planners on public maps nobody here made (issue 14): docs/reports/planner_real_maps.md.

MovingAI benchmark maps (maps/movingai, every entry of each map's
``-random-1.scen``, clearance 0): ``amr_sim bench --movingai`` runs the
default planner, grid A*, Theta* and the visibility graph (L*) on every
entry, and A* with the benchmark's rule against the stated octile optimum.
Real ROS map_server maps (maps/ros, random queries between free points at
the default clearance 0.15 m): ``amr_sim bench --map M --queries Q`` with the
same four, and every algorithm on the first few queries.

Every path any planner reports is checked here with shapely, independently
of the C checker: at c = 0 it may not enter the interior of the union of the
occupied cells (shrunk by the tolerance) nor leave the map; at c > 0 its
distance to the union must be at least c minus the tolerance and it must
keep c from the map's border. The tolerance is DESIGN.md's 1e-5 m, or four
float32 ulps of the map's largest coordinate where that is more (float
coordinates carry no more: 6e-5 m on a 530 m MovingAI map).

Usage:
  python -m amrtools.bench_maps --amr-sim build/host-release/sim_host/amr_sim \\
      [--out docs/reports/planner_real_maps.md] [--limit N] [--ros-queries 200]
Exit status: 0 report written (whatever it says), 1 bad input or a failed run.
"""
from __future__ import annotations

import argparse
import csv
import glob
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field
from typing import Iterable, Sequence

import numpy as np

from amrtools import amrmap, report_plots, sim
from amrtools.paths import REPO, REPORTS

ALGOS = ["default", "astar", "thetastar", "visgraph"]
EVERY = ["pso", "cpso", "mcpso", "fa", "hfamcpso", "default", "ga", "astar", "thetastar",
         "visgraph"]
ROS_CLEARANCE = 0.15  # amr_sim's default clearance (robot radius + margin)


# --------------------------------------------------------------------------- geometry

def tolerance(gm: amrmap.GridMap) -> float:
    """DESIGN.md's 1e-5 m, or four float32 ulps of the largest coordinate."""
    xmin, ymin, xmax, ymax = gm.bounds()
    big = max(abs(xmin), abs(ymin), abs(xmax), abs(ymax))
    return max(1e-5, 4.0 * big * 2.0 ** -23)


def obstacle_union(gm: amrmap.GridMap):
    """The union of the occupied cells as shapely geometry (row runs merged
    into rectangles first)."""
    from shapely.geometry import box
    from shapely.ops import unary_union
    ox, oy = gm.origin
    r = gm.resolution
    boxes = []
    for row in range(gm.occ.shape[0]):
        line = gm.occ[row]
        if not line.any():
            continue
        d = np.diff(np.concatenate(([0], line.astype(np.int8), [0])))
        for a, b in zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)):
            boxes.append(box(ox + a * r, oy + row * r, ox + b * r, oy + (row + 1) * r))
    return unary_union(boxes)


@dataclass
class Checker:
    """The independent collision check of one map at one clearance."""

    gm: amrmap.GridMap
    c: float
    tol: float = 0.0
    obst: object = None
    inner: object = None
    frame: object = None

    def __post_init__(self) -> None:
        from shapely.geometry import box
        from shapely.prepared import prep
        self.tol = tolerance(self.gm)
        union = obstacle_union(self.gm)
        xmin, ymin, xmax, ymax = self.gm.bounds()
        if self.c > 0.0:
            self.obst = union
            # the robot's disc inside the map: the path within the map shrunk by c
            self.frame = prep(box(xmin + self.c, ymin + self.c, xmax - self.c, ymax - self.c)
                              .buffer(self.tol))
        else:
            self.inner = prep(union.buffer(-self.tol)) if not union.is_empty else None
            self.frame = prep(box(xmin, ymin, xmax, ymax).buffer(self.tol))

    def violation(self, xy: Sequence[Sequence[float]]) -> float:
        """0 when the path is collision-free; else how much it breaks the
        rule by (m; inf when it leaves the map)."""
        from shapely.geometry import LineString, Point
        geom = LineString(xy) if len(xy) > 1 else Point(xy[0])
        if not self.frame.contains(geom):
            return math.inf
        if self.c > 0.0:
            d = geom.distance(self.obst) if not self.obst.is_empty else math.inf
            return max(0.0, self.c - self.tol - d)
        if self.inner is not None and self.inner.intersects(geom):
            return self.tol  # into the interior by more than the tolerance
        return 0.0


# --------------------------------------------------------------------------- runs

def run_bench(amr_sim: str, args: list[str], csv_path: str, paths_path: str) -> str:
    """amr_sim bench ARGS with --csv and --paths; returns its stdout."""
    return sim.run(amr_sim, "bench", [*args, "--csv", csv_path, "--paths", paths_path]) \
        .check((0, 2)).stdout


def read_rows(csv_path: str) -> list[dict[str, str]]:
    with open(csv_path, newline="") as f:
        return list(csv.DictReader(f))


def read_paths(paths_path: str) -> dict[tuple[int, str], list[list[float]]]:
    out = {}
    with open(paths_path) as f:
        for line in f:
            d = json.loads(line)
            out[(int(d["line"]), d["algorithm"])] = d["waypoints"]
    return out


def free_points(gm: amrmap.GridMap, c: float, rng: np.random.Generator, n: int) -> np.ndarray:
    """n cell centres at least c + one cell from every occupied cell and
    c from the border (a conservative pick: the planners check exactly)."""
    occ = gm.occ
    r = int(math.ceil(c / gm.resolution)) + 1
    near = occ.copy()
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            if dx * dx + dy * dy > r * r:
                continue
            near |= np.roll(np.roll(occ, dy, axis=0), dx, axis=1)
    near[:r, :] = near[-r:, :] = True
    near[:, :r] = near[:, -r:] = True
    rows, cols = np.nonzero(~near)
    if rows.size == 0:
        return np.zeros((0, 2))
    pick = rng.integers(0, rows.size, size=n)
    ox, oy = gm.origin
    return np.column_stack([ox + (cols[pick] + 0.5) * gm.resolution,
                            oy + (rows[pick] + 0.5) * gm.resolution])


# --------------------------------------------------------------------------- statistics

@dataclass
class AlgoStats:
    run: int = 0
    ok: int = 0
    no_path: int = 0
    errors: int = 0
    not_run: int = 0
    false_no_path: int = 0           # no path where visgraph found one
    longer_than_astar: int = 0
    violations: int = 0
    worst_violation: float = 0.0
    ratio: list[float] = field(default_factory=list)
    ratio_octile: list[float] = field(default_factory=list)
    ms: list[float] = field(default_factory=list)
    reasons: dict[str, int] = field(default_factory=dict)


def quant(v: Sequence[float], q: float) -> float:
    if not v:
        return math.nan
    s = sorted(v)
    return s[min(len(s) - 1, max(0, math.ceil(q * len(s)) - 1))]


def evaluate(rows: list[dict[str, str]], paths: dict, checker: Checker,
             algos: Iterable[str]) -> tuple[dict[str, AlgoStats], dict[str, int]]:
    """Per algorithm statistics; and the octile check (A* with the benchmark's rule)."""
    st = {a: AlgoStats() for a in algos}
    octile = {"entries": 0, "agree": 0}
    by_line: dict[int, dict[str, dict[str, str]]] = {}
    for r in rows:
        by_line.setdefault(int(r["line"]), {})[r["algorithm"]] = r
    for line, per in by_line.items():
        oc = per.get("astar-octile")
        if oc is not None:
            octile["entries"] += 1
            opt, ln = float(oc["optimal"]), float(oc["length"])
            octile["agree"] += oc["status"] == "ok" and abs(ln - opt) <= 1e-4 * max(1.0, opt)
        vis_ok = per.get("visgraph", {}).get("status") == "ok"
        astar = per.get("astar")
        a_len = float(astar["length"]) if astar is not None and astar["status"] == "ok" else math.nan
        for a in st:
            r = per.get(a)
            if r is None:
                continue
            s = st[a]
            if r["status"] == "not_run":
                s.not_run += 1
                s.reasons[r["reason"]] = s.reasons.get(r["reason"], 0) + 1
                continue
            s.run += 1
            if r["status"] == "ok":
                s.ok += 1
                s.ms.append(float(r["time_ms"]))
                length, lstar = float(r["length"]), float(r["lstar"])
                if math.isfinite(lstar) and lstar > 0:
                    s.ratio.append(length / lstar)
                if math.isfinite(float(r["optimal"])):
                    s.ratio_octile.append(length / float(r["optimal"]))
                if a != "astar" and math.isfinite(a_len) and length > a_len * (1 + 1e-6) + 1e-6:
                    s.longer_than_astar += 1
                xy = paths.get((line, a))
                v = checker.violation(xy) if xy is not None else math.inf
                if v > 0:
                    s.violations += 1
                    s.worst_violation = max(s.worst_violation, v)
            else:
                if r["status"] == "no_path":
                    s.no_path += 1
                    if vis_ok:
                        s.false_no_path += 1
                else:
                    s.errors += 1
                key = r["reason"].split(" (")[0][:90]
                s.reasons[key] = s.reasons.get(key, 0) + 1
    return st, octile


# --------------------------------------------------------------------------- report

def fmt(v: float, d: int = 4) -> str:
    return "-" if not math.isfinite(v) else f"{v:.{d}f}"


def table_rows(name: str, size: str, st: dict[str, AlgoStats]) -> list[str]:
    out = []
    vis_ms = statistics_median(st["visgraph"].ms) if "visgraph" in st else math.nan
    for a, s in st.items():
        med = statistics_median(s.ms)
        out.append(
            f"| {name} | {size} | {a} | {s.ok}/{s.run + s.not_run} | {s.false_no_path} | "
            f"{s.errors} | {fmt(quant(s.ratio, 0.5))} | {fmt(quant(s.ratio, 0.95))} | "
            f"{fmt(quant(s.ratio, 1.0))} | {s.longer_than_astar if a != 'astar' else '-'} | "
            f"{s.violations} | {fmt(med, 2)} | {fmt(med / vis_ms, 2) if a != 'visgraph' else '1'} |")
    return out


def statistics_median(v: Sequence[float]) -> float:
    return quant(v, 0.5) if v else math.nan


def plot_movingai(per_map: Sequence[tuple[str, dict[str, AlgoStats]]], totals: dict[str, AlgoStats],
                  out: str) -> str:
    """The MovingAI table as plots: the distribution of L/L* of each planner over every entry
    of every map (ECDF), and each planner's median plan time per map (log). img/REPORT_movingai.png
    beside OUT; returns its Markdown image line ('' for stdout or without maps)."""
    if not per_map:
        return ""
    fig, axes = report_plots.new_figure(9.0, 3.6, 1, 2, width_ratios=(1.0, 1.4))
    report_plots.ratio_ecdf(axes[0], [(a, s.ratio, s.run + s.not_run, report_plots.colour(a, i))
                                      for i, (a, s) in enumerate(totals.items())])
    axes[0].set_ylabel("fraction of entries with L/L* - 1 at most x")
    axes[0].set_ylim(0.0, 1.02)
    axes[0].legend(fontsize=7, loc="lower right")
    axes[0].set_title("L / L*, every entry of every map")
    algos = list(totals)
    w = 0.8 / max(len(algos), 1)
    for i, a in enumerate(algos):
        xs = [j + (i - (len(algos) - 1) / 2) * w for j in range(len(per_map))]
        axes[1].bar(xs, [statistics_median(st[a].ms) if a in st else math.nan for _, st in per_map],
                    w, color=report_plots.colour(a, i), label=a)
    report_plots.log_axes(axes[1], x=False)
    axes[1].set_xticks(range(len(per_map)), [n for n, _ in per_map], rotation=30, ha="right",
                       fontsize=7)
    axes[1].set_ylabel("median plan ms")
    axes[1].set_title("plan time per map")
    axes[1].grid(axis="x", visible=False)
    axes[1].legend(fontsize=7)
    fig.suptitle("MovingAI maps, clearance 0")
    return report_plots.save(fig, out, "movingai", "L/L* and plan time of the planners on the "
                             "MovingAI maps")


HEAD = ("| map | cells | planner | solved | false \"no path\" | errors | L/L* median | p95 | worst | "
        "longer than A* | collisions (shapely) | median ms | time / visgraph's |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: 0 report written, 1 bad input or a failed run (one line on stderr)."""
    try:
        return bench(argv)
    except (RuntimeError, sim.SimError) as e:
        print(f"bench_maps: {e}", file=sys.stderr)
        return 1


def bench(argv: Sequence[str] | None) -> int:
    """Parses the command line, runs every map and writes the report."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sim.add_argument(ap)
    ap.add_argument("--maps", default=os.path.join(REPO, "maps"), help="the maps directory")
    ap.add_argument("--out", default=os.path.join(REPORTS, "planner_real_maps.md"),
                    help="the Markdown report ('-' for stdout)")
    ap.add_argument("--work", default=os.path.join(REPO, "out", "bench_maps"),
                    help="directory for the runs' CSV and path files")
    ap.add_argument("--limit", type=int, default=0, help="entries per .scen (0: all)")
    ap.add_argument("--ros-queries", type=int, default=100, help="random queries per ROS map")
    ap.add_argument("--every", type=int, default=5,
                    help="queries per ROS map on which every algorithm runs")
    ap.add_argument("--seed", type=int, default=14, help="the query generator's seed")
    args = ap.parse_args(argv)
    args.amr_sim = sim.require(sim.locate(args.amr_sim))
    os.makedirs(args.work, exist_ok=True)
    t_all = time.time()
    lim = ["--limit", str(args.limit)] if args.limit > 0 else []
    mai_rows, fw_rows, ros_rows, every_rows = [], [], [], []
    musts = []
    totals = {a: AlgoStats() for a in ALGOS}
    per_map: list[tuple[str, dict[str, AlgoStats]]] = []
    octile_all = {"entries": 0, "agree": 0, "maps": 0}
    for scen in sorted(glob.glob(os.path.join(args.maps, "movingai", "*.scen"))):
        name = os.path.basename(scen).replace("-random-1.scen", "")
        mp = os.path.join(os.path.dirname(scen), name + ".map")
        gm = amrmap.load_movingai(mp)
        size = f"{gm.occ.shape[1]} x {gm.occ.shape[0]}"
        print(f"bench_maps: {name} ({size})", file=sys.stderr, flush=True)
        c_csv, c_paths = (os.path.join(args.work, f"{name}.{x}") for x in ("csv", "jsonl"))
        run_bench(args.amr_sim, ["--movingai", scen, "--algos", ",".join(ALGOS), *lim], c_csv,
                  c_paths)
        chk = Checker(gm, 0.0)
        st, oc = evaluate(read_rows(c_csv), read_paths(c_paths), chk, ALGOS)
        mai_rows += table_rows(name, size, st)
        per_map.append((name, st))
        octile_all["entries"] += oc["entries"]
        octile_all["agree"] += oc["agree"]
        octile_all["maps"] += 1
        for a in ALGOS:
            t, s = totals[a], st[a]
            for k in ("run", "ok", "no_path", "errors", "not_run", "false_no_path",
                      "longer_than_astar", "violations"):
                setattr(t, k, getattr(t, k) + getattr(s, k))
            t.ratio += s.ratio
            t.ms += s.ms
        d = st["default"]
        musts.append((name, d, st["visgraph"], oc))
        # the firmware's fixed memory (the target's capacity: 256 x 256 cells)
        if gm.occ.size <= 256 * 256 and max(gm.occ.shape) <= 256:
            f_csv, f_paths = (os.path.join(args.work, f"{name}.fw.{x}") for x in ("csv", "jsonl"))
            run_bench(args.amr_sim, ["--movingai", scen, "--algos", "default,visgraph",
                                     "--memory", "firmware", *lim], f_csv, f_paths)
            fst, _ = evaluate(read_rows(f_csv), read_paths(f_paths), chk, ["default"])
            s = fst["default"]
            caps = sum(n for k, n in s.reasons.items() if "path points" in k)
            fw_rows.append(f"| {name} | {size} | {s.ok}/{s.run} | {s.false_no_path} | {caps} | "
                           f"{s.errors - caps} | {fmt(quant(s.ratio, 0.5))} | "
                           f"{fmt(quant(s.ratio, 0.95))} | {fmt(quant(s.ratio, 1.0))} | "
                           f"{s.violations} | {fmt(statistics_median(s.ms), 2)} |")
    rng = np.random.default_rng(args.seed)
    for yml in sorted(glob.glob(os.path.join(args.maps, "ros", "*.yaml"))):
        name = os.path.splitext(os.path.basename(yml))[0]
        gm = amrmap.load_map(yml)
        size = f"{gm.occ.shape[1]} x {gm.occ.shape[0]} @ {gm.resolution:g} m"
        print(f"bench_maps: {name} ({size})", file=sys.stderr, flush=True)
        pts = free_points(gm, ROS_CLEARANCE, rng, 2 * args.ros_queries)
        q_path = os.path.join(args.work, f"{name}.queries.csv")
        with open(q_path, "w") as f:
            f.write(f"# {args.ros_queries} random queries between free cell centres, seed {args.seed}\n")
            for i in range(0, len(pts) - 1, 2):
                f.write(f"{pts[i][0]:.6f},{pts[i][1]:.6f},{pts[i + 1][0]:.6f},{pts[i + 1][1]:.6f}\n")
        chk = Checker(gm, ROS_CLEARANCE)
        c_csv, c_paths = (os.path.join(args.work, f"{name}.{x}") for x in ("csv", "jsonl"))
        run_bench(args.amr_sim, ["--map", yml, "--queries", q_path, "--algos", ",".join(ALGOS),
                                 "--clearance", str(ROS_CLEARANCE)], c_csv, c_paths)
        st, _ = evaluate(read_rows(c_csv), read_paths(c_paths), chk, ALGOS)
        ros_rows += table_rows(name, size, st)
        e_csv, e_paths = (os.path.join(args.work, f"{name}.every.{x}") for x in ("csv", "jsonl"))
        run_bench(args.amr_sim, ["--map", yml, "--queries", q_path, "--algos", ",".join(EVERY),
                                 "--clearance", str(ROS_CLEARANCE), "--limit", str(args.every)],
                  e_csv, e_paths)
        est, _ = evaluate(read_rows(e_csv), read_paths(e_paths), chk, EVERY)
        cells = " | ".join(f"{est[a].ok}/{est[a].run}" + (f" ({est[a].errors} err)" if est[a].errors else "")
                           for a in EVERY)
        every_rows.append(f"| {name} | {cells} |")
    # ---- what issue 14 asks
    d_all = totals["default"]
    lines = [
        "# The planners on public maps",
        "",
        "Generated by `tools/amrtools/bench_maps.py` (`make bench-maps`, about "
        f"{(time.time() - t_all) / 60:.0f} min here) from maps nobody on the team made: the",
        "MovingAI benchmark maps of `maps/movingai/` (every entry of each map's `-random-1.scen`,",
        "clearance 0, 1 m cells) and the ROS map_server maps of `maps/ros/` (random queries between",
        f"free points, seed {args.seed}, at the default clearance {ROS_CLEARANCE} m). Provenance and",
        "licences are in the READMEs beside the maps.",
        "",
        "- L* is the visibility graph's length: the exact Euclidean optimum at c = 0; at c > 0 (the ROS"
        " maps)",
        "  its circumscribed arc polygons add at most 0.08 %, and where a passage is within their"
        " bulge of tight",
        "  the visibility graph takes a longer way (then a planner's L/L* is below 1, and A* may be"
        " shorter than it).",
        "- A false \"no path\" is a \"no path\" where the visibility graph found a path.",
        "- Collisions are counted by an independent check in shapely (double precision) of every"
        " path reported:",
        "  at c = 0 no point may lie inside the union of the occupied cells deeper than the"
        " tolerance, at c > 0",
        "  the distance to it must be at least c minus the tolerance; the tolerance is 1e-5 m, or"
        " four float32",
        "  ulps of the map's largest coordinate where that is more (5.1e-5 m on the 530 x 481 map).",
        "- Times are each planner's own wall-clock plan time in one process, run in turn on every"
        " entry,",
        "  so the ratios to visgraph's hold better than the milliseconds on a shared machine.",
        "",
        "## What issue 14 asks, measured",
        "",
        "| requirement | measured | met |",
        "|---|---|---|",
    ]

    def mark(ok: bool) -> str:
        return "yes" if ok else "**no**"

    sr = d_all.ok / max(1, d_all.run + d_all.not_run)
    lines.append(f"| default planner: every MovingAI entry solved, no false \"no path\" | "
                 f"{d_all.ok}/{d_all.run + d_all.not_run} solved, {d_all.false_no_path} false "
                 f"\"no path\", {d_all.errors} errors | {mark(sr == 1.0 and d_all.false_no_path == 0)} |")
    lines.append(f"| every path collision-free by the independent check | default {d_all.violations}, "
                 f"A* {totals['astar'].violations}, Theta* {totals['thetastar'].violations}, visgraph "
                 f"{totals['visgraph'].violations} violations | "
                 f"{mark(all(totals[a].violations == 0 for a in ALGOS))} |")
    med, p95 = quant(d_all.ratio, 0.5), quant(d_all.ratio, 0.95)
    lines.append(f"| median L/L* <= 1.005, p95 <= 1.02 (all entries of all maps) | median "
                 f"{fmt(med, 5)}, p95 {fmt(p95, 5)}, worst {fmt(quant(d_all.ratio, 1.0), 5)} | "
                 f"{mark(med <= 1.005 and p95 <= 1.02)} |")
    per_map_ok = all(quant(d.ratio, 0.5) <= 1.005 and quant(d.ratio, 0.95) <= 1.02
                     for _, d, _, _ in musts)
    lines.append(f"| the same on each map | " + ", ".join(
        f"{n} {fmt(quant(d.ratio, 0.5), 4)}/{fmt(quant(d.ratio, 0.95), 4)}" for n, d, _, _ in musts)
        + f" | {mark(per_map_ok)} |")
    lines.append(f"| no path longer than A*'s | {d_all.longer_than_astar} of {d_all.ok} | "
                 f"{mark(d_all.longer_than_astar == 0)} |")
    faster = [(n, statistics_median(d.ms), statistics_median(v.ms)) for n, d, v, _ in musts]
    lines.append("| median plan time below visgraph's, on every map | " + ", ".join(
        f"{n} {a:.2f}/{b:.2f} ms" for n, a, b in faster) + f" | {mark(all(a < b for _, a, b in faster))} |")
    lines.append(f"| A* equals the stated octile optimum on every entry | {octile_all['agree']} of "
                 f"{octile_all['entries']} entries ({octile_all['maps']} maps) | "
                 f"{mark(octile_all['agree'] == octile_all['entries'])} |")
    image = plot_movingai(per_map, totals, args.out)
    lines += ["", "## MovingAI maps (clearance 0)", "", HEAD, *mai_rows, "",
              *([image, ""] if image else []),
              "## The default planner in the firmware's fixed memory (maps the target takes)", "",
              "`amr_sim bench --memory firmware`: the coarse lattice and the flood, "
              "`AMR_PLAN_MAX_POINTS` path points; a path needing more is an error that names the "
              "numbers (counted apart), not a \"no path\".", "",
              "| map | cells | solved | false \"no path\" | path points over capacity | other errors | "
              "L/L* median | p95 | worst | collisions (shapely) | median ms |",
              "|---|---|---|---|---|---|---|---|---|---|---|", *fw_rows, "",
              f"## ROS map_server maps (clearance {ROS_CLEARANCE} m, {args.ros_queries} random queries each)",
              "", HEAD, *ros_rows, "",
              f"### Every algorithm, first {args.every} queries of each map", "",
              "Solved / run (default mode: the swarms refine the default planner's path where they "
              "can add something; a \"no path\" is a proof).", "",
              "| map | " + " | ".join(EVERY) + " |", "|---|" + "---|" * len(EVERY), *every_rows, "",
              "Reproduce: `make bench-maps` (or `python -m amrtools.bench_maps --amr-sim "
              "build/host-release/sim_host/amr_sim`); the per-entry CSV rows (status, reason, "
              "length, L*, time, the seed's search) and the paths are in `out/bench_maps/`.", ""]
    text = "\n".join(lines)
    if args.out == "-":
        sys.stdout.write(text)
    else:
        with open(args.out, "w") as f:
            f.write(text)
        print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
