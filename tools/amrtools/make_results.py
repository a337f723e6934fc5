"""Regenerate docs/reports/results.md: the paper's Tables 3-8 beside our measurements.

For every scenario file (maps/scenarios/case_*.yaml, paper_*.yaml) this runs
``amr_sim bench`` at the paper's budget (50 particles x 100 iterations, paper
mode for the five metaheuristics and GA; the default planner and the
deterministic baselines beside them), 30 seeds or more, and writes one
Markdown report whose every number comes from those runs or from the
scenario file's ``paper:`` block (the paper's printed values). Its last
section, "Multi-objective cost on Case A" (issue 8), runs ``amr_sim run
--scenario maps/scenarios/case_a.yaml --cost SPEC`` for each of COST_SPECS on
seeds 1..--cost-seeds and tabulates the torque energy, lengths and cost terms
of the run summaries. The convergence of the five on Case A and Case B (Figs. 6(b), 19) is
plotted from ``amr_sim plan --paper --history`` on the same seeds (img/results_convergence.png).
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import statistics
import sys
import time
from dataclasses import dataclass, field

import numpy as np
import yaml
from matplotlib.lines import Line2D

from amrtools import report_plots, sim
from amrtools.paths import REPO as ROOT, REPORTS
SWARMS = ["pso", "cpso", "mcpso", "fa", "hfamcpso"]
OPTIONAL = ["ga", "default", "astar", "thetastar", "visgraph"]
DETERMINISTIC = {"astar", "thetastar", "visgraph"}


@dataclass
class Problem:
    """One robot of one scenario: what the bench measured for it."""

    scenario: str
    name: str
    robot: int
    lstar: float = math.nan
    runs: dict[str, list[dict]] = field(default_factory=dict)


def known_algorithms(amr_sim: str) -> list[str]:
    """The algorithms this amr_sim build offers (probe each optional one)."""
    algos = list(SWARMS)
    for a in OPTIONAL:
        p = sim.run(amr_sim, "bench", ["--algos", a, "--map", "/nonexistent.yaml",
                                       "--start", "0,0", "--goal", "1,1"])
        if "unknown algorithm" not in p.stderr:
            algos.append(a)
    return algos


def run_bench(amr_sim: str, scen: str, algos: list[str], seeds: int, out_dir: str) -> str:
    """Runs one bench call; returns the CSV path."""
    base = os.path.splitext(os.path.basename(scen))[0]
    csv_path = os.path.join(out_dir, base + ".csv")
    rows: list[list[str]] = []
    header: list[str] | None = None
    for group in (["stochastic", [a for a in algos if a not in DETERMINISTIC], seeds],
                  ["deterministic", [a for a in algos if a in DETERMINISTIC], 1]):
        _, names, n = group
        if not names:
            continue
        part = csv_path + "." + group[0]
        args = ["--scenario", scen, "--paper", "--algos", ",".join(names),
                "--seeds", str(n), "--csv", part, "--md", os.devnull]
        if "visgraph" in algos:
            args += ["--lstar", "visgraph"]
        sim.run(amr_sim, "bench", args, capture=False).check()
        with open(part, newline="") as f:
            r = list(csv.reader(f))
        header = r[0]
        rows += r[1:]
        os.remove(part)
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    return csv_path


def load_problems(scen: str, csv_path: str) -> list[Problem]:
    """Groups the CSV rows by problem."""
    probs: dict[str, Problem] = {}
    with open(csv_path, newline="") as f:
        for row in csv.DictReader(f):
            p = probs.setdefault(row["problem"], Problem(scen, row["problem"], int(row["robot"])))
            if row["lstar"] not in ("", "nan"):
                p.lstar = float(row["lstar"])
            p.runs.setdefault(row["algorithm"], []).append(row)
    return list(probs.values())


def fmt(v: float, nd: int = 3) -> str:
    """A number, or a dash for NaN."""
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{nd}f}"


def summarize(runs: list[dict]) -> dict:
    """Success, best, median, worst and best iteration of a list of CSV rows."""
    ok = [float(r["length"]) for r in runs if r["solved"] == "1"]
    its = [int(r["best_iteration"]) for r in runs if r["solved"] == "1"]
    ms = [float(r["time_ms"]) for r in runs]
    if not ok:
        return {"n": len(runs), "ok": 0, "best": math.nan, "median": math.nan, "worst": math.nan,
                "best_it": math.nan, "ms": statistics.median(ms) if ms else math.nan}
    best_i = min(range(len(ok)), key=lambda i: ok[i])
    return {"n": len(runs), "ok": len(ok), "best": ok[best_i], "median": statistics.median(ok),
            "worst": max(ok), "best_it": its[best_i], "median_it": statistics.median(its),
            "ms": statistics.median(ms)}


def paper_rows(scen_path: str, robot: int) -> tuple[str, list[dict]]:
    """The paper block of a scenario: (table name, rows for this robot)."""
    with open(scen_path) as f:
        doc = yaml.safe_load(f)
    paper = doc.get("paper") or {}
    rows = [r for r in paper.get("rows", []) if int(r.get("robot", robot)) == robot]
    return str(paper.get("table", "")), rows


def verdict(paper_best: float, lstar: float, ours_best: float) -> str:
    """Plain words on how the paper's best compares with our optimum and ours."""
    if math.isnan(lstar):
        return "no L* (the exact planner is not built in)"
    d = paper_best / lstar - 1.0
    words = []
    if d < -0.005:
        words.append(f"the paper's best is {-d:.1%} BELOW our exact optimum: on our reconstruction "
                     "no collision-free path is that short (the map differs from the paper's, or "
                     "the paper's path breaks our clearance)")
    elif d <= 0.03:
        words.append(f"the paper's best is within {abs(d):.1%} of our L* (the reconstruction's target)")
    else:
        words.append(f"the paper's best is {d:.1%} above our L*")
    if not math.isnan(ours_best):
        words.append(f"our best HFAMCPSO (paper mode) is {ours_best / lstar - 1:.1%} above L*")
    return "; ".join(words)


