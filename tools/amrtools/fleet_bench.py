"""The fleet benchmark (issue 19, item 6): docs/reports/fleet_bench.md.

Every fleet scenario (maps/scenarios/fleet_*.yaml and case_b.yaml) is run in
four ways: in one process; as one process per robot over LCM on loopback
(udpm, ttl=0, lock-step on the simulated time); and both again with 10 % of
the peers' STATE messages dropped on receipt (--peer-drop 0.1). Per run:
robots that arrived at their goal, arrived beside it (short of it, or
aside: a parked peer holds the goal; two robots of case_b share one), the
times robots moved aside for a peer, robots still under way when the run's --max-time (300 s) ended it
(a deadlock or a livelock); collisions robot-robot (two robots' true
positions closer than the required separation, 2 x max(clearance, L/2), at one time) and robot-map (a true
driven segment within the clearance of an occupied cell, refpath.check_path
on the TRUTH log, independent of amr_sim's own check); the minimum
separation; the makespan (the last arrival) and the sum of the arrival
times; the peer STATEs received, dropped, rejected by the host and by the
firmware's peer guard; whether every wheel command stayed within the
motors' limit. One more row runs fleet_warehouse_10 as ten processes at
5 Hz of wall time (--realtime) and counts the periods that ran late and the
STATEs lost (lock-step waits that timed out).

Timing against the rules alone: each scenario once more in one process with --untimed
(no timing around the robots of higher priority: the peer rules and moving aside alone), and
the warehouse with an energy cost and in paper mode both ways: the periods robots were held
by the peer rules, the periods they waited as timed, the timings searched and those with no
safe timing (docs/fleet.md, "Planning around the others").

Against a centralised reference (tools/amrtools/fleet_central.py, whose text says exactly
how it plans and what it ignores): per scenario, prioritised space-time planning with full
knowledge in one process, several priority orders, the best reported with its order; every
plan checked independently (map at the clearance, separation at and between periods). The
price of decentralisation is ours (the one-process run) divided by the reference, for the
makespan and the sum of arrival times; the reference is optimistic (no accelerations, no
turning, no tracking, no margins, no delays), so the price is an upper estimate of what a
real centralised planner would save, except for the reference's lattice headings (up to
11 % slower, stated there).

Plots beside the report (img/): ours against the reference per scenario, and the true driven
paths of fleet_warehouse_10 (--tracks).

Run: make bench-fleet (or python -m amrtools.fleet_bench, or amr-fleet-bench)
"""
from __future__ import annotations

import argparse
import math
import os
import random
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import yaml
from matplotlib.colors import ListedColormap

from amrtools import amrlog, amrmap, fleet_central, refpath, report_plots, sim
from amrtools.paths import REPO, REPORTS, write_output

SCN_DIR = os.path.join(REPO, "maps", "scenarios")
DEFAULT_SCENARIOS = ("case_b", "fleet_corridor_swap", "fleet_door_cross", "fleet_parked_goal",
                     "fleet_warehouse_10")
MAX_TIME = 300.0
MOTOR_LIMIT = 1.0   # m/s at the wheel: the mission's default wheel_hw_max (amr/mission.h)


class FleetBenchError(Exception):
    """A one-line message for the user."""


def truth_tracks(log_path: str) -> dict[int, list[tuple[int, float, float]]]:
    """Robot id -> [(utime, x, y), ...] from the AMR<id>/TRUTH channels of an LCM log."""
    import lcm
    state_t = amrlog.import_msgs().state_t
    out: dict[int, list[tuple[int, float, float]]] = {}
    for ev in lcm.EventLog(log_path, "r"):
        if ev.channel.startswith("AMR") and ev.channel.endswith("/TRUTH"):
            rid = int(ev.channel[3:].split("/")[0])
            s = state_t.decode(ev.data)
            out.setdefault(rid, []).append((s.utime, s.x, s.y))
    return out


