"""The statistics and the verdict rules of the reproduction report (amrtools.reproduce).

Every number here comes from scipy (statsmodels only for Holm's correction, which scipy does
not have): the Wilson interval of a success rate (``binomtest(...).proportion_ci``), the
bootstrap interval of a median or of an improvement in median length (``scipy.stats.bootstrap``,
percentile method, a fixed generator so the report is the same every time), the one-sided
Mann-Whitney U test of "A's runs are shorter than B's" (independent runs: different
algorithms do not share random streams, so seeds do not pair them), the one-sided Wilcoxon
signed-rank test of "A's runs are shorter than a deterministic baseline's one length", and
Holm's step-down correction of a family of such p-values (``multipletests(method='holm')``).

A run that found no path ranks behind every path: it enters the rank tests as FAIL, a length
no path reaches. Medians and improvements are over the runs that found a path.

The verdict rules (:func:`verdict_pairs`, :func:`verdict_reach`, :func:`verdict_improve`,
:func:`overall`) turn the tests into "reproduced", "not reproduced" or "untestable" with a
one-line reason; the report states them.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
from scipy import stats
from statsmodels.stats.multitest import multipletests

#: the length of a run without a path in the rank tests: behind every path
FAIL = 1e9
#: significance level of every test, after Holm's correction
ALPHA = 0.05
#: bootstrap resamples and the generator's seed (the same report for the same runs)
RESAMPLES = 4999
BOOT_SEED = 20240516
REPRODUCED, NOT_REPRODUCED, UNTESTABLE = "reproduced", "not reproduced", "untestable"


@dataclass
class Interval:
    """An estimate with its 95% interval (NaN where there is none)."""

    est: float
    lo: float = math.nan
    hi: float = math.nan


@dataclass
class PairTest:
    """One "A beats B" test: A's lengths shorter than B's (or than B's one length)."""

    a: str
    b: str
    test: str             # "Mann-Whitney U" or "Wilcoxon signed-rank"
    stat: float
    p: float              # one-sided, raw
    p_holm: float = math.nan
    cles: float = math.nan  # P(an A run is shorter than a B run), ties half
    identical: bool = False  # every run of both gave the same value


def wilson(k: int, n: int) -> Interval:
    """k of n with the Wilson 95% interval (binomtest's proportion_ci)."""
    if n <= 0:
        return Interval(math.nan)
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    return Interval(k / n, float(ci.low), float(ci.high))


def _boot(data: tuple, statistic: Callable, seed: int) -> tuple[float, float]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = stats.bootstrap(data, statistic, n_resamples=RESAMPLES, method="percentile",
                            vectorized=True, rng=np.random.default_rng(seed))
    return float(r.confidence_interval.low), float(r.confidence_interval.high)


def median_ci(xs: Sequence[float], seed: int = BOOT_SEED) -> Interval:
    """The median of XS with its bootstrap 95% interval (none below 2 values)."""
    a = np.asarray(xs, dtype=float)
    if a.size == 0:
        return Interval(math.nan)
    med = float(np.median(a))
    if a.size < 2:
        return Interval(med)
    if np.all(a == a[0]):
        return Interval(med, med, med)
    lo, hi = _boot((a,), lambda x, axis: np.median(x, axis=axis), seed)
    return Interval(med, lo, hi)


def improvement_ci(a: Sequence[float], b: Sequence[float] | float,
                   seed: int = BOOT_SEED) -> Interval:
    """1 - median(A) / median(B) (B a sample, or one deterministic length) with its bootstrap
    95% interval: how much shorter A's median path is (none below 2 values a side)."""
    xa = np.asarray(a, dtype=float)
    if np.ndim(b) == 0:
        c = float(b)  # type: ignore[arg-type]
        if xa.size == 0:
            return Interval(math.nan)
        est = 1.0 - float(np.median(xa)) / c
        if xa.size < 2 or np.all(xa == xa[0]):
            return Interval(est, *((est, est) if xa.size >= 2 else (math.nan, math.nan)))
        lo, hi = _boot((xa,), lambda x, axis: 1.0 - np.median(x, axis=axis) / c, seed)
        return Interval(est, lo, hi)
    xb = np.asarray(b, dtype=float)
    if xa.size == 0 or xb.size == 0:
        return Interval(math.nan)
    est = 1.0 - float(np.median(xa)) / float(np.median(xb))
    if xa.size < 2 or xb.size < 2:
        return Interval(est)
    if np.all(xa == xa[0]) and np.all(xb == xb[0]):
        return Interval(est, est, est)
    lo, hi = _boot((xa, xb), lambda x, y, axis: 1.0 - np.median(x, axis=axis)
                   / np.median(y, axis=axis), seed)
    return Interval(est, lo, hi)


def with_failures(lengths: Sequence[float | None]) -> np.ndarray:
    """Lengths with a run without a path (None or NaN) as FAIL."""
    return np.array([FAIL if v is None or not math.isfinite(v) else float(v) for v in lengths])


def mwu_less(a_name: str, a: Sequence[float], b_name: str, b: Sequence[float]) -> PairTest:
    """One-sided Mann-Whitney U: are A's values smaller than B's? (scipy's U is A's count of
    pairs where A is the larger; the common-language effect is 1 - U / (n_a n_b))."""
    xa, xb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = stats.mannwhitneyu(xa, xb, alternative="less")
    same = bool(np.all(xa == xa[0]) and np.all(xb == xa[0]))
    return PairTest(a_name, b_name, "Mann-Whitney U", float(r.statistic), float(r.pvalue),
                    cles=1.0 - float(r.statistic) / (xa.size * xb.size), identical=same)


def wilcoxon_less(a_name: str, a: Sequence[float], b_name: str, b: float) -> PairTest:
    """One-sided Wilcoxon signed-rank of A - B: are A's values smaller than the one value B
    (a deterministic baseline)? Zero differences are dropped (scipy's 'wilcox'); all zero: p 1."""
    d = np.asarray(a, dtype=float) - float(b)
    cles = float(np.mean(d < 0) + 0.5 * np.mean(d == 0))
    if np.all(d == 0):
        return PairTest(a_name, b_name, "Wilcoxon signed-rank", 0.0, 1.0, cles=cles,
                        identical=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = stats.wilcoxon(d, alternative="less")
    return PairTest(a_name, b_name, "Wilcoxon signed-rank", float(r.statistic), float(r.pvalue),
                    cles=cles)


def holm(tests: Sequence[PairTest]) -> None:
    """Fills p_holm of every test: Holm's correction over TESTS as one family."""
    ps = [t.p for t in tests]
    if not ps:
        return
    adj = multipletests(ps, alpha=ALPHA, method="holm")[1]
    for t, q in zip(tests, adj):
        t.p_holm = float(q)


# --- verdicts --------------------------------------------------------------------------------

@dataclass
class Outcome:
    """A verdict and its one-line reason."""

    verdict: str
    why: str


def holds(t: PairTest) -> bool:
    """The claimed direction is significant after Holm's correction."""
    return math.isfinite(t.p_holm) and t.p_holm < ALPHA


def verdict_pairs(tests: Sequence[PairTest]) -> Outcome:
    """A ranking or a set of "A beats B": reproduced when every test holds."""
    if not tests:
        return Outcome(UNTESTABLE, "no comparison can be run")
    bad = [t for t in tests if not holds(t)]
    if not bad:
        worst = max(t.p_holm for t in tests)
        return Outcome(REPRODUCED, f"all {len(tests)} comparisons hold (largest Holm p {worst:.2g})")
    if all(t.identical for t in bad):
        return Outcome(NOT_REPRODUCED, "identical results: " + ", ".join(
            f"{t.a} = {t.b}" for t in bad) + " (every run the same length)")
    words = []
    for t in bad:
        side = f"{t.b} shorter" if t.cles < 0.5 else f"{t.a} shorter, not significantly"
        words.append(f"{t.a} < {t.b} fails (Holm p {t.p_holm:.2g}, P({t.a} shorter) "
                     f"{t.cles:.2f}: {side})")
    return Outcome(NOT_REPRODUCED, f"{len(tests) - len(bad)}/{len(tests)} hold; " + "; ".join(words))


def verdict_reach(k: int, n: int, target: float) -> Outcome:
    """A printed best length: reproduced when some run reaches TARGET (the paper reports the
    best of several runs); the rate says how often."""
    if n == 0:
        return Outcome(UNTESTABLE, "no runs")
    if k > 0:
        return Outcome(REPRODUCED, f"{k}/{n} runs reach {target:.3f} m")
    return Outcome(NOT_REPRODUCED, f"none of {n} runs reaches {target:.3f} m")


def verdict_improve(test: PairTest | None, imp: Interval, paper: float) -> Outcome:
    """"A is PAPER shorter than B": reproduced when A beats B (Holm) and PAPER lies within the
    bootstrap interval of the improvement in median length."""
    if test is None:
        return Outcome(UNTESTABLE, "the baseline is not available")
    if not holds(test):
        if test.identical:
            return Outcome(NOT_REPRODUCED, f"identical results ({test.a} = {test.b})")
        return Outcome(NOT_REPRODUCED, f"{test.a} does not beat {test.b} (Holm p {test.p_holm:.2g})")
    if not (math.isfinite(imp.lo) and math.isfinite(imp.hi)):
        return Outcome(UNTESTABLE, f"{test.a} beats {test.b} (Holm p {test.p_holm:.2g}) but too few "
                       "paths for an interval of the improvement")
    if imp.lo <= paper <= imp.hi:
        return Outcome(REPRODUCED, f"{paper:.1%} within [{imp.lo:.1%}, {imp.hi:.1%}]")
    return Outcome(NOT_REPRODUCED, f"{test.a} beats {test.b} (Holm p {test.p_holm:.2g}) but by "
                   f"{imp.est:.1%} [{imp.lo:.1%}, {imp.hi:.1%}], not {paper:.1%}")


def overall(per_setting: dict[str, Outcome], paper_settings: Sequence[str]) -> Outcome:
    """The claim's verdict: reproduced when the paper's algorithm (any of PAPER_SETTINGS)
    reproduces it; untestable when every setting is; else not reproduced."""
    got = {s: o for s, o in per_setting.items() if s in paper_settings}
    yes = [s for s, o in got.items() if o.verdict == REPRODUCED]
    if yes:
        return Outcome(REPRODUCED, "in setting " + ", ".join(yes))
    if got and all(o.verdict == UNTESTABLE for o in got.values()):
        return Outcome(UNTESTABLE, next(iter(got.values())).why)
    return Outcome(NOT_REPRODUCED, " / ".join(f"{s}: {o.why}" for s, o in got.items()))