# --- Convergence (Figs. 6(b), 19(b, c)) ----------------------------------------------------------

#: the scenarios whose problems get convergence curves: the paper's Case A and Case B
CONVERGENCE_SCENARIOS = ("case_a", "case_b")


@dataclass
class Curves:
    """Best cost after each iteration of every seed of the paper's five on one problem."""

    problem: str
    lstar: float
    histories: dict[str, list[list[float]]]        # algorithm -> one list per seed
    paper: dict[str, tuple[int, float]]            # algorithm -> the paper's (iteration, length)


def convergence(amr_sim: str, scen: str, seeds: int) -> list[Curves]:
    """`amr_sim plan --paper --history --seed S` of the five on every robot of SCEN, S = 1..seeds
    (the seeds of the bench: the same runs), one Curves per robot (lstar filled in later)."""
    with open(scen, encoding="utf-8") as f:
        doc = yaml.safe_load(f)
    map_path = os.path.join(os.path.dirname(scen), doc["map"])
    robots = doc["robots"]
    out = []
    for rob in robots:
        rid = int(rob.get("id", 0))
        name = doc["name"] if len(robots) == 1 else f"{doc['name']}#{rid}"
        hist: dict[str, list[list[float]]] = {}
        for algo in SWARMS:
            for seed in range(1, seeds + 1):
                p = sim.run(amr_sim, "plan", [
                    "--map", map_path, "--start", f"{rob['start'][0]!r},{rob['start'][1]!r}",
                    "--goal", f"{rob['goal'][0]!r},{rob['goal'][1]!r}",
                    "--clearance", repr(float(doc.get("clearance", 0.15))), "--algo", algo,
                    "--paper", "--history", "--seed", str(seed)]).check((0, 2))
                h = p.json().get("history")
                if not isinstance(h, list) or not h:
                    raise sim.SimError(f"amr_sim plan --history ({name}, {algo}, seed {seed}): "
                                       "no history in its JSON")
                hist.setdefault(algo, []).append([float(v) for v in h])
        _, rows = paper_rows(scen, rid)
        paper = {r["ours"]: (int(r["best_iteration"]), float(r["length"])) for r in rows
                 if r.get("ours") in SWARMS and "best_iteration" in r}
        out.append(Curves(name, math.nan, hist, paper))
    return out