def min_separation(tracks: dict[int, list[tuple[int, float, float]]]) -> float:
    """Smallest distance between two robots at the same time; a robot whose track has ended
    (its process finished) stays where it was last seen. inf for fewer than two robots."""
    ids = sorted(tracks)
    times = sorted({u for tr in tracks.values() for u, _, _ in tr})
    pos: dict[int, list[tuple[float, float] | None]] = {}
    for i in ids:
        d = {u: (x, y) for u, x, y in tracks[i]}
        last = None
        seq = []
        for u in times:
            last = d.get(u, last)
            seq.append(last)
        pos[i] = seq
    best = math.inf
    for a in range(len(ids)):
        for b in range(a + 1, len(ids)):
            for pa, pb in zip(pos[ids[a]], pos[ids[b]]):
                if pa is not None and pb is not None:
                    best = min(best, math.hypot(pa[0] - pb[0], pa[1] - pb[1]))
    return best


@dataclass
class Run:
    """One run of a scenario, measured."""

    scenario: str
    mode: str
    robots: int
    arrived: int
    short: int
    asides: int
    under_way: int
    robot_collisions: int
    map_collisions: int
    min_sep: float
    required_sep: float
    makespan: float
    sum_arrival: float
    received: int
    dropped: int
    host_rejected: int
    guard_rejected: int
    timeouts: int
    late_periods: int
    within_limits: bool
    wall_s: float
    #: periods robots were held by the peer rules; periods waited as timed; timings searched
    #: and of them those with no safe timing (docs/fleet.md, "Planning around the others")
    peer_holds: int = 0
    timed_waits: int = 0
    timings: int = 0
    timing_failures: int = 0
    #: robot id -> [(utime, x, y), ...]: the TRUTH poses (kept for the trajectory plot)
    tracks: dict[int, list[tuple[int, float, float]]] = field(default_factory=dict, repr=False)


def collision_pairs(tracks: dict[int, list[tuple[int, float, float]]], required: float) -> int:
    """Pairs of robots that were ever closer than REQUIRED at one time."""
    ids = sorted(tracks)
    return sum(1 for a in range(len(ids)) for b in range(a + 1, len(ids))
               if min_separation({ids[a]: tracks[ids[a]], ids[b]: tracks[ids[b]]}) < required - 1e-5)


def map_collisions(tracks: dict[int, list[tuple[int, float, float]]], gmap: amrmap.GridMap,
                   clearance: float) -> int:
    """Robots whose true driven path breaks the clearance (refpath.check_path)."""
    bad = 0
    for tr in tracks.values():
        pts = [(x, y) for _, x, y in tr]
        if len(pts) >= 2:
            ok, _ = refpath.check_path(gmap.occ, gmap.resolution, gmap.origin, clearance - 1e-5, pts)
            bad += not ok
    return bad


