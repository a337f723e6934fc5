"""Robustness of `amr_sim run` under plant faults (docs/reports/robustness.md).

At the default settings (no --tracker-gain: gain 1, deadbeat), for each fault (none, slip 0.1, noise 0.01 and 0.02 m, drop 0.2, delay 1,
2 and 5, saturate 0.35 m/s), then for ablations (the delay not compensated,
the noise not filtered) and combinations of faults, Case A is driven with
--fault-seed 1..N (the planner seed stays 1, so every run drives the same
plan and only the fault streams vary). The firmware is told what a
commissioned robot knows: its actuation delay (amr_sim's default
--actuation-delay is the injected one) and its pose sensor's noise (the
default --pose-filter is the Kalman weight of that noise). A run
counts as arrived when the true final error is within --tolerance (0.10 m).
Collisions are checked twice: the simulator's own `driven_collision_free`,
and independently the true driven path (AMR0/TRUTH, read from the run's LCM
log with the lcm bindings via amrlog) checked with refpath.check_path at
the clearance. The faults alone and the pairs with a lost command are then
driven again at --tracker-gain 0.5 (extra rows). Writes Markdown tables and, beside the
report, img/robustness_faults.png (each row's worst final error and cross-track).

Run: make robustness (or .venv/bin/python -m amrtools.robustness, or amr-robustness)
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
from dataclasses import dataclass, field
from typing import Sequence

from matplotlib.patches import Patch

from amrtools import amrlog, amrmap, refpath, report_plots, sim
from amrtools.paths import REPO as ROOT, REPORTS, write_output

# (row name, --fault specs, other amr_sim run arguments)
Case = tuple[str, list[str], list[str]]
FAULTS: list[Case] = [
    ("none", [], []),
    ("slip 0.1", ["slip=0.1"], []),
    ("noise 0.01 m", ["noise=0.01"], []),
    ("noise 0.02 m", ["noise=0.02"], []),
    ("drop 0.2", ["drop=0.2"], []),
    ("delay 1", ["delay=1"], []),
    ("delay 2", ["delay=2"], []),
    ("delay 5", ["delay=5"], []),
    ("saturate 0.35", ["saturate=0.35"], []),
]
# What the compensation buys (the same faults, the firmware not told), and
# faults together.
MORE: list[Case] = [
    ("delay 1, not compensated", ["delay=1"], ["--actuation-delay", "0"]),
    ("delay 2, not compensated", ["delay=2"], ["--actuation-delay", "0"]),
    ("noise 0.01 m, not filtered", ["noise=0.01"], ["--pose-filter", "1"]),
    ("noise 0.01 m + delay 2", ["noise=0.01", "delay=2"], []),
    ("slip 0.1 + delay 2", ["slip=0.1", "delay=2"], []),
    ("noise 0.01 m + slip 0.1", ["noise=0.01", "slip=0.1"], []),
    ("drop 0.2 + delay 1", ["drop=0.2", "delay=1"], []),
    ("drop 0.2 + noise 0.01 m", ["drop=0.2", "noise=0.01"], []),
    ("drop 0.2 + noise 0.01 m, no odometry", ["drop=0.2", "noise=0.01"], ["--odometry", "off"]),
    ("drop 0.2 + delay 2", ["drop=0.2", "delay=2"], []),
    ("drop 0.2 + delay 5", ["drop=0.2", "delay=5"], []),
    ("saturate 0.35 + delay 2", ["saturate=0.35", "delay=2"], []),
    ("saturate 0.35 + delay 2, limit not told", ["saturate=0.35", "delay=2"],
     ["--motor-limit", "1"]),
    ("saturate 0.35 + noise 0.01 m", ["saturate=0.35", "noise=0.01"], []),
]
# Extra rows: the faults alone and the pairs with a lost command at another
# tracker gain than the default.
OTHER_GAINS = [0.5]
DROP_PAIRS = ["drop 0.2 + delay 1", "drop 0.2 + noise 0.01 m", "drop 0.2 + delay 2",
              "drop 0.2 + delay 5"]


def at_gain(g: float) -> list[Case]:
    pairs = [c for c in MORE if c[0] in DROP_PAIRS]
    return [(f"{name}, gain {g:g}", specs, [*extra, "--tracker-gain", f"{g:g}"])
            for name, specs, extra in FAULTS + pairs]


# Why a row does not arrive cleanly (docs/reports/robustness.md).
WHY: dict[str, str] = {
    "delay 1, not compensated": "the deadbeat loop e' = e - g e_prev under one period of delay "
    "oscillates; the robot drifts, replans and faults after 10 replans (expected: this row is "
    "the problem the predictor solves)",
    "delay 2, not compensated": "as above, with two periods",
    "noise 0.01 m, not filtered": "the tracker chases the raw noise; where the reference "
    "waits for the robot (hold) the chord to it is a few cm long and its direction is mostly "
    "noise, so the robot turns towards noise and leaves the path",
    "drop 0.2 + delay 5": "a lost command is only seen d + 1 = 6 periods after it was sent, "
    "and the 5 commands then in flight were computed for a robot that drove it; the slowed "
    "reference and the brake (see Lost commands below) kept seeds 1..100 clear: a regression",
    "drop 0.2 + delay 5, gain 0.5": "a lost command is only seen d + 1 = 6 periods after it "
    "was sent. At the default gain the slowed reference and the brake (see Lost commands "
    "below) keep every run clear; at gain 0.5 the corrections are larger until the lossy "
    "mode lowers the gain, and one run still breaks the clearance: not fixed",
    "drop 0.2 + delay 2, gain 0.5": "as drop 0.2 + delay 5 with two periods in flight; at "
    "the default gain the lossy mode (gain 0.3 and the heading bound) arrives clean",
    "drop 0.2 + noise 0.01 m, no odometry": "the filter's prior assumes the command was "
    "driven; after a lost command the estimate runs ahead of the robot and the filter "
    "(weight 0.39) takes several periods to pull it back (expected: the row odometry fixes)",
    "saturate 0.35 + delay 2, limit not told": "the motors deliver less than commanded "
    "(0.35 of the trajectory's 0.6 m/s wheel speed) and, in turns, a different curvature; "
    "the predictor integrates the commanded speeds over the two periods in flight and is "
    "wrong by up to 0.1 m. The encoders show the clipping, so the tracker runs in its lossy "
    "mode and the robot arrives, but its driven path breaks the clearance (expected: this row "
    "is the problem the known limit solves)",
}
CASE_A = ["--map", "maps/case_a.yaml", "--start", "0.75,7.5", "--goal", "4.7,3.0"]
CLEARANCE = 0.15


@dataclass
class Row:
    fault: str
    runs: int = 0
    arrived: int = 0
    max_final_error: float = 0.0
    max_cross_track: float = 0.0
    replans: int = 0
    collisions_sim: int = 0
    collisions_ref: int = 0
    actuation_delay: int = 0
    pose_filter: float = 1.0
    arrival_s: list[float] = field(default_factory=list)  # simulated s, the arrived runs
    failures: list[str] = field(default_factory=list)

    def arrival(self) -> str:
        """Mean / max arrival time of the arrived runs (s), '-' without any."""
        if not self.arrival_s:
            return "-"
        return (f"{sum(self.arrival_s) / len(self.arrival_s):.1f} / "
                f"{max(self.arrival_s):.1f}")


def run_one(amr_sim: str, specs: Sequence[str], extra: Sequence[str], seed: int, log: str) -> dict:
    """One `amr_sim run` on Case A; returns its JSON summary."""
    args = [*CASE_A, "--lcm-url", "none", "--log", log, "--fault-seed", str(seed), *extra]
    for s in specs:
        args += ["--fault", s]
    return sim.run(amr_sim, "run", args, cwd=ROOT).check((0, 2)).json()


def truth_path_clear(log: str, gmap: amrmap.GridMap, clearance: float) -> tuple[bool, float]:
    """Checks the true driven path of a log (AMR0/TRUTH) at the clearance."""
    lg = amrlog.load(log)
    st = lg.robots["AMR0"].arrays("TRUTH")
    pts = list(zip(st["x"].tolist(), st["y"].tolist()))
    # DESIGN.md 2: float rounding may cost up to 1e-5 m
    return refpath.check_path(gmap.occ, gmap.resolution, gmap.origin, clearance - 1e-5, pts)


def evaluate(amr_sim: str, seeds: int, tolerance: float, cases: Sequence[Case]) -> list[Row]:
    gmap = amrmap.load_map(os.path.join(ROOT, "maps/case_a.yaml"))
    rows: list[Row] = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, specs, extra in cases:
            row = Row(fault=name)
            for seed in range(1, seeds + 1):
                log = os.path.join(tmp, f"run_{seed}.lcm")
                d = run_one(amr_sim, specs, extra, seed, log)
                row.actuation_delay = int(d["faults"]["actuation_delay"])
                row.pose_filter = float(d["faults"]["pose_filter"])
                row.runs += 1
                fe = float(d["final_error"])
                ok = d["state"] == "arrived" and fe <= tolerance
                row.arrived += ok
                if ok:
                    row.arrival_s.append(float(d["arrival_s"]))
                row.max_final_error = max(row.max_final_error, fe)
                row.max_cross_track = max(row.max_cross_track, float(d["max_cross_track"]))
                row.replans += int(d["replans"])
                row.collisions_sim += not d["driven_collision_free"]
                clear, _ = truth_path_clear(log, gmap, CLEARANCE)
                row.collisions_ref += not clear
                if not ok:
                    row.failures.append(f"seed {seed}: {d['state']}, final error {fe:.3f} m")
            rows.append(row)
            print(f"{name}: {row.arrived}/{row.runs} arrived", file=sys.stderr)
    return rows


def table(rows: Sequence[Row]) -> list[str]:
    out = [
        "| fault | runs | arrived | max final error (m) | max cross-track (m) | replans "
        "| collisions (sim / ref) | arrival, mean / max (s) | compensated delay "
        "| filter weight |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        out.append(f"| {r.fault} | {r.runs} | {r.arrived} | {r.max_final_error:.4f} | "
                   f"{r.max_cross_track:.4f} | {r.replans} | {r.collisions_sim} / "
                   f"{r.collisions_ref} | {r.arrival()} | {r.actuation_delay} | "
                   f"{r.pose_filter:.3f} |")
    return out


def clean(r: Row) -> bool:
    return r.arrived == r.runs and r.collisions_sim == 0 and r.collisions_ref == 0


DESIGN = """\
## What the firmware does about each fault

