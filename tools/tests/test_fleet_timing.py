"""Planning around the others (issue 19, item 2; docs/fleet.md "Planning around the others").

The guarantee, checked on the shared trajectories themselves (the TRAJ messages of an LCM
log) with an interpolation of our own (numpy): whenever a robot's latest TRAJ is timed, it
keeps peer_separation + peer_margin (0.48 m) from the latest TRAJ of every robot it was
timed around (a moving robot of lower id, not the one it is making way for; or one making
way for it), at every period from its timing until either robot shares a new one. Then the
effects: the warehouse with an energy cost, which deadlocked the peer rules alone, arrives;
in the corridor swap the robot of higher priority waits for the one making way for it; and
the timing is what removes the holds (--untimed against the default)."""
from __future__ import annotations

import bisect
import json
import math
import os
import subprocess

import numpy as np
import pytest

from amrtools import amrlog
from test_fleet import SCN
from test_fleet_tools import read_log

TS = 0.2
KEEP = 0.30 + 0.18  # peer_separation + peer_margin at the default clearance (docs/fleet.md)
MOVING = (1, 2)     # PLAN, TRACK (amrlog.MISSION_STATES)


def run(amr_sim: str, scenario: str, log: str, *extra: str) -> dict:
    p = subprocess.run([amr_sim, "run", "--scenario", os.path.join(SCN, scenario + ".yaml"),
                        "--lcm-url", "none", "--log", log, "--max-time", "300", *extra],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode in (0, 2), p.stderr
    return json.loads(p.stdout)


def read(log: str) -> tuple[dict[int, list], dict[int, list[tuple[float, int]]]]:
    """robot -> its TRAJs in order; robot -> [(time s, mission state)] from its STATEs."""
    trajs: dict[int, list] = {}
    states: dict[int, list[tuple[float, int]]] = {}
    for channel, msgs in read_log(log).items():
        prefix, _, topic = channel.partition("/")
        rid = int(prefix[3:])
        if topic == "TRAJ":
            trajs[rid] = msgs
        else:
            states[rid] = [(s.utime * 1e-6, s.mission_state) for s in msgs]
    return trajs, states


def position(tr, t: np.ndarray) -> np.ndarray:
    """Where TRAJ tr puts its robot at times t (s): linear between samples, clamped at both ends."""
    times = tr.utime * 1e-6 + tr.dt * np.arange(tr.n_points)
    return np.stack([np.interp(t, times, np.asarray(tr.x[:tr.n_points])),
                     np.interp(t, times, np.asarray(tr.y[:tr.n_points]))], axis=1)


def latest(items: list, key, t: float):
    """The last of items (sorted by key) with key <= t, or None."""
    i = bisect.bisect_right([key(x) for x in items], t + 1e-9)
    return items[i - 1] if i > 0 else None


def state_at(states: list[tuple[float, int]], t: float) -> int:
    s = latest(states, lambda x: x[0], t)
    return s[1] if s is not None else 0


def check_timed(trajs: dict[int, list], states: dict[int, list[tuple[float, int]]]) -> tuple[int, float]:
    """(windows checked, the smallest distance in them) over every timed TRAJ and every robot
    it was timed around."""
    windows, worst = 0, math.inf
    for i, mine in trajs.items():
        for k, a in enumerate(mine):
            if not a.timed:
                continue
            t0 = a.utime * 1e-6
            t_next_a = mine[k + 1].utime * 1e-6 if k + 1 < len(mine) else math.inf
            for j, theirs in trajs.items():
                # what robot i had heard of j when it made a: j's TRAJ and STATE a period before
                b = latest(theirs, lambda x: x.utime * 1e-6, t0 - TS)
                if j == i or b is None or state_at(states[j], t0 - TS) not in MOVING:
                    continue
                constrained = (j < i and a.making_way_for != j) or b.making_way_for == i
                if not constrained:
                    continue
                later = [x.utime * 1e-6 for x in theirs if x.utime > b.utime]
                t1 = min(t_next_a, later[0] if later else math.inf,
                         t0 + a.duration + 1.0, b.utime * 1e-6 + b.duration + 1.0)
                t = np.arange(t0 + TS, t1 - 1e-9, TS)
                if t.size == 0:
                    continue
                d = np.hypot(*(position(a, t) - position(b, t)).T)
                windows += 1
                worst = min(worst, float(d.min()))
    return windows, worst


@pytest.mark.parametrize("scenario", ["fleet_warehouse_10", "fleet_door_cross", "fleet_corridor_swap"])
def test_timed_trajectories_keep_apart(amr_sim: str, tmp_path, scenario: str) -> None:
    log = str(tmp_path / "f.lcm")
    out = run(amr_sim, scenario, log)
    assert out["success"], out
    windows, worst = check_timed(*read(log))
    assert windows >= 2, windows          # the check is not vacuous
    assert worst >= KEEP - 1e-3, worst


def fake_traj(utime_s: float, xs: list[float], ys: list[float], timed: int = 1, way: int = -1):
    t = amrlog.import_msgs().traj_t()
    t.utime, t.seq, t.n_points, t.dt = int(utime_s * 1e6), 1, len(xs), TS
    t.duration = TS * (len(xs) - 1)
    t.x = xs + [0.0] * (32 - len(xs))
    t.y = ys + [0.0] * (32 - len(ys))
    t.making_way_for, t.timed = way, timed
    return t


def test_the_check_sees_a_crossing() -> None:
    """The checker itself: robot 1's timed TRAJ crosses robot 0's at the same period (0.1 m
    apart at t = 1 s); robot 1 making way for robot 0 is not timed around it; robot 0 is."""
    r0 = fake_traj(0.0, [0.1 * k for k in range(11)], [0.0] * 11)
    r1 = fake_traj(0.2, [0.5] * 11, [0.5 - 0.1 * k for k in range(11)])
    states = {0: [(0.0, 2)], 1: [(0.0, 2)]}
    windows, worst = check_timed({0: [r0], 1: [r1]}, states)
    assert windows == 1 and worst < 0.2
    r1.making_way_for = 0
    assert check_timed({0: [r0], 1: [r1]}, states)[0] == 0
    r0b = fake_traj(0.4, r0.x[:11], r0.y[:11])
    assert check_timed({0: [r0b], 1: [r1]}, states)[0] == 1  # robot 0 timed around robot 1
    r1.timed = 0
    r1.making_way_for = -1
    assert check_timed({0: [r0], 1: [r1]}, {0: [(0.0, 3)], 1: [(0.0, 2)]})[0] == 0


def test_energy_cost_warehouse_arrives(amr_sim: str, tmp_path) -> None:
    """The failure issue 19's note left open: ten robots with an energy cost deadlocked with
    the policy before the timing (commit c1d788f: 2 of 10 arrived, 9021 periods held); now
    every robot arrives, with no collision."""
    out = run(amr_sim, "fleet_warehouse_10", str(tmp_path / "e.lcm"), "--cost", "length=1,energy=1")
    assert out["success"] and out["obstacle_collision_free"]
    assert all(r["state"] == "arrived" for r in out["robots"])
    assert out["min_separation"] >= out["required_separation"]


def test_robot_making_way_goes_first(amr_sim: str, tmp_path) -> None:
    """Corridor swap: robot 1 drives to the bay for robot 0 and says so on TRAJ; robot 0 times
    itself around that trajectory (it waits) instead of meeting robot 1 at the bay."""
    log = str(tmp_path / "c.lcm")
    out = run(amr_sim, "fleet_corridor_swap", log)
    assert out["success"]
    trajs, _ = read(log)
    assert any(t.making_way_for == 0 for t in trajs[1])
    r0 = next(r for r in out["robots"] if r["id"] == 0)
    assert r0["scheduled_waits"] > 0 and r0["peer_holds"] == 0


def test_timing_removes_the_holds(amr_sim: str, tmp_path) -> None:
    """The same scenario with --untimed (the peer rules and moving aside alone): robots are
    held by the rules many times more often; timed, they wait where their timing says."""
    timed = run(amr_sim, "fleet_door_cross", str(tmp_path / "t.lcm"))
    rules = run(amr_sim, "fleet_door_cross", str(tmp_path / "u.lcm"), "--untimed")
    assert timed["success"] and rules["success"] and rules["timed"] is False
    held = [sum(r["peer_holds"] for r in o["robots"]) for o in (timed, rules)]
    assert held[0] * 5 < held[1], held
    assert sum(r["scheduled_waits"] for r in timed["robots"]) > 0
    assert all(r["schedules"] == 0 for r in rules["robots"])