def run_scenario(amr_sim: str, name: str, processes: bool, drop: float, work: str,
                 realtime: bool = False, flags: Sequence[str] = ()) -> Run:
    """Runs one scenario one way (with FLAGS for amr_sim run) and measures it."""
    path = os.path.join(SCN_DIR, name + ".yaml")
    with open(path, encoding="utf-8") as f:
        scn = yaml.safe_load(f)  # amr_sim reads it strictly; here only the ids and the map
    ids = [r["id"] for r in scn["robots"]]
    extra = ["--max-time", str(MAX_TIME), "--fault-seed", "1", *flags]
    if drop > 0:
        extra += ["--peer-drop", str(drop)]
    if realtime:
        extra += ["--realtime"]
    summaries: list[dict] = []
    logs: list[str] = []
    wall = 0.0
    if not processes:
        log = os.path.join(work, f"{name}-one.lcm")
        r = sim.run(amr_sim, "run", ["--scenario", path, "--lcm-url", "none", "--log", log, *extra],
                    timeout=3600).check((0, 2))
        summaries, logs, wall = [r.json()], [log], r.wall_s
    else:
        url = f"udpm://239.255.76.67:{random.randint(7700, 8999)}?ttl=0"
        procs = []
        for rid in ids:
            log = os.path.join(work, f"{name}-p{rid}.lcm")
            logs.append(log)
            procs.append(subprocess.Popen(sim.command(amr_sim, "run", [
                "--scenario", path, "--robot", str(rid), "--lcm-url", url, "--log", log, *extra]),
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
        for p in procs:
            out, err = p.communicate(timeout=3600)
            if p.returncode not in (0, 2):
                raise FleetBenchError(f"{name}: a process of the fleet failed: {err.strip()}")
            res = sim.Result(list(p.args), p.returncode, out, err, 0.0)
            summaries.append(res.json())
        wall = max(s["wall_ms"] for s in summaries) / 1e3
    robots = [r for s in summaries for r in s["robots"]]
    tracks: dict[int, list] = {}
    for log, s in zip(logs, summaries):
        mine = {r["id"] for r in s["robots"]}
        tracks.update({k: v for k, v in truth_tracks(log).items() if k in mine})
    clearance = summaries[0]["clearance"]
    required = summaries[0]["required_separation"]  # 2 max(clearance, body radius)
    gmap = amrmap.load_map(os.path.join(SCN_DIR, scn["map"]))
    arrivals = [r["arrival_s"] for r in robots if r["state"] == "arrived"]
    mode = ("one process" if not processes else f"{len(ids)} processes") + \
        (f", {drop:.0%} dropped" if drop > 0 else "") + (", 5 Hz" if realtime else "") + \
        (", " + " ".join(flags) if flags else "")
    return Run(
        scenario=name, mode=mode, robots=len(robots),
        arrived=sum(r["state"] == "arrived" and not r["arrived_short"] and not r["arrived_aside"]
                    for r in robots),
        short=sum(bool(r["arrived_short"] or r["arrived_aside"]) for r in robots),
        asides=sum(r["asides"] for r in robots),
        under_way=sum(r["state"] in ("plan", "track") for r in robots),
        robot_collisions=collision_pairs(tracks, required),
        map_collisions=map_collisions(tracks, gmap, clearance),
        min_sep=min_separation(tracks), required_sep=required,
        makespan=max(arrivals) if len(arrivals) == len(robots) else math.inf,
        sum_arrival=sum(arrivals) if len(arrivals) == len(robots) else math.inf,
        received=sum(s["peer_messages_received"] for s in summaries),
        dropped=sum(s["peer_messages_dropped"] for s in summaries),
        host_rejected=sum(s["peer_messages_rejected"] for s in summaries),
        guard_rejected=sum(r["peer_reports_rejected"] for r in robots),
        timeouts=sum(s["peer_timeouts"] for s in summaries),
        late_periods=sum(s["late_periods"] for s in summaries),
        within_limits=all(r["peak_wheel_speed"] <= MOTOR_LIMIT + 1e-6 for r in robots),
        wall_s=wall, tracks=tracks,
        peer_holds=sum(r["peer_holds"] for r in robots),
        timed_waits=sum(r["scheduled_waits"] for r in robots),
        timings=sum(r["schedules"] for r in robots),
        timing_failures=sum(r["schedule_failures"] for r in robots))


def fmt_s(v: float) -> str:
    return "-" if math.isinf(v) else f"{v:.1f}"


def ratio(ours: float, ref: float) -> str:
    return "-" if math.isinf(ours) or math.isinf(ref) or ref <= 0 else f"{ours / ref:.2f}"


def central_section(runs: Sequence[Run], central: Sequence[fleet_central.CentralResult],
                    image: str = "") -> list[str]:
    """The reference's section: the best order per scenario against our one-process run (and
    IMAGE, its plot, after that table), then every order."""
    if not central:
        return []
    lines = [
        "## Against a centralised reference: the price of decentralisation",
        "",
        "The reference (tools/amrtools/fleet_central.py, `amr-fleet-central`) plans the robots one after "
        "another in a priority order, each by a space-time search around the exact future motions of "
        "the robots before it (prioritised planning with full knowledge, in one process), on a lattice "
        f"of {fleet_central.H * 100:.2f} cm (v_max Ts / 3) in steps of Ts = {fleet_central.TS} s, "
        f"at most v_max Ts = {fleet_central.STEP:.2f} m a step (v_max = {fleet_central.V_MAX} m/s), "
        "waiting allowed, the required separation kept at and between steps, each robot parked at its "
        "goal for ever once it arrives (a robot whose goal a robot before it holds stops beside it, at "
        "the separation). It is optimistic: no accelerations, no turning in place, no tracking, no "
        "margins beyond the separation, no delays (it knows everything at t = 0); only its lattice "
        "headings make it slower than a continuous plan, by up to 11 %. Price = ours (one process) / "
        "reference. Lower bound: each robot alone on its exact shortest path (refpath) at v_max "
        "(not given where two robots share a goal). Every plan below passed the independent check "
        "(map at the clearance with refpath.check_path, separation of every pair at and between steps, "
        "steps within v_max Ts), or says NO.",
        "",
        "| scenario | robots | best order | reference makespan s | reference sum of arrivals s | "
        "ours makespan s | ours sum s | price: makespan | price: sum | lower bound makespan / sum s | "
        "orders with a plan | reference wall s |",
        "|" + "---|" * 12,
    ]
    for res in central:
        ours = next((r for r in runs if r.scenario == res.problem.name and r.mode == "one process"), None)
        best = res.best
        om = ours.makespan if ours else math.inf
        osum = ours.sum_arrival if ours else math.inf
        rm = best.makespan if best else math.inf
        rs = best.sum_arrival if best else math.inf
        lb = ("-" if res.lower_makespan is None else
              f"{res.lower_makespan:.1f} / {res.lower_sum:.1f}")
        lines.append(
            f"| {res.problem.name} | {len(res.problem.robots)} | "
            f"{best.name + ': ' + ' '.join(map(str, best.order)) if best else 'none'} | {fmt_s(rm)} | {fmt_s(rs)} | "
            f"{fmt_s(om)} | {fmt_s(osum)} | {ratio(om, rm)} | {ratio(osum, rs)} | {lb} | "
            f"{sum(o.ok for o in res.orders)} of {len(res.orders)} | {res.seconds:.1f} |")
    if image:
        lines += ["", image]
    lines += [
        "",
        "Every order tried (\"beside\": robots that stopped beside a goal a robot before them holds):",
        "",
        "| scenario | order | makespan s | sum of arrivals s | robots beside a held goal | checked |",
        "|---|---|---|---|---|---|",
    ]
    for res in central:
        lines += fleet_central.order_rows(res)
    lines.append("")
    return lines


def plot_times(runs: Sequence[Run], central: Sequence[fleet_central.CentralResult], out: str) -> str:
    """Per scenario the makespan and the sum of arrivals: ours in one process (without and with
    10 % dropped) beside the centralised reference's best order, and the lower bound (each
    robot alone on its shortest path) as a tick. img/fleet_bench_times.png beside OUT; returns
    its Markdown image line ('' for stdout or without the reference)."""
    if not central:
        return ""
    names = [res.problem.name for res in central]
    fig, axes = report_plots.new_figure(8.0, 3.4, 1, 2)
    x = np.arange(len(names))
    w = 0.27

    def ours(name: str, mode: str, key: str) -> float:
        r = next((r for r in runs if r.scenario == name and r.mode == mode), None)
        v = getattr(r, key) if r else math.inf
        return v if math.isfinite(v) else math.nan

    for ax, key, title in ((axes[0], "makespan", "makespan (s)"),
                           (axes[1], "sum_arrival", "sum of arrival times (s)")):
        ref = [getattr(res.best, key) if res.best else math.nan for res in central]
        a = [ours(n, "one process", key) for n in names]
        b = [ours(n, "one process, 10% dropped", key) for n in names]
        ax.bar(x - w, a, w, label="ours, one process", color="tab:blue")
        ax.bar(x, b, w, label="ours, 10 % of the STATEs dropped", color="tab:cyan")
        ax.bar(x + w, ref, w, label="centralised reference (best order)", color="tab:gray")
        lb = [(res.lower_makespan if key == "makespan" else res.lower_sum) for res in central]
        xs = [xi + w for xi, v in zip(x, lb) if v is not None]
        ax.scatter(xs, [v for v in lb if v is not None], marker="_", s=300, color="k", zorder=3,
                   label="lower bound: each alone at v_max")
        for xi, o, r in zip(x, a, ref):
            if math.isfinite(o) and math.isfinite(r) and r > 0:
                ax.text(xi - w, o, f"{o / r:.2f}x", ha="center", va="bottom", fontsize=7)
        ax.set_xticks(x, [n.replace("fleet_", "") for n in names], rotation=20, fontsize=7)
        ax.set_title(title)
        ax.grid(axis="x", visible=False)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=4, fontsize=7)
    fig.suptitle("Decentralised (ours) against the centralised reference; over the blue bars: "
                 "ours / reference")
    return report_plots.save(fig, out, "times", "makespan and sum of arrivals per scenario, ours "
                             "against the centralised reference")


def plot_tracks(run: Run, out: str) -> str:
    """The robots' true driven paths (TRUTH) of one run on its map, start (square) and goal
    (star) of each. img/fleet_bench_tracks_SCENARIO.png beside OUT; its Markdown image line."""
    path = os.path.join(SCN_DIR, run.scenario + ".yaml")
    with open(path, encoding="utf-8") as f:
        scn = yaml.safe_load(f)
    gmap = amrmap.load_map(os.path.join(SCN_DIR, scn["map"]))
    x0, y0, x1, y1 = gmap.bounds()
    h = 5.0
    fig, ax = report_plots.new_figure(min(10.0, 1.6 + h * (x1 - x0) / (y1 - y0)), h)
    ax.imshow(gmap.occ.astype(np.uint8), origin="lower", extent=(x0, x1, y0, y1),
              cmap=ListedColormap(["white", "0.25"]), vmin=0, vmax=1, interpolation="nearest")
    robots = {int(r["id"]): r for r in scn["robots"]}
    for i, rid in enumerate(sorted(run.tracks)):
        tr = run.tracks[rid]
        c = f"C{i % 10}"
        ax.plot([p[1] for p in tr], [p[2] for p in tr], color=c, lw=1.2, label=f"robot {rid}")
        if rid in robots:
            sx, sy = robots[rid]["start"]
            gx, gy = robots[rid]["goal"]
            ax.plot([sx], [sy], "s", color=c, ms=5)
            ax.plot([gx], [gy], "*", color=c, ms=9, mec="k", mew=0.4)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(False)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
    ax.set_title(f"{run.scenario}, {run.mode}: true driven paths (TRUTH), start square, goal star; "
                 f"makespan {fmt_s(run.makespan)} s")
    return report_plots.save(fig, out, f"tracks_{run.scenario}",
                             f"true driven paths of {run.scenario}")


TRACKS_SCENARIO = "fleet_warehouse_10"


#: the A/B runs (one process): the default (timed) and --untimed; the energy cost on the
#: warehouse, which deadlocked the rules alone (issue 19's note)
AB_FLAGS: tuple[tuple[str, ...], ...] = ((), ("--untimed",))
AB_EXTRA: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("fleet_warehouse_10", ("--cost", "length=1,energy=1")),
    ("fleet_warehouse_10", ("--cost", "length=1,energy=1", "--untimed")),
    ("fleet_warehouse_10", ("--paper",)),
    ("fleet_warehouse_10", ("--paper", "--untimed")),
)


