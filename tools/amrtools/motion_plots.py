"""The figures of the motion report (amrtools.motion_report): img/motion_*.png beside it,
written and linked as the other reports do (amrtools.report_plots)."""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from amrtools import motion_dynamics as md, report_plots


def plot_case_profile(rows: Sequence[dict[str, Any]], out: str) -> str:
    """Case A's reference at 1 kHz: v, w, dw/dt and the wheel torques, with their limits."""
    r = next((x for x in rows if x["ref"].get("profile") is not None), None)
    if r is None:
        return ""
    p, lim = r["ref"]["profile"], md.Limits(**r["limits"])
    fig, ax = report_plots.new_figure(9.0, 7.0, 4, 1, sharex=True)
    t = p["t"]
    panels = [("v (m/s)", [("v", p["v"]), ("v_r", p["v_r"]), ("v_l", p["v_l"])],
               [lim.v_max, lim.wheel_max]),
              ("w (rad/s)", [("w", p["w"])], [lim.w_max]),
              ("dw/dt (rad/s^2)", [("dw/dt", p["acc_ang"])], [lim.alpha_max]),
              ("wheel torque (N m)", [("tau_R", p["tau_r"]), ("tau_L", p["tau_l"])],
               [lim.wheel_torque] if lim.wheel_torque else [])]
    for a, (name, series, caps) in zip(ax, panels):
        for i, (lab, y) in enumerate(series):
            a.plot(t, y, lw=0.8, label=lab, color=report_plots.OTHER_COLOURS[i])
        for c in caps:
            a.axhline(c, color="tab:red", lw=0.7, ls="--")
            a.axhline(-c, color="tab:red", lw=0.7, ls="--")
        a.set_ylabel(name)
        a.legend(loc="upper right", fontsize=7)
        if name.startswith("dw") or name.startswith("wheel"):
            a.set_yscale("symlog", linthresh=max(caps) if caps else 1.0)
    ax[-1].set_xlabel("trajectory time (s)")
    fig.suptitle("Case A: the reference at 1 kHz against the limits (dashed); symlog where "
                 "the curvature jumps")
    return report_plots.save(fig, out, "case_a_reference",
                             "Case A's reference at 1 kHz: speeds, turn rate, angular "
                             "acceleration and wheel torques against their limits")


def plot_ratios(rows: Sequence[dict[str, Any]], out: str, target: float) -> str:
    """Our duration over TOPP-RA's, under every limit and under the generator's own, for every
    robot of every case (empirical CDF)."""
    fig, ax = report_plots.new_figure(7.0, 3.6)
    for i, (key, lab) in enumerate((("ratio", "TOPP-RA under every limit"),
                                    ("ratio_kin", "TOPP-RA under the generator's limits"))):
        vals = [float(r[key]) for r in rows if np.isfinite(r[key])]
        xs, ys = report_plots.ecdf(vals)
        ax.step(xs, ys, where="post", label=f"ours / {lab}", color=report_plots.OTHER_COLOURS[i])
    ax.axvline(target, color="tab:red", ls="--", lw=0.8, label=f"target <= {target:g}")
    ax.axvline(1.0, color="black", lw=0.5)
    ax.set_xlabel("reference duration / TOPP-RA's time-optimal duration")
    ax.set_ylabel("fraction of runs")
    ax.legend(fontsize=8)
    return report_plots.save(fig, out, "ratio", "Ours over TOPP-RA's duration, every case")


def plot_violations(rows: Sequence[dict[str, Any]], out: str) -> str:
    """Runs with any sample (1 kHz) or period beyond each limit."""
    fig, ax = report_plots.new_figure(8.0, 3.4)
    x = np.arange(len(md.CHECKS))
    for i, (key, lab) in enumerate((("ref", "reference at 1 kHz"),
                                    ("period", "commands per control period"))):
        n = [sum(1 for r in rows if r[key]["per"].get(c, 0) > 0) for c in md.CHECKS]
        ax.bar(x + (i - 0.5) * 0.4, n, 0.4, label=lab, color=report_plots.OTHER_COLOURS[i])
    ax.set_xticks(x, [c.replace("_", "\n") for c in md.CHECKS], fontsize=8)
    ax.set_ylabel(f"runs with a violation (of {len(rows)})")
    ax.legend(fontsize=8)
    return report_plots.save(fig, out, "violations", "Runs beyond each limit")
