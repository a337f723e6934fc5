"""Where the present motion stands against issue 15's targets: docs/reports/motion.md.

For Case A, Case B (both robots), the dynamic door and box scenarios and 60 generated maps
(gen_suite: 12 of each kind, clearance 0.15 m, their start and goal), runs

    amr_sim run ... --lcm-url none --log RUN.lcm --reference-csv RUN.csv

(at most --jobs processes at a time) and measures, per robot, from the run's JSON, its LCM log
(amrtools.amrlog: TRUTH, WHEEL_CMD) and every reference it built, sampled at 1 kHz:

* the reference's duration and the run's (arrival), final error, max cross-track (the JSON's,
  and recomputed: the true poses against the reference sampled at 1 kHz);
* the driven path's clearance: refpath.check_path on the TRUTH poses, against the map as the
  scenario's events made it at each period;
* limit violations per control period (the JSON's limit_violations, and recomputed here from
  the WHEEL_CMD v and w with Eqs. 25-30, wheel torque included) and on the reference at 1 kHz
  (amrtools.motion_dynamics, the paper's equations written independently of the firmware);
* TOPP-RA's time-optimal duration of the same geometric path under every limit, and under the
  limits the present generator plans under (motion_dynamics.topp_move), and the ratios.

The report states each target of the issue and, for each case, met or not with the numbers.
Exit status 0 (the report says what is not met), 1 on bad usage or a run that failed to run.
"""
from __future__ import annotations

import argparse
import math
import os
import shlex
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np
import shapely
import yaml

from amrtools import amrlog, amrmap, gen_suite, motion_dynamics as md, refpath, sim
from amrtools.motion_plots import plot_case_profile, plot_ratios, plot_violations
from amrtools.paths import REPO, REPORTS, write_output

CASE_A_ARGS = ["--map", "maps/case_a.yaml", "--start", "0.75,7.5", "--goal", "4.7,3.0"]
SUITE_MAPS_PER_KIND = 12          # x 5 kinds = 60 maps
SUITE_CLEARANCE = 0.15
#: the issue's targets
RATIO_MAX = 1.05
FINAL_ERROR_MAX = 0.02
CROSS_TRACK_MAX = 0.03
CLEARANCE_TOL = 1e-5              # DESIGN.md 2: float rounding may cost up to 1e-5 m
TRUTH_TRACKING = (2, 3)           # mission_state TRACK, ARRIVED


@dataclass
class Case:
    """One amr_sim run: a name, its arguments, its map, clearance and timed events."""

    name: str
    group: str                     # "named" or "generated"
    args: list[str]
    map_path: str
    clearance: float = SUITE_CLEARANCE
    events: list[dict] = field(default_factory=list)
    keep_profile: bool = False     # return the 1 kHz reference for the figure


def scenario_case(name: str, path: str, keep: bool = False) -> Case:
    """A case from a scenario file: its map, clearance and events."""
    full = os.path.join(REPO, path)
    with open(full, encoding="utf-8") as f:
        d = yaml.safe_load(f)
    return Case(name, "named", ["--scenario", path],
                os.path.normpath(os.path.join(os.path.dirname(full), d["map"])),
                float(d.get("clearance", SUITE_CLEARANCE)), list(d.get("events") or []), keep)


def named_cases() -> list[Case]:
    """Case A, Case B, the dynamic door and box."""
    return [Case("Case A", "named", CASE_A_ARGS, os.path.join(REPO, "maps", "case_a.yaml"),
                 0.15, [], True),
            scenario_case("Case B", "maps/scenarios/case_b.yaml"),
            scenario_case("dynamic door", "maps/scenarios/dynamic_door.yaml"),
            scenario_case("dynamic box", "maps/scenarios/dynamic_box.yaml")]


