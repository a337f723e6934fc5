"""The centralised reference of the fleet benchmark (tools/amrtools/fleet_central.py): tiny
hand-made cases whose answers are computed by hand, and the independent plan checker."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest

from amrtools import amrmap, fleet_central as fc
from amrtools.paths import REPO

V, TS = 0.4, 0.2      # firmware defaults: v_max (trajectory.h) and the control period
STEP = V * TS


def empty_map(w: float, h: float) -> amrmap.GridMap:
    return amrmap.GridMap(np.zeros((round(h / 0.05), round(w / 0.05)), dtype=bool), 0.05, (0.0, 0.0))


def corridor_with_bay() -> amrmap.GridMap:
    """A corridor 0.5 m wide (y 0.8-1.3: robot centres only at y 0.95-1.15 at c = 0.15), x 0.5-5.5,
    with a bay 1 x 0.6 m above it at x 2.5-3.5 (fleet_maps.py's corridor, shorter)."""
    occ = np.ones((48, 120), dtype=bool)
    occ[16:26, 10:110] = False      # y 0.8-1.3, x 0.5-5.5
    occ[26:38, 50:70] = False       # y 1.3-1.9, x 2.5-3.5
    return amrmap.GridMap(occ, 0.05, (0.0, 0.0))


def solve(gmap, robots, orders=None) -> fc.CentralResult:
    prob = fc.Problem("t", gmap, 0.15, [fc.Robot(i, s, g) for i, (s, g) in enumerate(robots)])
    return fc.solve(prob, n_random=0, orders=orders, bounds=False)


def ticks(d: float) -> int:
    return math.ceil(d / STEP - 1e-9)


@pytest.mark.parametrize("goal", [(4.1, 1.0), (4.13, 1.0), (0.5, 2.7)])
def test_single_robot_on_an_empty_map_arrives_after_distance_over_v_max_rounded_up_to_periods(goal):
    start = (0.5, 1.0)
    res = solve(empty_map(5.0, 3.0), [(start, goal)])
    best = res.best
    assert best is not None and best.ok
    assert best.makespan == pytest.approx(ticks(math.dist(start, goal)) * TS)
    assert best.sum_arrival == best.makespan


def test_single_robot_on_the_diagonal_is_slowed_by_the_lattice_to_0943_v_max():
    # (2, 2) cells a period is the fastest diagonal move (3 cells = v_max Ts): 1.6 m each way
    # takes 1.6 / (2 x 0.08 / 3) = 30 periods, not ceil(2.263 / 0.08) = 29
    res = solve(empty_map(3.0, 3.0), [((0.5, 0.5), (2.1, 2.1))])
    assert res.best.makespan == pytest.approx(30 * TS)
    assert res.best.makespan > ticks(1.6 * math.sqrt(2)) * TS


def test_start_equal_to_goal_arrives_at_time_zero():
    res = solve(empty_map(3.0, 3.0), [((1.0, 1.0), (1.0, 1.0))])
    assert res.best.makespan == 0.0


def test_corridor_swap_lower_priority_robot_waits_in_the_bay_and_makespan_is_the_first_robots_trip():
    # robot 0 (first) drives 0.9 -> 5.1 unhindered: 4.2 m = 53 periods; robot 1 (3.9 -> 1.9)
    # must let it pass, which it can only do in the bay; it still arrives earlier
    r0, r1 = ((0.9, 1.05), (5.1, 1.05)), ((3.9, 1.05), (1.9, 1.05))
    res = solve(corridor_with_bay(), [r0, r1], orders=[("id", (0, 1)), ("reverse", (1, 0))])
    first, reverse = res.orders
    assert first.ok
    assert first.makespan == pytest.approx(ticks(4.2) * TS) == pytest.approx(10.6)
    p0, p1 = first.plans
    assert p0.arrival == first.makespan and p1.arrival < p0.arrival
    n = min(len(p0.path), len(p1.path))
    flip = next(t for t in range(n) if p1.path[t, 0] < p0.path[t, 0])   # robot 1 now on the left
    for t in (flip - 1, flip):
        assert p1.path[t, 1] > 1.15 and 2.5 < p1.path[t, 0] < 3.5, "robot 1 is in the bay"
    # the other order: robot 1 parks at 1.9, on robot 0's only way (the corridor holds one robot)
    assert reverse.plans is None and "robot 0" in reverse.reason


def test_order_matters_when_a_goal_lies_on_another_robots_path():
    # A (1, 1) -> (5, 1); B (3, 3) -> (3, 1), on A's straight path
    a, b = ((1.0, 1.0), (5.0, 1.0)), ((3.0, 3.0), (3.0, 1.0))
    res = solve(empty_map(6.0, 4.0), [a, b], orders=[("A first", (0, 1)), ("B first", (1, 0))])
    a_first, b_first = res.orders
    assert a_first.ok and b_first.ok
    pa, pb = a_first.plans
    assert pa.arrival == pytest.approx(ticks(4.0) * TS)             # 50 periods, straight
    # lower bound: B may stand at (3, 1) only once A is 0.3 m past it: x_A = 1 + 0.4 t >= 3.3,
    # t >= 5.75 s, i.e. period 29 (5.8 s). Upper bound, a plan by hand: B drives down to
    # (3, 1.4) (20 periods), waits there, and from period 26 (A at x 3.08) drives the last 0.4 m
    # straight down in 5 periods, always >= 0.339 m from A: it stands at the goal at 6.2 s
    assert 5.8 - 1e-9 <= pb.arrival <= 6.2 + 1e-9
    assert pb.arrival > ticks(2.0) * TS                              # B had to wait for A
    qb, qa = b_first.plans
    assert qb.arrival == pytest.approx(ticks(2.0) * TS)             # 25 periods, straight down
    # A must go round the disc of radius 0.3 about B parked at (3, 1): at least two tangents of
    # sqrt(2^2 - 0.3^2) and the arc between them
    r, d = 0.3, 2.0
    around = 2 * math.sqrt(d * d - r * r) + r * (math.pi - 2 * math.acos(r / d))
    assert qa.arrival >= ticks(around) * TS
    assert b_first.makespan > a_first.makespan


def plan(i: int, pts, beside: bool = False) -> fc.RobotPlan:
    p = np.array(pts, dtype=float)
    return fc.RobotPlan(i, p, (float(p[-1, 0]), float(p[-1, 1])), beside)


def two_robot_problem(starts, goals) -> fc.Problem:
    return fc.Problem("t", empty_map(4.0, 3.0), 0.15, [fc.Robot(i, s, g) for i, (s, g) in
                                                        enumerate(zip(starts, goals))])


def test_checker_accepts_two_robots_kept_apart():
    a = [(1.0, 1.0), (1.08, 1.0)]
    b = [(1.0, 1.5), (1.0, 1.5)]
    prob = two_robot_problem([a[0], b[0]], [a[-1], b[-1]])
    assert fc.check_plans(prob, [plan(0, a), plan(1, b)]) == []


def test_checker_catches_two_robots_at_one_place_at_one_time():
    a = [(1.0 + 0.08 * k, 1.0) for k in range(11)]            # (1, 1) -> (1.8, 1)
    b = [(1.4, 1.4 - 0.08 * k) for k in range(11)]            # (1.4, 1.4) -> (1.4, 0.6)
    prob = two_robot_problem([a[0], b[0]], [a[-1], b[-1]])
    bad = fc.check_plans(prob, [plan(0, a), plan(1, b)])
    assert len(bad) == 1 and "robots 0 and 1" in bad[0]


def test_checker_catches_a_collision_between_samples_only():
    # 0.3008 m apart at both ticks, 0.29 m half way: the motions cross, the samples do not
    a = [(1.0, 1.0), (1.08, 1.0)]
    b = [(1.08, 1.29), (1.0, 1.29)]
    assert math.dist(a[0], b[0]) >= 0.3 and math.dist(a[1], b[1]) >= 0.3
    prob = two_robot_problem([a[0], b[0]], [a[-1], b[-1]])
    bad = fc.check_plans(prob, [plan(0, a), plan(1, b)])
    assert len(bad) == 1 and "between t = 0.0 and 0.2 s" in bad[0]


def test_checker_catches_a_robot_parked_on_anothers_way_after_its_plan_ends():
    a = [(1.0, 1.0)]                                           # parked at its start for ever
    b = [(2.0 - 0.08 * k, 1.0) for k in range(13)]             # drives up to 0.04 m from it
    prob = two_robot_problem([a[0], b[0]], [a[-1], b[-1]])
    assert any("robots 0 and 1" in m for m in fc.check_plans(prob, [plan(0, a), plan(1, b)]))


def test_checker_catches_a_wall_a_too_fast_step_and_a_wrong_goal():
    occ = np.zeros((60, 80), dtype=bool)
    occ[:, 30:32] = True                                       # a wall at x 1.5-1.6
    prob = fc.Problem("t", amrmap.GridMap(occ, 0.05, (0.0, 0.0)), 0.15,
                      [fc.Robot(0, (1.0, 1.0), (2.0, 1.0)), fc.Robot(1, (1.0, 2.0), (1.0, 2.5))])
    through = [(1.0 + 0.08 * k, 1.0) for k in range(13)] + [(2.0, 1.0)]
    jump = [(1.0, 2.0), (1.0, 2.3), (1.0, 2.4)]               # 0.3 m in one period; ends short
    bad = fc.check_plans(prob, [plan(0, through), plan(1, jump)])
    assert any("robot 0: breaks the clearance" in m for m in bad)
    assert any("robot 1: a step of 0.3000 m" in m for m in bad)
    assert any("robot 1: does not end at its goal" in m for m in bad)


def test_fleet_corridor_swap_reference_is_checked_and_not_faster_than_each_robot_alone():
    prob = fc.load_problem(os.path.join(REPO, "maps", "scenarios", "fleet_corridor_swap.yaml"))
    res = fc.solve(prob)
    best = res.best
    assert best is not None and best.ok
    # the lower bound: each robot alone on its exact shortest path (refpath) at v_max
    assert res.lower_makespan is not None and best.makespan >= res.lower_makespan - 1e-9
    assert best.sum_arrival >= res.lower_sum - 1e-9
    # 8.2 m each way: neither can beat 8.2 / 0.4 = 20.5 s, and one of them goes into the bay
    assert best.makespan >= 20.6 - 1e-9
    assert max(p.path[:, 1].max() for p in best.plans) > 1.3


def test_shared_goal_second_robot_stops_beside_it_at_the_separation():
    a, b = ((1.0, 1.0), (2.5, 1.5)), ((4.0, 1.0), (2.5, 1.5))
    res = solve(empty_map(5.0, 3.0), [a, b], orders=[("id", (0, 1))])
    o = res.orders[0]
    assert o.ok
    pa, pb = o.plans
    assert not pa.beside and pb.beside
    d = math.dist(pb.goal, (2.5, 1.5))
    assert 0.3 <= d <= 0.3 + 3 * fc.H


def test_cli_prints_each_order_and_exit_0(capsys):
    path = os.path.join(REPO, "maps", "scenarios", "fleet_parked_goal.yaml")
    assert fc.main([path]) == 0
    out = capsys.readouterr().out
    assert "| fleet_parked_goal | id order: 0 1 |" in out and "reverse id order: 1 0" in out


def test_cli_bad_order_is_one_line_exit_1(capsys):
    path = os.path.join(REPO, "maps", "scenarios", "fleet_parked_goal.yaml")
    assert fc.main([path, "--order", "0,5"]) == 1
    assert "--order" in capsys.readouterr().err
