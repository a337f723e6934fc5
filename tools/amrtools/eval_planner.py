"""Evaluate `amr_sim plan` against the exact optimum L* on a generated suite; write a Markdown report.

For every scenario of a gen_suite suite (kinds x maps x clearances), every
seed and every --algo, runs
    amr_sim plan --map M --start x,y --goal x,y --clearance c --seed s [--algo NAME]
(two processes at a time by default), then checks each reported success on
its own: the JSON must parse, the waypoints must run from the start to the
goal, `length` must be the polyline's length, and refpath.check_path must
find no violation above 1e-5 m (a violation is a collision, counted as a
failure and, separately, as "collision reported as success", which must be
0). A valid path shorter than refpath's lower bound by more than 1e-4 m (paths
may cut corners by up to 1e-5 m) would mean a reference bug; it is counted
too. The binary is copied to a temporary directory first, so rebuilding it
during a run does not disturb the run. The report is generated entirely from the runs; its
plot, the distribution of L/L*, is img/REPORT_ratio.png beside it.

Exit status: 0, or 1 when any collision was reported as success or any path
beat the lower bound (or on bad usage).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, asdict
from typing import Sequence

import numpy as np

from amrtools import amrmap, gen_suite, refpath, report_plots, sim
from amrtools.paths import REPO, REPORTS

ENDPOINT_TOL_M = 1e-5          # float32 coordinates carry ~1e-6 m at 10 m
LENGTH_TOL_REL = 1e-5
LENGTH_TOL_ABS = 1e-4
BELOW_TOL_ABS = 1e-4           # "shorter than the lower bound" needs more than this (m)
BELOW_TOL_REL = 1e-5
DEFAULTS = {"maps_per_kind": 40, "seeds": 40}
QUICK = {"maps_per_kind": 1, "seeds": 2}


@dataclass
class Run:
    """One amr_sim invocation and its independent verdict."""

    map: str
    kind: str
    clearance: float
    seed: int
    algo: str
    L_star: float
    lower: float
    status: str = ""          # ok, collision, no_path, bad_output, error, timeout
    exit_code: int | None = None
    length: float | None = None
    polyline_length: float | None = None
    ratio: float | None = None
    worst_violation: float | None = None
    plan_ms: float | None = None
    wall_s: float = 0.0
    detail: str = ""
    below_lower: bool = False


def command(amr_sim: str, map_path: str, sc: dict, seed: int, algo: str) -> list[str]:
    """The amr_sim plan command line of one run."""
    cmd = sim.command(amr_sim, "plan", [
        "--map", map_path, "--start", f"{sc['start'][0]!r},{sc['start'][1]!r}",
        "--goal", f"{sc['goal'][0]!r},{sc['goal'][1]!r}",
        "--clearance", repr(float(sc["clearance"])), "--seed", str(seed)])
    if algo:
        name, _, mode = algo.partition(":")
        cmd += ["--algo", name] + (["--paper"] if mode == "paper" else [])
    return cmd


def verify(run: Run, out: dict, gmap: amrmap.GridMap, sc: dict) -> None:
    """Fill run's verdict from a parsed success: endpoints, length, exact collision check."""
    wp = out.get("waypoints")
    try:
        W = np.asarray(wp, dtype=float).reshape(-1, 2)
    except (TypeError, ValueError):
        run.status, run.detail = "bad_output", "waypoints is not a list of [x, y]"
        return
    if len(W) < 2 or not np.all(np.isfinite(W)):
        run.status, run.detail = "bad_output", f"{len(W)} waypoints or non-finite values"
        return
    e0 = math.dist(W[0], sc["start"])
    e1 = math.dist(W[-1], sc["goal"])
    run.polyline_length = float(np.sum(np.hypot(*np.diff(W, axis=0).T)))
    ok, worst = refpath.check_path(gmap.occ, gmap.resolution, gmap.origin, sc["clearance"], W)
    run.worst_violation = worst
    if not ok:
        run.status, run.detail = "collision", f"violation {worst:.3g} m"
        return
    if e0 > ENDPOINT_TOL_M or e1 > ENDPOINT_TOL_M:
        run.status, run.detail = "bad_output", f"endpoints off by {e0:.3g} / {e1:.3g} m"
        return
    length = out.get("length")
    if not isinstance(length, (int, float)) or \
            abs(length - run.polyline_length) > max(LENGTH_TOL_ABS, LENGTH_TOL_REL * run.polyline_length):
        run.status, run.detail = "bad_output", f"length {length} != polyline {run.polyline_length:.9g}"
        return
    run.status = "ok"
    run.ratio = run.polyline_length / sc["L_star"]
    # a path may cut corners by up to 1e-5 m, so it may beat L* by a little; more is a reference bug
    run.below_lower = run.polyline_length < sc["lower"] - max(BELOW_TOL_ABS, BELOW_TOL_REL * sc["lower"])