def generated_cases(suite_dir: str, n_per_kind: int, jobs: int) -> list[Case]:
    """gen_suite's maps (seed 1) at the robot's clearance, with their start and goal."""
    scs = gen_suite.generate_suite(suite_dir, 1, n_per_kind, clearances=(SUITE_CLEARANCE,),
                                   jobs=jobs)
    out = []
    for sc in scs:
        mp = os.path.join(suite_dir, sc["map"])
        out.append(Case(os.path.splitext(sc["map"])[0], "generated",
                        ["--map", mp, "--start", f"{sc['start'][0]!r},{sc['start'][1]!r}",
                         "--goal", f"{sc['goal'][0]!r},{sc['goal'][1]!r}",
                         "--clearance", repr(float(sc["clearance"]))], mp, sc["clearance"]))
    return out


# --------------------------------------------------------------------------
# Measuring one run

def map_at(base: amrmap.GridMap, events: Sequence[dict], t: float) -> np.ndarray:
    """The occupancy as the events due by t made it (sim.c: the cells whose squares overlap
    a rectangle's interior)."""
    occ = base.occ.copy()
    res, (ox, oy) = base.resolution, base.origin
    h, w = occ.shape
    for e in events:
        if float(e["t"]) > t + 1e-4:
            continue
        x0, y0, x1, y1 = (float(v) for v in e["rect"])
        c0 = int(math.floor(min(max((x0 - ox) / res, 0), w)))
        c1 = int(math.ceil(min(max((x1 - ox) / res, 0), w)))
        r0 = int(math.floor(min(max((y0 - oy) / res, 0), h)))
        r1 = int(math.ceil(min(max((y1 - oy) / res, 0), h)))
        occ[r0:r1, c0:c1] = e.get("action", "appear") == "appear"
    return occ


def truth_clearance(truth: dict[str, np.ndarray], base: amrmap.GridMap, case: Case,
                    ts: float) -> float:
    """The worst violation of the clearance by the true driven path (0: kept), each period's
    segment against the map of that period."""
    x, y, t = truth["x"], truth["y"], truth["utime"] * 1e-6
    worst = 0.0
    times = sorted({float(e["t"]) for e in case.events})
    edges = [-math.inf, *times, math.inf]
    for lo, hi in zip(edges[:-1], edges[1:]):
        # segment k ends at sample k, driven during [t_k - Ts, t_k]
        idx = [k for k in range(1, len(x)) if lo <= t[k] - ts + 1e-4 < hi]
        if not idx:
            continue
        occ = map_at(base, case.events, max(lo, t[idx[0]] - ts))
        for run in np.split(np.array(idx), np.where(np.diff(idx) > 1)[0] + 1):
            pts = [(x[k - 1], y[k - 1]) for k in run] + [(x[run[-1]], y[run[-1]])]
            _, v = refpath.check_path(occ, base.resolution, base.origin,
                                      case.clearance - CLEARANCE_TOL, pts)
            worst = max(worst, v)
    return worst


def cross_track(truth: dict[str, np.ndarray], refs: list[np.ndarray]) -> float:
    """Max distance of the true poses while tracking to the reference being tracked (the last
    built before the pose), sampled at 1 kHz."""
    if not refs:
        return math.nan
    t = truth["utime"] * 1e-6
    built = np.array([r[0, 2] for r in refs])
    lines = [shapely.LineString(r[:, 4:6]) if len(r) > 1 else shapely.Point(r[0, 4:6])
             for r in refs]
    worst = 0.0
    for k in np.where(np.isin(truth["mission_state"], TRUTH_TRACKING))[0]:
        j = max(0, int(np.searchsorted(built, t[k], side="right")) - 1)
        worst = max(worst, lines[j].distance(shapely.Point(truth["x"][k], truth["y"][k])))
    return float(worst)


def period_check(cmd: dict[str, np.ndarray], rb: md.Robot, lim: md.Limits, ts: float
                 ) -> dict[str, Any]:
    """The commands, one a period, against the limits (Eqs. 25-30 at T_s, from rest)."""
    v, w = cmd.get("v", np.zeros(0)), cmd.get("w", np.zeros(0))
    if len(v) == 0:
        return {"any": 0, "per": {}, "peak": {}, "tau_diff": 0.0}
    q = md.inverse_dynamics(np.arange(len(v)) * ts, v, w, rb)
    per, anyv, peak = md.violations(q, lim)
    tau_diff = float(max(np.max(np.abs(q["tau_r"] - cmd["tau_r"])),
                         np.max(np.abs(q["tau_l"] - cmd["tau_l"]))))
    return {"any": anyv, "per": per, "peak": peak, "tau_diff": tau_diff}