def plot_convergence(curves: list[Curves], out: str) -> str:
    """One panel per problem: per optimizer the best cost after each iteration of its best run
    (solid) and the median over the seeds (dashed), the paper's best (x at its iteration) and L*.
    img/REPORT_convergence.png beside OUT; returns its Markdown image line."""
    if not curves:
        return ""
    fig, axes = report_plots.new_figure(3.3 * len(curves) + 0.4, 3.6, 1, len(curves),
                                        squeeze=False)
    for ax, cv in zip(axes[0], curves):
        for algo, hs in cv.histories.items():
            a = np.array(hs, dtype=float)
            it = np.arange(1, a.shape[1] + 1)
            c = report_plots.colour(algo)
            ax.plot(it, a[int(np.argmin(a[:, -1]))], color=c, lw=1.4, label=algo.upper())
            ax.plot(it, np.median(a, axis=0), color=c, lw=0.9, ls="--", alpha=0.8)
            if algo in cv.paper:
                pi, pl = cv.paper[algo]
                ax.plot([pi], [pl], "x", color=c, ms=6, mew=1.5)
        if math.isfinite(cv.lstar):
            ax.axhline(cv.lstar, color="k", ls=":", lw=1)
            # below the line, where no cost can be (L* bounds every feasible length)
            ax.annotate(f"L* = {cv.lstar:.3f} m", (1.0, cv.lstar), xycoords=("axes fraction", "data"),
                        xytext=(-2, -2), textcoords="offset points", ha="right", va="top",
                        fontsize=7)
        report_plots.log_axes(ax, x=False)
        if math.isfinite(cv.lstar):
            ax.set_ylim(bottom=0.85 * cv.lstar)
        ax.set_xlabel("iteration")
        ax.set_title(cv.problem)
    axes[0][0].set_ylabel("best cost (m; a colliding path adds its penalty)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    handles += [Line2D([], [], color="k", lw=1.4), Line2D([], [], color="k", lw=0.9, ls="--"),
                Line2D([], [], color="k", ls="", marker="x", mew=1.5),
                Line2D([], [], color="k", ls=":", lw=1)]
    n = len(next(iter(curves[0].histories.values()), []))
    labels += [f"best run of {n} seeds", "median over the seeds", "the paper's best", "L*"]
    fig.legend(handles, labels, loc="outside lower center", ncols=9, fontsize=7)
    fig.suptitle("Convergence in paper mode (50 particles x 100 iterations)")
    return report_plots.save(fig, out, "convergence", "best cost per iteration of the paper's "
                             "five optimizers, Case A and Case B")


def convergence_section(curves: list[Curves], image: str) -> list[str]:
    """The Markdown lines of the convergence figure (none without it)."""
    if not image:
        return []
    names = ", ".join(c.problem for c in curves)
    return ["## Convergence (Figs. 6(b), 19(b, c))", "",
            f"`amr_sim plan --paper --history --seed S` for the five on {names} (the seeds of "
            "the tables below, so the same runs): the best cost (the paper-mode cost: length "
            "plus the penalty of colliding segments and of cells within the clearance, "
            "docs/equations.md) after each iteration. The solid line is the run with the "
            "lowest final cost, the dashed one the median over the seeds (it stays high where "
            "most runs end with a colliding path), x the paper's best length at its best "
            "iteration; L* the exact optimum of our reconstruction.", "", image, ""]