def run_one(amr_sim: str, suite_dir: str, sc: dict, seed: int, algo: str, timeout: float,
            maps: dict[str, amrmap.GridMap]) -> Run:
    """Run amr_sim once and verify its answer."""
    map_path = os.path.join(suite_dir, sc["map"])
    run = Run(sc["map"], sc["kind"], sc["clearance"], seed, algo or "default", sc["L_star"], sc["lower"])
    t0 = time.perf_counter()
    try:
        p = sim.run_command(command(amr_sim, map_path, sc, seed, algo), timeout=timeout)
    except subprocess.TimeoutExpired:
        run.status, run.detail, run.wall_s = "timeout", f"> {timeout:g} s", time.perf_counter() - t0
        return run
    except OSError as exc:
        run.status, run.detail = "error", str(exc)
        return run
    run.wall_s = time.perf_counter() - t0
    run.exit_code = p.returncode
    try:
        out = p.json() if p.stdout.strip() else None
    except sim.SimError:
        out = None
    if isinstance(out, dict):
        if isinstance(out.get("plan_ms"), (int, float)):
            run.plan_ms = float(out["plan_ms"])
        if isinstance(out.get("length"), (int, float)):
            run.length = float(out["length"])
    stderr = p.stderr.strip().splitlines()
    if p.returncode == 2:
        run.status = "no_path"
        run.detail = stderr[-1] if stderr else ""
        if isinstance(out, dict) and out.get("success") is True:
            run.status, run.detail = "bad_output", "exit 2 with success true"
        return run
    if p.returncode != 0:
        run.status = "error"
        run.detail = f"exit {p.returncode}: " + (stderr[-1] if stderr else "")
        return run
    if not isinstance(out, dict) or out.get("success") is not True:
        run.status, run.detail = "bad_output", "exit 0 without a JSON object with success true"
        return run
    verify(run, out, maps[sc["map"]], sc)
    return run


def run_all(amr_sim: str, suite_dir: str, scenarios: list[dict], seeds: Sequence[int],
            algos: Sequence[str], jobs: int, timeout: float) -> list[Run]:
    """All runs, `jobs` processes at a time, in a deterministic order."""
    maps = {sc["map"]: amrmap.load_map(os.path.join(suite_dir, sc["map"])) for sc in scenarios}
    tasks = [(sc, s, a) for a in algos for sc in scenarios for s in seeds]
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futs = [pool.submit(run_one, amr_sim, suite_dir, sc, s, a, timeout, maps) for sc, s, a in tasks]
        return [f.result() for f in futs]


# --------------------------------------------------------------------------
# Report

def _fmt(x: float | None, nd: int = 3) -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{nd}f}"


def summarize(runs: list[Run]) -> dict:
    """Counts and statistics of a group of runs."""
    n = len(runs)
    ok = [r for r in runs if r.status == "ok"]
    ratios = np.array([r.ratio for r in ok], dtype=float)
    ms = np.array([r.plan_ms for r in runs if r.plan_ms is not None], dtype=float)
    return {
        "runs": n,
        "ok": len(ok),
        "success_rate": len(ok) / n if n else float("nan"),
        "collisions": sum(r.status == "collision" for r in runs),
        "no_path": sum(r.status == "no_path" for r in runs),
        "other_fail": sum(r.status in ("bad_output", "error", "timeout") for r in runs),
        "below_lower": sum(r.below_lower for r in runs),
        "ratio_median": float(np.median(ratios)) if len(ratios) else None,
        "ratio_p95": float(np.percentile(ratios, 95)) if len(ratios) else None,
        "ratio_worst": float(ratios.max()) if len(ratios) else None,
        "plan_ms_median": float(np.median(ms)) if len(ms) else None,
    }


