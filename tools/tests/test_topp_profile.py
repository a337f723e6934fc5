"""The speed profile is time-optimal under every limit (issue 15, item 3): the reference
amr_sim run builds, sampled at 1 kHz (--reference-csv), against TOPP-RA (PyPI toppra, the
reference, not a dependency of the firmware) on the same geometric path with the same
constraints (amrtools.motion_dynamics.topp_duration: speed, acceleration, angular speed,
angular acceleration, each wheel's speed and torque through Eqs. 25-30): ours within 5 % of
its duration and, since the optimum cannot be beaten, not below it beyond its grid's error;
and 0 samples beyond a limit. On Case A, both robots of Case B, and on Case A with a robot
whose wheel torque binds (robots/paper.yaml with wheel_torque 0.04 N m)."""
from __future__ import annotations

import os

import numpy as np
import pytest

from amrtools import motion_dynamics as md, motion_report, sim

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CASE_A = ["--map", os.path.join(ROOT, "maps", "case_a.yaml"), "--start", "0.75,7.5",
          "--goal", "4.7,3.0"]
CASE_B = ["--scenario", os.path.join(ROOT, "maps", "scenarios", "case_b.yaml")]


def weak_torque_robot(tmp_path) -> str:
    text = open(os.path.join(ROOT, "robots", "paper.yaml"), encoding="utf-8").read()
    assert "wheel_torque: 1.0" in text
    path = tmp_path / "weak.yaml"
    path.write_text(text.replace("wheel_torque: 1.0", "wheel_torque: 0.04"), encoding="utf-8")
    return str(path)


def references(amr_sim: str, args: list[str], tmp_path) -> tuple[dict, dict]:
    csv = tmp_path / "ref.csv"
    p = sim.run(amr_sim, "run", [*args, "--lcm-url", "none", "--reference-csv", str(csv)],
                cwd=ROOT, timeout=300)
    assert p.returncode == 0, p.stderr
    return p.json(), motion_report.read_refs(str(csv))


@pytest.mark.parametrize("case", ["case_a", "case_b", "case_a_weak_torque"])
def test_profile_is_within_5_percent_of_toppra(amr_sim: str, tmp_path, case: str) -> None:
    args = {"case_a": CASE_A, "case_b": CASE_B, "case_a_weak_torque": CASE_A}[case]
    robot = os.path.join(ROOT, "robots", "paper.yaml")
    if case == "case_a_weak_torque":
        robot = weak_torque_robot(tmp_path)
        args = [*args, "--robot-model", robot]
    rb, lim = md.robot_from_yaml(robot)
    js, refs = references(amr_sim, args, tmp_path)
    assert refs
    peak_tau = 0.0
    for rid, rs in refs.items():
        for r in rs:
            t, v, w, s, th = r[:, 3], r[:, 7], r[:, 8], r[:, 9], r[:, 6]
            q = md.inverse_dynamics(t, v, w, rb)
            per, anyv, _ = md.violations(q, lim)
            assert anyv == 0, (rid, per)
            ours = float(t[-1] - t[0])
            topp, _, _ = md.topp_duration(s, th, rb, lim, full=True)
            assert np.isfinite(topp)
            assert ours <= 1.05 * topp, (rid, ours, topp)
            assert ours >= 0.98 * topp, (rid, ours, topp)
            peak_tau = max(peak_tau, float(np.max(np.abs(np.r_[q["tau_r"], q["tau_l"]]))))
    if case == "case_a_weak_torque":
        assert peak_tau >= 0.95 * 0.04       # the torque limit binds, and is kept
        strong, _ = references(amr_sim, CASE_A, tmp_path)
        assert js["duration_s"] > strong["duration_s"]