def ab_section(ab: Sequence[Run]) -> list[str]:
    """Timing around the robots of higher priority against the peer rules alone."""
    if not ab:
        return []
    lines = [
        "## Timing around the robots of higher priority, against the rules alone",
        "",
        "Each robot times its reference around the shared trajectories of the moving robots of "
        "higher priority (docs/fleet.md, \"Planning around the others\"); `--untimed` switches that "
        "off, leaving the peer rules and moving aside (the policy before). One process each; "
        "\"timings\" counts the timings searched and, in brackets, those with no safe timing (the "
        "robot then ran untimed and made way).",
        "",
        "| scenario | run | robots | at goal | beside a held goal | under way at the end | "
        "collisions robot-robot / robot-map | min separation m | makespan s | sum of arrivals s | "
        "periods held by the peer rules | periods waited as timed | timings (none safe) | moved aside |",
        "|" + "---|" * 14,
    ]
    for r in ab:
        lines.append(
            f"| {r.scenario} | {r.mode} | {r.robots} | {r.arrived} | {r.short} | {r.under_way} | "
            f"{r.robot_collisions} / {r.map_collisions} | {r.min_sep:.3f} | {fmt_s(r.makespan)} | "
            f"{fmt_s(r.sum_arrival)} | {r.peer_holds} | {r.timed_waits} | {r.timings} "
            f"({r.timing_failures}) | {r.asides} |")
    lines += [
        "",
        "- `--paper` rows: robots whose paper-mode planner finds no path fault at the start; they "
        "count as neither arrived nor under way.",
        "",
    ]
    return lines