def reference_check(refs: list[np.ndarray], rb: md.Robot, lim: md.Limits,
                    keep: bool) -> dict[str, Any]:
    """Every reference at 1 kHz against the limits; TOPP-RA's durations of their paths."""
    per: dict[str, int] = {}
    peak: dict[str, float] = {}
    out: dict[str, Any] = {"any": 0, "samples": 0, "ours": 0.0, "topp": 0.0, "topp_kin": 0.0,
                           "legs": 0, "turns": 0, "profile": None}
    for r in refs:
        t, v, w = r[:, 3], r[:, 7], r[:, 8]
        q = md.inverse_dynamics(t, v, w, rb)
        p, a, pk = md.violations(q, lim)
        out["any"] += a
        out["samples"] += len(t)
        for k, n in p.items():
            per[k] = per.get(k, 0) + n
        for k, x in pk.items():
            peak[k] = max(peak.get(k, 0.0), x)
        out["ours"] += float(t[-1] - t[0])
        full, legs, turns = md.topp_duration(r[:, 9], r[:, 6], rb, lim, full=True)
        kin, _, _ = md.topp_duration(r[:, 9], r[:, 6], rb, lim, full=False)
        out["topp"] += full
        out["topp_kin"] += kin
        out["legs"] += legs
        out["turns"] += turns
        if keep and out["profile"] is None:
            out["profile"] = {k: q[k] for k in ("v", "w", "acc_lin", "acc_ang", "tau_r",
                                                "tau_l", "v_r", "v_l")} | {"t": t}
    out["per"], out["peak"] = per, peak
    out["first_duration"] = float(refs[0][-1, 3]) if refs else math.nan
    return out


def robot_row(case: Case, rj: dict, model: dict, run: amrlog.Run | None,
              refs: list[np.ndarray]) -> dict[str, Any]:
    """The measurements of one robot of one run."""
    rb, lim = md.robot_from_run({**rj, "robot_model": model})
    ts = float(rj["limits"]["ts"])
    truth = run.arrays("TRUTH") if run else {}
    cmd = run.arrays("WHEEL_CMD") if run else {}
    base = amrmap.load_map(case.map_path)
    row: dict[str, Any] = {
        "case": case.name, "group": case.group, "robot": int(rj.get("id", 0)),
        "success": bool(rj.get("success")), "state": rj.get("state"),
        "run_duration": rj.get("arrival_s"), "duration_s": rj.get("duration_s"),
        "final_error": rj.get("final_error"), "cross_track_json": rj.get("max_cross_track"),
        "violations_json": int(rj.get("limit_violations", 0)), "replans": rj.get("replans", 0),
        "references": len(refs), "sharp_corners": rj.get("sharp_corners"),
        "limits": lim.__dict__, "ts": ts,
    }
    row["cross_track"] = cross_track(truth, refs) if truth else math.nan
    row["clearance_worst"] = truth_clearance(truth, base, case, ts) if truth else math.inf
    row["period"] = period_check(cmd, rb, lim, ts)
    row["ref"] = reference_check(refs, rb, lim, case.keep_profile)
    ref = row["ref"]
    row["ratio"] = ref["ours"] / ref["topp"] if 0 < ref["topp"] < math.inf else math.nan
    row["ratio_kin"] = (ref["ours"] / ref["topp_kin"] if 0 < ref["topp_kin"] < math.inf
                        else math.nan)
    row["ref_end"] = float(refs[-1][0, 2] + refs[-1][-1, 3]) if refs else math.nan
    row["notes"] = ", ".join(
        n for n, on in (("arrived short (a parked robot holds the goal)", rj.get("arrived_short")),
                        (f"{rj.get('replans')} replan(s)", rj.get("replans")),
                        (f"{rj.get('peer_holds')} periods holding for a peer",
                         rj.get("peer_holds")),
                        (f"{rj.get('sharp_corners')} sharp corner(s)", rj.get("sharp_corners")),
                        ("arrived aside (a peer holds the shared goal)", rj.get("arrived_aside")),
                        (f"did not arrive ({rj.get('state')}; no reference built)" if not refs
                         else f"did not arrive ({rj.get('state')})", not rj.get("success")))
        if on)
    return row