def write_report(problems: list[Problem], algos: list[str], seeds: int, out: str, cmd: str,
                 elapsed: float, extra: list[str] | None = None, figure: list[str] | None = None) -> None:
    """docs/reports/results.md; extra: Markdown lines of further sections, appended at the end;
    figure: lines after the overview (the convergence section)."""
    lines = ["# Results: the paper's Tables 3-8 beside our measurements", "",
             f"Generated by `{cmd}` ({elapsed:.0f} s); do not edit by hand.", "",
             f"Every problem was run with `amr_sim bench --paper`: the paper's five and GA in paper "
             f"mode (random initialisation, Table 2 parameters, K = 6, 50 particles x 100 "
             f"iterations), seeds 1..{seeds}; `default` is our default planner (seeded and "
             f"refined, same budget bound); A*, Theta* and visgraph are deterministic (one run). "
             f"L* is the exact optimum (visgraph) on our reconstruction of each map "
             f"(maps/README.md). Lengths in metres; 'best/L*' is the best run over L*.", ""]
    by_table: dict[str, list[tuple[Problem, list[dict]]]] = {}
    for p in problems:
        table, rows = paper_rows(p.scenario, p.robot)
        by_table.setdefault(table or "other", []).append((p, rows))
    # Overview: one row per problem.
    lines += ["## Overview", "",
              "| table | problem | L* (m) | paper's proposed (m) | paper / L* | ours: default best/L* "
              "| ours: HFAMCPSO paper mode, success | best/L* | A*/L* |",
              "|---|---|---|---|---|---|---|---|---|"]
    for table in sorted(by_table, key=lambda t: (len(t), t)):
        for p, rows in by_table[table]:
            prop = [r for r in rows if r.get("ours") == "hfamcpso"]
            pl = float(prop[0]["length"]) if prop else math.nan
            d = summarize(p.runs["default"]) if "default" in p.runs else None
            h = summarize(p.runs["hfamcpso"]) if "hfamcpso" in p.runs else None
            a = summarize(p.runs["astar"]) if "astar" in p.runs else None
            r = lambda v: fmt(v / p.lstar if p.lstar == p.lstar else math.nan)
            lines.append(f"| {table} | {p.name} | {fmt(p.lstar, 4)} | {fmt(pl)} | {r(pl)} | "
                         f"{r(d['best']) if d else '-'} | {h['ok'] if h else 0}/{h['n'] if h else 0} | "
                         f"{r(h['best']) if h else '-'} | {r(a['best']) if a else '-'} |")
    lines += ["", "### Why our numbers and the paper's differ", "",
              "- **The maps are reconstructions.** The paper's figures are not available; each map "
              "was rebuilt from the text so that its exact optimum is within 3% of the paper's best "
              "(maps/README.md). A paper length below our L* means no collision-free path on our "
              "map is that short, not that the paper's planner beat the optimum.",
              "- **Paper mode is the optimizer exactly as printed** (random initialisation, K = 6 "
              "waypoints, Table 2 parameters). On maps with walls and doorways a random start "
              "rarely finds a feasible path within 50 x 100; the success column says how often it "
              "did. The paper reports its best of several runs and no failures.",
              "- **Other papers' methods** (APF, QOPSO, FMM, VCD/RCD, and the A* of [16]) were run on "
              "those papers' own maps and grids; their printed lengths are listed, not rerun. Our "
              "own A*, Theta* and visibility graph run on our maps.",
              "- **Clearance.** Our lengths keep the stated clearance from every obstacle; where the "
              "paper's robot is a point (the [16] maps) we use clearance 0.", ""]
    lines += figure or []
    for table in sorted(by_table, key=lambda t: (len(t), t)):
        lines += [f"## {table}", ""]
        for p, rows in by_table[table]:
            lines += [f"### {p.name}", "", f"L* = {fmt(p.lstar, 4)} m "
                      f"(scenario `{os.path.relpath(p.scenario, ROOT)}`, robot {p.robot})", ""]
            if rows:
                lines += ["| the paper's algorithm | paper (m) | paper iter. | paper / L* |",
                          "|---|---|---|---|"]
                for r in rows:
                    ln = float(r["length"])
                    lines.append(f"| {r['algorithm']} | {ln:.3f} | {r.get('best_iteration', '-')} "
                                 f"| {fmt(ln / p.lstar if p.lstar == p.lstar else math.nan, 3)} |")
                lines.append("")
            lines += ["| ours | success | best | median | worst | best/L* | median/L* | "
                      "best iter. | median time (ms) |", "|---|---|---|---|---|---|---|---|---|"]
            summ = {}
            for a in algos:
                if a not in p.runs:
                    continue
                s = summarize(p.runs[a])
                summ[a] = s
                rb = s["best"] / p.lstar if p.lstar == p.lstar else math.nan
                rm = s["median"] / p.lstar if p.lstar == p.lstar else math.nan
                lines.append(f"| {a} | {s['ok']}/{s['n']} | {fmt(s['best'])} | {fmt(s['median'])} | "
                             f"{fmt(s['worst'])} | {fmt(rb)} | {fmt(rm)} | "
                             f"{s.get('best_it', '-') if s['ok'] else '-'} | {s['ms']:.1f} |")
            lines.append("")
            proposed = [r for r in rows if r.get("ours") == "hfamcpso"]
            if proposed:
                ours = summ.get("hfamcpso", {}).get("best", math.nan)
                text = verdict(float(proposed[0]["length"]), p.lstar, ours)
                h, d = summ.get("hfamcpso"), summ.get("default")
                if h and d:
                    text += (f"; paper-mode HFAMCPSO found a path in {h['ok']}/{h['n']} runs, "
                             f"our default planner in {d['ok']}/{d['n']} (best/L* "
                             f"{fmt(d['best'] / p.lstar if p.lstar == p.lstar else math.nan)})")
                lines += ["**Where we and the paper differ.** " + text[0].upper() + text[1:] + ".", ""]
            for r in rows:
                if r.get("ours") and r["ours"] != "hfamcpso" and r["ours"] in summ:
                    s = summ[r["ours"]]
                    lines.append(f"- {r['algorithm']}: paper {float(r['length']):.3f} m, ours "
                                 f"best {fmt(s['best'])} m ({s['ok']}/{s['n']} runs succeeded).")
            other = [r for r in rows if not r.get("ours")]
            if other:
                lines.append("- Rows without an `ours` counterpart ("
                             + ", ".join(r["algorithm"] for r in other)
                             + ") are other papers' methods on their own maps and grids; they are "
                             "listed as printed and compared only with L*.")
            lines.append("")
    lines += extra or []
    with open(out, "w") as f:
        f.write("\n".join(lines))


