"""Regenerate docs/reproduction.md: every claim of the paper, tested, with a verdict (issue 16).

Each claim (:data:`CLAIMS`: Table 3's ranking, the abstract's 2.3% / 22.7% / 25.5% / 43.3%,
convergence by iteration 50, Tables 4-8, smoothness, the printed reference curves) is tested
over --seeds seeds (>= 30) per algorithm in each of three settings (:data:`SETTINGS`, one
table: the arguments each passes to amr_sim): the optimizer as printed, as printed plus the
usual PSO practice (velocity clamp, walls stop), and our default planner. The runs are
``amr_sim bench`` (lengths, success, best iteration, path terms) and ``amr_sim plan --history``
(convergence curves and waypoints of Case A and Case B, the figures); the statistics are
amrtools.repro_stats (scipy; Holm's correction from statsmodels), the curves' check
amrtools.repro_curves (which also rewrites its section of maps/README.md). Figures go to
docs/img/reproduction_*.png beside the report.

``python -m amrtools.reproduce figures --out DIR`` writes only the comparison figures
(Fig. 6(a, b) and Fig. 19 for the five and the default planner) from a few seeds: `make demo`.
"""
from __future__ import annotations

import argparse
import csv
import math
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import yaml

from amrtools import repro_curves, sim
from amrtools.paths import REPO

SWARMS = ("pso", "cpso", "mcpso", "fa", "hfamcpso")
STOCHASTIC = SWARMS + ("ga",)
BASELINES = ("astar", "thetastar", "visgraph")
SCENARIOS = ("case_a", "case_b", "paper_simple", "paper_congested", "paper_cluttered1",
             "paper_cluttered2", "paper_corridor1", "paper_corridor2", "paper_fa_a", "paper_fa_b")
#: the problems whose convergence curves and paths are drawn (Figs. 6 and 19)
CURVE_SCENARIOS = ("case_a", "case_b")
DEFAULT_OUT = os.path.join(REPO, "docs", "reproduction.md")
#: a run reaches a printed length when within this of it (or of L*, where the print is below)
REACH_TOL = 0.01
#: a run has converged at the first iteration whose best cost is within this of its final one
CONV_TOL = 1e-3
CONV_BY = 50


@dataclass(frozen=True)
class Setting:
    """One way of running the algorithms: its name, and the amr_sim arguments it adds."""

    key: str
    label: str
    args: tuple[str, ...]
    paper: bool                     # the paper's algorithm (its verdict counts for the claim)


#: The three settings, in one place. "--set" is the paper branch's named parameters
#: (vmax: velocity clamp as a fraction of the range, 0 none; walls: stop at the bounds).
SETTINGS = (
    Setting("printed", "(a) as printed", ("--paper",), True),
    Setting("clamp", "(b) as printed + clamp", ("--paper", "--set", "vmax=0.2,walls=stop"), True),
    Setting("default", "(c) our default planner", (), False),
)


@dataclass
class Env:
    """What the runs found out about the amr_sim they used."""

    amr_sim: str
    has_set: bool
    args: dict[str, tuple[str, ...]] = field(default_factory=dict)   # as actually run


def supports_set(amr_sim: str) -> bool:
    """Whether this amr_sim takes --set (the paper branch's named parameters)."""
    p = sim.run(amr_sim, "plan", ["--map", "/nonexistent.yaml", "--start", "0,0", "--goal",
                                  "1,1", "--set", "vmax=0.2"])
    return "unknown option '--set'" not in p.stderr


def setting_args(env: Env, s: Setting) -> tuple[str, ...]:
    """S's arguments; without --set in this build, the arguments before it (so (b) runs as (a)
    and the report says so)."""
    if "--set" in s.args and not env.has_set:
        return s.args[:s.args.index("--set")]
    return s.args


def scenario_path(name: str) -> str:
    """maps/scenarios/NAME.yaml."""
    return os.path.join(REPO, "maps", "scenarios", name + ".yaml")


