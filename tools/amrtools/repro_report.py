"""The Markdown and the figures of docs/reproduction.md (amrtools.reproduce).

Figures (docs/img/reproduction_*.png beside the report; for `make demo` the same figures as
fig06a_five.png, fig06b_five.png, fig19a_five.png, fig19bc_five.png in its directory):
Fig. 6(a) / 19(a): the best path of each of the five in each paper setting, with the default
planner's path, on the map; Fig. 6(b) / 19(b, c): the best cost per iteration of each of the
five (its best run solid, the median over the seeds dashed) in each paper setting.
"""
from __future__ import annotations

import math
import os
from typing import Any

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.lines import Line2D

from amrtools import amrmap, repro_curves, report_plots
from amrtools import repro_stats as st
from amrtools.repro_claims import Result, ok
from amrtools.reproduce import (CONV_BY, CONV_TOL, REACH_TOL, SETTINGS, SWARMS, Data, Env,
                                lengths)

PAPER_SETTINGS = [s for s in SETTINGS if s.paper]
LABEL = {s.key: s.label for s in SETTINGS}


def best_plan(plans: list[dict]) -> dict | None:
    """The shortest successful plan, else the one of lowest cost (None without plans)."""
    good = [p for p in plans if p.get("success")]
    if good:
        return min(good, key=lambda p: p["length"])
    return min(plans, key=lambda p: p.get("best_cost", math.inf), default=None)


def problems_on(data: Data, scenario: str) -> list[str]:
    return [n for n, p in data.problems.items() if os.path.basename(p["scenario"]) == scenario + ".yaml"]


def draw_map(ax: Any, map_path: str) -> None:
    g = amrmap.load_map(map_path)
    x0, y0, x1, y1 = g.bounds()
    ax.imshow(g.occ.astype(np.uint8), origin="lower", extent=(x0, x1, y0, y1),
              cmap=ListedColormap(["white", "0.25"]), vmin=0, vmax=1, interpolation="nearest")
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")