- **Delay** (`--fault delay=N`: a wheel command acts N periods after it was
  sent). The tracker predicts, Smith-predictor style, the pose at which the
  coming command will start to act: the estimate of the present pose driven
  through the plant model (Eqs. 3-5) by the N commands it sent that are still
  in flight (`amr_tracker_predict`), and computes the command from that pose.
  On an exact plant without noise the loop is deadbeat again: the robot drives
  the reference exactly, N periods later (`predictor_keeps_deadbeat_under_delay`
  in `tests/test_control.c`, `delay_compensated_arrives_clear` in
  `tests/test_faults.c`). The delay is a property of the drive chain that is
  measured when the robot is commissioned, so it is configuration
  (`actuation_delay` in the mission config, 0 .. `AMR_TRACKER_MAX_DELAY` = 5);
  `amr_sim run` passes the injected delay unless `--actuation-delay` says
  otherwise. It is not estimated on line.
- **Pose noise** (`--fault noise=S`: std S m on x and y, S/L rad on the
  heading). The estimate is a fixed-gain (steady-state Kalman) filter of the
  measurement against the pose predicted from the commands sent: weight
  K = (-l + sqrt(l^2 + 4 l)) / 2, l = (0.005 m / S)^2, i.e. the sensor's
  noise (from its data sheet) against 5 mm per period of model error; 0.39 at
  S = 0.01 m, 1 (no filter) without noise. The unfiltered row shows why: the
  mission lets the reference wait while the robot is 4 cm behind it, and the
  chord to a waiting reference is a few cm long, so its direction is mostly
  noise and the deadbeat turn to it spun the robot off the path (seed 2: 6 cm
  cross-track, through the 3 cm tracking margin into the clearance). The
  tracking margin is not widened and the check is the same.