def read_refs(path: str) -> dict[int, list[np.ndarray]]:
    """--reference-csv's rows by robot, one array per reference (columns as written)."""
    with open(path, encoding="utf-8") as f:
        f.readline()
        if not f.readline():
            return {}                 # the header alone: no reference was built
    d = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    out: dict[int, list[np.ndarray]] = {}
    for rid in np.unique(d[:, 0]).astype(int):
        mine = d[d[:, 0] == rid]
        out[int(rid)] = [mine[mine[:, 1] == k] for k in np.unique(mine[:, 1])]
    return out


def evaluate_case(amr_sim: str, case: Case, work: str) -> list[dict[str, Any]]:
    """Runs one case and measures each of its robots."""
    stem = os.path.join(work, case.name.replace(" ", "_"))
    args = [*case.args, "--lcm-url", "none", "--log", stem + ".lcm",
            "--reference-csv", stem + ".csv"]
    p = sim.run(amr_sim, "run", args, cwd=REPO, timeout=600)
    if p.returncode not in (0, 2) or not p.stdout.strip():
        raise sim.SimError(f"{case.name}: amr_sim run exit {p.returncode}: {p.stderr.strip()}")
    js = p.json()
    refs = read_refs(stem + ".csv")
    log = amrlog.load(stem + ".lcm")
    robots = js["robots"] if "robots" in js else [js]
    rows = []
    for rj in robots:
        rid = int(rj.get("id", 0))
        rl = log.robots.get(f"AMR{rid}")
        run = rl.runs[-1] if rl and rl.runs else None
        rows.append(robot_row(case, rj, js["robot_model"], run, refs.get(rid, [])))
    for ext in (".lcm", ".csv"):
        if os.path.exists(stem + ext):
            os.remove(stem + ext)
    return rows


def _evaluate(job: tuple[str, Case, str]) -> list[dict[str, Any]]:
    return evaluate_case(*job)


def evaluate_all(amr_sim: str, cases: Sequence[Case], jobs: int, work: str
                 ) -> list[dict[str, Any]]:
    """Every case, jobs processes at a time, in the cases' order."""
    tasks = [(amr_sim, c, work) for c in cases]
    if jobs <= 1:
        return [r for t in tasks for r in _evaluate(t)]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        return [r for rows in pool.map(_evaluate, tasks) for r in rows]


# --------------------------------------------------------------------------
# Verdicts and the report

def verdicts(r: dict[str, Any]) -> dict[str, tuple[bool, str]]:
    """Each target of the issue: met, and the number that says so."""
    ct = max(x for x in (r["cross_track"], r["cross_track_json"] or 0.0) if x == x)
    fe = r["final_error"] if r["final_error"] is not None else math.inf
    per = max(r["violations_json"], r["period"]["any"])
    return {
        "0 violations per period": (per == 0, f"{r['violations_json']} / {r['period']['any']}"),
        "0 violations at 1 kHz": (r["ref"]["any"] == 0, f"{r['ref']['any']}"),
        # a reference faster than TOPP-RA's because it breaks a limit does not meet it
        "duration <= 1.05 x TOPP-RA": (
            r["ratio"] <= RATIO_MAX and r["ref"]["any"] == 0,
            (f"{r['ratio']:.3f}" + (", limits broken" if r["ref"]["any"] else ""))
            if math.isfinite(r["ratio"]) else "no reference" if not r["references"]
            else "TOPP-RA infeasible"),
        "final error <= 2 cm": (fe <= FINAL_ERROR_MAX, f"{fe * 100:.2f} cm"),
        "cross-track <= 3 cm": (ct <= CROSS_TRACK_MAX, f"{ct * 100:.2f} cm"),
        "clearance kept": (r["clearance_worst"] <= CLEARANCE_TOL,
                           f"{r['clearance_worst'] * 1000:.2f} mm"),
    }