# --- Multi-objective cost on Case A (issue 8) --------------------------------------------------

COST_SPECS = ["length=1", "length=1,energy=30", "length=1,smooth=1", "length=1,clearance=1"]
TERMS = ["length", "clearance", "smooth", "energy"]
# Units of the run summary's fields (sim_host/sim_json.c, firmware/include/amr/objective.h).
UNITS = {"torque_energy": "N^2 m^2 s", "wheel_work": "J", "length": "m", "clearance": "m",
         "smooth": "rad", "energy": "N^2 m^2 s"}


class ResultsError(Exception):
    """A failed or unreadable amr_sim run: a one-line message."""


@dataclass
class CostRun:
    """One robot of one `amr_sim run --scenario` call, as its summary reports it."""

    spec: str
    seed: int
    robot: int
    success: bool
    torque_energy: float
    wheel_work: float
    planned_length: float
    driven_length: float
    terms: dict[str, float]


def _num(robot: dict, key: str, where: str) -> float:
    """A number of a summary's robot entry, or ResultsError naming the field."""
    v = robot.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ResultsError(f"{where}: field '{key}': expected a number, got {v!r}")
    return float(v)


def run_cost(amr_sim: str, scen: str, spec: str, seed: int) -> list[CostRun]:
    """`amr_sim run --scenario SCEN --seed SEED --cost SPEC`: one CostRun per robot of the summary."""
    where = f"amr_sim run --scenario {os.path.relpath(scen, ROOT)} --seed {seed} --cost {spec}"
    p = sim.run(amr_sim, "run", ["--scenario", scen, "--seed", str(seed), "--cost", spec,
                                 "--lcm-url", "none"])
    if p.returncode not in (0, 2):  # 2: a robot did not arrive, still a summary
        msg = p.last_error() or f"exit status {p.returncode}"
        raise ResultsError(f"{where}: {msg}")
    try:
        doc = json.loads(p.stdout)
    except json.JSONDecodeError as e:
        raise ResultsError(f"{where}: summary is not JSON ({e})") from None
    robots = doc.get("robots") if isinstance(doc, dict) else None
    if not isinstance(robots, list) or not robots:
        raise ResultsError(f"{where}: field 'robots': missing or empty")
    runs = []
    for r in robots:
        terms = r.get("terms")
        if not isinstance(terms, dict):
            raise ResultsError(f"{where}: field 'terms': missing")
        runs.append(CostRun(spec, seed, int(_num(r, "id", where)), r.get("success") is True,
                            _num(r, "torque_energy", where), _num(r, "wheel_work", where),
                            _num(r, "planned_length", where), _num(r, "driven_length", where),
                            {t: _num(terms, t, where + " terms") for t in TERMS}))
    return runs


