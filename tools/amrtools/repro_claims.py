"""The paper's claims (one entry each) and how each is tested (amrtools.reproduce).

A claim is one of these kinds:

- ``rank``: an order of algorithms by length on one problem (Tables 3, 8): each neighbouring
  pair "A beats B" by a one-sided Mann-Whitney U test of the runs' lengths (a run without a
  path behind every path), Holm-corrected over every test of the setting; reproduced when all
  pairs hold.
- ``table``: a printed best length of HFAMCPSO (Tables 4-7): reproduced when some run reaches
  it (within REACH_TOL of the print, or of L* where the print is below L*: no path on our map is
  shorter), and HFAMCPSO beats each of ``beats`` (our counterparts of the table's other
  methods; a deterministic one by the one-sided Wilcoxon signed-rank test against its length).
- ``improve``: "HFAMCPSO's path is P shorter than B's" (the abstract): B beaten, and P inside
  the bootstrap interval of 1 - median(HFAMCPSO) / median(B).
- ``converge``: most of HFAMCPSO's runs that found a path are within CONV_TOL of their final
  cost by iteration CONV_BY (Wilson lower bound above 1/2).
- ``smooth``: HFAMCPSO's path turns less than each of the four's (the path's smooth term,
  firmware/include/amr/objective.h: the total turning in rad), Mann-Whitney as for ``rank``.
- ``curve``: a printed reference curve's length against its table (amrtools.repro_curves).
- ``untestable``: no test here; the reason says why.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from amrtools import repro_curves
from amrtools import repro_stats as st
from amrtools.reproduce import (CONV_BY, REACH_TOL, SETTINGS, Data, converged_at, lengths,
                                metric)

H = "hfamcpso"


@dataclass(frozen=True)
class Claim:
    """One claim of the paper."""

    cid: str
    text: str
    paper: str                              # the paper's numbers, as printed
    kind: str
    problem: str = ""
    algos: tuple[str, ...] = ()             # rank: best first; table: the beaten; improve: B
    target: float = math.nan                # table: printed length (m); improve: the fraction
    why: str = ""                           # untestable: the reason; others: a note


CLAIMS = (
    Claim("T3", "Table 3: on Case A, HFAMCPSO < MCPSO < CPSO < FA < PSO by best length",
          "737.4 < 738.5 < 739.2 < 743.6 < 750.8 cm", "rank", "case_a",
          ("hfamcpso", "mcpso", "cpso", "fa", "pso")),
    Claim("T3-len", "Table 3: HFAMCPSO's best path on Case A is 737.399 cm", "7.374 m", "table",
          "case_a", (), 7.37399),
    Claim("conv50", "Case A: HFAMCPSO converges by iteration 50 (Table 3, Fig. 6(b))",
          "best at iteration 50 (MCPSO 58, CPSO 60, FA 65, PSO 73)", "converge", "case_a"),
    Claim("abs-FA", "Abstract: HFAMCPSO's path 2.3% shorter than FA's (Table 7, map (a))",
          "17.03 vs 17.44 m: 2.3%", "improve", "paper_fa_a", ("fa",), 0.023),
    Claim("abs-GA", "Abstract: HFAMCPSO's path 22.7% shorter than GA's (Table 7, map (b))",
          "14.73 vs 19.07 m: 22.7%", "improve", "paper_fa_b", ("ga",), 0.227),
    Claim("abs-A*", "Abstract: HFAMCPSO's path 25.5% shorter than A*'s (Table 6, corridor 2)",
          "12.558 vs 16.87 m: 25.5%", "improve", "paper_corridor2", ("astar",), 0.255),
    Claim("abs-RCD", "Abstract: HFAMCPSO's path 43.3% shorter than RCD's (Table 6, corridor 2)",
          "12.558 vs 25.36 m: 43.3% (the table's numbers give 50.5%)", "untestable",
          "paper_corridor2", why="RCD (radial cell decomposition, [16]) is not implemented "
          "here and [16]'s map is not available; note also that Table 6's own lengths give "
          "1 - 12.558/25.36 = 50.5%, not 43.3%"),
    Claim("T4", "Table 4 (map of [11]): HFAMCPSO 6.609 m, shorter than APF+PSO, QOPSO, FMM, "
          "FMMHRS", "660.918 cm (next: FMMHRS 664.26 cm)", "table", "paper_simple", (), 6.60918,
          why="the other methods are other papers' and are not run"),
    Claim("T5", "Table 5 (map of [15]): HFAMCPSO 6.426 m, shorter than QO, PSO, QOPSO",
          "642.596 cm; PSO 757.105 cm", "table", "paper_congested", ("pso",), 6.425958,
          why="QO and QOPSO are [15]'s and are not run; PSO is ours"),
    Claim("T6-c1", "Table 6 (cluttered 1 of [16]): HFAMCPSO 12.534 m, shorter than VCD, RCD",
          "12.534 m; VCD 17.88, RCD 16.66 m", "table", "paper_cluttered1", (), 12.534,
          why="VCD and RCD are [16]'s and are not run"),
    Claim("T6-c2", "Table 6 (cluttered 2 of [16]): HFAMCPSO 14.103 m, shorter than VCD, RCD",
          "14.103 m; VCD 19.55, RCD 15.88 m", "table", "paper_cluttered2", (), 14.103,
          why="VCD and RCD are [16]'s and are not run"),
    Claim("T6-k1", "Table 6 (corridor, goal 1): HFAMCPSO 9.677 m, shorter than A*, RCD",
          "9.677 m; A* 12.62, RCD 17.44 m", "table", "paper_corridor1", ("astar",), 9.677,
          why="RCD is [16]'s and is not run; A* is ours (8-connected grid)"),
    Claim("T6-k2", "Table 6 (corridor, goal 2): HFAMCPSO 12.558 m, shorter than A*, RCD",
          "12.558 m; A* 16.87, RCD 25.36 m", "table", "paper_corridor2", ("astar",), 12.558,
          why="RCD is [16]'s and is not run; A* is ours (8-connected grid)"),
    Claim("T7-a", "Table 7 (map (a) of [17]): HFAMCPSO 17.03 m, shorter than GA, PSO-w, FA",
          "17.03 m; GA 17.3, PSO-w 17.13, FA 17.44 m", "table", "paper_fa_a", ("ga", "pso", "fa"),
          17.03, why="ours: GA on the same encoding, PSO (linearly decreasing inertia, Eq. 8: "
          "PSO-w), FA"),
    Claim("T7-b", "Table 7 (map (b) of [17]): HFAMCPSO 14.73 m, shorter than GA, PSO-w, FA",
          "14.73 m; GA 19.07, PSO-w 17.85, FA 17.96 m", "table", "paper_fa_b", ("ga", "pso", "fa"),
          14.73, why="ours: GA on the same encoding, PSO (Eq. 8: PSO-w), FA"),
    Claim("T8-1", "Table 8 (Case B, robot 1): FAMCPSO < MCPSO < CPSO < PSO < FA",
          "444.0 < 445.1 < 445.9 < 448.0 < 450.2 cm", "rank", "case_b#0",
          ("hfamcpso", "mcpso", "cpso", "pso", "fa")),
    Claim("T8-2", "Table 8 (Case B, robot 2): FAMCPSO < MCPSO < CPSO < FA < PSO",
          "420.6 < 420.9 < 421.1 < 421.4 < 422.2 cm", "rank", "case_b#1",
          ("hfamcpso", "mcpso", "cpso", "fa", "pso")),
    Claim("smooth", "Case A: HFAMCPSO's path is smoother than the four's (text after Table 3)",
          "no number", "smooth", "case_a", ("pso", "cpso", "mcpso", "fa")),
    Claim("figs7-10", "Figs. 7-10 (20-23): smooth wheel velocities and torques along the path",
          "figures only", "untestable", why="the paper gives no measure and no number, and its "
          "figures are not in the text: nothing to compare with (docs/reports/robustness.md and "
          "make demo draw ours)"),
    Claim("eq22", "Eq. 22 is the reference path of Table 3's best (737.399 cm)",
          "Eq. 22; 737.399 cm", "curve", "case_a", target=0),
    Claim("eq31", "Eq. 31 is the reference path of Table 8's robot 1 (444.037 cm)",
          "Eq. 31; 444.037 cm", "curve", "case_b#0", target=1),
    Claim("eq32", "Eq. 32 is the reference path of Table 8's robot 2 (420.617 cm)",
          "Eq. 32; 420.617 cm", "curve", "case_b#1", target=2),
)


@dataclass
class Cell:
    """A claim in one setting: the headline numbers, its tests and its verdict."""

    summary: str
    tests: list[st.PairTest] = field(default_factory=list)
    outcome: st.Outcome | None = None
    extra: dict = field(default_factory=dict)      # what the verdict needs after Holm


@dataclass
class Result:
    """A claim's cells per setting and its verdict."""

    claim: Claim
    cells: dict[str, Cell]
    outcome: st.Outcome