TARGETS = ["0 violations per period", "0 violations at 1 kHz", "duration <= 1.05 x TOPP-RA",
           "final error <= 2 cm", "cross-track <= 3 cm", "clearance kept"]


def label(r: dict[str, Any]) -> str:
    """Case, and the robot when the case has several."""
    return f"{r['case']} r{r['robot']}" if r["case"] == "Case B" else r["case"]


def _f(x: Any, nd: int = 2) -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{nd}f}"


def measures_table(rows: Sequence[dict[str, Any]]) -> list[str]:
    """The numbers of each robot."""
    out = ["| case | refs | ref. ends s | refs' durations s | run (arrival) s | TOPP-RA, every limit s | ratio | "
           "TOPP-RA, generator's limits s | ratio | final error cm | cross-track cm (JSON / "
           "truth vs ref.) | clearance worst mm | violating periods (JSON / recomputed) | "
           "1 kHz samples violating |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        ref = r["ref"]
        out.append(
            f"| {label(r)} | {r['references']} | {_f(r['ref_end'])} | {_f(ref['ours'])} | {_f(r['run_duration'], 1)} | "
            f"{_f(ref['topp'])} | {_f(r['ratio'], 3)} | {_f(ref['topp_kin'])} | "
            f"{_f(r['ratio_kin'], 3)} | {_f((r['final_error'] or 0) * 100)} | "
            f"{_f((r['cross_track_json'] or 0) * 100)} / {_f(r['cross_track'] * 100)} | "
            f"{_f(r['clearance_worst'] * 1000)} | {r['violations_json']} / {r['period']['any']} | "
            f"{ref['any']} of {ref['samples']} |")
    return out


def verdict_table(rows: Sequence[dict[str, Any]]) -> list[str]:
    """Met or not, per target and robot."""
    out = ["| case | " + " | ".join(TARGETS) + " | notes |", "|---|" + "---|" * (len(TARGETS) + 1)]
    for r in rows:
        v = verdicts(r)
        out.append(f"| {label(r)} | " + " | ".join(
            f"{'met' if v[t][0] else '**not met**'} ({v[t][1]})" for t in TARGETS)
            + f" | {r['notes']} |")
    return out


def limit_table(rows: Sequence[dict[str, Any]], key: str) -> list[str]:
    """Samples (or periods) beyond each limit, and the peak, per robot."""
    out = ["| case | " + " | ".join(f"{c.replace('_', ' ')} (n / peak)" for c in md.CHECKS)
           + " |", "|---|" + "---:|" * len(md.CHECKS)]
    for r in rows:
        d = r[key]
        out.append(f"| {label(r)} | " + " | ".join(
            f"{d['per'].get(c, '-')} / {_f(d['peak'].get(c), 3)}" for c in md.CHECKS) + " |")
    return out


def suite_summary(rows: Sequence[dict[str, Any]]) -> list[str]:
    """Per target: how many of the generated maps meet it, the median and the worst."""
    if not rows:
        return ["(no generated maps in this run)"]
    out = ["| target | maps meeting it | median | worst |", "|---|---:|---:|---:|"]
    num = {"0 violations per period": lambda r: max(r["violations_json"], r["period"]["any"]),
           "0 violations at 1 kHz": lambda r: r["ref"]["any"],
           "duration <= 1.05 x TOPP-RA": lambda r: r["ratio"],
           "final error <= 2 cm": lambda r: (math.inf if r["final_error"] is None
                                             else r["final_error"]) * 100,
           "cross-track <= 3 cm": lambda r: max(r["cross_track"], r["cross_track_json"] or 0) * 100,
           "clearance kept": lambda r: r["clearance_worst"] * 1000}
    unit = {"final error <= 2 cm": " cm", "cross-track <= 3 cm": " cm", "clearance kept": " mm"}
    for t in TARGETS:
        met = sum(1 for r in rows if verdicts(r)[t][0])
        vals = np.array([num[t](r) for r in rows], dtype=float)
        fin = vals[np.isfinite(vals)]
        worst = f"{fin.max():.3g}{unit.get(t, '')}" if len(fin) else "-"
        if len(fin) < len(vals):
            worst += f" ({len(vals) - len(fin)} without a value)"
        med = f"{np.median(fin):.3g}{unit.get(t, '')}" if len(fin) else "-"
        out.append(f"| {t} | {met} of {len(rows)} | {med} | {worst} |")
    kin = np.array([r["ratio_kin"] for r in rows])
    out.append(f"| (ours / TOPP-RA under the generator's own limits) | - | {np.nanmedian(kin):.3f} "
               f"| {np.nanmax(kin):.3f} |")
    return out


METHOD = """\
## How it is measured

* **Runs.** `amr_sim run ... --lcm-url none --log RUN.lcm --reference-csv RUN.csv`; the
  robots' summaries from its JSON (`limits`, `robot_model`, `limit_violations`, `final_error`,
  `max_cross_track`, `arrival_s`), the true poses (`AMR<id>/TRUTH`) and the commands
  (`AMR<id>/WHEEL_CMD`) from the log, every reference the mission built (first plan and each
  replan) from `--reference-csv`: `amr_traj_sample` at 1 kHz of trajectory time
  (sim_host/ref_csv.h).
* **Limits.** The mission's (`limits` of the JSON: v_max, a_max, w_max = 2 wheel_max / L,
  alpha_max, wheel_max) and the robot file's `wheel_torque` (robots/paper.yaml). A sample
  violates a limit when it exceeds it by more than 0.1 % of it (sim_host/motion.h's tolerance).
* **The inverse dynamics** (tools/amrtools/motion_dynamics.py, from the paper, not from
  firmware/src/kinematics.c): along samples (t_k, v_k, w_k), from rest, T_s = t_k - t_{{k-1}}:
  a = (v_k - v_{{k-1}}) / T_s (Eq. 25), dw/dt = (w_k - w_{{k-1}}) / T_s (Eq. 26), F = M a (Eq. 27),
  tau_a = I dw/dt (Eq. 28), tau_R = (r F + (2 r / L) tau_a) / 2 (Eq. 29),
  tau_L = (r F - (2 r / L) tau_a) / 2 (Eq. 30), wheel speeds v +- w L / 2 (Eqs. 3-5:
  v = (v_r + v_l) / 2, w = (v_r - v_l) / L). Per control period T_s = 0.2 s on the commands'
  v and w (the torques recomputed so agree with the logged ones to {tau_diff:.2g} N m at
  worst); on the reference T_s = 1 ms.
* **TOPP-RA** (`toppra` {toppra}, tools/requirements.txt). The geometric path is the
  reference's own, from its 1 kHz samples: arc length s and heading theta(s) (unwrapped);
  each run of samples along which s grows is a leg from rest to rest, each run at constant s
  a turn in place. A leg goes to TOPP-RA as a cubic spline (toppra.SplineInterpolator)
  through the samples of six joints, all linear in (s, theta), so that every limit is a box
  on a joint's velocity or acceleration: q0 = s (|v| <= v_max, |a| <= a_max), q1 = theta
  (|w| <= w_max, |dw/dt| <= alpha_max), q2, q3 = s +- (L/2) theta (each wheel's rim speed
  <= wheel_max), q4, q5 = (r M s +- (2 r / L) I theta) / 2, whose second derivatives are
  tau_R and tau_L of Eqs. 27-30 (<= wheel_torque); JointVelocityConstraint and
  JointAccelerationConstraint, grid of 5 mm in s (at least 100 intervals), interpolation
  discretisation, start and end at rest; the duration is the sum over the grid of
  2 ds / (sd_i + sd_i+1). A turn in place by dtheta is the closed-form bang-bang under w_max
  and min(alpha_max, wheel_torque L / (r I)). "TOPP-RA, every limit" is the issue's reference;
  "TOPP-RA, generator's limits" drops dw/dt and the wheel torques along the legs (v_max,
  a_max, wheel speed, w_max: what firmware/include/amr/trajectory.h plans its legs under), so
  its ratio says how close the present profile is to the optimum of what it enforces.
  The test tools/tests/test_motion_report.py checks both against the closed-form trapezoid
  and triangle within 1 %.
* **Cross-track** (recomputed): each true pose while tracking, its distance to the polyline
  of the 1 kHz samples of the reference built last before it. **Clearance**: refpath.check_path
  on the true poses at clearance - 1e-5 m, each period's segment against the map as the
  scenario's events made it by the period's start.
"""


def findings(rows: Sequence[dict[str, Any]]) -> list[str]:
    """What the numbers say, computed from them."""
    n = len(rows)
    per_bad = sum(1 for r in rows if not verdicts(r)["0 violations per period"][0])
    khz_bad = sum(1 for r in rows if r["ref"]["any"] > 0)
    alpha = sum(r["ref"]["per"].get("angular_acceleration", 0) for r in rows)
    tau = sum(r["ref"]["per"].get("wheel_torque", 0) for r in rows)
    peak_alpha = max(r["ref"]["peak"].get("angular_acceleration", 0) for r in rows)
    peak_tau = max(r["ref"]["peak"].get("wheel_torque", 0) for r in rows)
    kin = np.array([r["ratio_kin"] for r in rows])
    full = np.array([r["ratio"] for r in rows])
    return [
        f"* {per_bad} of {n} robots' runs have control periods beyond a limit, {khz_bad} of {n} "
        f"references have 1 kHz samples beyond one: {alpha} samples beyond alpha_max (peak "
        f"{peak_alpha:.4f} rad/s^2) and {tau} beyond the wheel torque (peak {peak_tau:.3f} N m). "
        "The baseline before items 2-6 (lines and circular fillets, commit 4d101c0): 63 of 65 "
        "runs and 62 of 65 references, peaks 4308 rad/s^2 and 217 N m where a line met a "
        "fillet. The periods still beyond a limit that were examined (zigzag_07) hold the end "
        "of a turn in place, a leg shorter than a period and the next turn: runs of sharp "
        "corners close together, which the plant of Eqs. 3-5 (turn, then drive, once a period) "
        "cannot follow (docs/equations.md, \"Periods within the limits\").",
        f"* Ours / TOPP-RA under every limit: median {np.nanmedian(full):.3f}, worst "
        f"{np.nanmax(full):.3f} (TOPP-RA 0.6.10 on the reference's own path, its grid refined "
        f"where the curvature changes; below 1 only by its grid's error). Under the looser "
        f"limits the generator planned its legs with before issue 15 (no dw/dt nor torque along "
        f"them) TOPP-RA is faster: median {np.nanmedian(kin):.3f}, worst {np.nanmax(kin):.3f}.",
    ]


def markdown(rows: Sequence[dict[str, Any]], cmdline: str, wall: float, images: list[str]
             ) -> str:
    """The report."""
    import importlib.metadata as im
    named = [r for r in rows if r["group"] == "named"]
    gen = [r for r in rows if r["group"] == "generated"]
    lim = md.Limits(**named[0]["limits"]) if named else None
    tau_diff = max(r["period"]["tau_diff"] for r in rows)
    out = ["# Motion a real robot can execute (issue 15)", "",
           "Generated by `make motion-report` (" + f"`{cmdline}`, {wall:.0f} s); do not edit.",
           "", "The measurement of the trajectory generator (curvature-continuous spiral pairs "
           "and a time-optimal speed profile under every limit, docs/equations.md), the planned "
           "stops and the tracker (feed-forward through Eqs. 23-24 plus feedback) against the "
           "targets of issue 15 (\"What it must show\").", "",
           "## The targets", "",
           "On Case A, Case B (both robots), the dynamic door and box scenarios and 60 generated "
           "maps: 0 limit violations at every control period and on the reference sampled at "
           "1 kHz; duration within 1.05 x TOPP-RA's; final error <= 2 cm; max cross-track <= "
           "3 cm; the driven path keeps the clearance.", ""]
    if lim is not None:
        out += [f"Limits (the paper's robot, robots/paper.yaml, as the mission uses them): "
                f"v_max {lim.v_max:g} m/s, a_max {lim.a_max:g} m/s^2, w_max {lim.w_max:g} rad/s, "
                f"alpha_max {lim.alpha_max:g} rad/s^2, wheel speed {lim.wheel_max:g} m/s, wheel "
                f"torque {lim.wheel_torque:g} N m; tolerance 0.1 % of a limit.", ""]
    out += ["## Findings", "", *findings(rows), "", "## Verdicts: Case A, Case B, dynamic", "",
            *verdict_table(named), "", "## Generated maps (60: gen_suite seed 1, 12 of each kind, "
            "clearance 0.15 m)", "", *suite_summary(gen), "", *images, "",
            "## The numbers", "", *measures_table(named), "",
            "### Reference at 1 kHz: samples beyond each limit, and the peak", "",
            *limit_table(named, "ref"), "",
            "### Control periods: periods beyond each limit (recomputed), and the peak", "",
            *limit_table(named, "period"), "",
            "<details><summary>The 60 generated maps, one row each</summary>", "",
            *measures_table(gen), "", *verdict_table(gen), "", "</details>", "",
            METHOD.format(toppra=im.version("toppra"), tau_diff=tau_diff)]
    return "\n".join(out) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """CLI."""
    ap = argparse.ArgumentParser(description="Measure the present motion against issue 15's "
                                 "targets (limits per period and at 1 kHz, TOPP-RA, errors, "
                                 "clearance) and write a Markdown report.")
    sim.add_argument(ap)
    ap.add_argument("--out", default=os.path.join(REPORTS, "motion.md"),
                    help="Markdown report, '-' for stdout (default docs/reports/motion.md)")
    ap.add_argument("--suite-dir", default=os.path.join(REPO, "out", "motion_suite"),
                    help="where the generated maps go (default out/motion_suite)")
    ap.add_argument("--maps-per-kind", type=int, default=SUITE_MAPS_PER_KIND,
                    help=f"generated maps of each of the 5 kinds (default {SUITE_MAPS_PER_KIND})")
    ap.add_argument("--only", choices=("all", "named", "case-a"), default="all",
                    help="run every case (default), the named ones, or Case A alone")
    ap.add_argument("--jobs", type=int, default=2, help="parallel processes (default 2)")
    args = ap.parse_args(argv)
    amr_sim = sim.locate(args.amr_sim)
    try:
        sim.require(amr_sim)
    except sim.SimError as e:
        print(f"motion_report: {e}", file=sys.stderr)
        return 1
    t0 = time.perf_counter()
    cases = named_cases()[:1] if args.only == "case-a" else named_cases()
    if args.only == "all" and args.maps_per_kind > 0:
        cases += generated_cases(args.suite_dir, args.maps_per_kind, max(1, args.jobs))
    with tempfile.TemporaryDirectory(prefix="motion_report_") as work:
        try:
            rows = evaluate_all(os.path.abspath(amr_sim), cases, args.jobs, work)
        except (sim.SimError, subprocess.TimeoutExpired, OSError) as e:
            print(f"motion_report: {e}", file=sys.stderr)
            return 1
    wall = time.perf_counter() - t0
    images = [plot_case_profile(rows, args.out), plot_ratios(rows, args.out, RATIO_MAX),
              plot_violations(rows, args.out)]
    cmd = ["make", "motion-report"] if args.only == "all" and argv is None else \
        [".venv/bin/python", "-m", "amrtools.motion_report", *(argv or sys.argv[1:])]
    write_output(args.out, markdown(rows, " ".join(shlex.quote(c) for c in cmd), wall,
                                    [i for i in images if i]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