- **Odometry** (every fault). The port reports in `hal_pose_t` v and w the
  speeds the wheels turned at over the last period (the wheel encoders:
  after drop, delay, the watchdog and saturation, but not the slip on the
  ground, which encoders cannot see). The pose filter's prior is driven by
  them instead of by the command as sent, so a lost command (the motors
  held the previous one or stopped) or a clipped one no longer pulls the
  estimate away from the robot (`odometry_prior_analytic` in
  `tests/test_control.c`; `odometry_keeps_estimate_on_truth_under_drop` in
  `tests/test_faults.c`: with exact poses, filter 0.4 and 20 % of the
  commands lost, the estimate stays within 1e-4 m of the truth with
  odometry and is more than 1 cm off without). The commands still in flight
  are integrated as sent: whether they will arrive is not known yet. A lost
  command is not detected as such; the odometry shows what happened,
  whatever the cause. `--odometry off` switches it off (the ablation row).
- **Saturation** (`--fault saturate=V`). The motors' limit is a data-sheet
  value, so it is configuration (`wheel_hw_max`; `amr_sim run` passes the
  injected V unless `--motor-limit` says otherwise). The tracker keeps its
  commands within it (yaw priority), and the mission builds the reference
  within (1 - `feedback_reserve`) = 0.8 of it (the trajectory's
  `wheel_max` and `v_max` are lowered to 0.28 m/s at V = 0.35), so the
  corrections fit under the limit, the motors never clip and the delay
  predictor stays exact (`saturation_known_keeps_delay_deadbeat` in
  `tests/test_faults.c`: deadbeat under saturation 0.35 + delay 2 arrives
  like the fault-free plant with the same limit, 2 periods later). The
  default limits (0.6 m/s wheels of 1 m/s motors) are unchanged.