def runs_of(data: Data, setting: str, problem: str, algo: str) -> list[float]:
    """Lengths (NaN: no path) of one algorithm on one problem in one setting."""
    return lengths(data.rows.get((setting, problem, algo), []))


def ok(xs: list[float]) -> list[float]:
    return [x for x in xs if math.isfinite(x)]


def pair(data: Data, setting: str, problem: str, a: str, b: str, column: str = "") -> st.PairTest:
    """"A beats B" on PROBLEM: Mann-Whitney (B stochastic) or Wilcoxon (B a baseline)."""
    if b in ("astar", "thetastar", "visgraph"):
        return st.wilcoxon_less(a, st.with_failures(runs_of(data, setting, problem, a)), b,
                                data.base[(problem, b)])
    get = (lambda x: metric(data.rows.get((setting, problem, x), []), column)) if column else \
        (lambda x: runs_of(data, setting, problem, x))
    return st.mwu_less(a, st.with_failures(get(a)), b, st.with_failures(get(b)))


def reach_target(data: Data, c: Claim) -> float:
    """The length a run must reach: the print, or L* where the print is below it, plus the tol."""
    return max(c.target, data.lstar.get(c.problem, 0.0)) * (1.0 + REACH_TOL)


def cell_of(data: Data, c: Claim, s: str) -> Cell:
    """The numbers and the tests of claim C in setting S (verdicts come after Holm)."""
    if c.kind == "rank":
        xs = {a: runs_of(data, s, c.problem, a) for a in c.algos}
        text = ", ".join(f"{a} {len(ok(v))}/{len(v)}" for a, v in xs.items())
        return Cell("paths " + text, [pair(data, s, c.problem, a, b) for a, b in zip(c.algos, c.algos[1:])])
    if c.kind == "smooth":
        tests = [pair(data, s, c.problem, H, b, "term_smooth") for b in c.algos]
        v = ok(metric(data.rows.get((s, c.problem, H), []), "term_smooth"))
        return Cell(f"HFAMCPSO turning med {fmt(st.median_ci(v))} rad", tests)
    if c.kind == "table":
        xs = runs_of(data, s, c.problem, H)
        tgt = reach_target(data, c)
        k = sum(1 for x in ok(xs) if x <= tgt)
        w = st.wilson(k, len(xs))
        best = min(ok(xs), default=math.nan)
        text = (f"reach {k}/{len(xs)} [{w.lo:.0%}, {w.hi:.0%}]; best {fmt(st.Interval(best))}; "
                f"med {fmt(st.median_ci(ok(xs)))}")
        return Cell(text, [pair(data, s, c.problem, H, b) for b in c.algos],
                    extra={"k": k, "n": len(xs), "target": tgt})
    if c.kind == "improve":
        b = c.algos[0]
        a = ok(runs_of(data, s, c.problem, H))
        bs = data.base[(c.problem, b)] if b in ("astar", "thetastar", "visgraph") else \
            ok(runs_of(data, s, c.problem, b))
        imp = st.improvement_ci(a, bs)
        best_b = bs if isinstance(bs, float) else min(bs, default=math.nan)
        best = 1.0 - min(a, default=math.nan) / best_b
        return Cell(f"median {imp.est:+.1%} [{imp.lo:+.1%}, {imp.hi:+.1%}], best {best:+.1%}",
                    [pair(data, s, c.problem, H, b)], extra={"imp": imp})
    if c.kind == "converge":
        plans = [p for p in data.plans.get((s, c.problem, H), [])]
        its = [converged_at(p["history"]) for p in plans if p.get("success") and p.get("history")]
        k = sum(1 for i in its if i <= CONV_BY)
        w = st.wilson(k, len(its))
        if not its:
            what = "the swarm stage does not run" if any(p.get("success") for p in plans) \
                else "no paths"
            return Cell(f"{what} ({len(plans)} runs)", extra={"k": 0, "n": 0, "w": w,
                                                               "why": what})
        return Cell(f"{k}/{len(its)} paths by it. {CONV_BY} [{w.lo:.0%}, {w.hi:.0%}]; median it. "
                    f"{fmt(st.median_ci(its), 0)} ({len(plans)} runs)",
                    extra={"k": k, "n": len(its), "w": w})
    return Cell("-")