# --- runs ------------------------------------------------------------------------------------

@dataclass
class Data:
    """Every run: bench rows by (setting, problem, algorithm), baselines' lengths by (problem,
    algorithm), plan results (success, length, history, waypoints) by (setting, problem, algo)."""

    rows: dict[tuple[str, str, str], list[dict]] = field(default_factory=dict)
    base: dict[tuple[str, str], float] = field(default_factory=dict)
    lstar: dict[str, float] = field(default_factory=dict)
    plans: dict[tuple[str, str, str], list[dict]] = field(default_factory=dict)
    problems: dict[str, dict] = field(default_factory=dict)   # name -> start, goal, map, c
    seeds: int = 0


def read_csv(path: str) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def bench_job(amr_sim: str, scen: str, algos: tuple[str, ...], seeds: int, extra: tuple[str, ...],
              out_csv: str) -> list[dict]:
    """`amr_sim bench --scenario SCEN --algos ALGOS --seeds N EXTRA --csv OUT`: its rows."""
    sim.run(amr_sim, "bench", ["--scenario", scen, "--algos", ",".join(algos), "--seeds",
                               str(seeds), *extra, "--csv", out_csv, "--md", os.devnull]).check()
    return read_csv(out_csv)


def problems_of(scen: str) -> dict[str, dict]:
    """The problems of a scenario file: name -> map, start, goal, clearance (as bench names them)."""
    with open(scen, encoding="utf-8") as f:
        doc = yaml.safe_load(f)
    robots = doc["robots"]
    out = {}
    for rob in robots:
        rid = int(rob.get("id", 0))
        name = doc["name"] if len(robots) == 1 else f"{doc['name']}#{rid}"
        out[name] = {"map": os.path.normpath(os.path.join(os.path.dirname(scen), doc["map"])),
                     "start": tuple(rob["start"]), "goal": tuple(rob["goal"]),
                     "clearance": float(doc.get("clearance", 0.15)), "scenario": scen,
                     "robot": rid}
    return out


def plan_job(amr_sim: str, prob: dict, algo: str, seed: int, extra: tuple[str, ...]) -> dict:
    """`amr_sim plan ... --history`: its JSON (success, length, waypoints, history)."""
    args = ["--map", prob["map"], "--start", "%r,%r" % prob["start"], "--goal",
            "%r,%r" % prob["goal"], "--clearance", repr(prob["clearance"]), "--algo", algo,
            "--seed", str(seed), "--history", *extra]
    d = sim.run(amr_sim, "plan", args).check((0, 2)).json()
    d["seed"] = seed
    return d


def collect(env: Env, scenarios: tuple[str, ...], seeds: int, work: str, jobs: int = 2,
            curve_scenarios: tuple[str, ...] = CURVE_SCENARIOS,
            settings: tuple[Setting, ...] = SETTINGS) -> Data:
    """Runs everything (at most JOBS processes at a time)."""
    os.makedirs(work, exist_ok=True)
    data = Data(seeds=seeds)
    for sc in scenarios:
        data.problems.update(problems_of(scenario_path(sc)))
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futs = {}
        for s in settings:
            env.args[s.key] = setting_args(env, s)
            for sc in scenarios:
                out = os.path.join(work, f"{s.key}_{sc}.csv")
                futs[(s.key, sc)] = pool.submit(bench_job, env.amr_sim, scenario_path(sc),
                                                STOCHASTIC, seeds, env.args[s.key], out)
        for sc in scenarios:
            out = os.path.join(work, f"baselines_{sc}.csv")
            futs[("base", sc)] = pool.submit(bench_job, env.amr_sim, scenario_path(sc), BASELINES,
                                             1, (), out)
        pfuts = {}
        for s in settings:
            for name, prob in data.problems.items():
                if prob["scenario"] not in {scenario_path(c) for c in curve_scenarios}:
                    continue
                for algo in SWARMS:
                    for seed in range(1, seeds + 1):
                        pfuts[(s.key, name, algo, seed)] = pool.submit(
                            plan_job, env.amr_sim, prob, algo, seed, env.args[s.key])
        for (key, _sc), fu in futs.items():
            for r in fu.result():
                if key == "base":
                    data.base[(r["problem"], r["algorithm"])] = num(r["length"])
                else:
                    data.rows.setdefault((key, r["problem"], r["algorithm"]), []).append(r)
                if r["lstar"] not in ("", "nan"):
                    data.lstar[r["problem"]] = float(r["lstar"])
        for (key, name, algo, _seed), fu in pfuts.items():
            data.plans.setdefault((key, name, algo), []).append(fu.result())
    return data


