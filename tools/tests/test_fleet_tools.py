"""The fleet scenarios' maps and the fleet benchmark (issue 19, items 5 and 6): the maps in
maps/ are what amrtools.fleet_maps writes, their geometry is what the scenarios say (a corridor
one robot wide, a door 0.6 m wide) checked on the grid with shapely-free numpy; the benchmark's
measurements of a real run agree with amr_sim's own summary, and its report says what failed."""
from __future__ import annotations

import math
import os
import subprocess

import numpy as np
import pytest

from amrtools import amrmap, fleet_bench, fleet_maps
from amrtools.paths import REPO

MAPS = os.path.join(REPO, "maps")


def test_maps_are_the_generators(tmp_path) -> None:
    assert fleet_maps.main(["--out", str(tmp_path)]) == 0
    for name in fleet_maps.MAPS:
        for ext in (".pgm", ".yaml"):
            with open(os.path.join(MAPS, name + ext), "rb") as a, open(tmp_path / (name + ext), "rb") as b:
                assert a.read() == b.read(), name + ext


def free_run(m: amrmap.GridMap, x: float, axis: int) -> float:
    """Length (m) of the free cells across the map at coordinate x (axis 1: a column at x)."""
    c = int((x - m.origin[axis ^ 1]) / m.resolution)
    line = ~m.occ[:, c] if axis == 1 else ~m.occ[c, :]
    best = run = 0
    for f in line:
        run = run + 1 if f else 0
        best = max(best, run)
    return best * m.resolution


def test_map_geometry() -> None:
    corridor = amrmap.load_map(os.path.join(MAPS, "fleet_corridor.yaml"))
    # one robot wide: 0.5 m of free cells across, so two robots (2 x 0.15 clearance and 0.30
    # apart) cannot pass; the bay makes it 1.1 m
    assert free_run(corridor, 2.0, 1) == pytest.approx(0.5)
    assert free_run(corridor, 5.0, 1) == pytest.approx(1.1)
    door = amrmap.load_map(os.path.join(MAPS, "fleet_door.yaml"))
    assert free_run(door, 4.1, 1) == pytest.approx(0.6)
    wh = amrmap.load_map(os.path.join(MAPS, "fleet_warehouse.yaml"))
    assert wh.occ.shape == (200, 280)
    assert wh.occ.sum() > 0.1 * wh.occ.size


def test_separation_of_made_up_tracks() -> None:
    tracks = {0: [(0, 0.0, 0.0), (1, 1.0, 0.0)], 1: [(0, 3.0, 0.0), (1, 1.5, 0.0), (2, 1.2, 0.0)]}
    # robot 0 stays at (1, 0) after its track ends
    assert fleet_bench.min_separation(tracks) == pytest.approx(0.2)
    assert fleet_bench.collision_pairs(tracks, 0.3) == 1
    assert fleet_bench.collision_pairs(tracks, 0.2) == 0
    assert math.isinf(fleet_bench.min_separation({0: tracks[0]}))


def test_a_run_measured(amr_sim: str, tmp_path) -> None:
    r = fleet_bench.run_scenario(amr_sim, "fleet_parked_goal", False, 0.0, str(tmp_path))
    # robot 1, parked on robot 0's goal, moves aside; robot 0 reaches it
    assert (r.robots, r.arrived, r.short, r.asides, r.under_way) == (2, 1, 1, 1, 0)
    assert r.robot_collisions == 0 and r.map_collisions == 0 and r.within_limits
    assert r.min_sep >= 0.30
    assert r.received > 0 and r.dropped == 0
    text = fleet_bench.report([r])
    assert "| fleet_parked_goal | one process | 2 | 1 | 1 | 1 | 0 | 0 | 0 |" in text
    assert "1 of 1 runs" in text


def test_bad_scenario_name(tmp_path, capsys) -> None:
    assert fleet_bench.main(["--scenario", "nope", "--out", str(tmp_path / "r.md")]) == 1
    assert "--scenario: no maps/scenarios/nope.yaml" in capsys.readouterr().err


