"""Plot the paper's figures (Figs. 6-10, or 19-23 for several robots) from an AMR LCM log.

Figures written into --out (PNG), for one robot (channel prefix AMR0):

- ``fig06a_path.png``         Fig. 6(a): the map to scale, every PATH in the log
                              (one colour per algorithm), the driven x, y (STATE),
                              start (square) and goal (star)
- ``fig06b_convergence.png``  Fig. 6(b): best cost per iteration (CONVERGENCE)
- ``fig07_wheel_speeds.png``  Fig. 7: wheel speeds v_r, v_l vs time (WHEEL_CMD)
- ``fig08_platform_velocity.png``  Fig. 8: platform V and omega (WHEEL_CMD v, w)
- ``fig09_force_torque.png``  Fig. 9: force F and torque tau_a (WHEEL_CMD force, torque)
- ``fig10_wheel_torques.png`` Fig. 10: wheel torques tau_R, tau_L (WHEEL_CMD tau_r, tau_l)

Several logs (``amr_plot a.lcm b.lcm ...``, e.g. one ``amr_sim run --algo X`` per algorithm)
are read as one: every PATH and CONVERGENCE of every log on the same figures, each log's runs
after the previous one's. ``--bench CSV`` (``amr_sim bench --csv``, repeatable, with or
without logs) writes ``bench_lengths.png``: per problem, the length of every solved run of each
algorithm (a dot each, the median a bar) with its success count, the five side by side.

For two or more robots the same figures are numbered as the paper's Case B,
``fig19a_paths.png``, ``fig19bc_convergence.png`` (one panel per robot),
``fig20_wheel_speeds.png`` .. ``fig23_wheel_torques.png``, with one line per robot.

With ``--summary RUN.json`` (the JSON ``amr_sim run`` printed for that log) the limits of its
``limits`` object are drawn as horizontal lines at +-value on Figs. 7-10 / 20-23 (dashed; the
motors' wheel_hw_max dotted): wheel_max on the wheel speeds, v_max and w_max on V and omega,
force_max and torque_max on F and tau_a, wheel_torque_max on the wheel torques
(sim_host/motion.h; README "run summary").

The time series (Figs. 7-10, 20-23) and the driven trajectory come from one run
per robot (``--run``, default the last run that drove); the paths and cost curves from every
run in the log. Time is the simulated time (msg.utime) in seconds from the
first message of the plotted runs. Wheel commands are held for one sampling
period, so they are drawn as steps.

The map (``--map``, a ROS map_server YAML) is drawn to scale with the semantics
of DESIGN.md section 2 (tools/amrtools/amrmap.py): origin = lower-left corner of the
lower-left cell, image row 0 = top row; occupied and unknown cells dark.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import FormatStrFormatter  # noqa: E402

from amrtools import amrlog

PROG = "amr_plot"
#: The paper's colours (Case A, Fig. 6): HFAMCPSO green, MCPSO red, CPSO blue,
#: PSO black, FA cyan; the baselines get their own.
ALGO_COLOURS = {
    "hfamcpso": "tab:green", "mcpso": "tab:red", "cpso": "tab:blue", "pso": "black",
    "fa": "c", "ga": "tab:purple", "astar": "tab:brown", "thetastar": "tab:pink",
    "visgraph": "tab:olive",
}
ALGO_LABELS = {"hfamcpso": "HFAMCPSO", "mcpso": "MCPSO", "cpso": "CPSO", "pso": "PSO",
               "fa": "FA", "ga": "GA", "astar": "A*", "thetastar": "Theta*",
               "visgraph": "visibility graph"}
EXTRA_COLOURS = ["tab:orange", "tab:gray", "gold", "navy", "maroon"]
ROBOT_COLOURS = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:brown", "tab:orange"]
ROBOT_STYLES = ["-", "--", "-.", ":"]
DRIVEN_COLOUR = "darkorange"


def algo_colour(algo: str, _cache: dict[str, str] = {}) -> str:  # noqa: B006 - a deliberate cache
    """The colour of an algorithm (the paper's where it has one)."""
    if algo in ALGO_COLOURS:
        return ALGO_COLOURS[algo]
    if algo not in _cache:
        _cache[algo] = EXTRA_COLOURS[len(_cache) % len(EXTRA_COLOURS)]
    return _cache[algo]


def algo_label(algo: str) -> str:
    """Display name of an algorithm."""
    return ALGO_LABELS.get(algo, algo or "(unnamed)")


@dataclass
class FigNames:
    """File names and figure numbers for one robot or several."""

    path: tuple[str, str]
    conv: tuple[str, str]
    wheels: tuple[str, str]
    platform: tuple[str, str]
    force: tuple[str, str]
    torques: tuple[str, str]


SINGLE = FigNames(("fig06a_path.png", "Fig. 6(a)"), ("fig06b_convergence.png", "Fig. 6(b)"),
                  ("fig07_wheel_speeds.png", "Fig. 7"), ("fig08_platform_velocity.png", "Fig. 8"),
                  ("fig09_force_torque.png", "Fig. 9"), ("fig10_wheel_torques.png", "Fig. 10"))
MULTI = FigNames(("fig19a_paths.png", "Fig. 19(a)"), ("fig19bc_convergence.png", "Fig. 19(b, c)"),
                 ("fig20_wheel_speeds.png", "Fig. 20"), ("fig21_platform_velocity.png", "Fig. 21"),
                 ("fig22_force_torque.png", "Fig. 22"), ("fig23_wheel_torques.png", "Fig. 23"))


# --------------------------------------------------------------------------- helpers


def load_grid(map_yaml: str) -> Any:
    """Load a map with tools/amrtools/amrmap.py (DESIGN.md section 2 semantics)."""
    from amrtools import amrmap  # local: needs PyYAML, only when a map is drawn
    return amrmap.load_map(map_yaml)


def select_runs(log: amrlog.AmrLog, run: int | None) -> dict[str, amrlog.Run]:
    """The run chosen by --run for each robot (robots without that run are left out).

    ``run`` None: the last run that has WHEEL_CMD messages, else the last run.
    """
    out: dict[str, amrlog.Run] = {}
    for name in log.robot_names():
        runs = log.robots[name].runs
        if run is None:
            driven = [r for r in runs if r.count("WHEEL_CMD")]
            if driven or runs:
                out[name] = (driven or runs)[-1]
        elif -len(runs) <= run < len(runs):
            out[name] = runs[run]
    return out


def path_points(p: Any) -> tuple[np.ndarray, np.ndarray]:
    """The first n_points vertices of a path_t."""
    n = max(0, min(int(p.n_points), len(p.x)))
    return np.asarray(p.x[:n], dtype=float), np.asarray(p.y[:n], dtype=float)


def convergence_curves(run: amrlog.Run) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(algorithm, iterations, best costs) per optimizer pass in a run.

    A new curve starts when the algorithm changes or the iteration number does
    not increase (a replan).
    """
    curves: list[tuple[str, list[int], list[float]]] = []
    for m in run.msgs("CONVERGENCE"):
        it, algo = int(m.iteration), str(m.algorithm)
        if not curves or curves[-1][0] != algo or (curves[-1][1] and it <= curves[-1][1][-1]):
            curves.append((algo, [], []))
        curves[-1][1].append(it)
        curves[-1][2].append(float(m.best_cost))
    return [(a, np.asarray(i), np.asarray(c)) for a, i, c in curves]


def time_axis(runs: dict[str, amrlog.Run], topic: str) -> float:
    """The common time origin (us): the first utime of the plotted runs."""
    starts = []
    for r in runs.values():
        for t in ("STATE", topic):
            a = r.arrays(t)
            if a:
                starts.append(int(a["utime"].min()))
    return float(min(starts)) if starts else 0.0


def robot_label(name: str, names: Sequence[str]) -> str:
    """'robot 1 (AMR0)' for several robots."""
    return f"robot {list(names).index(name) + 1} ({name})"


def save(fig: plt.Figure, out_dir: str, name: str, written: list[str], dpi: int) -> None:
    """Save a figure (tight bounding box: legends outside the axes are not clipped)."""
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    written.append(path)


# --------------------------------------------------------------------------- figures


def plot_paths(log: amrlog.AmrLog, sel: dict[str, amrlog.Run], grid: Any, map_name: str | None,
               fig_no: str, multi: bool) -> plt.Figure:
    """Fig. 6(a) / 19(a): the map to scale, every PATH, the driven x, y, start and goal."""
    names = log.robot_names()
    if grid is not None:
        x0, y0, x1, y1 = grid.bounds()
        w, h = x1 - x0, y1 - y0
    else:
        xs, ys = [], []
        for rl in log.robots.values():
            for p in rl.msgs("PATH"):
                px, py = path_points(p)
                xs += list(px)
                ys += list(py)
            st = rl.arrays("STATE")
            if st:
                xs += list(st["x"])
                ys += list(st["y"])
        if not xs:
            xs, ys = [0.0, 1.0], [0.0, 1.0]
        pad = 0.05 * max(np.ptp(xs), np.ptp(ys), 1.0)
        x0, x1, y0, y1 = min(xs) - pad, max(xs) + pad, min(ys) - pad, max(ys) + pad
        w, h = x1 - x0, y1 - y0
    fig_h = 7.0
    fig, ax = plt.subplots(figsize=(max(3.0, fig_h * w / h) + 0.8, fig_h))
    if grid is not None:
        ax.imshow(grid.occ.astype(np.uint8), origin="lower", extent=(x0, x1, y0, y1),
                  cmap=ListedColormap(["white", "0.2"]), vmin=0, vmax=1,
                  interpolation="nearest", zorder=0)
    handles: list[Any] = []
    seen_algo: dict[tuple[str, str, float], bool] = {}
    for ri, name in enumerate(names):
        rl = log.robots[name]
        style = ROBOT_STYLES[ri % len(ROBOT_STYLES)] if multi else "-"
        for p in rl.msgs("PATH"):
            px, py = path_points(p)
            if len(px) == 0:
                continue
            algo = str(p.algorithm)
            key = (name, algo, round(float(p.length), 6))
            label = (f"{algo_label(algo)}: {float(p.length):.3f} m, best at iteration "
                     f"{int(p.best_iteration)}/{int(p.iterations)}"
                     + (f" ({name})" if multi else ""))
            (ln,) = ax.plot(px, py, style, color=algo_colour(algo), lw=1.6, marker="o", ms=3,
                            label=None if key in seen_algo else label, zorder=3)
            if key not in seen_algo:
                handles.append(ln)
            seen_algo[key] = True
    for ri, name in enumerate(names):
        run = sel.get(name)
        st = run.arrays("STATE") if run else {}
        if st and len(st["x"]) > 1:
            style = ROBOT_STYLES[ri % len(ROBOT_STYLES)] if multi else "-"
            nruns = len(log.robots[name].runs)
            which = (f", run {run.index + 1} of {nruns}"
                     + (f" ({algo_label(run.algorithm())})" if run.algorithm() else "")
                     if nruns > 1 else "")
            colour = ROBOT_COLOURS[ri % len(ROBOT_COLOURS)] if multi else DRIVEN_COLOUR
            (ln,) = ax.plot(st["x"], st["y"], style, color=colour, lw=1.2 if multi else 1.0,
                            alpha=0.9, label="driven x, y (STATE)" + (f" {name}" if multi else "")
                            + which, zorder=4)
            handles.append(ln)
            if multi:
                # where each robot stopped (a robot may stop short of a shared goal)
                (end,) = ax.plot(st["x"][-1], st["y"][-1], "X", color=colour, ms=8, mec="black",
                                 mew=0.6, zorder=6, label=f"final position {name}")
                handles.append(end)
    starts, goals = [], []
    for name in names:
        rl = log.robots[name]
        paths = rl.msgs("PATH")
        st = rl.arrays("STATE")
        if paths:
            px, py = path_points(paths[-1])
            if len(px):
                starts.append((name, px[0], py[0]))
                goals.append((px[-1], py[-1]))
        elif st:
            starts.append((name, st["x"][0], st["y"][0]))
    for name, sx, sy in starts:
        ax.plot(sx, sy, "s", ms=11, mfc="yellow", mec="black", mew=1.0, zorder=5)
        if multi:
            ax.annotate(name, (sx, sy), xytext=(8, -12), textcoords="offset points", fontsize=9)
    for gx, gy in {(round(float(a), 6), round(float(b), 6)) for a, b in goals}:
        ax.plot(gx, gy, "*", ms=17, mfc="yellow", mec="black", mew=1.0, zorder=5)
    if starts:
        handles.append(Line2D([], [], ls="", marker="s", ms=9, mfc="yellow", mec="black",
                              label="start"))
    if goals:
        handles.append(Line2D([], [], ls="", marker="*", ms=13, mfc="yellow", mec="black",
                              label="goal"))
    if grid is not None:
        handles.append(Line2D([], [], ls="", marker="s", ms=9, mfc="0.2", mec="0.2",
                              label=f"obstacle ({grid.resolution:g} m cells)"))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, color="0.8", lw=0.5, zorder=1)
    ax.set_axisbelow(True)
    if grid is not None:
        where = f"map {map_name}: {w:.2f} m x {h:.2f} m, drawn to scale"
    else:
        where = "no map given (--map): obstacles not drawn"
    failed = [r for rl in log.robots.values() for r in rl.runs if r.count("PATH") == 0]
    extra = f"; {len(failed)} run(s) without a PATH (planning failed)" if failed else ""
    what = "planned paths" + (" of the robots" if multi else "")
    ax.set_title(f"{fig_no} {what} and driven trajectory\n{where}{extra}", fontsize=10)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0,
              fontsize=8, frameon=False)
    return fig


def plot_convergence(log: amrlog.AmrLog, fig_no: str, multi: bool) -> plt.Figure | None:
    """Fig. 6(b) / 19(b, c): best cost per iteration, one panel per robot."""
    names = [n for n in log.robot_names()
             if any(r.count("CONVERGENCE") for r in log.robots[n].runs)]
    if not names:
        return None
    fig, axes = plt.subplots(len(names), 1, figsize=(8.5, 3.6 * len(names)), squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        all_costs: list[float] = []
        seen: set[tuple[str, int]] = set()
        for run in log.robots[name].runs:
            paths = run.msgs("PATH")
            for algo, its, costs in convergence_curves(run):
                all_costs += list(costs)
                label = f"{algo_label(algo)}: final {costs[-1]:.3f} m"
                ax.plot(its, costs, "-", color=algo_colour(algo), lw=1.5, drawstyle="steps-post",
                        label=label)
                bests = [p for p in paths if str(p.algorithm) == algo]
                if bests:
                    bi = int(bests[-1].best_iteration)
                    k = np.searchsorted(its, bi)
                    if 0 < bi and k < len(its) and (algo, bi) not in seen:
                        seen.add((algo, bi))
                        ax.plot(its[k], costs[k], "o", color=algo_colour(algo), ms=5, mec="black",
                                mew=0.6)
        ax.set_xlabel("iteration")
        pos = np.asarray([c for c in all_costs if c > 0])
        if pos.size and pos.max() / pos.min() > 4.0:
            ax.set_yscale("log")
            ax.yaxis.set_major_formatter(FormatStrFormatter("%g"))
            ax.yaxis.set_minor_formatter(FormatStrFormatter("%g"))
            ax.tick_params(axis="y", which="minor", labelsize=7)
            ax.set_ylabel("best cost (m), log scale")
        else:
            ax.set_ylabel("best cost (m)")
        ax.grid(True, color="0.85", lw=0.5)
        sub = f" - {robot_label(name, log.robot_names())}" if multi else ""
        ax.set_title(f"best cost per iteration (path length + penalty){sub}", fontsize=10)
        h, _l = ax.get_legend_handles_labels()
        h.append(Line2D([], [], ls="", marker="o", ms=5, mfc="white", mec="black",
                        label="best iteration (PATH)"))
        ax.legend(handles=h, fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                  borderaxespad=0, frameon=False)
    fig.suptitle(f"{fig_no} Best cost function per iteration (CONVERGENCE)", fontsize=11)
    fig.tight_layout()
    return fig


@dataclass
class Quantity:
    """One WHEEL_CMD field to plot."""

    field: str
    label: str      # legend / panel name, mathtext allowed
    unit: str       # y label; "shared|panel": the first part when both share one axes
    limit: str = "" # the key of its limit in the run summary's "limits" (--summary)


#: Limits drawn as lines: key of the summary's "limits" -> the values (one per distinct value
#: among the robots), and the dotted ones (the motors' limit, above the reference's).
Limits = dict[str, list[float]]


def read_limits(path: str) -> Limits:
    """The "limits" of an amr_sim run summary (one robot, or each robot of a scenario)."""
    with open(path, encoding="utf-8") as f:
        summary = json.load(f)
    if not isinstance(summary, dict):
        raise ValueError(f"{path}: not a JSON object")
    robots = summary.get("robots", [summary])
    out: Limits = {}
    for i, r in enumerate(robots if isinstance(robots, list) else []):
        lim = r.get("limits") if isinstance(r, dict) else None
        if not isinstance(lim, dict):
            where = f"robots[{i}].limits" if "robots" in summary else "limits"
            raise ValueError(f"{path}: field '{where}' is missing (a summary of amr_sim run?)")
        for k, v in lim.items():
            if isinstance(v, (int, float)) and v not in out.setdefault(k, []):
                out[k].append(float(v))
    return out


def draw_limits(ax: plt.Axes, limits: Limits | None, keys: Sequence[str]) -> None:
    """Each limit of keys as a pair of horizontal lines at +-value (the motors' wheel limit
    dotted, the others dashed), labelled once."""
    for key in keys:
        for v in (limits or {}).get(key, []):
            ls = ":" if key == "wheel_hw_max" else "--"
            ax.axhline(v, color="0.35", ls=ls, lw=0.9, label=f"limit {key} \u00b1{v:.3g}")
            ax.axhline(-v, color="0.35", ls=ls, lw=0.9)


def limit_keys(q: Quantity) -> list[str]:
    """The limits drawn on q's axes: its own, and the motors' with the wheel speeds."""
    return [q.limit, "wheel_hw_max"] if q.limit == "wheel_max" else [q.limit] if q.limit else []


def _series(run: amrlog.Run, field: str, t0: float) -> tuple[np.ndarray, np.ndarray]:
    """(time in s, values) of a WHEEL_CMD field; the last command is held for one more period."""
    a = run.arrays("WHEEL_CMD")
    t = (a["utime"] - t0) / 1e6
    y = a[field]
    if len(t) > 1:
        dt = float(np.median(np.diff(t)))
        t = np.append(t, t[-1] + dt)
        y = np.append(y, y[-1])
    return t, y


def _legend_right(ax: plt.Axes) -> None:
    """A legend outside the axes, right of it (never on the data)."""
    ax.legend(fontsize=9, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0,
              frameon=False)


def plot_pair(sel: dict[str, amrlog.Run], names: Sequence[str], qa: Quantity, qb: Quantity,
              title: str, same_axes_single: bool, multi: bool,
              limits: Limits | None = None) -> plt.Figure | None:
    """Two WHEEL_CMD quantities vs time: one axes (same unit, one robot) or two panels; the
    limits of the quantities as lines (--summary)."""
    runs = {n: sel[n] for n in names if n in sel and sel[n].count("WHEEL_CMD")}
    if not runs:
        return None
    t0 = time_axis(runs, "WHEEL_CMD")
    all_names = list(names)
    if same_axes_single and not multi:
        fig, ax = plt.subplots(figsize=(8.5, 4.2))
        (name, run), = runs.items()
        for q, col, ls in ((qa, "tab:blue", "-"), (qb, "tab:red", "--")):
            t, y = _series(run, q.field, t0)
            ax.plot(t, y, ls, color=col, lw=1.5, drawstyle="steps-post", label=q.label)
        draw_limits(ax, limits, limit_keys(qa))
        ax.set_xlabel("time (s)")
        ax.set_ylabel(f"{qa.unit.split('|')[0]}")
        ax.grid(True, color="0.85", lw=0.5)
        _legend_right(ax)
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_title(title, fontsize=11)
        fig.tight_layout()
        return fig
    fig, axes = plt.subplots(2, 1, figsize=(8.5, 6.4), sharex=True)
    for ax, q in zip(axes, (qa, qb)):
        for name, run in runs.items():
            i = all_names.index(name)
            t, y = _series(run, q.field, t0)
            lab = robot_label(name, all_names) if multi else q.label
            ax.plot(t, y, ROBOT_STYLES[i % len(ROBOT_STYLES)] if multi else "-",
                    color=ROBOT_COLOURS[i % len(ROBOT_COLOURS)] if multi else "tab:blue",
                    lw=1.5, drawstyle="steps-post", label=lab)
        draw_limits(ax, limits, limit_keys(q))
        ax.set_ylabel(q.unit.split("|")[-1])
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.grid(True, color="0.85", lw=0.5)
        ax.set_title(q.label, fontsize=10)
        if multi or limits:
            _legend_right(ax)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig


def run_title_suffix(log: amrlog.AmrLog, sel: dict[str, amrlog.Run]) -> str:
    """' - AMR0 run k of n (algo)' when a robot's log holds several runs."""
    parts: list[str] = []
    for name, run in sel.items():
        n = len(log.robots[name].runs)
        if n > 1:
            algo = run.algorithm()
            parts.append(f"{name} run {run.index + 1} of {n}" + (f" ({algo_label(algo)})" if algo else ""))
    return (" - " + ", ".join(parts)) if parts else ""


def merge_logs(logs: Sequence[amrlog.AmrLog]) -> amrlog.AmrLog:
    """Several logs as one: each robot's channels and runs in the order of the logs."""
    out = amrlog.AmrLog(path=" + ".join(lg.path for lg in logs))
    for lg in logs:
        out.channel_counts.update(lg.channel_counts)
        out.undecoded.update(lg.undecoded)
        out.records += lg.records
        for ch, t in lg.channel_types.items():
            out.channel_types.setdefault(ch, t)
        for name, rl in lg.robots.items():
            dst = out.robots.setdefault(name, amrlog.RobotLog(name=name))
            for topic, recs in rl.channels.items():
                dst.channels.setdefault(topic, []).extend(recs)
            for run in rl.runs:
                run.index = len(dst.runs)
                dst.runs.append(run)
    return out


def read_bench(paths: Sequence[str]) -> dict[str, dict[str, list[float | None]]]:
    """Bench CSV rows: problem -> algorithm -> length per run (None: not solved)."""
    import csv  # noqa: PLC0415 - only for --bench
    out: dict[str, dict[str, list[float | None]]] = {}
    for path in paths:
        with open(path, newline="", encoding="utf-8") as f:
            for r in csv.DictReader(f):
                runs = out.setdefault(r["problem"], {}).setdefault(r["algorithm"], [])
                runs.append(float(r["length"]) if r.get("solved") == "1" else None)
    return out


def plot_bench(bench: dict[str, dict[str, list[float | None]]]) -> plt.Figure:
    """Per problem, each algorithm's solved lengths (dots), their median (bar), success counts."""
    fig, axes = plt.subplots(1, len(bench), figsize=(4.8 * len(bench), 4.2), squeeze=False)
    for ax, (prob, algos) in zip(axes[0], bench.items()):
        for i, (algo, runs) in enumerate(algos.items()):
            ok = [v for v in runs if v is not None]
            if ok:
                jitter = np.linspace(-0.18, 0.18, len(ok)) if len(ok) > 1 else [0.0]
                ax.plot(i + np.asarray(jitter), ok, "o", ms=3, alpha=0.7, color=algo_colour(algo))
                ax.plot([i - 0.3, i + 0.3], [np.median(ok)] * 2, "-", lw=2, color=algo_colour(algo))
            ax.annotate(f"{len(ok)}/{len(runs)}", (i, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(0, -10), textcoords="offset points", ha="center", fontsize=8)
        ax.set_xticks(range(len(algos)), [algo_label(a) for a in algos], rotation=30, fontsize=8)
        ax.set_ylabel("length of solved runs (m)")
        ax.set_title(f"{prob}: length per run (top: solved / runs)", fontsize=10)
        ax.grid(True, color="0.85", lw=0.5)
    fig.tight_layout()
    return fig


def make_figures(log: amrlog.AmrLog, out_dir: str, grid: Any, map_name: str | None, run: int | None,
                 dpi: int, limits: Limits | None = None) -> tuple[list[str], list[str]]:
    """Write every figure the log supports, the limits (if any) as lines on Figs. 7-10 / 20-23;
    returns (files written, notes on skipped figures)."""
    names = log.robot_names()
    multi = len(names) > 1
    fn = MULTI if multi else SINGLE
    sel = select_runs(log, run)
    written: list[str] = []
    notes: list[str] = []
    suffix = run_title_suffix(log, sel)

    fig = plot_paths(log, sel, grid, map_name, fn.path[1], multi)
    save(fig, out_dir, fn.path[0], written, dpi)

    fig = plot_convergence(log, fn.conv[1], multi)
    if fig is None:
        notes.append(f"{fn.conv[0]}: skipped, no CONVERGENCE messages")
    else:
        save(fig, out_dir, fn.conv[0], written, dpi)

    who = "for the two mobile robots" if len(names) == 2 else ("for the robots" if multi else "")
    specs = [
        (fn.wheels, Quantity("v_r", r"right wheel $v_r$", "wheel speed (m/s)|$v_r$ (m/s)",
                               "wheel_max"),
         Quantity("v_l", r"left wheel $v_l$", "wheel speed (m/s)|$v_l$ (m/s)", "wheel_max"),
         f"linear velocities of the right and left wheels {who}", True,
         "v_r, v_l = V \u00b1 \u03c9L/2"),
        (fn.platform, Quantity("v", r"linear velocity $V$ (Eq. 23)", "$V$ (m/s)", "v_max"),
         Quantity("w", r"angular velocity $\omega$ (Eq. 24)", r"$\omega$ (rad/s)", "w_max"),
         f"linear and angular velocities of the platform {who}", False, "v, w; Eqs. 23-24"),
        (fn.force, Quantity("force", r"linear force $F$ (Eq. 27)", "$F$ (N)", "force_max"),
         Quantity("torque", r"angular torque $\tau_a$ (Eq. 28)", r"$\tau_a$ (N m)",
                  "torque_max"),
         f"linear force and angular torque of the platform {who}", False,
         "force, torque; Eqs. 27-28"),
        (fn.torques, Quantity("tau_r", r"right wheel $\tau_R$ (Eq. 29)",
                              r"wheel torque (N m)|$\tau_R$ (N m)", "wheel_torque_max"),
         Quantity("tau_l", r"left wheel $\tau_L$ (Eq. 30)", r"wheel torque (N m)|$\tau_L$ (N m)",
                  "wheel_torque_max"),
         f"right and left wheel torque control actions {who}", True,
         "tau_r, tau_l; Eqs. 29-30"),
    ]
    for (fname, fno), qa, qb, what, same, eqs in specs:
        title = f"{fno} The {what.strip()}\n(WHEEL_CMD {eqs}){suffix}"
        fig = plot_pair(sel, names, qa, qb, title, same, multi, limits)
        if fig is None:
            notes.append(f"{fname}: skipped, no WHEEL_CMD messages in the selected run")
            continue
        save(fig, out_dir, fname, written, dpi)
    return written, notes


def main(argv: Sequence[str] | None = None) -> int:
    """CLI: write the figures of a log as PNG files and print their paths."""
    ap = argparse.ArgumentParser(
        description="Plot the paper's figures from an AMR LCM log: path on the map and best "
                    "cost per iteration (Fig. 6), wheel speeds (Fig. 7), platform V and omega "
                    "(Fig. 8), F and tau_a (Fig. 9), wheel torques (Fig. 10); for two or more "
                    "robots (channel prefixes AMR0/, AMR1/, ...) Figs. 19-23 with one line per "
                    "robot. Prints the files written.",
        epilog="Time series use simulated time (msg.utime). Paths and cost curves come from "
               "every run in the log, time series and the driven trajectory from --run.")
    ap.add_argument("log", nargs="*", help="LCM log files (amr_sim run --log, or "
                    "lcm-logger); several are drawn together")
    ap.add_argument("--bench", action="append", default=[], metavar="CSV",
                    help="an amr_sim bench --csv file: bench_lengths.png (repeatable)")
    ap.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    ap.add_argument("--map", metavar="YAML", default=None,
                    help="ROS map_server YAML to draw under the paths (without it the path "
                         "figure has no obstacles and says so in its title)")
    ap.add_argument("--run", type=int, default=None, metavar="N",
                    help="which run of each robot the time series and the driven trajectory "
                         "show when a log holds several: 0-based, negative counts from the end "
                         "(default: the last run that drove, i.e. has WHEEL_CMD)")
    ap.add_argument("--dpi", type=int, default=150, help="resolution of the PNGs (default 150)")
    ap.add_argument("--summary", metavar="JSON", default=None,
                    help="the run's summary (amr_sim run > RUN.json): its \"limits\" drawn as "
                         "dashed lines at +-value on Figs. 7-10 / 20-23 (wheel_max, and the "
                         "motors' wheel_hw_max dotted; v_max, w_max; force_max, torque_max; "
                         "wheel_torque_max)")
    amrlog.add_lcmtypes_argument(ap)
    args = ap.parse_args(argv)
    if not args.log and not args.bench:
        ap.error("give a log, or --bench CSV")
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as exc:
        print(f"{PROG}: error: --out: cannot create '{args.out}': {exc.strerror}", file=sys.stderr)
        return 1
    limits = None
    if args.summary:
        try:
            limits = read_limits(args.summary)
        except (OSError, ValueError) as exc:  # JSONDecodeError is a ValueError
            print(f"{PROG}: error: --summary: {exc}", file=sys.stderr)
            return 1
    written: list[str] = []
    if args.bench:
        try:
            bench = read_bench(args.bench)
        except (OSError, KeyError, ValueError) as exc:
            print(f"{PROG}: error: --bench: {exc}", file=sys.stderr)
            return 1
        if not bench:
            print(f"{PROG}: error: --bench: no rows", file=sys.stderr)
            return 1
        save(plot_bench(bench), args.out, "bench_lengths.png", written, args.dpi)
    if not args.log:
        for path in written:
            print(path)
        return 0
    try:
        log = merge_logs([amrlog.load(p, args.lcmtypes) for p in args.log])
    except amrlog.AmrLogError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 1
    amrlog.warn_undecoded(log, PROG)
    if not log.robots:
        print(f"{PROG}: error: {' '.join(args.log)}: no amr_msgs messages in the log",
              file=sys.stderr)
        return 1
    grid = None
    if args.map:
        try:
            grid = load_grid(args.map)
        except Exception as exc:  # noqa: BLE001 - OSError, ValueError, YAMLError: one line
            print(f"{PROG}: error: --map: {exc}", file=sys.stderr)
            return 1
    files, notes = make_figures(log, args.out, grid,
                                os.path.basename(args.map) if args.map else None,
                                args.run, args.dpi, limits)
    written += files
    for n in notes:
        print(f"{PROG}: {n}", file=sys.stderr)
    for path in written:
        print(path)
    return 0 if written else 1


if __name__ == "__main__":
    sys.exit(main())