def fmt(iv: st.Interval, nd: int = 3) -> str:
    """'est [lo, hi]', or 'est', or '-'."""
    if not math.isfinite(iv.est):
        return "-"
    if not (math.isfinite(iv.lo) and math.isfinite(iv.hi)):
        return f"{iv.est:.{nd}f}"
    return f"{iv.est:.{nd}f} [{iv.lo:.{nd}f}, {iv.hi:.{nd}f}]"


def decide(c: Claim, cell: Cell) -> st.Outcome:
    """The verdict of one cell (after Holm)."""
    if c.kind in ("rank", "smooth"):
        return st.verdict_pairs(cell.tests)
    if c.kind == "table":
        r = st.verdict_reach(cell.extra["k"], cell.extra["n"], cell.extra["target"])
        if not cell.tests or r.verdict != st.REPRODUCED:
            return r
        p = st.verdict_pairs(cell.tests)
        return st.Outcome(p.verdict, r.why + "; " + p.why)
    if c.kind == "improve":
        return st.verdict_improve(cell.tests[0] if cell.tests else None, cell.extra["imp"],
                                  c.target)
    if c.kind == "converge":
        n, w = cell.extra["n"], cell.extra["w"]
        if n == 0:
            return st.Outcome(st.UNTESTABLE, cell.extra.get("why", "no paths"))
        if w.lo > 0.5:
            return st.Outcome(st.REPRODUCED, f"Wilson lower bound {w.lo:.0%} > 50%")
        return st.Outcome(st.NOT_REPRODUCED, f"{cell.extra['k']}/{n} by iteration {CONV_BY}, "
                          f"Wilson [{w.lo:.0%}, {w.hi:.0%}]: not most runs")
    return st.Outcome(st.UNTESTABLE, c.why)


