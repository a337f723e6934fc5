"""Plots of the generated reports (issue 20, item 4): the PNGs beside docs/reports/*.md.

A generator that writes REPORT.md draws its figures with :func:`new_figure`, saves each with
:func:`save` into ``img/`` beside the report (``docs/reports/img/REPORT_WHAT.png``) and puts the
Markdown line :func:`save` returns into the report: a relative image link, so the report and
its images move together. The images are small (100 dpi, a few tens of KB) and deterministic:
the Agg backend, matplotlib's own fonts, and no "Software" entry in the PNG, so that the same
numbers give the same bytes (re-generation shows in git only when a number moved).

A report written to stdout ('-') gets no images (:func:`image_dir` is None): there is no
place beside it.
"""
from __future__ import annotations

import io
import os
from typing import Any, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter  # noqa: E402

DPI = 100
IMG_DIR = "img"
matplotlib.rcParams.update({
    "svg.hashsalt": "amr-planner",     # fixed ids should anyone save SVG
    "path.simplify": True,
    "font.size": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.3,
})
#: The paper's colours (Fig. 6: HFAMCPSO green, MCPSO red, CPSO blue, PSO black, FA cyan),
#: as amr_plot draws them; the others get their own.
ALGO_COLOURS = {
    "hfamcpso": "tab:green", "mcpso": "tab:red", "cpso": "tab:blue", "pso": "black", "fa": "c",
    "ga": "tab:purple", "default": "tab:orange", "astar": "tab:brown", "thetastar": "tab:pink",
    "visgraph": "tab:olive",
}
OTHER_COLOURS = ["tab:gray", "gold", "navy", "maroon", "teal", "olive", "indigo"]


def colour(name: str, i: int = 0) -> str:
    """The colour of an algorithm (name[:mode] or a label): the paper's where it has one."""
    key = name.split(":")[0].split(" ")[0].lower()
    return ALGO_COLOURS.get(key, OTHER_COLOURS[i % len(OTHER_COLOURS)])


def image_dir(report_path: str) -> str | None:
    """img/ beside the report, or None for a report on stdout ('-')."""
    if report_path == "-":
        return None
    return os.path.join(os.path.dirname(os.path.abspath(report_path)), IMG_DIR)


def image_name(report_path: str, what: str) -> str:
    """REPORT_WHAT.png for REPORT.md."""
    stem = os.path.splitext(os.path.basename(report_path))[0]
    return f"{stem}_{what}.png"


def new_figure(width: float, height: float, rows: int = 1, cols: int = 1,
               **kw: Any) -> tuple[plt.Figure, Any]:
    """A figure of WIDTH x HEIGHT inches with ROWS x COLS axes (plt.subplots), laid out tight."""
    fig, axes = plt.subplots(rows, cols, figsize=(width, height), layout="constrained", **kw)
    return fig, axes


def save(fig: plt.Figure, report_path: str, what: str, alt: str) -> str:
    """Writes FIG as img/REPORT_WHAT.png beside REPORT_PATH; returns the Markdown line that
    shows it (''  for a report on stdout, and then nothing is written)."""
    d = image_dir(report_path)
    if d is None:
        plt.close(fig)
        return ""
    os.makedirs(d, exist_ok=True)
    name = image_name(report_path, what)
    write_png(fig, os.path.join(d, name))
    plt.close(fig)
    return f"![{alt}]({IMG_DIR}/{name})"


def write_png(fig: plt.Figure, path: str) -> None:
    """FIG as a PNG of at most 256 colours (pillow: a third of the size of matplotlib's RGBA
    at no visible cost for line plots), without a "Software" entry or any time stamp."""
    from PIL import Image  # pillow: a matplotlib dependency, pinned in requirements.txt
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    buf.seek(0)
    with Image.open(buf) as im:
        pal = im.convert("RGB").quantize(256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
        pal.save(path, format="PNG", optimize=True)


def log_axes(ax: Any, x: bool = True, y: bool = True) -> None:
    """Logarithmic x and/or y (call it after plotting) with ticks at 1, 2, 5 x 10^k labelled as
    plain numbers, or at 1, 1.5, 2, 3, 5, 7 x 10^k where the data span less than a decade."""
    for on, axis, setter, lim in ((x, ax.xaxis, ax.set_xscale, ax.get_xlim),
                                  (y, ax.yaxis, ax.set_yscale, ax.get_ylim)):
        if on:
            setter("log")
            lo, hi = lim()
            narrow = lo > 0 and hi / lo < 10
            subs = (1.0, 1.5, 2.0, 3.0, 5.0, 7.0) if narrow else (1.0, 2.0, 5.0)
            axis.set_major_locator(LogLocator(subs=subs))
            axis.set_major_formatter(FormatStrFormatter("%g"))
            axis.set_minor_formatter(NullFormatter())


def ecdf(values: Sequence[float], total: int | None = None) -> tuple[list[float], list[float]]:
    """Step points (x, F(x)) of the empirical distribution of VALUES over TOTAL runs (default
    len(values)): runs without a value (failures) keep F below 1."""
    xs = sorted(values)
    n = total if total is not None else len(xs)
    if not xs or n <= 0:
        return [], []
    return xs, [(i + 1) / n for i in range(len(xs))]


def ratio_ecdf(ax: Any, series: Sequence[tuple[str, Sequence[float], int, str]],
               right: float | None = None) -> None:
    """On AX, for each (label, ratios L/L*, runs, colour) the ECDF of L/L* - 1 over RUNS (a run
    without a path never counts, so the line ends below 1 by the failures), on a symlog x axis
    (exact at 0; a ratio below 1, a corner cut within the tolerance, counts as 0), each line
    flat to the right edge; the label says the share solved."""
    data = []
    for label, ratios, n, c in series:
        xs, ys = ecdf([max(r - 1.0, 0.0) for r in ratios], n)
        data.append((label, xs, ys, n, c))
    if right is None:
        right = max(1e-3, 1.3 * max((d[1][-1] for d in data if d[1]), default=0.0))
    for label, xs, ys, n, c in data:
        if n:
            ax.step([-1.0, 0.0] + xs + [right], [0.0, 0.0] + ys + [ys[-1] if ys else 0.0],
                    where="post", lw=1.3, color=c, label=f"{label} ({100 * len(xs) / n:.0f} % solved)")
    ax.set_xscale("symlog", linthresh=1e-4, linscale=0.5)
    ax.set_xlim(-2e-5, right)
    ax.set_xlabel("L / L* - 1 (symlog)")