- **Lost commands** (`--fault drop=P`: the motors hold the previous
  command for a period, two lost in a row and the watchdog stops them). At
  gain 1 the deadbeat correction of a position error is an impulse: turn to
  the chord, then back. When the turn back is lost the motors repeat the
  turn and the heading error doubles (a lateral error e at chord c: e / c,
  then 2 e / c), the next correction is larger still, and a correction
  towards a waiting reference beside the robot turned it round; under a
  delay the robot drives that error for d periods before the correction can
  act. That is why drop 0.2 collided at gain 1 (with delay 1, 2 or 5 or
  noise 0.01 m: 3, 3, 8 and 4 of 20 runs before this change). The tracker
  now compares, every period, the wheel speeds the encoders measured with
  the command that should have acted (the one sent d + 1 periods ago); a
  disagreement of more than 1 mm/s on a wheel (a lost command, the
  watchdog, or clipping by motors whose limit it was not told) puts it into
  its lossy mode for 50 periods (10 s, re-armed by every further one): the
  gain is at most 0.3 and the heading the command turns to stays within
  0.5 rad of the reference's direction of motion, the distance then being
  the chord's projection on that heading (`lost_command_bounds_heading_and_gain_analytic`
  in `tests/test_control.c`). Without losses nothing changes (gain 1,
  deadbeat: the no-fault, delay, noise and saturation rows are the same bit
  for bit). The loss gain and bound were chosen by measurement (Case A, 20
  seeds, at gain 0.3 / 0.5 with bound 0.3 / 0.5 / none): 0.3 / 0.5 was the
  only one with no collision in drop, drop + delay 1 and 2, drop + noise.
  `--odometry off` switches the watch off too.
  Under an actuation delay (d >= 1) two more rules apply while the lossy
  mode is on, because a loss is then seen only d + 1 periods after the
  command was sent and the d commands in flight were computed for a robot
  that drove it (drop 0.2 + delay 5 broke the clearance in 4 of 20 runs,
  at the corner near (2.25, 5.4), by up to 20 mm, and at the corner near
  (5.2, 4.4) in another): the reference slows down to half its speed
  (time scaling, ramped over 10 periods: at most 0.1 m/s^2 more
  deceleration, `lost_command_slows_reference_ramped_analytic`), which
  shrinks the drift of a loss by about s^2 = 1/4; and when the commands in
  flight, driven from the estimate, would break the clearance, the mission
  brakes (the local brake is not delayed and discards them;
  `amr_tracker_in_flight`, `in_flight_unsafe` in `firmware/src/mission.c`).
  Each alone left collisions on seeds 1..100 (slowdown: 4, brake: 3 in
  drop + delay 5, brake: 2 in drop + delay 2); together none. The cost is
  time: the drop + delay rows arrive in about 40 s instead of 25 s.
  Without a delay nothing changed (drop, drop + noise).
  An uncompensated delay also shows up as disagreement, which is why the
  "delay 1, not compensated" row arrives (gain 0.3 is stable under one
  period of delay), with drift replans on the way. Two periods uncompensated
  drift off the reference faster than the replans bring the robot back: it
  gives up after max_replans (10) and faults, at rest and without a
  collision (before issue 15 it arrived after 9; the smooth reference's
  corners differ). A robot must be told its delay (--actuation-delay).