def table(runs: list[Run], kinds: Sequence[str], clearances: Sequence[float]) -> list[str]:
    """Markdown table rows: per kind and clearance, per clearance, overall."""
    head = ("| kind | c (m) | runs | success | collisions reported as success | no path "
            "| other failures | median L/L* | p95 L/L* | worst L/L* | median plan_ms |")
    lines = [head, "|" + "---|" * 11]

    def row(label: str, c: str, group: list[Run]) -> str:
        s = summarize(group)
        return (f"| {label} | {c} | {s['runs']} | {100 * s['success_rate']:.1f}% | {s['collisions']} "
                f"| {s['no_path']} | {s['other_fail']} | {_fmt(s['ratio_median'], 4)} "
                f"| {_fmt(s['ratio_p95'], 4)} | {_fmt(s['ratio_worst'], 4)} "
                f"| {_fmt(s['plan_ms_median'], 1)} |")

    for k in kinds:
        for c in clearances:
            lines.append(row(k, f"{c:g}", [r for r in runs if r.kind == k and r.clearance == c]))
    for c in clearances:
        lines.append(row("**all**", f"{c:g}", [r for r in runs if r.clearance == c]))
    lines.append(row("**all**", "all", runs))
    return lines


def source_version() -> str:
    """`git describe --always --dirty` of the repository, or 'unknown'."""
    try:
        p = subprocess.run(["git", "-C", REPO, "describe", "--always", "--dirty"],
                           capture_output=True, text=True, timeout=10, check=False)
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    return p.stdout.strip() or "unknown"


def plot(runs: list[Run], algos: Sequence[str], kinds: Sequence[str], clearances: Sequence[float],
         out: str) -> str:
    """The distribution of L/L* (ECDF over all runs, so failures keep it below 1): one panel
    per clearance, one line per algorithm, or per map kind when there is one algorithm.
    x is L/L* - 1 on a symlog axis (exact paths at 0; a path up to 1e-5 m below L*, a corner
    cut within the tolerance, counts as 0). img/REPORT_ratio.png beside OUT; returns its
    Markdown image line ('' for stdout)."""
    labels = [a or "default" for a in algos]
    by_kind = len(labels) == 1
    groups = [(k, lambda r, k=k: r.kind == k) for k in kinds] if by_kind else \
        [(a, lambda r, a=a: r.algo == a) for a in labels]
    fig, axes = report_plots.new_figure(4.0 * len(clearances) + 0.5, 3.4, 1, len(clearances),
                                        sharey=True, squeeze=False)
    series = []
    for c in clearances:
        for i, (name, sel) in enumerate(groups):
            rs = [r for r in runs if r.clearance == c and sel(r)]
            series.append((c, name, [r.ratio for r in rs if r.status == "ok"], len(rs),
                           f"C{i % 10}" if by_kind else report_plots.colour(name, i)))
    right = max(1e-3, 1.3 * max((max(s[2]) - 1.0 for s in series if s[2]), default=0.0))
    # where every line starts high (most paths within 1e-4 of L*) the y axis shows the tails
    near = [sum(x <= 1.0 + 1e-4 for x in s[2]) / s[3] for s in series if s[3]]
    low = math.floor((min(near) - 0.02) * 20) / 20 if near and min(near) > 0.6 else 0.0
    for ax, c in zip(axes[0], clearances):
        report_plots.ratio_ecdf(ax, [(name, rs, n, col) for cc, name, rs, n, col in series
                                     if cc == c], right)
        ax.set_ylim(low, 1.0 + 0.02 * (1.0 - low))
        ax.set_title(f"clearance {c:g} m")
        ax.legend(fontsize=7, loc="best")
    axes[0][0].set_ylabel("fraction of runs with L/L* - 1 at most x")
    what = "per map kind" if by_kind else "per algorithm"
    fig.suptitle(f"{labels[0] if by_kind else 'The planners'}: L / L* {what}, every run "
                 "(a failure never reaches the line)" + (f"; y from {low:g}" if low else ""))
    return report_plots.save(fig, out, "ratio", f"distribution of L/L* {what}")


