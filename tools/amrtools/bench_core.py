"""Core performance report (issue 9, parts 1, 2 and 4): docs/reports/performance_core.md.

Measures `amr_sim plan` on the paper's Case A for every algorithm, in the
default pipeline and in paper mode:

* median wall time of the whole process over --runs runs, and the median
  in-process plan time (the JSON's plan_ms);
* callgrind instruction counts of one plan (repeatable, unlike times), split
  into the cost evaluations, the collision checker, the searches and the
  rest, and per cost evaluation (needs valgrind; skipped without it);
* growth: plan time, instructions (optional) and maximum RSS against the map
  side (generated room maps, 0.05 m cells, the world growing with the map),
  against the number of particles and against the number of waypoints; a
  least-squares fit of log(time) on log(size) gives the exponent of each;
* plots of both beside the report (img/REPORT_case_a.png, img/REPORT_growth.png).

The swarm's workspace is fixed at build time (`amr_sim bench --sizes`);
the host process also holds the map (one bit per cell, its block summary and
its clearance field, one byte per cell) and the loader's buffers, which is
what max RSS shows.

Every number comes from this machine, in one run; wall times depend on the
machine's load (the report says how many runs each median is over).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
from typing import Sequence

import numpy as np

from amrtools import amrmap, sim

CASE_A_START = "0.75,7.5"
CASE_A_GOAL = "4.7,3.0"
SWARMS = ("pso", "cpso", "mcpso", "fa", "hfamcpso")
ALGOS = SWARMS + ("ga", "astar", "thetastar", "visgraph")
BASELINES_NO_PAPER = ("astar", "thetastar", "visgraph")
RES = 0.05

# callgrind_annotate --inclusive=yes line: "  95,045,045 (65.89%)  file:function [binary]"
_CG_LINE = re.compile(r"^\s*([\d,]+)\s+(?:\([\d.]+%\)\s+)?\S*?:([A-Za-z_][\w.]*)\s+\[")


class BenchError(Exception):
    """A one-line message for the user (exit status 1)."""


# --------------------------------------------------------------------------
# Running amr_sim

def plan_cmd(amr_sim: str, map_path: str, start: str, goal: str, algo: str, paper: bool,
             extra: Sequence[str] = ()) -> list[str]:
    """The `amr_sim plan` command line."""
    cmd = sim.command(amr_sim, "plan",
                      ["--map", map_path, "--start", start, "--goal", goal, "--algo", algo])
    if paper:
        cmd.append("--paper")
    return cmd + list(extra)


def run_plan(cmd: Sequence[str]) -> tuple[dict, float, int]:
    """Runs one plan; returns (JSON, wall seconds, max RSS KiB). Exit 0 or 2 (no path) is fine."""
    r = sim.run_command(cmd, rusage=True).check((0, 2))
    return r.json(), r.wall_s, r.maxrss_kib


def timed(cmd: Sequence[str], runs: int) -> dict:
    """Median wall ms, median plan_ms and max RSS over runs; the first run's JSON."""
    return timed_round_robin([cmd], runs)[0]


def timed_round_robin(cmds: Sequence[Sequence[str]], runs: int) -> list[dict]:
    """timed() for several commands, run in turn (one run of each, runs
    times over), so that a slow spell of a shared machine falls on all of
    them alike and their medians compare."""
    walls: list[list[float]] = [[] for _ in cmds]
    plans: list[list[float]] = [[] for _ in cmds]
    rss = [0] * len(cmds)
    first: list[dict] = [{} for _ in cmds]
    for i in range(runs):
        for j, cmd in enumerate(cmds):
            js, wall, kib = run_plan(cmd)
            if i == 0:
                first[j] = js
            walls[j].append(wall * 1e3)
            plans[j].append(float(js.get("plan_ms", math.nan)))
            rss[j] = max(rss[j], kib)
    return [{"wall_ms": statistics.median(walls[j]), "plan_ms": statistics.median(plans[j]),
             "rss_kib": rss[j], "json": first[j]} for j in range(len(cmds))]


def callgrind(cmd: Sequence[str], work: str, tag: str) -> dict | None:
    """Instruction counts of one run under callgrind, or None without valgrind."""
    if shutil.which("valgrind") is None or shutil.which("callgrind_annotate") is None:
        return None
    out = os.path.join(work, f"callgrind.{tag}.out")
    proc = sim.run_command(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", *cmd])
    if proc.returncode not in (0, 2):
        raise BenchError(f"valgrind {' '.join(cmd)}: exit {proc.returncode}")
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out],
                         capture_output=True, text=True, check=True).stdout
    return parse_callgrind(ann)