def num(v: str) -> float:
    """A CSV number ('' and 'nan' as NaN)."""
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def lengths(rows: list[dict]) -> list[float]:
    """Each run's length, NaN for a run without a path."""
    return [num(r["length"]) if r["solved"] == "1" else math.nan for r in rows]


def metric(rows: list[dict], column: str) -> list[float]:
    """A column of each run, NaN for a run without a path."""
    return [num(r[column]) if r["solved"] == "1" else math.nan for r in rows]


def converged_at(history: list[float], tol: float = CONV_TOL) -> int:
    """The first iteration (1-based) whose best cost is within TOL of the final best cost."""
    final = history[-1]
    for i, v in enumerate(history):
        if v <= final * (1.0 + tol):
            return i + 1
    return len(history)


# --- CLI ---------------------------------------------------------------------------------------

def main(argv: list[str] | None = None) -> int:
    """CLI: the report (default) or `figures` only."""
    from amrtools import repro_claims, repro_report  # the claims need the runs' data types
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", nargs="?", choices=("report", "figures"), default="report",
                    help="report (default): run everything, write --out, update maps/README.md; "
                         "figures: only the comparison figures into --out (a directory)")
    sim.add_argument(ap)
    ap.add_argument("--seeds", type=int, default=None,
                    help="seeds per algorithm and setting (default 100 for the report, 10 for "
                         "figures; the report needs >= 30 for its verdicts to mean much)")
    ap.add_argument("--scenarios", nargs="*", default=list(SCENARIOS), metavar="NAME",
                    help="scenario names under maps/scenarios (default: Case A, Case B and "
                         "the paper_* comparison maps)")
    ap.add_argument("--jobs", type=int, default=2, help="processes at a time (default 2)")
    ap.add_argument("--work", default=os.path.join(REPO, "out", "reproduce"),
                    help="where the bench CSVs go")
    ap.add_argument("--out", default=None, help="the report (default docs/reproduction.md) or, "
                    "for figures, the directory")
    ap.add_argument("--readme", default=os.path.join(REPO, "maps", "README.md"),
                    help="maps/README.md, whose reference-curves section is rewritten ('' none)")
    args = ap.parse_args(argv)
    seeds = args.seeds or (10 if args.what == "figures" else 100)
    if seeds < 1 or args.jobs < 1:
        ap.error("--seeds and --jobs must be >= 1")
    t0 = time.time()
    try:
        amr = sim.require(sim.locate(args.amr_sim))
        env = Env(amr, supports_set(amr))
        if args.what == "figures":
            out = args.out or os.path.join(REPO, "out", "demo")
            data = collect(env, tuple(c for c in args.scenarios if c in CURVE_SCENARIOS)
                           or CURVE_SCENARIOS, seeds, args.work, args.jobs)
            for path in repro_report.demo_figures(data, out):
                print(path)
            return 0
        data = collect(env, tuple(args.scenarios), seeds, args.work, args.jobs)
    except sim.SimError as e:
        print(f"reproduce: {e}", file=sys.stderr)
        return 1
    curves = repro_curves.facts()
    results = repro_claims.evaluate(data, curves)
    out = args.out or DEFAULT_OUT
    repro_report.write(out, env, data, results, curves, time.time() - t0)
    if args.readme:
        repro_curves.update_readme(args.readme, repro_curves.section(curves))
    print(f"wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