def report(runs: list[Run], scenarios: list[dict], args: argparse.Namespace, cmdline: str,
           wall_s: float, image: str = "") -> str:
    """The Markdown report."""
    kinds = [k for k in gen_suite.KINDS if any(s["kind"] == k for s in scenarios)]
    clearances = sorted({float(s["clearance"]) for s in scenarios})
    gaps = [s["gap"] for s in scenarios if s.get("gap") is not None]
    total = summarize(runs)
    out = [
        "# Planner quality: amr_sim plan against the exact optimum L*",
        "",
        "Generated by `tools/amrtools/eval_planner.py`; do not edit. Regenerate with:",
        "",
        "```",
        cmdline,
        "```",
        "",
        f"- Source: `{source_version()}`; amr_sim: `{args.amr_sim_shown}`.",
        f"- Suite: `tools/amrtools/gen_suite.py` seed {args.suite_seed}, {args.maps_per_kind} map(s) per kind, "
        f"kinds {', '.join(kinds)}; clearances {', '.join(f'{c:g}' for c in clearances)} m; "
        f"{len(scenarios)} scenarios, maps about 10 x 10 m at 0.05 m.",
        f"- Seeds {args.seed_list[0]}..{args.seed_list[-1]} per scenario; algorithms: "
        f"{', '.join(a or 'default (no --algo)' for a in args.algo_list)}; {len(runs)} runs, "
        f"{args.jobs} at a time, {wall_s:.0f} s wall.",
        "- L* from `tools/amrtools/refpath.py` (reduced visibility graph; exact at c = 0, "
        f"upper bound at c > 0; largest relative gap upper/lower - 1 in this suite "
        f"{max(gaps) if gaps else 0:.2e}).",
        "- Every success is re-checked with `refpath.check_path` (exact segment-to-square "
        "distances, float64): a violation above 1e-5 m is a collision and a failure. "
        "Endpoints must match the start and goal within 1e-5 m and `length` must equal the "
        "polyline's length. L is the polyline's length; ratios are over successful runs; "
        "p95 is the linearly interpolated 95th percentile.",
        "",
    ]
    if image:
        out += [image, "", "The empirical distribution of L/L* over every run of each line: "
                "the fraction of runs whose path is at most x above L* (0: the optimum); a run "
                "without a valid path never counts, so the line ends below 1 by the failures.", ""]
    for algo in args.algo_list:
        label = algo or "default"
        rs = [r for r in runs if r.algo == label]
        out += [f"## Algorithm: {label}", ""] + table(rs, kinds, clearances) + [""]
    out += [
        f"Collisions reported as success: **{total['collisions']}** (must be 0). "
        f"Valid paths shorter than the reference lower bound (by more than 1e-4 m): "
        f"**{total['below_lower']}** (must be 0).",
        "",
    ]
    groups: dict[tuple, list[Run]] = {}
    for r in runs:
        if r.status != "ok":
            groups.setdefault((r.map, r.clearance, r.algo, r.status), []).append(r)
    if groups:
        out += ["## Failed runs", "", "| map | c (m) | algorithm | status | seeds | detail (first) |",
                "|---|---|---|---|---|---|"]
        for (m, c, a, st), rs in sorted(groups.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][2])):
            seeds = ", ".join(str(r.seed) for r in rs[:12]) + (f" ... ({len(rs)})" if len(rs) > 12 else "")
            out.append(f"| {m} | {c:g} | {a} | {st} | {seeds} | {rs[0].detail.replace('|', '/')} |")
        out += ["", f"The maps are in `{os.path.relpath(os.path.abspath(args.suite_dir), REPO)}` after a run "
                "(regenerated from the seed each time).", ""]
    return "\n".join(out).rstrip("\n") + "\n"


# --------------------------------------------------------------------------
# CLI