def paths_figure(data: Data, scenario: str, fig_no: str) -> Any | None:
    """Fig. 6(a) / 19(a): one panel per paper setting."""
    names = problems_on(data, scenario)
    if not names:
        return None
    fig, axes = report_plots.new_figure(4.2 * len(PAPER_SETTINGS) + 1.6, 5.2, 1,
                                        len(PAPER_SETTINGS), squeeze=False)
    for ax, s in zip(axes[0], PAPER_SETTINGS):
        draw_map(ax, data.problems[names[0]]["map"])
        for ri, name in enumerate(names):
            ls = ["-", "--"][ri % 2]
            for algo in SWARMS:
                p = best_plan(data.plans.get((s.key, name, algo), []))
                if p is None:
                    continue
                w = np.asarray(p["waypoints"])
                lab = f"{algo.upper()}" if ri == 0 else None
                ax.plot(w[:, 0], w[:, 1], ls if p.get("success") else ":", color=report_plots.colour(algo),
                        lw=1.3, marker="o", ms=2, label=lab)
            d = best_plan(data.plans.get(("default", name, "hfamcpso"), []))
            if d is not None and d.get("success"):
                w = np.asarray(d["waypoints"])
                ax.plot(w[:, 0], w[:, 1], color=report_plots.colour("default"), lw=2.2, alpha=0.6,
                        label="default planner" if ri == 0 else None)
            pr = data.problems[name]
            ax.plot(*pr["start"], "s", ms=8, mfc="yellow", mec="k")
            ax.plot(*pr["goal"], "*", ms=12, mfc="yellow", mec="k")
        ax.set_title(f"{s.label}: best of {data.seeds} seeds")
    axes[0][0].set_ylabel("y (m)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    handles.append(Line2D([], [], color="k", ls=":"))
    labels.append("no path found: lowest-cost run")
    fig.legend(handles, labels, loc="outside right upper", fontsize=7)
    fig.suptitle(f"{fig_no}: {scenario}, the five (and the default planner)")
    return fig


def convergence_figure(data: Data, scenario: str, fig_no: str) -> Any | None:
    """Fig. 6(b) / 19(b, c): rows problems, columns paper settings."""
    names = problems_on(data, scenario)
    if not names:
        return None
    fig, axes = report_plots.new_figure(4.0 * len(PAPER_SETTINGS) + 1.4, 3.2 * len(names),
                                        len(names), len(PAPER_SETTINGS), squeeze=False)
    for row, name in zip(axes, names):
        for ax, s in zip(row, PAPER_SETTINGS):
            lstar = data.lstar.get(name, math.nan)
            for algo in SWARMS:
                hs = [p["history"] for p in data.plans.get((s.key, name, algo), []) if p.get("history")]
                if not hs:
                    continue
                a = np.asarray(hs, dtype=float)
                it = np.arange(1, a.shape[1] + 1)
                c = report_plots.colour(algo)
                ax.plot(it, a[int(np.argmin(a[:, -1]))], color=c, lw=1.3, label=algo.upper())
                ax.plot(it, np.median(a, axis=0), color=c, lw=0.8, ls="--")
            if math.isfinite(lstar):
                ax.axhline(lstar, color="k", ls=":", lw=1)
                ax.set_ylim(0.95 * lstar, 3.0 * lstar)
            ax.axvline(CONV_BY, color="0.5", lw=0.6)
            ax.set_title(f"{name}, {s.label}")
            ax.set_xlabel("iteration")
        row[0].set_ylabel("best cost (m + penalty)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    handles += [Line2D([], [], color="k", lw=1.3), Line2D([], [], color="k", lw=0.8, ls="--"),
                Line2D([], [], color="k", ls=":")]
    labels += ["best run", "median over seeds", "L*"]
    fig.legend(handles, labels, loc="outside right upper", fontsize=7)
    fig.suptitle(f"{fig_no}: best cost per iteration, {data.seeds} seeds")
    return fig


FIGURES = (("case_a", "fig06a", "Fig. 6(a)", paths_figure),
           ("case_a", "fig06b", "Fig. 6(b)", convergence_figure),
           ("case_b", "fig19a", "Fig. 19(a)", paths_figure),
           ("case_b", "fig19bc", "Fig. 19(b, c)", convergence_figure))


def demo_figures(data: Data, out_dir: str) -> list[str]:
    """The four figures as OUT_DIR/figXX_five.png; returns the files written."""
    os.makedirs(out_dir, exist_ok=True)
    written = []
    for scen, stem, no, fn in FIGURES:
        fig = fn(data, scen, no)
        if fig is not None:
            path = os.path.join(out_dir, f"{stem}_five.png")
            report_plots.write_png(fig, path)
            report_plots.plt.close(fig)
            written.append(path)
    return written


# --- Markdown ---------------------------------------------------------------------------------

def summary_table(results: list[Result]) -> list[str]:
    heads = " | ".join(LABEL[s.key] for s in SETTINGS)
    lines = [f"| # | claim | paper | {heads} | verdict | why |",
             "|---|---|---|" + "---|" * len(SETTINGS) + "---|---|"]
    for i, r in enumerate(results, 1):
        cells = []
        for s in SETTINGS:
            c = r.cells.get(s.key)
            cells.append(f"{c.summary}: **{c.outcome.verdict}**" if c and c.outcome else "-")
        lines.append(f"| {i} | {r.claim.text} | {r.claim.paper} | " + " | ".join(cells)
                     + f" | **{r.outcome.verdict}** | {r.outcome.why} |")
    return lines


def detail(data: Data, r: Result) -> list[str]:
    c = r.claim
    lines = [f"### {c.cid}: {c.text}", "", f"Paper: {c.paper}. Verdict: **{r.outcome.verdict}** "
             f"({r.outcome.why}).", ""]
    if c.why and r.cells:
        lines += [f"Note: {c.why}.", ""]
    if not r.cells:
        return lines
    algos = sorted({a for (s, p, a) in data.rows if p == c.problem},
                   key=lambda a: (a not in SWARMS, SWARMS.index(a) if a in SWARMS else 0, a))
    lines += ["| setting | algorithm | success [Wilson 95%] | median length (m) [bootstrap 95%] "
              "| best (m) |", "|---|---|---|---|---|"]
    for s in SETTINGS:
        for a in algos:
            xs = lengths(data.rows.get((s.key, c.problem, a), []))
            if not xs:
                continue
            w = st.wilson(len(ok(xs)), len(xs))
            m = st.median_ci(ok(xs))
            lines.append(f"| {s.label} | {a} | {len(ok(xs))}/{len(xs)} [{w.lo:.0%}, {w.hi:.0%}] | "
                         f"{_iv(m)} | {min(ok(xs), default=math.nan):.4f} |")
    base = [f"{b} {data.base[(c.problem, b)]:.4f} m" for b in ("astar", "thetastar", "visgraph")
            if (c.problem, b) in data.base]
    lines += ["", f"L* = {data.lstar.get(c.problem, math.nan):.4f} m; deterministic: "
              + ", ".join(base) + ".", ""]
    tests = [(s, t) for s in SETTINGS for t in r.cells[s.key].tests]
    if tests:
        lines += ["| setting | A beats B | test | statistic | P(A shorter) | p | Holm p | holds |",
                  "|---|---|---|---|---|---|---|---|"]
        for s, t in tests:
            lines.append(f"| {s.label} | {t.a} < {t.b} | {t.test} | {t.stat:.1f} | {t.cles:.2f} | "
                         f"{t.p:.3g} | {t.p_holm:.3g} | {'yes' if st.holds(t) else 'no'} |")
        lines.append("")
    lines += [f"- {LABEL[k]}: {v.outcome.verdict}: {v.outcome.why}" for k, v in r.cells.items()]
    return lines + [""]


def _iv(m: st.Interval) -> str:
    if not math.isfinite(m.est):
        return "-"
    if math.isfinite(m.lo):
        return f"{m.est:.4f} [{m.lo:.4f}, {m.hi:.4f}]"
    return f"{m.est:.4f}"


def settings_section(env: Env) -> list[str]:
    lines = ["## Settings", "", "| setting | amr_sim arguments (as run) | as defined |", "|---|---|---|"]
    for s in SETTINGS:
        ran = " ".join(env.args.get(s.key, ())) or "(none)"
        lines.append(f"| {s.label} | `{ran}` | `{' '.join(s.args) or '(none)'}` |")
    lines.append("")
    if not env.has_set:
        lines += ["**Setting (b) needs `--set`, which this amr_sim does not have** (the paper "
                  "branch adds it). It ran without it, so (a) and (b) are the same runs, and "
                  "`--paper` in this build still clamps velocities and stops at the walls "
                  "(docs/equations.md): both columns are 'as printed + clamp'. Regenerate with "
                  "`make reproduce` once `--set` is merged.", ""]
    return lines


def write(out: str, env: Env, data: Data, results: list[Result],
          curves: list[repro_curves.CurveFacts], elapsed: float) -> None:
    """docs/reproduction.md and its figures."""
    counts = {v: sum(1 for r in results if r.outcome.verdict == v)
              for v in (st.REPRODUCED, st.NOT_REPRODUCED, st.UNTESTABLE)}
    lines = ["# Reproduction: every claim of the paper, tested", "",
             f"Generated by `make reproduce` ({elapsed:.0f} s); do not edit by hand.", "",
             f"{len(results)} claims: " + ", ".join(f"{n} {v}" for v, n in counts.items()) + ". "
             f"Seeds 1..{data.seeds} per algorithm per setting (the paper's budget: 50 particles x "
             "100 iterations), on our reconstructions of the paper's maps (maps/README.md).", ""]
    lines += settings_section(env)
    lines += ["## How a claim is tested", "",
              "- Success: the share of runs that found a collision-free path, with the Wilson 95% "
              "interval. Median length: over the runs with a path, with the bootstrap 95% interval "
              "(percentile, 4999 resamples).",
              "- \"A beats B\": one-sided Mann-Whitney U of the runs' lengths (a run without a path "
              "ranks behind every path); against a deterministic baseline (A*) the one-sided "
              "Wilcoxon signed-rank test of A's lengths minus its length. P(A shorter) is the "
              "common-language effect. Holm's correction over all tests of a setting; a test "
              f"holds when its Holm p < {st.ALPHA}.",
              "- Ranking (Tables 3, 8): reproduced when every neighbouring pair holds. A printed "
              f"best length (Tables 4-7): reproduced when some run reaches it within "
              f"{REACH_TOL:.0%} (of L* where the print is below our L*), and every counterpart "
              "we have is beaten. An improvement (abstract): the counterpart beaten and the "
              "paper's percentage inside the bootstrap interval of 1 - median(A)/median(B). "
              f"Convergence: most paths (Wilson lower bound > 50%) within {CONV_TOL:.1%} of their "
              f"final cost by iteration {CONV_BY}.",
              "- Verdict of a claim: reproduced when setting (a) or (b) (the paper's algorithm) "
              "reproduces it; (c) is shown beside it. Untestable: what would be needed is not "
              "here; the reason says what.", "",
              "## Claims", ""]
    lines += summary_table(results) + [""]
    lines += repro_curves.section(curves)
    figs = []
    for scen, stem, no, fn in FIGURES:
        fig = fn(data, scen, no)
        if fig is not None:
            figs.append(report_plots.save(fig, out, stem, f"{no}: {scen}, the five"))
    if figs:
        lines += ["## Figures (Figs. 6 and 19 for the five)", ""] + [f + "\n" for f in figs if f]
    lines += ["## Details", ""]
    for r in results:
        lines += detail(data, r)
    with open(out, "w", encoding="utf-8") as f:
        f.write("\n".join(lines).rstrip("\n") + "\n")