def cost_study(amr_sim: str, scen: str, specs: list[str], seeds: int) -> dict[str, list[CostRun]]:
    """Every spec on seeds 1..seeds: spec -> runs (one per seed and robot)."""
    return {spec: [r for s in range(1, seeds + 1) for r in run_cost(amr_sim, scen, spec, s)]
            for spec in specs}


def cost_summary(runs: list[CostRun]) -> dict:
    """Arrivals, and means (min/max of torque energy) over the runs that arrived."""
    ok = [r for r in runs if r.success]
    mean = lambda xs: statistics.fmean(xs) if xs else math.nan  # noqa: E731
    te = [r.torque_energy for r in ok]
    return {"n": len(runs), "ok": len(ok), "te_mean": mean(te),
            "te_min": min(te) if te else math.nan, "te_max": max(te) if te else math.nan,
            "work": mean([r.wheel_work for r in ok]),
            "planned": mean([r.planned_length for r in ok]),
            "driven": mean([r.driven_length for r in ok]),
            "terms": {t: mean([r.terms[t] for r in ok]) for t in TERMS}}


def _ranks(xs: list[float]) -> list[float]:
    """Ranks 1..n, ties given their mean rank."""
    order = sorted(range(len(xs)), key=lambda i: xs[i])
    r = [0.0] * len(xs)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and xs[order[j + 1]] == xs[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0 + 1.0
        i = j + 1
    return r


def spearman(pairs: list[tuple[float, float]]) -> float | None:
    """Spearman's rank correlation of (x, y) pairs; None below 3 pairs or with a constant side."""
    if len(pairs) < 3:
        return None
    rx, ry = _ranks([p[0] for p in pairs]), _ranks([p[1] for p in pairs])
    mx, my = statistics.fmean(rx), statistics.fmean(ry)
    sxy = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    sxx = sum((a - mx) ** 2 for a in rx)
    syy = sum((b - my) ** 2 for b in ry)
    if sxx == 0.0 or syy == 0.0:
        return None
    return sxy / math.sqrt(sxx * syy)


def cost_section(study: dict[str, list[CostRun]], scen: str, seeds: int) -> list[str]:
    """The Markdown section "Multi-objective cost on Case A"."""
    rel = os.path.relpath(scen, ROOT)
    lines = ["## Multi-objective cost on Case A", "",
             f"Each cost spec was run with `amr_sim run --scenario {rel} --seed S --cost SPEC` for "
             f"S = 1..{seeds} (the whole mission: plan, smooth timed reference, tracking on the "
             f"plant). Torque energy is the summary's `torque_energy`, the sum over periods of "
             f"(tau_r^2 + tau_l^2) Ts of the wheel torques commanded ({UNITS['torque_energy']}); "
             f"wheel work is `wheel_work` ({UNITS['wheel_work']}); the terms are the summary's "
             f"`terms` of the planned polyline at the planning clearance "
             f"(firmware/include/amr/objective.h: length "
             f"{UNITS['length']}, clearance {UNITS['clearance']}, smooth {UNITS['smooth']}, energy "
             f"{UNITS['energy']}, whatever the weights). Means, min and max over the runs that "
             f"arrived.", "",
             "| cost | arrived | torque energy mean | min | max | wheel work mean (J) | "
             "planned length (m) | driven length (m) | term length | term clearance | "
             "term smooth | term energy |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    summ = {spec: cost_summary(runs) for spec, runs in study.items()}
    for spec, s in summ.items():
        lines.append(f"| `{spec}` | {s['ok']}/{s['n']} | {fmt(s['te_mean'])} | {fmt(s['te_min'])} | "
                     f"{fmt(s['te_max'])} | {fmt(s['work'], 2)} | {fmt(s['planned'])} | "
                     f"{fmt(s['driven'])} | " + " | ".join(fmt(s['terms'][t]) for t in TERMS) + " |")
    lines.append("")
    base, energy = COST_SPECS[0], COST_SPECS[1]
    if base in summ and energy in summ and summ[base]["ok"] and summ[energy]["ok"]:
        b, e = summ[base], summ[energy]
        pairs = {(r.seed, r.robot): r for r in study[base] if r.success}
        paired = [(pairs[(r.seed, r.robot)], r) for r in study[energy]
                  if r.success and (r.seed, r.robot) in pairs]
        lower = sum(1 for x, y in paired if y.torque_energy < x.torque_energy)
        d = e["te_mean"] / b["te_mean"] - 1.0
        lines += [f"Against the length-only cost (`{base}`), the energy-weighted cost (`{energy}`) "
                  f"changes the mean torque energy on Case A by {d:+.1%} ({fmt(b['te_mean'])} -> "
                  f"{fmt(e['te_mean'])} {UNITS['torque_energy']}; lower on {lower} of {len(paired)} "
                  f"seeds), the mean wheel work by {e['work'] / b['work'] - 1.0:+.1%} and the mean "
                  f"driven length by {e['driven'] / b['driven'] - 1.0:+.1%}.", ""]
    distinct = {spec: len({(r.planned_length, r.torque_energy) for r in runs if r.success})
                for spec, runs in study.items()}
    lines += ["Distinct plans over the seeds (planned length and torque energy): "
              + ", ".join(f"`{x}` {n}" for x, n in distinct.items()) + ".", ""]
    rho = spearman([(r.terms["energy"], r.torque_energy) for runs in study.values()
                    for r in runs if r.success])
    if rho is not None:
        lines += [f"Rank correlation (Spearman) of the planned energy term with the torque "
                  f"energy driven, over every run that arrived: {rho:.2f}.", ""]
    same = [spec for spec, runs in study.items() if len(runs) > 1 and all(
        r.success and (r.torque_energy, r.planned_length) == (runs[0].torque_energy, runs[0].planned_length)
        for r in runs)]
    if same:
        lines += ["Identical runs on every seed (the same plan whatever the seed): "
                  + ", ".join(f"`{x}`" for x in same) + ".", ""]
    ok = {spec: v for spec, v in summ.items() if v["ok"]}
    if ok:
        lo = min(ok, key=lambda x: ok[x]["te_mean"])
        lo_term = min(ok, key=lambda x: ok[x]["terms"]["energy"])
        text = (f"The lowest mean torque energy of these costs is that of `{lo}` "
                f"({fmt(ok[lo]['te_mean'])} {UNITS['torque_energy']}, planned energy term "
                f"{fmt(ok[lo]['terms']['energy'])})")
        if lo_term != lo:
            text += (f"; the lowest planned energy term is that of `{lo_term}` "
                     f"({fmt(ok[lo_term]['terms']['energy'])}): the energy term of the plan "
                     f"(objective.h: the filleted drive, with the fillets trajectory.c would use) "
                     f"does not rank these costs as the torque energy driven does")
        else:
            text += ("; it also has the lowest planned energy term: the term ranks these costs "
                     "as the torque energy driven does")
        lines += [text + ".", ""]
    return lines


def main(argv: list[str] | None = None) -> int:
    """CLI."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sim.add_argument(ap)
    ap.add_argument("--scenarios", nargs="*", default=None, help="scenario files (default: maps/scenarios/case_*.yaml and paper_*.yaml)")
    ap.add_argument("--seeds", type=int, default=30, help="seeds per stochastic algorithm (default 30)")
    ap.add_argument("--work", default=os.path.join(ROOT, "out/results"), help="where the CSVs go")
    ap.add_argument("--out", default=os.path.join(REPORTS, "results.md"))
    ap.add_argument("--cost-scenario", default=os.path.join(ROOT, "maps/scenarios/case_a.yaml"),
                    help="scenario of the multi-objective cost section (default Case A)")
    ap.add_argument("--cost-seeds", type=int, default=10,
                    help="seeds per cost spec in that section (default 10; 0 leaves it out)")
    args = ap.parse_args(argv)
    if args.seeds < 1:
        ap.error("--seeds must be >= 1")
    if args.cost_seeds < 0:
        ap.error("--cost-seeds must be >= 0")
    scen_dir = os.path.join(ROOT, "maps/scenarios")
    scens = args.scenarios or sorted(os.path.join(scen_dir, f) for f in os.listdir(scen_dir)
                                     if f.endswith(".yaml") and (f.startswith("case_") or f.startswith("paper_")))
    os.makedirs(args.work, exist_ok=True)
    t0 = time.time()
    problems: list[Problem] = []
    try:
        args.amr_sim = sim.require(sim.locate(args.amr_sim))
        algos = known_algorithms(args.amr_sim)
        for s in scens:
            print(f"bench {os.path.relpath(s, ROOT)}", file=sys.stderr)
            problems += load_problems(s, run_bench(args.amr_sim, s, algos, args.seeds, args.work))
        curves: list[Curves] = []
        for s in scens:
            if os.path.splitext(os.path.basename(s))[0] in CONVERGENCE_SCENARIOS:
                print(f"convergence {os.path.relpath(s, ROOT)}", file=sys.stderr)
                curves += convergence(args.amr_sim, s, args.seeds)
    except sim.SimError as e:
        print(f"make_results: {e}", file=sys.stderr)
        return 1
    lstar = {p.name: p.lstar for p in problems}
    for cv in curves:
        cv.lstar = lstar.get(cv.problem, math.nan)
    figure = convergence_section(curves, plot_convergence(curves, args.out))
    extra: list[str] = []
    if args.cost_seeds:
        print(f"cost specs on {os.path.relpath(args.cost_scenario, ROOT)}", file=sys.stderr)
        try:
            study = cost_study(args.amr_sim, args.cost_scenario, COST_SPECS, args.cost_seeds)
        except (ResultsError, OSError) as e:
            print(f"make_results: {e}", file=sys.stderr)
            return 1
        extra = cost_section(study, args.cost_scenario, args.cost_seeds)
    write_report(problems, algos, args.seeds, args.out, "make results", time.time() - t0, extra,
                 figure)
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