def main(argv: Sequence[str] | None = None) -> int:
    """CLI."""
    ap = argparse.ArgumentParser(description="Run amr_sim plan over a generated suite, check every "
                                 "path exactly and write a Markdown quality report.")
    sim.add_argument(ap)
    ap.add_argument("--out", default=os.path.join(REPORTS, "planner_quality.md"),
                    help="Markdown report (default docs/reports/planner_quality.md)")
    ap.add_argument("--json", help="also write every run as JSON here")
    ap.add_argument("--suite-dir", default=os.path.join(REPO, "out", "quality_suite"),
                    help="where the suite is generated (default out/quality_suite)")
    ap.add_argument("--suite-seed", type=int, default=1, help="gen_suite seed (default 1)")
    ap.add_argument("--maps-per-kind", type=int, help=f"default {DEFAULTS['maps_per_kind']} "
                    f"({QUICK['maps_per_kind']} with --quick)")
    ap.add_argument("--seeds", type=int, help=f"planner seeds 1..N per scenario (default "
                    f"{DEFAULTS['seeds']}, {QUICK['seeds']} with --quick)")
    ap.add_argument("--kinds", default=",".join(gen_suite.KINDS), help="comma list of map kinds")
    ap.add_argument("--clearances", default="0,0.15", help="comma list in metres (default 0,0.15)")
    ap.add_argument("--algo", action="append", help="algorithm name (repeatable; default: none, "
                    "the planner's default); NAME:paper runs it with --paper")
    ap.add_argument("--jobs", type=int, default=2, help="parallel amr_sim processes (default 2)")
    ap.add_argument("--timeout", type=float, default=120.0, help="seconds per run (default 120)")
    ap.add_argument("--quick", action="store_true", help="a small run (1 map per kind, 2 seeds)")
    args = ap.parse_args(argv)

    preset = QUICK if args.quick else DEFAULTS
    args.maps_per_kind = args.maps_per_kind or preset["maps_per_kind"]
    args.seeds = args.seeds or preset["seeds"]
    args.seed_list = list(range(1, args.seeds + 1))
    args.algo_list = args.algo or [""]
    amr_sim = sim.locate(args.amr_sim)
    try:
        sim.require(amr_sim)
    except sim.SimError as e:
        print(f"eval_planner: {e}", file=sys.stderr)
        return 1
    kinds = [k for k in args.kinds.split(",") if k]
    if any(k not in gen_suite.KINDS for k in kinds):
        ap.error(f"--kinds: choose from {','.join(gen_suite.KINDS)}")
    clearances = [float(c) for c in args.clearances.split(",")]

    t0 = time.perf_counter()
    scenarios = gen_suite.generate_suite(args.suite_dir, args.suite_seed, args.maps_per_kind,
                                         kinds, clearances, args.jobs)
    # run a private copy, so that a rebuild of amr_sim during the run cannot disturb it
    with tempfile.TemporaryDirectory(prefix="eval_planner_") as tmp:
        private = os.path.join(tmp, "amr_sim")
        shutil.copy2(amr_sim, private)
        runs = run_all(private, args.suite_dir, scenarios, args.seed_list, args.algo_list,
                       args.jobs, args.timeout)
    wall = time.perf_counter() - t0

    cmd = ["-m", "amrtools.eval_planner"]
    if args.quick:
        cmd.append("--quick")
    for flag, val, default in (("--maps-per-kind", args.maps_per_kind, preset["maps_per_kind"]),
                               ("--seeds", args.seeds, preset["seeds"]),
                               ("--suite-seed", args.suite_seed, 1),
                               ("--kinds", ",".join(kinds), ",".join(gen_suite.KINDS)),
                               ("--clearances", args.clearances, "0,0.15")):
        if val != default:
            cmd += [flag, str(val)]
    for a in args.algo or []:
        cmd += ["--algo", a]
    cmd += ["--amr-sim", os.path.relpath(amr_sim, REPO) if amr_sim.startswith(REPO) else amr_sim,
            "--out", os.path.relpath(os.path.abspath(args.out), REPO)
            if os.path.abspath(args.out).startswith(REPO) else args.out]
    cmdline = ".venv/bin/python " + " ".join(shlex.quote(c) for c in cmd)
    args.amr_sim_shown = cmd[cmd.index("--amr-sim") + 1]
    kinds_run = [k for k in gen_suite.KINDS if any(sc["kind"] == k for sc in scenarios)]
    image = plot(runs, args.algo_list, kinds_run, sorted({float(sc["clearance"]) for sc in scenarios}),
                 args.out)
    text = report(runs, scenarios, args, cmdline, wall, image)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w", encoding="utf-8") as f:
        f.write(text)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump([asdict(r) for r in runs], f, indent=1)
    total = summarize(runs)
    print(f"eval_planner: {total['runs']} runs, {total['ok']} ok, {total['collisions']} collisions "
          f"reported as success, {total['below_lower']} below the lower bound; report {args.out}",
          file=sys.stderr)
    return 1 if total["collisions"] or total["below_lower"] else 0


if __name__ == "__main__":
    sys.exit(main())