def parse_callgrind(text: str) -> dict:
    """Inclusive instructions per function (largest count when a name repeats) and the total."""
    incl: dict[str, int] = {}
    total = 0
    for line in text.splitlines():
        if "PROGRAM TOTALS" in line:
            total = int(line.split()[0].replace(",", ""))
            continue
        m = _CG_LINE.match(line)
        if m:
            name = m.group(2).split(".")[0]  # amr_segment_violations.part.0 -> base name
            n = int(m.group(1).replace(",", ""))
            incl[name] = max(incl.get(name, 0), n)
    return {"total": total, "incl": incl}


def sizes(amr_sim: str) -> dict:
    """`amr_sim bench --sizes`: fixed workspace bytes, or {} when this amr_sim lacks it."""
    proc = sim.run(amr_sim, "bench", ["--sizes"])
    if proc.returncode != 0:
        return {}
    try:
        return proc.json()
    except sim.SimError:
        return {}


# --------------------------------------------------------------------------
# Generated maps

def rooms_map(cells: int, res: float = RES) -> tuple[amrmap.GridMap, str, str]:
    """A square map of cells x cells: three rooms in a row joined by doors, a
    desk in each, the same layout at every size (scaled with the world).
    Returns the map and start / goal ('x,y' metres), the goal hidden behind
    two walls so that the straight line is blocked."""
    occ = np.zeros((cells, cells), dtype=bool)
    side = cells * res

    def box(x0: float, y0: float, x1: float, y1: float) -> None:
        c0, c1 = int(round(x0 / res)), max(int(round(x1 / res)), int(round(x0 / res)) + 1)
        r0, r1 = int(round(y0 / res)), max(int(round(y1 / res)), int(round(y0 / res)) + 1)
        occ[max(r0, 0):min(r1, cells), max(c0, 0):min(c1, cells)] = True

    t = max(2 * res, 0.02 * side)        # wall thickness
    door = max(0.5, 0.15 * side)         # >= 2 c + margin at c = 0.15
    for fx, dy in ((1 / 3, 0.75), (2 / 3, 0.15)):
        x = fx * side
        box(x, 0.0, x + t, dy * side)
        box(x, dy * side + door, x + t, side)
    box(0.12 * side, 0.45 * side, 0.22 * side, 0.52 * side)   # desks
    box(0.45 * side, 0.40 * side, 0.55 * side, 0.60 * side)
    box(0.78 * side, 0.55 * side, 0.88 * side, 0.62 * side)
    start = f"{0.1 * side:.4f},{0.1 * side:.4f}"
    goal = f"{0.9 * side:.4f},{0.9 * side:.4f}"
    return amrmap.GridMap(occ=occ, resolution=res, origin=(0.0, 0.0)), start, goal


def write_rooms(work: str, cells: int) -> tuple[str, str, str]:
    """Writes rooms_<cells>.yaml/.pgm into work; returns (yaml path, start, goal)."""
    gmap, start, goal = rooms_map(cells)
    path = os.path.join(work, f"rooms_{cells}.yaml")
    amrmap.save_map(path, gmap)
    return path, start, goal


# --------------------------------------------------------------------------
# Analysis and report

