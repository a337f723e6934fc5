"""The motion report (amrtools.motion_report, amrtools.motion_dynamics; issue 15 item 3):
the inverse dynamics of Eqs. 25-30 against hand-computed values, TOPP-RA against the
closed-form time-optimal profiles, amr_sim run --reference-csv, and a real report of Case A."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest

from amrtools import motion_dynamics as md, motion_report, sim

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
ROBOT, LIMITS = md.robot_from_yaml(os.path.join(ROOT, "robots", "paper.yaml"))
CASE_A = ["--map", os.path.join(ROOT, "maps", "case_a.yaml"), "--start", "0.75,7.5",
          "--goal", "4.7,3.0", "--lcm-url", "none"]


def test_paper_robot_file() -> None:
    assert (ROBOT.r, ROBOT.L, ROBOT.M, ROBOT.I) == (0.035, 0.25, 1.130, 0.36)
    assert LIMITS.w_max == pytest.approx(2 * 0.6 / 0.25)
    assert LIMITS.wheel_torque == 1.0


def test_inverse_dynamics_straight_line() -> None:
    """From rest at a = 0.5 m/s^2 on a line, Ts = 0.2 s: v_k = 0.1 k, w = 0.
    By hand: acc 0.5, F = 1.13 * 0.5 = 0.565 N, tau_a = 0, tau_R = tau_L = 0.035 * 0.565 / 2
    = 0.0098875 N m, wheel speeds v."""
    t = np.arange(1, 5) * 0.2
    q = md.inverse_dynamics(t, 0.1 * np.arange(1, 5), np.zeros(4), ROBOT)
    assert np.allclose(q["acc_lin"], 0.5) and np.allclose(q["acc_ang"], 0.0)
    assert np.allclose(q["force"], 0.565) and np.allclose(q["torque"], 0.0)
    assert np.allclose(q["tau_r"], 0.0098875) and np.allclose(q["tau_l"], 0.0098875)
    assert np.allclose(q["v_r"], q["v"]) and np.allclose(q["v_l"], q["v"])


def test_inverse_dynamics_circle() -> None:
    """A circle of radius R = 0.5 m, speeding up from rest at 0.5 m/s^2 (w = v / R), then at a
    constant 0.2 m/s. By hand, while speeding up: acc 0.5, dw/dt = 1 rad/s^2, F = 0.565 N,
    tau_a = 0.36 N m, tau_R = (0.035 * 0.565 + 0.28 * 0.36) / 2 = 0.0602875,
    tau_L = (0.019775 - 0.1008) / 2 = -0.0405125 N m; at constant speed every torque is 0 and
    the wheels run at 0.2 (1 +- 0.25) = 0.25, 0.15 m/s."""
    t = np.arange(1, 5) * 0.2
    v = np.array([0.1, 0.2, 0.2, 0.2])
    q = md.inverse_dynamics(t, v, v / 0.5, ROBOT)
    assert q["acc_lin"][:2] == pytest.approx([0.5, 0.5]) and q["acc_ang"][:2] == pytest.approx([1, 1])
    assert q["tau_r"][:2] == pytest.approx([0.0602875] * 2)
    assert q["tau_l"][:2] == pytest.approx([-0.0405125] * 2)
    assert np.allclose(q["tau_r"][2:], 0) and np.allclose(q["tau_l"][2:], 0)
    assert q["v_r"][2:] == pytest.approx([0.25, 0.25]) and q["v_l"][2:] == pytest.approx([0.15, 0.15])


def test_violations_count_beyond_the_tolerance() -> None:
    q = md.inverse_dynamics(np.array([0.0, 1.0]), np.array([0.4004, 0.4]), np.zeros(2), ROBOT,
                            v0=0.4004)
    per, anyv, peak = md.violations(q, LIMITS)
    assert per["speed"] == 0 and anyv == 0            # 0.1 % over: within the tolerance
    q = md.inverse_dynamics(np.array([0.0]), np.array([0.401]), np.zeros(1), ROBOT, v0=0.401)
    assert md.violations(q, LIMITS)[0]["speed"] == 1


@pytest.mark.parametrize("length", [2.0, 0.2])
def test_toppra_matches_the_trapezoid_and_triangle(length: float) -> None:
    """Straight segment from rest to rest under v_max 0.4, a_max 0.5: 2 m is a trapezoid
    (2 / 0.4 + 0.4 / 0.5 = 5.8 s), 0.2 m a triangle (2 sqrt(0.2 / 0.5) = 1.2649 s)."""
    s = np.linspace(0.0, length, 801)
    exact = md.trapezoid_time(length, LIMITS.v_max, LIMITS.a_max)
    assert exact == pytest.approx(5.8 if length == 2.0 else 2 * math.sqrt(0.4))
    for full in (True, False):
        got, legs, turns = md.topp_duration(s, np.zeros_like(s), ROBOT, LIMITS, full)
        assert (legs, turns) == (1, 0)
        assert got == pytest.approx(exact, rel=0.01)


def test_turn_in_place_is_bang_bang() -> None:
    """A stop, a turn in place by pi/2 and a straight leg: the turn is alpha-limited
    (pi/2 * 2 < 4.8^2: a triangle, 2 sqrt(pi/4) s)."""
    s = np.concatenate([np.zeros(50), np.linspace(0, 1, 400)])
    th = np.concatenate([np.linspace(0, math.pi / 2, 50), np.full(400, math.pi / 2)])
    segs = md.segments(s, th)
    assert [g.kind for g in segs] == ["turn", "move"]
    got, legs, turns = md.topp_duration(s, th, ROBOT, LIMITS)
    assert (legs, turns) == (1, 1)
    expect = 2 * math.sqrt((math.pi / 2) / 2.0) + md.trapezoid_time(1.0, 0.4, 0.5)
    assert got == pytest.approx(expect, rel=0.01)


def test_reference_csv_is_the_reference(amr_sim: str, tmp_path) -> None:
    """--reference-csv: the reference at 1 kHz, from rest to rest, at the planned speeds."""
    out = tmp_path / "ref.csv"
    p = sim.run_command([amr_sim, "run", *CASE_A, "--reference-csv", str(out)], timeout=60)
    assert p.returncode == 0, p.stderr
    refs = motion_report.read_refs(str(out))
    r = refs[0][0]
    assert np.allclose(np.diff(r[:-1, 3]), 1e-3, atol=2e-6)
    assert r[0, 7] == 0 and r[-1, 7] == 0 and r[:, 7].max() == pytest.approx(0.4, rel=1e-6)
    assert r[-1, 9] == pytest.approx(p.json()["trajectory_length"], rel=1e-6)
    assert math.dist(r[-1, 4:6], (4.7, 3.0)) < 1e-5


def test_reference_csv_write_failure_is_one_line(amr_sim: str) -> None:
    p = sim.run_command([amr_sim, "run", *CASE_A, "--reference-csv", "/dev/full"], timeout=60)
    assert p.returncode == 1 and p.stderr.count("\n") == 1
    assert "--reference-csv" in p.stderr and "/dev/full" in p.stderr


def test_case_a_report(amr_sim: str, tmp_path) -> None:
    """A real report of Case A alone: the numbers the issue asks for, and the figures."""
    out = tmp_path / "motion.md"
    assert motion_report.main(["--amr-sim", amr_sim, "--only", "case-a", "--jobs", "1",
                               "--out", str(out)]) == 0
    text = out.read_text()
    for t in motion_report.TARGETS:
        assert t in text
    assert "| Case A |" in text and "TOPP-RA" in text
    assert (tmp_path / "img" / "motion_case_a_reference.png").exists()
    row = next(line for line in text.splitlines() if line.startswith("| Case A | 1 |"))
    cells = [c.strip() for c in row.split("|")]
    ours, ratio, kin_ratio = float(cells[4]), float(cells[7]), float(cells[9])
    # within 5 % of TOPP-RA's time-optimal duration under every limit, and not faster than
    # the optimum beyond its grid's error; the generator's old limits (without dw/dt and the
    # torques along the legs) are looser, so ours is no faster than that optimum either
    assert 10 < ours < 40 and 0.98 <= ratio <= 1.05 and kin_ratio >= 0.98
