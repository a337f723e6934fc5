"""make reproduce (issue 16): the statistics wrappers against scipy on data whose answer is known,
the verdict rules on constructed rows, the reference curves, and a tiny real run that writes a
report (2 seeds, two scenarios)."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest
from scipy import stats

from amrtools import repro_claims, repro_curves, reproduce
from amrtools import repro_stats as st

AMR_SIM = os.environ.get("AMR_SIM") or reproduce.sim.locate()


# --- statistics ---------------------------------------------------------------------------

def test_identical_samples_give_p_one() -> None:
    t = st.mwu_less("a", [7.0] * 30, "b", [7.0] * 30)
    assert t.p == 1.0 and t.identical and t.cles == 0.5


def test_fully_separated_samples_give_the_exact_mann_whitney_p() -> None:
    # all of A below all of B, no ties: U = 0 and the exact one-sided p is 1 / C(n_a + n_b, n_a)
    t = st.mwu_less("a", [1.0, 2.0, 3.0, 4.0], "b", [5.0, 6.0, 7.0, 8.0, 9.0])
    assert t.stat == 0.0 and t.cles == 1.0
    assert t.p == pytest.approx(1.0 / math.comb(9, 4), rel=1e-12)


def test_failures_rank_behind_every_path() -> None:
    a = st.with_failures([7.0, float("nan"), None, 7.5])
    assert list(a) == [7.0, st.FAIL, st.FAIL, 7.5]
    t = st.mwu_less("a", st.with_failures([7.0] * 10), "b", st.with_failures([None] * 10))
    assert t.cles == 1.0 and t.p < 1e-4


def test_wilcoxon_against_a_constant() -> None:
    t = st.wilcoxon_less("a", [1.0, 2.0, 3.0, 4.0, 5.0], "b", 10.0)
    assert t.p == pytest.approx(1.0 / 2 ** 5)        # all below: exact p = 2^-n
    z = st.wilcoxon_less("a", [3.0] * 5, "b", 3.0)
    assert z.p == 1.0 and z.identical


def test_wilson_is_scipys() -> None:
    w = st.wilson(5, 30)
    ci = stats.binomtest(5, 30).proportion_ci(method="wilson")
    assert (w.est, w.lo, w.hi) == (5 / 30, ci.low, ci.high)
    assert st.wilson(0, 30).lo == 0.0


def test_median_interval() -> None:
    assert math.isnan(st.median_ci([]).est)
    one = st.median_ci([3.0])
    assert one.est == 3.0 and math.isnan(one.lo)
    same = st.median_ci([2.0] * 10)
    assert (same.est, same.lo, same.hi) == (2.0, 2.0, 2.0)
    xs = np.linspace(1.0, 2.0, 41)
    m = st.median_ci(xs)
    assert m.est == 1.5 and 1.0 <= m.lo < 1.5 < m.hi <= 2.0
    assert st.median_ci(xs) == m                          # fixed generator: the same interval


def test_improvement_interval() -> None:
    imp = st.improvement_ci([9.0] * 10, [10.0] * 10)
    assert imp.est == pytest.approx(0.1) and imp.lo == imp.hi == pytest.approx(0.1)
    c = st.improvement_ci(np.linspace(7.0, 9.0, 21), 10.0)
    assert c.est == pytest.approx(0.2) and c.lo < 0.2 < c.hi


def test_holm_is_statsmodels_holm() -> None:
    ts = [st.PairTest("a", "b", "x", 0.0, p) for p in (0.01, 0.04, 0.03)]
    st.holm(ts)
    assert [t.p_holm for t in ts] == pytest.approx([0.03, 0.06, 0.06])


# --- verdicts -----------------------------------------------------------------------------

def _t(p_holm: float, cles: float = 0.9, identical: bool = False) -> st.PairTest:
    return st.PairTest("hfamcpso", "pso", "Mann-Whitney U", 0.0, p_holm, p_holm, cles, identical)


def test_verdict_pairs() -> None:
    assert st.verdict_pairs([_t(0.001), _t(0.01)]).verdict == st.REPRODUCED
    o = st.verdict_pairs([_t(0.001), _t(0.2, cles=0.3)])
    assert o.verdict == st.NOT_REPRODUCED and "1/2 hold" in o.why and "pso shorter" in o.why
    same = st.verdict_pairs([_t(1.0, 0.5, identical=True)])
    assert same.verdict == st.NOT_REPRODUCED and "identical" in same.why
    assert st.verdict_pairs([]).verdict == st.UNTESTABLE


def test_verdict_reach_and_improve() -> None:
    assert st.verdict_reach(1, 30, 7.4).verdict == st.REPRODUCED
    assert st.verdict_reach(0, 30, 7.4).verdict == st.NOT_REPRODUCED
    assert st.verdict_improve(None, st.Interval(0.1, 0, 0.2), 0.1).verdict == st.UNTESTABLE
    inside = st.verdict_improve(_t(0.001), st.Interval(0.03, 0.01, 0.05), 0.023)
    assert inside.verdict == st.REPRODUCED
    outside = st.verdict_improve(_t(0.001), st.Interval(0.03, 0.01, 0.05), 0.227)
    assert outside.verdict == st.NOT_REPRODUCED and "not 22.7%" in outside.why
    assert st.verdict_improve(_t(0.3), st.Interval(0.03, 0.01, 0.05), 0.023).verdict \
        == st.NOT_REPRODUCED


def test_overall_counts_the_paper_settings_only() -> None:
    yes, no = st.Outcome(st.REPRODUCED, ""), st.Outcome(st.NOT_REPRODUCED, "")
    assert st.overall({"printed": no, "clamp": yes, "default": no}, ["printed", "clamp"]).verdict \
        == st.REPRODUCED
    assert st.overall({"printed": no, "clamp": no, "default": yes}, ["printed", "clamp"]).verdict \
        == st.NOT_REPRODUCED


def _rows(lengths: list[float | None], algo: str) -> list[dict]:
    return [{"algorithm": algo, "solved": "0" if v is None else "1",
             "length": "nan" if v is None else repr(v), "term_smooth": "1.0"} for v in lengths]


def test_rank_claim_on_constructed_rows() -> None:
    data = reproduce.Data(seeds=30)
    claim = next(c for c in repro_claims.CLAIMS if c.cid == "T3")
    for i, a in enumerate(claim.algos):      # each algorithm 0.1 m behind the one before
        for s in reproduce.SETTINGS:
            data.rows[(s.key, "case_a", a)] = _rows([7.4 + 0.1 * i + 0.001 * k for k in range(30)], a)
    cell = repro_claims.cell_of(data, claim, "printed")
    st.holm(cell.tests)
    assert repro_claims.decide(claim, cell).verdict == st.REPRODUCED
    data.rows[("printed", "case_a", "mcpso")] = _rows([None] * 30, "mcpso")   # MCPSO never finds one
    cell = repro_claims.cell_of(data, claim, "printed")
    st.holm(cell.tests)
    out = repro_claims.decide(claim, cell)
    assert out.verdict == st.NOT_REPRODUCED and "mcpso < cpso fails" in out.why


def test_converged_at() -> None:
    assert reproduce.converged_at([10.0, 8.0, 7.0, 7.0]) == 3
    assert reproduce.converged_at([7.0, 7.0]) == 1
    assert reproduce.converged_at([9.0, 7.005, 7.0]) == 2      # within 0.1%


# --- the curves ---------------------------------------------------------------------------

def test_eq22_is_100_cm_short_of_table_3_and_crosses_case_a() -> None:
    fs = repro_curves.facts()
    e22 = fs[0]
    assert e22.curve.eq == "Eq. 22"
    assert e22.length == pytest.approx(6.374, abs=5e-4)
    assert e22.curve.table_length - e22.length == pytest.approx(1.0, abs=1e-3)
    assert e22.bound < e22.curve.table_length
    ch = e22.checks[("case_a", 0.0)]
    assert not ch.feasible and any(3.3 <= a <= 4.4 for a, _ in ch.bad)
    assert fs[2].checks[("case_b", 0.0)].feasible             # Eq. 32 at c = 0 on case_b
    lines = repro_curves.section(fs)
    assert any("Why no map satisfies both Eq. 22 and Table 3" in ln for ln in lines)


def test_readme_section_replaced_in_place(tmp_path) -> None:
    p = tmp_path / "README.md"
    p.write_text("# Maps\n\nabove\n")
    assert repro_curves.update_readme(str(p), ["## X", "", "one", ""])
    assert repro_curves.update_readme(str(p), ["## X", "", "two", ""])
    text = p.read_text()
    assert text.count(repro_curves.README_BEGIN) == 1 and "two" in text and "one" not in text
    assert "### X" in text and text.startswith("# Maps\n\nabove\n")


# --- a tiny real run ----------------------------------------------------------------------

@pytest.mark.skipif(not os.access(AMR_SIM, os.X_OK), reason="amr_sim not built (make build)")
def test_tiny_real_run_writes_a_report(tmp_path) -> None:
    out = tmp_path / "docs" / "reproduction.md"
    out.parent.mkdir()
    readme = tmp_path / "README.md"
    readme.write_text("# Maps\n")
    rc = reproduce.main(["--amr-sim", AMR_SIM, "--seeds", "2", "--scenarios", "case_a",
                         "paper_corridor2", "--work", str(tmp_path / "work"), "--out", str(out),
                         "--readme", str(readme)])
    assert rc == 0
    text = out.read_text()
    assert "generated by `make reproduce`" in text.lower() and "do not edit" in text
    for c in repro_claims.CLAIMS:
        assert c.text in text
    assert text.count("| **") >= len(repro_claims.CLAIMS)      # a verdict per claim
    assert "Holm p" in text and "Wilson" in text
    assert (out.parent / "img" / "reproduction_fig06a.png").stat().st_size > 0
    assert repro_curves.README_BEGIN in readme.read_text()


def test_amr_plot_takes_a_bench_csv(tmp_path) -> None:
    from amrtools import amr_plot
    csv_path = tmp_path / "b.csv"
    lines = ["algorithm,problem,solved,length"]
    for algo in reproduce.SWARMS:
        lines += [f"{algo},case_a,1,{7.4 + 0.01 * k}" for k in range(5)] + [f"{algo},case_a,0,nan"]
    csv_path.write_text("\n".join(lines) + "\n")
    bench = amr_plot.read_bench([str(csv_path)])
    assert list(bench["case_a"]) == list(reproduce.SWARMS)
    assert bench["case_a"]["pso"][-1] is None and len(bench["case_a"]["fa"]) == 6
    assert amr_plot.main(["--bench", str(csv_path), "--out", str(tmp_path / "fig")]) == 0
    assert (tmp_path / "fig" / "bench_lengths.png").stat().st_size > 0