def report(runs: Sequence[Run], central: Sequence[fleet_central.CentralResult] = (),
           out: str = "-", tracks_of: str = TRACKS_SCENARIO, ab: Sequence[Run] = ()) -> str:
    """The Markdown report."""
    ok = [r for r in runs if r.arrived + r.short == r.robots and r.robot_collisions == 0 and
          r.map_collisions == 0]
    lines = [
        "# The fleet benchmark (generated)",
        "",
        "Generated by `make bench-fleet` (`python -m amrtools.fleet_bench --out docs/reports/fleet_bench.md`); "
        "do not edit, re-run it. What is measured and how: the module's text "
        "(tools/amrtools/fleet_bench.py); the policy the robots follow: docs/fleet.md.",
        "",
        f"{len(ok)} of {len(runs)} runs: every robot arrived (at its goal, or beside it where a parked "
        "peer holds it) with no collision. "
        "A robot still under way at the end of a run (300 s) is a deadlock or a livelock.",
        "",
        "| scenario | run | robots | at goal | beside a held goal | moved aside | under way at the end | "
        "collisions robot-robot | robot-map | min separation m (required) | makespan s | "
        "sum of arrivals s | STATEs received | dropped | rejected (host / guard) | "
        "lock-step timeouts | late periods | wheel commands within limits | wall s |",
        "|" + "---|" * 19,
    ]
    one = next((r for r in runs if r.scenario == tracks_of and r.mode == "one process"
                and r.tracks), None)
    tracks = plot_tracks(one, out) if one is not None else ""
    for r in runs:
        lines.append(
            f"| {r.scenario} | {r.mode} | {r.robots} | {r.arrived} | {r.short} | {r.asides} | {r.under_way} | "
            f"{r.robot_collisions} | {r.map_collisions} | {r.min_sep:.3f} ({r.required_sep:.2f}) | "
            f"{fmt_s(r.makespan)} | {fmt_s(r.sum_arrival)} | {r.received} | {r.dropped} | "
            f"{r.host_rejected} / {r.guard_rejected} | {r.timeouts} | {r.late_periods} | "
            f"{'yes' if r.within_limits else 'no'} | {r.wall_s:.2f} |")
    lines += [
        "",
        "- A dropped STATE (`--peer-drop`, drawn on receipt) is gone: the robot keeps its distance",
        "  from the peer's last accepted pose grown by how far it could have driven since",
        "  (docs/fleet.md, \"Late, lost and false messages\"). So drops slow a fleet down; they do not",
        "  bring the robots closer than the required separation.",
        "- Moving aside (docs/fleet.md) is what gets the corridor swap through (the robot of lower",
        "  priority waits in the passing bay) and a parked robot off another's goal.",
        "- One process per robot runs in lock-step on the simulated time: each process waits for the",
        "  others' TICK of the period before and the TRAJ it names, and draws the drops as one process",
        "  does, so its rows equal the one-process rows (the same arrivals, times and drops; only the",
        "  wall time differs). `amr-lockstep-check` (amrtools.lockstep_check) counts that over repeated",
        "  runs.",
        "",
    ]
    if tracks:
        lines += [tracks, ""]
    lines += ab_section(ab)
    lines += central_section(runs, central, plot_times(runs, central, out))
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Run the fleet scenarios every way and write the fleet "
                                             "benchmark report (Markdown).")
    sim.add_argument(ap)
    ap.add_argument("--scenario", action="append", metavar="NAME",
                    help="a scenario of maps/scenarios (repeatable; default: the fleet scenarios and case_b)")
    ap.add_argument("--no-realtime", action="store_true", help="skip the 5 Hz run (about 70 s)")
    ap.add_argument("--no-ab", action="store_true",
                    help="skip the runs with the timing switched off (--untimed) and the warehouse "
                         "with an energy cost and in paper mode (about 10 s)")
    ap.add_argument("--no-central", action="store_true",
                    help="skip the centralised reference (fleet_central, about 2 min)")
    ap.add_argument("--tracks", default=TRACKS_SCENARIO, metavar="NAME",
                    help="the scenario whose driven paths (one process) are plotted "
                         f"(default {TRACKS_SCENARIO})")
    ap.add_argument("--out", default=os.path.join(REPORTS, "fleet_bench.md"),
                    help="the report (default docs/reports/fleet_bench.md; '-' for stdout)")
    a = ap.parse_args(argv)
    try:
        amr_sim = sim.require(sim.locate(a.amr_sim))
        names = a.scenario or list(DEFAULT_SCENARIOS)
        for n in names:
            if not os.path.isfile(os.path.join(SCN_DIR, n + ".yaml")):
                raise FleetBenchError(f"--scenario: no maps/scenarios/{n}.yaml")
        runs: list[Run] = []
        with tempfile.TemporaryDirectory(prefix="amr_fleet_") as work:
            for n in names:
                for processes in (False, True):
                    for drop in (0.0, 0.1):
                        runs.append(run_scenario(amr_sim, n, processes, drop, work))
                        print(f"{n}: {runs[-1].mode}: {runs[-1].arrived}/{runs[-1].robots} at goal",
                              file=sys.stderr)
            if not a.no_realtime and "fleet_warehouse_10" in names:
                runs.append(run_scenario(amr_sim, "fleet_warehouse_10", True, 0.0, work, realtime=True))
            ab: list[Run] = []
            if not a.no_ab:
                cases = [(n, f) for n in names for f in AB_FLAGS] + [c for c in AB_EXTRA if c[0] in names]
                for n, f in cases:
                    ab.append(run_scenario(amr_sim, n, False, 0.0, work, flags=f))
                    print(f"{n}: {ab[-1].mode}: {ab[-1].arrived}/{ab[-1].robots} at goal", file=sys.stderr)
        central: list[fleet_central.CentralResult] = []
        if not a.no_central:
            for n in names:
                central.append(fleet_central.solve(fleet_central.load_problem(os.path.join(SCN_DIR, n + ".yaml"))))
                best = central[-1].best
                print(f"{n}: centralised reference: makespan "
                      f"{fleet_central.fmt_s(best.makespan if best else None)} s "
                      f"({central[-1].seconds:.0f} s)", file=sys.stderr)
        text = report(runs, central, a.out, a.tracks, ab)
    except (FleetBenchError, fleet_central.CentralError, sim.SimError, ValueError, OSError,
            subprocess.TimeoutExpired) as e:
        print(f"amr-fleet-bench: {e}", file=sys.stderr)
        return 1
    write_output(a.out, text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