def curve_outcome(c: Claim, curves: list[repro_curves.CurveFacts]) -> st.Outcome:
    """A printed curve against its table: consistent when within 1% of the table's length."""
    f = curves[int(c.target)]
    r = f.length / f.curve.table_length - 1.0
    free = [f"{m} at c = {cl:g}" for (m, cl), ch in f.checks.items() if ch.feasible]
    where = "free on " + ", ".join(free) if free else "crosses obstacles on every map of ours"
    if abs(r) <= 0.01:
        return st.Outcome(st.REPRODUCED, f"the curve is {f.length:.4f} m, {r:+.1%} from the "
                          f"table; {where}")
    return st.Outcome(st.NOT_REPRODUCED, f"the curve is {f.length:.4f} m, {r:+.1%} from the "
                      f"table: no path can be both; {where}")


def evaluate(data: Data, curves: list[repro_curves.CurveFacts]) -> list[Result]:
    """Every claim in every setting, Holm over each setting's tests, verdicts."""
    results = []
    cells: dict[str, dict[str, Cell]] = {}
    for c in CLAIMS:
        if c.kind in ("untestable", "curve") or c.problem not in data.problems:
            continue
        cells[c.cid] = {s.key: cell_of(data, c, s.key) for s in SETTINGS}
    for s in SETTINGS:
        st.holm([t for cs in cells.values() for t in cs[s.key].tests])
    paper = [s.key for s in SETTINGS if s.paper]
    for c in CLAIMS:
        if c.kind == "curve":
            o = curve_outcome(c, curves)
            results.append(Result(c, {}, o))
            continue
        if c.kind == "untestable":
            results.append(Result(c, {}, st.Outcome(st.UNTESTABLE, c.why)))
            continue
        if c.cid not in cells:
            results.append(Result(c, {}, st.Outcome(st.UNTESTABLE, f"{c.problem} was not run "
                                                    "(--scenarios)")))
            continue
        cs = cells[c.cid]
        for cell in cs.values():
            cell.outcome = decide(c, cell)
            if c.kind in ("rank", "smooth"):
                held = sum(1 for t in cell.tests if st.holds(t))
                cell.summary = f"{held}/{len(cell.tests)} hold; {cell.summary}"
        results.append(Result(c, cs, st.overall({k: v.outcome for k, v in cs.items()}, paper)))
    return results