def fit_exponent(xs: Sequence[float], ys: Sequence[float]) -> float:
    """Slope of log(y) against log(x) by least squares (NaN with fewer than 2 usable points)."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0 and math.isfinite(y)]
    if len(pts) < 2 or len({p[0] for p in pts}) < 2:
        return math.nan
    a = np.array(pts)
    return float(np.polyfit(a[:, 0], a[:, 1], 1)[0])


def fmt_int(n: float | int | None) -> str:
    """1234567 -> '1,234,567'; '-' for None."""
    return "-" if n is None else f"{int(n):,}"


def fmt_ms(v: float) -> str:
    """Milliseconds with two decimals, '-' for NaN."""
    return "-" if not math.isfinite(v) else f"{v:.2f}"


def cost_instr(inc: dict[str, int]) -> int:
    """Inclusive instructions of the cost evaluations: amr_path_cost and
    amr_path_cost_below (the swarm's bounded evaluations) share one pass,
    path_cost, whose count is theirs together when it is not inlined."""
    return max(inc.get("path_cost", 0),
               inc.get("amr_path_cost", 0) + inc.get("amr_path_cost_below", 0))


def split_instr(cg: dict | None, evaluations: int) -> tuple[str, ...]:
    """Total, cost evaluations, collision checker, optimizer's own arithmetic,
    coarse search, refinement, per evaluation."""
    if cg is None:
        return ("-",) * 7
    inc = cg["incl"]
    total = cg["total"]
    cost = cost_instr(inc)
    coll = inc.get("amr_segment_violations", 0)
    opt = inc.get("amr_swarm_run", 0) + inc.get("amr_ga_run", 0)
    own = fmt_int(opt - cost) if opt else "0"
    search = sum(inc.get(f, 0) for f in (
        "amr_search_plan_shifted", "amr_astar_plan", "amr_lazy_theta_plan", "amr_flood_plan",
        "amr_visgraph_plan", "amr_visgraph_plan_corridor"))
    refine = inc.get("amr_path_refine", 0)
    per_eval = f"{cost / evaluations:,.0f}" if evaluations and cost else "-"
    return (fmt_int(total), fmt_int(cost), fmt_int(coll), own, fmt_int(search), fmt_int(refine),
            per_eval)


def plots():
    """amrtools.report_plots, imported only when the measurements are done: a child's max RSS
    (wait4) starts at the parent's RSS at the fork on Linux, and matplotlib would add some
    40 MB to every row's max RSS."""
    from amrtools import report_plots
    return report_plots


def plot_growth(growth: dict, out: str) -> str:
    """The growth tables as log-log plots, one column each (the map's cells, the particles, K):
    the median plan time (and the process time for the maps) above, the instructions of one
    run under callgrind below (where they were counted). img/REPORT_growth.png beside OUT;
    returns its Markdown image line."""
    panels = [("map", "map cells (N x N)", [False]), ("particles", "particles", [False, True]),
              ("waypoints", "waypoints K", [True])]
    panels = [p for p in panels if growth.get(p[0])]
    if not panels:
        return ""
    from matplotlib.ticker import NullLocator
    report_plots = plots()
    with_cg = any(r.get("cg") for p in panels for r in growth[p[0]])
    nrows = 2 if with_cg else 1
    fig, axes = report_plots.new_figure(3.0 * len(panels) + 0.6, 2.3 * nrows + 0.6, nrows,
                                        len(panels), squeeze=False, sharex="col")
    for col, (key, xlabel, modes) in enumerate(panels):
        ax = axes[0][col]
        for paper in modes:
            rows = [r for r in growth[key] if key == "map" or r["paper"] == paper]
            xs = [r["n"] ** 2 if key == "map" else r["n"] for r in rows]
            c = "tab:red" if paper else "tab:blue"
            mode = "paper mode" if paper else "default"
            ax.plot(xs, [r["plan_ms"] for r in rows], "o-", color=c, ms=3, label=f"plan, {mode}")
            if key == "map":
                ax.plot(xs, [r["wall_ms"] for r in rows], "o:", color=c, ms=3, label="process")
            cg = [(x, r["cg"]["total"]) for x, r in zip(xs, rows) if r.get("cg")]
            if with_cg and cg:
                axes[1][col].plot([p[0] for p in cg], [p[1] / 1e6 for p in cg], "s-", color=c,
                                  ms=3, label=mode)
        ax.set_ylabel("ms (median)")
        ax.legend(fontsize=7, loc="upper left")
        for r in range(nrows):
            report_plots.log_axes(axes[r][col])
        # the measured sizes as the ticks (N² for the maps)
        ns = sorted({r["n"] for r in growth[key]})
        bottom = axes[nrows - 1][col]
        bottom.xaxis.set_minor_locator(NullLocator())
        bottom.set_xticks([n * n if key == "map" else n for n in ns],
                          [f"{n}²" if key == "map" else str(n) for n in ns], fontsize=7)
        bottom.set_xlabel(xlabel)
        if with_cg:
            axes[1][col].set_ylabel("instructions (millions)")
    fig.suptitle("Growth, HFAMCPSO on the tables' problems: times (a shared machine)"
                 + (" above, instructions (callgrind, repeatable) below" if with_cg else ""))
    return report_plots.save(fig, out, "growth", "plan time and instructions against map size, "
                             "particles and waypoints")


def plot_case_a(case_rows: list[dict], out: str) -> str:
    """Case A per algorithm and mode: the median plan time and, where callgrind ran, the
    instructions, as horizontal bars. img/REPORT_case_a.png beside OUT; its image line."""
    if not case_rows:
        return ""
    report_plots = plots()
    with_cg = any(r.get("cg") for r in case_rows)
    fig, axes = report_plots.new_figure(7.5, 0.9 + 0.22 * len(case_rows), 1, 2 if with_cg else 1,
                                        sharey=True, squeeze=False)
    names = [f"{r['algo']} ({'paper' if r['paper'] else 'default'})" for r in case_rows]
    cols = ["tab:red" if r["paper"] else "tab:blue" for r in case_rows]
    y = list(range(len(case_rows)))
    axes[0][0].barh(y, [r["plan_ms"] for r in case_rows], color=cols, height=0.7)
    axes[0][0].set_xlabel("plan ms (median)")
    if with_cg:
        axes[0][1].barh(y, [r["cg"]["total"] / 1e6 if r.get("cg") else 0.0 for r in case_rows],
                        color=cols, height=0.7)
        axes[0][1].set_xlabel("instructions, whole process (millions)")
    axes[0][0].set_yticks(y, names, fontsize=7)
    axes[0][0].set_ylim(len(y) - 0.5, -0.5)
    for ax in axes[0]:
        ax.grid(axis="y", visible=False)
    fig.suptitle("Case A, every algorithm: blue default pipeline, red paper mode")
    return report_plots.save(fig, out, "case_a", "plan time and instructions per algorithm on Case A")


def build_report(args: argparse.Namespace, case_rows: list[dict], growth: dict, ws: dict) -> str:
    """The Markdown report."""
    lines = ["# Core performance (generated)", "",
             "Generated by `tools/amrtools/bench_core.py` (`make bench`); do not edit by hand.", "",
             f"Command: `{args.command_line}`", "",
             f"Machine: {os.cpu_count()} CPUs, `{os.uname().machine}`, {os.uname().sysname} "
             f"{os.uname().release}. amr_sim: `{args.amr_sim}`.", "",
             "Wall times are medians over the runs stated, on a machine that may be shared "
             "(they move with its load); instruction counts (callgrind, one run) are "
             "repeatable and are the numbers to compare between versions.", "",
             "## Case A, every algorithm", "",
             f"`amr_sim plan --map {args.case_a} --start {CASE_A_START} --goal {CASE_A_GOAL} "
             f"--algo ALGO [--paper]`, clearance 0.15 m, seed 1, {args.runs} runs each, "
             "taken in turn (one run of every row, then the next round). "
             "*process* is the whole `amr_sim plan` process (start-up, map load, plan, JSON); "
             "*plan* is the in-process plan time it reports (plan_ms). Instructions: the "
             "whole process under callgrind; *cost* the swarm's cost evaluations "
             "(amr_path_cost and the swarm's bounded amr_path_cost_below, inclusive), *collision* every call of the collision checker "
             "(amr_segment_violations, from the cost, the search, the refinement and the "
             "final check), *optimizer* the swarm's or GA's own arithmetic (its run minus "
             "the cost evaluations: moves, random numbers, exponentials), *search* the "
             "default pipeline's seed searches and its corridor stage (or the grid / "
             "visibility-graph baseline itself), *refine* the local refinement; *per "
             "evaluation* is cost / "
             "evaluations.", "",
             "| algorithm | mode | success | length (m) | evaluations | process ms | plan ms | "
             "instructions | cost | collision | optimizer | search | refine | per evaluation | "
             "max RSS (KiB) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in case_rows:
        js = r["json"]
        ev = int(js.get("evaluations", 0))
        cols = split_instr(r.get("cg"), ev if r["algo"] in SWARMS + ("ga",) else 0)
        lines.append(f"| {r['algo']} | {'paper' if r['paper'] else 'default'} | "
                     f"{'yes' if js.get('success') else 'no'} | {float(js.get('length', math.nan)):.4f} | "
                     f"{ev} | {fmt_ms(r['wall_ms'])} | {fmt_ms(r['plan_ms'])} | "
                     + " | ".join(cols) + f" | {r['rss_kib']} |")
    hf = {r["paper"]: r for r in case_rows if r["algo"] == "hfamcpso"}
    if hf:
        lines += ["", "Issue 9 target for HFAMCPSO at the paper's budget (50 particles x 100 "
                  "iterations, paper mode) on Case A: median plan under 5 ms on one core, whole "
                  "process under 100 ms. The default pipeline (complete seed searches, the corridor "
                  "stage, the swarm only where it can add something, docs/equations.md) is "
                  "measured against the same numbers for "
                  "scale:", ""]
        for paper, r in sorted(hf.items(), reverse=True):
            ok = r["plan_ms"] < 5.0 and r["wall_ms"] < 100.0
            what = ("paper mode (the target)" if paper else
                    "default pipeline (search + swarm + refinement)")
            lines.append(f"- {what}: plan {fmt_ms(r['plan_ms'])} ms, "
                         f"process {fmt_ms(r['wall_ms'])} ms: "
                         f"{'within' if ok else 'not within'} 5 ms / 100 ms")
    image = plot_case_a(case_rows, args.out)
    if image:
        lines += ["", image]
    if ws:
        lines += ["", "## Fixed memory", "",
                  "The planner's built-in memory is sized at build time (amr/config.h); "
                  "`amr_sim bench --sizes`:", "", "| struct | bytes |", "|---|---|"]
        lines += [f"| `{k}` | {v:,} |" for k, v in ws.items()]
        lines += ["", "`amr_planner_t` (the swarm, GA, lattice, flood and corridor workspaces in "
                  "one union, and its path buffers) is all the default planner uses on the target "
                  "besides the caller's map and stack. `amr_grid_ws_t` and `amr_visgraph_ws_t` "
                  "are headers: on the host amr_sim gives them, and the default planner, arrays "
                  "sized for the map at hand (21 bytes per cell for the grid searches, 37 per "
                  "visibility-graph node), besides the map's bits and its clearance field (one "
                  "byte per cell)."]
    lines += ["", "## Growth", ""]
    image = plot_growth(growth, args.out)
    if image:
        lines += [image, "", "The tables below as plots (log-log): plan time, the process "
                  "time for the maps, and the instructions (one run under callgrind) where they "
                  "were counted.", ""]
    ms = growth.get("map")
    if ms:
        lines += [f"Generated square room maps (`rooms_N`: three rooms joined by doors, a desk "
                  f"in each, the layout scaled with the world), {RES} m cells, so the world "
                  f"grows with N (64 cells = {64 * RES:g} m, 1024 cells = {1024 * RES:g} m); "
                  f"start at 10 %, goal at 90 % of the side; default planner "
                  f"(`--algo hfamcpso`), {args.growth_runs} runs each.", "",
                  "| cells | side (m) | success | length (m) | evaluations | search checks | "
                  "process ms | plan ms | instructions | max RSS (KiB) |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for r in ms:
            js = r["json"]
            lines.append(f"| {r['n']}² | {r['n'] * RES:g} | {'yes' if js.get('success') else 'no'} | "
                         f"{float(js.get('length', math.nan)):.3f} | {js.get('evaluations', '-')} | "
                         f"{js.get('search_checks', '-')} | {fmt_ms(r['wall_ms'])} | "
                         f"{fmt_ms(r['plan_ms'])} | {fmt_int(r['cg']['total']) if r.get('cg') else '-'} | "
                         f"{r['rss_kib']} |")
        cells = [r["n"] ** 2 for r in ms]
        e_plan = fit_exponent(cells, [r["plan_ms"] for r in ms])
        e_rss = fit_exponent(cells, [r["rss_kib"] for r in ms])
        with_cg = [r for r in ms if r.get("cg")]
        e_ins = fit_exponent([r["n"] ** 2 for r in with_cg], [r["cg"]["total"] for r in with_cg])
        e_len = fit_exponent(cells, [float(r["json"].get("length") or math.nan) for r in ms])
        big = ms[-1]
        lines += ["", f"Fitted exponents against the number of cells: plan time ∝ cells^{e_plan:.2f}"
                  f" (∝ side^{2 * e_plan:.2f})"
                  + (f", instructions ∝ cells^{e_ins:.2f} (maps up to {with_cg[-1]['n']}²)"
                     if math.isfinite(e_ins) else "")
                  + f"; path length ∝ cells^{e_len:.2f}; max RSS ∝ cells^{e_rss:.2f} (the map bits, "
                  "its clearance field and the loader's image buffer grow with the cells; the planner's workspace does "
                  "not).",
                  "", f"Largest map ({big['n']}², {big['n'] * RES:g} m): plan "
                  f"{fmt_ms(big['plan_ms'])} ms, process {fmt_ms(big['wall_ms'])} ms "
                  f"(issue 9: within 1 s: **{'met' if big['wall_ms'] < 1000 else 'not met'}**)."]
    for key, label, flag in (("particles", "particles", "--particles"),
                             ("waypoints", "waypoints K (paper mode)", "--waypoints")):
        rows = growth.get(key)
        if not rows:
            continue
        mode = "paper mode" if key == "waypoints" else "default pipeline and paper mode"
        lines += ["", f"### Against {label}", "",
                  f"Case A, HFAMCPSO, 100 iterations, `{flag} N`, {mode}, {args.growth_runs} runs each.", "",
                  "| N | mode | evaluations | plan ms | instructions | per evaluation |",
                  "|---|---|---|---|---|---|"]
        for r in rows:
            js = r["json"]
            ev = int(js.get("evaluations", 0))
            cg = r.get("cg")
            per = f"{cost_instr(cg['incl']) / ev:,.0f}" if cg and ev else "-"
            lines.append(f"| {r['n']} | {'paper' if r['paper'] else 'default'} | {ev} | "
                         f"{fmt_ms(r['plan_ms'])} | {fmt_int(cg['total']) if cg else '-'} | {per} |")
        for paper in (False, True):
            sel = [r for r in rows if r["paper"] == paper]
            if len(sel) >= 2:
                e = fit_exponent([r["n"] for r in sel], [r["plan_ms"] for r in sel])
                text = f"\n{'Paper' if paper else 'Default'} mode: plan time ∝ N^{e:.2f}"
                if all(r.get("cg") for r in sel):
                    ei = fit_exponent([r["n"] for r in sel], [r["cg"]["total"] for r in sel])
                    text += f", instructions ∝ N^{ei:.2f}"
                lines.append(text + ".")
    lines += ["", "## What grows how", "",
              "- One cost evaluation is at most one exact collision check per segment. A check "
              "walks the rows of the segment's band (|Δy| / res + 2 c / res + 1 rows) that hold "
              "an occupied cell (the block summary's row masks), a few dozen instructions a row, "
              "and decides the occupied cells it meets (those whose centre is near enough to the "
              "segment a word at a time); so it grows with the segment's extent in cells, not "
              "with the map's area. On the host, a segment that stays more than about c + 1 cell "
              "from every occupied cell is answered first by a few steps along the map's "
              "clearance field (most of the free ones on Case A), without its band. PSO, CPSO, "
              "MCPSO and HFAMCPSO evaluations after the first stop as soon as the cost is proven "
              "not to beat the particle's best (amr_path_cost_below): before any check when the "
              "length alone reaches it, else at the first segment whose violations reach it.",
              "- A swarm plan makes particles × (iterations + 1) evaluations of K + 1 segments "
              "each (the default pipeline's swarm runs only where its corridor stage left "
              "something to gain, so its cost is mostly the searches'). The instructions per evaluation fall as the swarm grows (more of its "
              "evaluations are of converged, short paths), so the fitted exponents in particles "
              "are below 1. FA's attraction pass is O(n²) pairs, each brighter pair moving a "
              "whole particle with one random number per coordinate: its *optimizer* column is "
              "as large as its cost column, unlike the PSO family's.",
              "- In K (paper mode) the work per evaluation grows about linearly: K random waypoints "
              "make a path whose length in cells, hence its band rows, grows with K.",
              "- With the map side, the default pipeline's seed searches (Lazy Theta* and A* over "
              "every cell, with workspaces sized for the map on the host) grow with the cells "
              "they expand, the corridor stage with the corridor's area.",
              "- Memory: the swarm's workspace is fixed (table above); the host sizes the "
              "searches' workspaces for the map (21 bytes per cell), so the process's RSS grows "
              "with the map.", ""]
    return "\n".join(lines)


# --------------------------------------------------------------------------

def parse_sizes(text: str) -> list[int]:
    """'64,128' -> [64, 128] (argparse type)."""
    try:
        vals = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a comma-separated list of integers") from None
    if not vals or any(v < 1 for v in vals):
        raise argparse.ArgumentTypeError(f"'{text}': values must be positive integers")
    return vals


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sim.add_argument(ap)
    ap.add_argument("--out", default="docs/reports/performance_core.md", help="report to write")
    ap.add_argument("--json", help="also write every measurement here")
    ap.add_argument("--work", default="out/bench_core", help="generated maps and callgrind files")
    ap.add_argument("--case-a", default="maps/case_a.yaml", help="the Case A map")
    ap.add_argument("--algos", default=",".join(ALGOS), help="algorithms for the Case A table")
    ap.add_argument("--runs", type=int, default=15, help="runs per Case A median (default 15)")
    ap.add_argument("--growth-runs", type=int, default=5, help="runs per growth median (default 5)")
    ap.add_argument("--map-sizes", type=parse_sizes, default=parse_sizes("64,128,256,512,1024"),
                    help="sides in cells of the generated maps (default 64,...,1024)")
    ap.add_argument("--particles", type=parse_sizes, default=parse_sizes("10,20,30,40,50"),
                    help="swarm sizes for the growth table (default 10,...,50)")
    ap.add_argument("--waypoints", type=parse_sizes, default=parse_sizes("2,4,6,8,12,16,20,26"),
                    help="K values for the growth table (default 2,...,32)")
    ap.add_argument("--no-callgrind", action="store_true", help="skip the instruction counts")
    args = ap.parse_args(argv)
    args.command_line = "python -m amrtools.bench_core " + " ".join(
        a for a in (argv if argv is not None else sys.argv[1:]))
    try:
        return run(args)
    except (BenchError, sim.SimError) as e:
        print(f"bench_core: {e}", file=sys.stderr)
        return 1


def run(args: argparse.Namespace) -> int:
    args.amr_sim = sim.require(sim.locate(args.amr_sim))
    if not os.path.isfile(args.case_a):
        raise BenchError(f"--case-a: '{args.case_a}' does not exist")
    if args.runs < 1 or args.growth_runs < 1:
        raise BenchError(f"--runs / --growth-runs: must be >= 1 (got {args.runs}, {args.growth_runs})")
    algos = [a for a in args.algos.split(",") if a]
    for a in algos:
        if a not in ALGOS:
            raise BenchError(f"--algos: unknown algorithm '{a}' (known: {', '.join(ALGOS)})")
    os.makedirs(args.work, exist_ok=True)
    use_cg = not args.no_callgrind
    amr_sim = args.amr_sim

    def progress(msg: str) -> None:
        print(f"bench_core: {msg}", file=sys.stderr, flush=True)

    case_rows = []
    jobs = [(algo, paper) for algo in algos for paper in (False, True)
            if not (paper and algo in BASELINES_NO_PAPER)]
    cmds = [plan_cmd(amr_sim, args.case_a, CASE_A_START, CASE_A_GOAL, a, p) for a, p in jobs]
    progress(f"Case A: {len(cmds)} algorithm/mode pairs, {args.runs} rounds")
    for (algo, paper), cmd, row in zip(jobs, cmds, timed_round_robin(cmds, args.runs)):
        progress(f"Case A {algo} {'paper' if paper else 'default'}: callgrind")
        row.update(algo=algo, paper=paper)
        row["cg"] = callgrind(cmd, args.work, f"case_a.{algo}.{int(paper)}") if use_cg else None
        case_rows.append(row)

    growth: dict[str, list[dict]] = {"map": [], "particles": [], "waypoints": []}
    for n in args.map_sizes:
        path, start, goal = write_rooms(args.work, n)
        cmd = plan_cmd(amr_sim, path, start, goal, "hfamcpso", False)
        progress(f"map {n}x{n}")
        row = timed(cmd, args.growth_runs)
        row["n"] = n
        row["cg"] = callgrind(cmd, args.work, f"rooms_{n}") if use_cg and n <= 256 else None
        growth["map"].append(row)
    for key, flag, values, modes in (("particles", "--particles", args.particles, (False, True)),
                                     ("waypoints", "--waypoints", args.waypoints, (True,))):
        for paper in modes:
            for n in values:
                cmd = plan_cmd(amr_sim, args.case_a, CASE_A_START, CASE_A_GOAL, "hfamcpso", paper,
                               [flag, str(n)])
                progress(f"{key} {n} {'paper' if paper else 'default'}")
                row = timed(cmd, args.growth_runs)
                row.update(n=n, paper=paper)
                row["cg"] = callgrind(cmd, args.work, f"{key}_{n}_{int(paper)}") if use_cg else None
                growth[key].append(row)

    report = build_report(args, case_rows, growth, sizes(amr_sim))
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w", encoding="utf-8") as f:
        f.write(report)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"case_a": case_rows, "growth": growth}, f, indent=1, default=str)
    progress(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