- **Slip**: not modelled by the firmware (the encoders cannot see it); the
  feedback, the hold of the reference and the replan absorb it.
- **A replan that starts inside the clearance** is still refused (the mission
  faults). Backing out first is what a robotics engineer would expect from a
  robot that only grazed the clearance zone, but with the compensation no run
  in these tables replans from there, and a back-out path breaks the
  clearance contract of DESIGN.md section 2 on its first segment, which the
  trajectory builder and the driven-path check would then have to allow; left
  for a later issue.
"""


SECTION_COLOURS = ("tab:blue", "tab:orange", "tab:gray")


def plot(sections: Sequence[tuple[str, Sequence[Row]]], out: str) -> str:
    """Every row's max final error and max cross-track (mm), one bar each, the sections in
    their own colour; a row with a collision (sim or ref) is drawn red and says how many, a
    row where not every run arrived is hatched. Writes img/robustness_faults.png beside OUT;
    returns its Markdown image line ('' for stdout)."""
    names: list[str] = []
    cols: list[str] = []
    rows: list[Row] = []
    for (_, rs), c in zip(sections, SECTION_COLOURS):
        for r in rs:
            names.append(r.fault)
            cols.append(c)
            rows.append(r)
    n = len(rows)
    fig, axes = report_plots.new_figure(7.5, 1.2 + 0.16 * max(n, 1), 1, 2, sharey=True)
    y = list(range(n))
    bad = [r.collisions_sim + r.collisions_ref > 0 for r in rows]
    for ax, key, label in ((axes[0], "max_final_error", "max final error (mm)"),
                           (axes[1], "max_cross_track", "max cross-track (mm)")):
        vals = [1e3 * getattr(r, key) for r in rows]
        # a run that did not arrive may end metres away: the axis is the arrived rows'
        # (at least 1 mm), a longer bar is cut there and says its length
        fits = [v for v, r in zip(vals, rows) if r.arrived == r.runs]
        top = 1.15 * max(max(fits, default=1.0), 1.0)
        shown = [min(v, top) for v in vals]
        ax.barh(y, shown, color=["tab:red" if b else c for b, c in zip(bad, cols)], height=0.7)
        for i, r in enumerate(rows):
            note = []
            if r.arrived < r.runs:
                ax.barh(i, shown[i], color="none", edgecolor="k", hatch="////", height=0.7, lw=0)
                note.append(f"{r.runs - r.arrived} not arrived")
            if vals[i] > top:
                note.append(f"{vals[i]:.0f} mm")
            if bad[i]:
                note.append(f"{max(r.collisions_sim, r.collisions_ref)} colliding")
            if note:
                ax.text(min(shown[i], 0.3 * top), i, " " + ", ".join(note), va="center",
                        fontsize=7, color="k", bbox={"fc": "white", "ec": "none", "pad": 0.5})
        ax.set_xlim(0, top)
        ax.set_xlabel(label)
        ax.grid(axis="y", visible=False)
    axes[0].set_yticks(y, names, fontsize=7)
    axes[0].set_ylim(n - 0.5, -0.5)
    handles = [Patch(color=c, label=t) for (t, _), c in zip(sections, SECTION_COLOURS)]
    handles.append(Patch(color="tab:red", label="a run broke the clearance"))
    fig.legend(handles=handles, loc="outside lower center", ncols=2, fontsize=7)
    fig.suptitle("Case A under plant faults: worst run of each row")
    return report_plots.save(fig, out, "faults", "max final error and cross-track per fault row")


def markdown(rows: Sequence[Row], more: Sequence[Row], seeds: int, tolerance: float,
             command: str, gains: Sequence[Row] = (), image: str = "") -> str:
    out = [
        "# Robustness under plant faults",
        "",
        "Generated by `tools/amrtools/robustness.py`; regenerate with:",
        "",
        "```sh",
        command,
        "```",
        "",
        f"Case A (`maps/case_a.yaml`, (0.75, 7.5) to (4.7, 3.0), clearance {CLEARANCE} m), "
        f"default planner with planner seed 1 (fixed), `--fault-seed 1..{seeds}`, "
        "the default settings (tracker gain 1, deadbeat: exact without noise; lost commands "
        "seen through the odometry switch the tracker to its lossy mode, see below; other "
        "gains are extra rows at the end). "
        f"Arrived: the mission reached ARRIVED and the true final error is at most "
        f"{tolerance:.2f} m. Collisions: runs whose true driven path breaks the clearance, "
        "by `driven_collision_free` (sim) / by `refpath.check_path` on the AMR0/TRUTH "
        "poses of the run's LCM log (ref). Replans: total over the runs. Arrival: the "
        "simulated time from the start to ARRIVED (`arrival_s`), over the arrived runs. "
        "Compensated delay "
        "and filter weight: what the firmware was told (`--actuation-delay`, "
        "`--pose-filter`; by default the injected delay and the Kalman weight of the "
        "injected noise, see below).",
        "",
        *([image, "", "The worst run of every row below (a red bar: a run broke the clearance; "
           "hatched: not every run arrived).", ""] if image else []),
        "## Each fault alone",
        "",
        *table(rows),
        "",
        "## Without the compensation, and faults together",
        "",
        *table(more),
    ]
    if gains:
        out += ["", "## At another tracker gain (extra rows)", "",
                "The faults alone and the pairs with a lost command at `--tracker-gain "
                + ", ".join(f"{g:g}" for g in OTHER_GAINS) + "` (the gain this report "
                "was measured at before; once a lost command is seen, the lossy mode lowers "
                "it to 0.3 there too).", "", *table(gains)]
    bad = [r for r in list(rows) + list(more) + list(gains) if not clean(r)]
    if bad:
        out += ["", "### Why these rows do not arrive cleanly", ""]
        for r in bad:
            why = WHY.get(r.fault, "not explained: a regression")
            runs = "; ".join(r.failures[:3]) + (f"; ... ({len(r.failures)} in all)"
                                                if len(r.failures) > 3 else "")
            out.append(f"- **{r.fault}** ({r.arrived}/{r.runs} arrived, "
                       f"{r.collisions_sim} colliding): {why}."
                       + (f" Not arrived: {runs}." if runs else ""))
    out += ["", DESIGN]
    return "\n".join(out).rstrip("\n") + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sim.add_argument(ap, "--sim")
    ap.add_argument("--seeds", type=int, default=20, help="fault seeds 1..N (default 20)")
    ap.add_argument("--tolerance", type=float, default=0.10, help="arrival tolerance, m")
    ap.add_argument("--out", default=os.path.join(REPORTS, "robustness.md"),
                    help="Markdown file to write ('-' for stdout)")
    a = ap.parse_args(argv)
    if a.seeds < 1:
        ap.error("--seeds: must be >= 1")
    try:
        amr_sim = sim.require(sim.locate(a.amr_sim))
        rows = evaluate(amr_sim, a.seeds, a.tolerance, FAULTS)
        more = evaluate(amr_sim, a.seeds, a.tolerance, MORE)
        gains = evaluate(amr_sim, a.seeds, a.tolerance,
                         [c for g in OTHER_GAINS for c in at_gain(g)])
    except sim.SimError as e:
        print(f"robustness: {e}", file=sys.stderr)
        return 1
    cmd = ("make robustness" if a.seeds == 20 else
           ".venv/bin/python -m amrtools.robustness"
           f" --seeds {a.seeds}")
    image = plot([("each fault alone", rows), ("without the compensation, together", more),
                  ("at another tracker gain", gains)], a.out)
    text = markdown(rows, more, a.seeds, a.tolerance, cmd, gains, image)
    write_output(a.out, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
