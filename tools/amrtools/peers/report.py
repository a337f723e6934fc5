"""bench_peers' report: the Markdown of docs/reports/performance.md from the runs (tables, summary)."""
from __future__ import annotations

import argparse
import datetime
import math
import os
import subprocess
from typing import Sequence

from amrtools import report_plots
from amrtools.paths import REPO
from amrtools.peers.harness import PAPER_K, Problem
from amrtools.peers.runner import TIME_MULTIPLES, Collected, Run, median
from amrtools.peers.runner import PYSWARMS_OPTIONS

LSTAR_TARGET = 1.05             # second "time to reach" target: 1.05 L*


def time_to_reach(events: Sequence[tuple[float, float]], target: float) -> float:
    """First time (ms) at which the length is <= target (1e-6 m slack); inf when never."""
    for t, length in events:
        if length <= target + 1e-6:
            return t
    return math.inf


def length_at(events: Sequence[tuple[float, float]], ms: float) -> float:
    """Best length found by time ms; inf when there was no solution yet."""
    best = math.inf
    for t, length in events:
        if t <= ms:
            best = min(best, length)
    return best


def fmt(x: float, digits: int = 3, unit: str = "") -> str:
    """Number for a table; '–' for nan, '∞' for inf."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    if math.isinf(x):
        return "∞"
    return f"{x:.{digits}f}{unit}"


def fmt_ratio(x: float, limit_ms: float | None = None, base_ms: float | None = None) -> str:
    """A time ratio: 12.3x; '> Nx' when not reached within the limit."""
    if math.isnan(x):
        return "–"
    if math.isinf(x):
        if limit_ms is not None and base_ms:
            return f"not in {limit_ms / 1e3:.3g} s (> {limit_ms / base_ms:.0f}x)"
        return "not reached"
    return f"{x:.3g}x" if x < 1000 else f"{x:.0f}x"


def optimizer_table(p: Problem, runs: list[Run], refs: dict[str, str]) -> list[str]:
    """Markdown rows of the same-cost optimizer comparison of one problem."""
    rows = ["| optimizer | runs | evaluations / run | median time / run | µs / evaluation "
            "| time vs ours | median best cost | feasible | median length / L* (feasible) |",
            "|---|---|---|---|---|---|---|---|---|"]
    by: dict[str, list[Run]] = {}
    for r in runs:
        by.setdefault(r.who, []).append(r)
    med_ms = {who: median([r.ms for r in rs]) for who, rs in by.items()}
    for who, rs in by.items():
        ev = median([r.evaluations for r in rs])
        ms = med_ms[who]
        ref = refs.get(who)
        if ref is not None and ref in med_ms:
            ratio = f"{ms / med_ms[ref]:.3g}x our {ref.split()[1].upper()}"
        else:
            ratio = "1 (ours)" if who.startswith("our") else "–"
        feas = [r for r in rs if r.feasible]
        ratio_l = median([r.length / p.lstar for r in feas]) if feas else math.nan
        rows.append(f"| {who} | {len(rs)} | {ev:.0f} | {fmt(ms, 2, ' ms')} | "
                    f"{fmt(1e3 * ms / ev if ev else math.nan, 2)} | {ratio} | "
                    f"{fmt(median([r.cost for r in rs]), 3)} | {len(feas)}/{len(rs)} | "
                    f"{fmt(ratio_l, 4)} |")
    return rows


def planner_table(p: Problem, ours: list[Run], baselines: list[Run], peers: list[Run],
                  limit_ms: float | None) -> tuple[list[str], dict[str, float]]:
    """Markdown rows of the planners-to-L* comparison of one problem; key numbers."""
    base_ms = median([r.ms for r in ours])
    feas = [r for r in ours if r.feasible]
    our_len = median([r.length for r in feas]) if feas else math.inf
    key = {"our_ms": base_ms, "our_ratio": our_len / p.lstar}
    head = (f"| planner | runs | solved | time to our median length ({fmt(our_len / p.lstar, 4)} L*) "
            f"| time to {LSTAR_TARGET:g} L* | "
            + " | ".join(f"length / L* at {m}x our time" for m in TIME_MULTIPLES)
            + " | length / L* at the end |")
    rows = [head, "|---" * (6 + len(TIME_MULTIPLES)) + "|"]
    # Our planner returns once: by 1x (its median time) the median run is done.
    t_l_ours = median([r.ms if r.feasible and r.length <= LSTAR_TARGET * p.lstar + 1e-6 else math.inf
                       for r in ours])
    rows.append(f"| our default (HFAMCPSO pipeline) | {len(ours)} | {len(feas)}/{len(ours)} | "
                f"1x ({fmt(base_ms, 1, ' ms')}) | {fmt_ratio(t_l_ours / base_ms)} | "
                + " | ".join(fmt(our_len / p.lstar, 4) for _ in TIME_MULTIPLES)
                + f" | {fmt(our_len / p.lstar, 4)} |")
    for r in baselines:
        key[r.who] = r.ms / base_ms

        def reach(target: float, r: Run = r) -> str:
            return fmt_ratio(r.ms / base_ms) if r.feasible and r.length <= target + 1e-6 else "never"
        rows.append(f"| our {r.who.split()[1]} (returns at {fmt_ratio(r.ms / base_ms)}) | 1 | "
                    f"{'1/1' if r.feasible else '0/1'} | {reach(our_len)} | "
                    f"{reach(LSTAR_TARGET * p.lstar)} | "
                    + " | ".join(fmt(r.length / p.lstar if r.ms <= m * base_ms else math.inf, 4)
                                 for m in TIME_MULTIPLES)
                    + f" | {fmt(r.length / p.lstar, 4)} |")
    by: dict[str, list[Run]] = {}
    for r in peers:
        by.setdefault(r.who, []).append(r)
    for who, rs in by.items():
        t_our = median([time_to_reach(r.events, our_len) for r in rs])
        t_l = median([time_to_reach(r.events, LSTAR_TARGET * p.lstar) for r in rs])
        key[who] = t_our / base_ms
        lim = limit_ms if limit_ms is not None else max(r.ms for r in rs)
        if any(r.extra.get("sampled") for r in rs):
            lim = max(r.ms for r in rs)
        sampled = " (at checkpoints)" if any(r.extra.get("sampled") for r in rs) else ""
        bad = sum(bool(r.extra.get("invalid")) for r in rs)
        solved = f"{sum(r.feasible for r in rs)}/{len(rs)}" + (
            f" ({bad} rejected by our checker)" if bad else "")
        rows.append(f"| {who}{sampled} | {len(rs)} | {solved} | "
                    f"{fmt_ratio(t_our / base_ms, lim, base_ms)} | {fmt_ratio(t_l / base_ms, lim, base_ms)} | "
                    + " | ".join(fmt(median([length_at(r.events, m * base_ms) for r in rs]) / p.lstar, 4)
                                 for m in TIME_MULTIPLES)
                    + f" | {fmt(median([r.length for r in rs]) / p.lstar, 4)} |")
    return rows, key


def plot_planners(problems: Sequence[Problem], plan_runs: dict, out: str) -> str:
    """Section 2 as anytime curves, one panel per problem: the median over a peer's runs of
    its best length so far / L* against the time as a multiple of our default planner's median
    time (log), each of our planners as one point (it returns once). img/REPORT_planners.png
    beside OUT; returns its Markdown image line ('' for stdout or no problem)."""
    probs = [p for p in problems if p.name in plan_runs and plan_runs[p.name][0]]
    if not probs:
        return ""
    fig, axes = report_plots.new_figure(3.6 * len(probs) + 0.4, 3.4, 1, len(probs), squeeze=False,
                                        sharey=True)
    for ax, p in zip(axes[0], probs):
        ours, baselines, peers = plan_runs[p.name]
        base = median([r.ms for r in ours])
        feas = [r.length for r in ours if r.feasible]
        pts = [("our default", base, median(feas) if feas else math.inf)]
        pts += [(r.who, r.ms, r.length if r.feasible else math.inf) for r in baselines]
        for i, (who, ms, length) in enumerate(pts):
            if math.isfinite(length) and base > 0:
                ax.plot([ms / base], [length / p.lstar], "o" if i == 0 else "D", ms=6 if i == 0 else 4,
                        color=report_plots.colour(who.split()[-1], i), label=who, zorder=3)
        by: dict[str, list] = {}
        for r in peers:
            by.setdefault(r.who, []).append(r)
        for i, (who, rs) in enumerate(by.items()):
            end = max(r.ms for r in rs)
            ts = [t for t in sorted({t for r in rs for t, _ in r.events} | {end}) if t > 0]
            ys = [median([length_at(r.events, t) for r in rs]) / p.lstar for t in ts]
            fin = [(t / base, y) for t, y in zip(ts, ys) if math.isfinite(y)]
            if fin and base > 0:
                ax.step([f[0] for f in fin], [f[1] for f in fin], where="post", lw=1.2,
                        color=f"C{(i + 3) % 10}", label=f"{who} (median)")
        ax.axhline(1.0, color="k", ls=":", lw=0.8)
        ax.axvline(1.0, color="0.5", ls=":", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel("time / our default planner's median time")
        ax.set_title(p.name)
        ax.legend(fontsize=6.5, loc="upper right")
    axes[0][0].set_ylabel("best length so far / L*")
    fig.suptitle("Planners to the optimum: best length against time (a peer's line starts at "
                 "its first path)")
    return report_plots.save(fig, out, "planners", "length / L* against time, our planners "
                             "and the peers")


# --------------------------------------------------------------------------
# The report

def git_rev() -> str:
    """Short commit, '+changes' when the work tree differs."""
    try:
        rev = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return rev + (" + uncommitted changes" if dirty else "")
    except OSError:
        return "?"


def report(a: argparse.Namespace, c: Collected) -> str:
    """The Markdown text of docs/reports/performance.md."""
    problems, opt_runs, plan_runs = c.problems, c.opt_runs, c.plan_runs
    machine, vers, peers_missing = c.machine, c.versions, c.peers_missing
    has_ompl_cpp, has_ompl_py = c.has_ompl_cpp, c.has_ompl_py
    cost_diff, cost_checked, elapsed = c.cost_diff, c.cost_checked, c.elapsed
    L: list[str] = []
    ompl_v = next((r.extra["ompl"] for runs in plan_runs.values() for r in runs[2]
                   if "ompl" in r.extra), None)
    L += ["# Performance beside the peers (generated)", "",
          "Generated by `make bench-peers` (tools/amrtools/bench_peers.py); do not edit, re-run it. "
          "One run on one machine:", "",
          f"- {datetime.datetime.now().strftime('%Y-%m-%d %H:%M')}, {machine}; commit {git_rev()}; "
          f"the whole run took {elapsed:.0f} s (load average at the end "
          f"{os.getloadavg()[0]:.2f}).",
          "- " + ", ".join(f"{k} {v}" for k, v in vers.items())
          + (f", OMPL {ompl_v} (C++, Debian libompl-dev)" if ompl_v else "") + ".",
          "- Times are wall clock on a machine shared with other work (2 cores): "
          "compare the ratios, not the milliseconds.", ""]
    if peers_missing or not has_ompl_cpp:
        miss = peers_missing + ([] if has_ompl_cpp else ["OMPL C++ (peers_ompl)"])
        L += [f"**Not installed, left out:** {', '.join(miss)}.", ""]
    L += ["## Problems", "",
          "| problem | scenario | map | cells | start | goal | clearance | L* (refpath) |",
          "|---|---|---|---|---|---|---|---|"]
    for p in problems:
        L.append(f"| {p.name} | {p.scenario} | {p.map_yaml} | {p.cells[0]} x {p.cells[1]} | "
                 f"{p.start[0]:g}, {p.start[1]:g} | {p.goal[0]:g}, {p.goal[1]:g} | {p.clearance:g} m | "
                 f"{p.lstar:.4f} m |")
    L += ["", "## 1. Optimizers on the same cost and budget", "",
          f"Every optimizer minimises the same function: our paper-mode cost `amr_path_cost` "
          f"(firmware/src/cost.c: length of start → K = {PAPER_K} waypoints → goal, plus "
          "(colliding segments) × (W + H) + (occupied cells within the clearance) × resolution, "
          "docs/equations.md), with the same bounds (the map shrunk by the clearance), "
          f"{a.particles} individuals, {a.iterations} iterations. The peers call the firmware's "
          "C function through ctypes (bench/peers/peer_cost.c, built from firmware/src in "
          "build/bench-peers; map loaded by amr_sim's own loader) — no re-implementation. "
          f"Check: our best_cost re-evaluated through that library on {cost_checked} of our runs "
          f"differs by at most {cost_diff:.3g}.", "",
          "Time per run is the optimizer call alone (amr_sim's `plan_ms`; mealpy's `solve`, "
          "pyswarms' constructor + `optimize`). mealpy's OriginalFFA moves each firefly towards "
          "every brighter one and refills its population with random ones, so it evaluates the "
          "cost pop² times per epoch (250,000 per run against our FA's 5,050): the µs / evaluation "
          "column separates that from per-evaluation overhead. Peer parameters: library defaults "
          f"(mealpy); pyswarms, which has none: c1 = c2 = {PYSWARMS_OPTIONS['c1']}, "
          f"w = {PYSWARMS_OPTIONS['w']}. \"feasible\": the best path has no colliding segment. "
          "\"our default\" is the default planner (search seed, HFAMCPSO on K from the seed, "
          "refinement): a different K and not the same cost, shown for scale.", ""]
    refs = {"mealpy OriginalFFA": "our fa (paper)", "mealpy OriginalPSO": "our pso (paper)",
            "pyswarms GlobalBestPSO": "our pso (paper)"}
    headline: list[str] = []
    for p in problems:
        L += [f"### {p.name}", ""]
        L += optimizer_table(p, opt_runs[p.name], refs)
        L.append("")
        rs = opt_runs[p.name]
        ffa = [r for r in rs if r.who == "mealpy OriginalFFA"]
        fa = [r for r in rs if r.who == "our fa (paper)"]
        if ffa and fa:
            per_run = median([r.ms for r in ffa]) / median([r.ms for r in fa])
            per_eval = median([r.ms / r.evaluations for r in ffa]) / \
                median([r.ms / r.evaluations for r in fa])
            headline.append(f"{p.name} {per_run:.0f}x per run ({per_eval:.1f}x per evaluation)")
    L += ["## 2. Planners to the optimum L*", "",
          "OMPL runs with our exact collision checker: `amr_point_free` as state validity checker, "
          "`amr_segment_free` (exact, no sampling along the motion) as motion validator, in the "
          "box our optimizers search; default planner settings, path-length objective with a "
          f"threshold of 0, so each run optimizes for {a.ompl_time:g} s. Each improvement of its "
          "solution is timed from the start of `solve()` (intermediate-solution callback); its "
          "raw path is used (no simplification). Our default planner's time is its `plan_ms`; "
          "our baselines are deterministic (one path, median time of 3 runs). Times are ratios to "
          "our default planner's median time (1x); \"∞\" / \"not in\": not reached within the "
          "run; length / L* at a time is the median best so far (∞: no path yet).", ""]
    if has_ompl_py:
        over = max((r.extra.get("overshoot_ms", 0.0) for runs in plan_runs.values()
                    for r in runs[2]), default=0.0)
        L += ["The rows \"ompl (PyPI) … Python checker\" are the `ompl` package from PyPI with "
              "Python callbacks (the same C checks called from Python through ctypes), "
              f"{a.python_ompl_time:g} s per run, solved in slices up to checkpoints (these "
              "bindings take no intermediate-solution callback): a time is the first checkpoint "
              "that reached the length, and each value was read when `solve()` returned, at most "
              f"{over:.1f} ms after its checkpoint. They show the cost of a Python checker; the C++ "
              "rows are the planner comparison.", ""]
    rrt_lines: list[str] = []
    vis_lines: list[str] = []
    for p in problems:
        ours, baselines, peers = plan_runs[p.name]
        rows, key = planner_table(p, ours, baselines, peers, a.ompl_time * 1e3)
        L += [f"### {p.name}", "", *rows, ""]
        if "our visgraph" in key:
            vis_lines.append(f"{p.name} {key['our visgraph']:.3g}x")
        for who in ("OMPL RRT*", "OMPL BIT*"):
            if who in key:
                x = key[who]
                rrt_lines.append(f"{who} on {p.name}: " + (
                    f"{x:.0f}x our time" if math.isfinite(x) else
                    f"not within {a.ompl_time:g} s (> {a.ompl_time * 1e3 / key['our_ms']:.0f}x)"))
    image = plot_planners(problems, plan_runs, getattr(a, "out", "-"))
    L += [image, ""] if image else []
    L += ["## Summary", ""]
    if headline:
        L.append("- mealpy OriginalFFA / our FA, median time per run on the same cost and budget: "
                 + ", ".join(headline) + " (the issue asks for at least 100x).")
    if rrt_lines:
        L.append("- OMPL (C++, our checker), median time to reach our default planner's median "
                 "length: " + "; ".join(rrt_lines) + ".")
    if vis_lines:
        L.append("- Our visibility graph (L* up to its 16-piece arcs), time as a ratio to our "
                 "default planner's: " + "; ".join(vis_lines) + ".")
    L += ["", "Reproduce: `make bench-peers` (installs libompl-dev and the pinned "
          "tools/requirements-peers.txt into .venv-peers, builds bench/peers into "
          "build/bench-peers, runs tools/amrtools/bench_peers.py). "
          "Options: `python -m amrtools.bench_peers --help`.", ""]
    return "\n".join(L)