def read_log(path: str) -> dict[str, list]:
    """channel -> decoded messages, in order."""
    import lcm
    from amrtools import amrlog
    msgs = amrlog.import_msgs()
    kinds = {"TRAJ": msgs.traj_t, "STATE": msgs.state_t}
    out: dict[str, list] = {}
    for ev in lcm.EventLog(path, "r"):
        topic = ev.channel.split("/")[-1]
        if topic in kinds:
            out.setdefault(ev.channel, []).append(kinds[topic].decode(ev.data))
    return out


def test_shared_trajectory_is_the_reference(amr_sim: str, tmp_path) -> None:
    """TRAJ (issue 19, items 1 and 2) against the reference the robot published period by
    period in its STATEs: sample k is where the reference is at the TRAJ's time + k dt, by the
    clock (the turn in place and any waits included), and a receiver interpolating between the
    samples is never further off than max_deviation. A STATE's reference is where the command
    of its period aims: where the robot is a period later."""
    log = str(tmp_path / "a.lcm")
    p = subprocess.run([amr_sim, "run", "--map", os.path.join(MAPS, "case_a.yaml"), "--start", "0.75,7.5",
                        "--goal", "4.7,3.0", "--lcm-url", "none", "--log", log],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    ch = read_log(log)
    (tr,) = ch["AMR0/TRAJ"]  # alone, on time: one timing for the whole run
    assert tr.seq == 1 and 2 <= tr.n_points <= 32
    per = tr.dt / 0.2
    assert abs(per - round(per)) < 1e-4 and round(per) >= 1
    assert (tr.n_points - 2) * tr.dt < tr.duration <= (tr.n_points - 1) * tr.dt + 1e-4
    assert (tr.x[tr.n_points - 1], tr.y[tr.n_points - 1]) == pytest.approx((4.7, 3.0), abs=1e-4)
    assert (tr.x[0], tr.y[0]) == pytest.approx((0.75, 7.5), abs=1e-4)
    matched = 0
    worst = 0.0
    for s in ch["AMR0/STATE"]:
        tau = (s.utime - tr.utime) * 1e-6 + 0.2
        if not s.has_ref or tau > tr.duration + 1e-4:
            continue
        q = tau / tr.dt
        if abs(q - round(q)) < 1e-4:
            assert (s.ref_x, s.ref_y) == pytest.approx((tr.x[round(q)], tr.y[round(q)]), abs=1e-4)
            matched += 1
        k = min(int(q), tr.n_points - 2)
        f = min(1.0, (tau - k * tr.dt) / (min((k + 1) * tr.dt, tr.duration) - k * tr.dt))
        lx = tr.x[k] + f * (tr.x[k + 1] - tr.x[k])
        ly = tr.y[k] + f * (tr.y[k + 1] - tr.y[k])
        worst = max(worst, math.hypot(s.ref_x - lx, s.ref_y - ly))
    assert matched >= tr.n_points - 2
    assert worst <= tr.max_deviation + 1e-4
    assert tr.max_deviation > 0.0  # Case A turns: the chords cut its corners


def test_a_replan_shares_a_new_trajectory(amr_sim: str, tmp_path) -> None:
    log = str(tmp_path / "door.lcm")
    p = subprocess.run([amr_sim, "run", "--scenario", os.path.join(MAPS, "scenarios", "dynamic_door.yaml"),
                        "--lcm-url", "none", "--log", log], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    trs = read_log(log)["AMR0/TRAJ"]
    # the plan's, then the ones shared while it brakes to rest for the
    # replan (each a new timing: the TRAJ is where the robot will be by the
    # clock) and the replan's
    seqs = [t.seq for t in trs]
    assert seqs == list(range(1, len(seqs) + 1)) and len(seqs) >= 2
    assert all(b.utime > a.utime for a, b in zip(trs, trs[1:]))
    # the last, the replan's, starts where the robot stopped, far from the start
    assert math.dist((trs[-1].x[0], trs[-1].y[0]), (trs[0].x[0], trs[0].y[0])) > 0.5
