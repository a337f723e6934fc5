"""What a run's commands ask of a real robot (issue 15, item 8; docs/equations.md "Motion
limits"; sim_host/motion.h).

Every metric of the run summary is recomputed here from the LCM log alone, with numpy: the
command of each period is the WHEEL_CMD published with that period's STATE (same utime), or
the robot at rest when there is none (the mission publishes WHEEL_CMD only while it tracks;
in every other state it has stopped the motors). The period before the first is at rest.
Also: the acceleration each WHEEL_CMD logs is the real one, (v_k - v_{k-1}) / Ts, for a stop
or a hold too (item 4); and the recomputation counts a limit exceeded on a made-up sequence.
"""
from __future__ import annotations

import json
import os
import subprocess
from dataclasses import dataclass

import numpy as np
import pytest

from amrtools import amrlog

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASE_A = ["--map", os.path.join(ROOT, "maps", "case_a.yaml"), "--start", "0.75,7.5",
          "--goal", "4.7,3.0"]
CASE_B = ["--scenario", os.path.join(ROOT, "maps", "scenarios", "case_b.yaml")]
METRICS = ("max_angular_acceleration", "max_linear_acceleration", "max_jerk", "max_wheel_torque",
           "max_torque_rate")
F = np.float32


@dataclass
class Commands:
    """One robot's command per period (float32, as sent)."""

    v: np.ndarray
    w: np.ndarray
    v_r: np.ndarray
    v_l: np.ndarray
    tau_r: np.ndarray
    tau_l: np.ndarray
    acc_lin: np.ndarray  # as logged (nan where no WHEEL_CMD was published: at rest)
    acc_ang: np.ndarray


def read_commands(log: str) -> dict[int, Commands]:
    """robot id -> its commands, one per STATE (the last STATE, published at rest after the
    mission ended, is a period of its own only in the log: it is at rest and changes nothing)."""
    import lcm
    msgs = amrlog.import_msgs()
    states: dict[int, list[int]] = {}
    cmds: dict[int, dict[int, object]] = {}
    for ev in lcm.EventLog(log, "r"):
        prefix, _, topic = ev.channel.partition("/")
        if not prefix.startswith("AMR"):
            continue
        rid = int(prefix[3:])
        if topic == "STATE":
            states.setdefault(rid, []).append(msgs.state_t.decode(ev.data).utime)
        elif topic == "WHEEL_CMD":
            c = msgs.wheel_cmd_t.decode(ev.data)
            cmds.setdefault(rid, {})[c.utime] = c
    out = {}
    for rid, times in states.items():
        got = [cmds.get(rid, {}).get(t) for t in times]
        col = {k: np.array([getattr(c, k) if c else 0.0 for c in got], dtype=F)
               for k in ("v", "w", "v_r", "v_l", "tau_r", "tau_l")}
        logged = {k: np.array([getattr(c, k) if c else np.nan for c in got], dtype=F)
                  for k in ("acc_lin", "acc_ang")}
        out[rid] = Commands(**col, **logged)
    return out


def metrics(c: Commands, ts: float, lim: dict) -> dict:
    """The summary's metrics of a command sequence (motion.h's definitions, in float32)."""
    ts = F(ts)
    prev = lambda a, k=1: np.concatenate([np.zeros(k, dtype=F), a[:-k]])  # noqa: E731
    acc = (c.v - prev(c.v)) / ts
    alpha = (c.w - prev(c.w)) / ts
    jerk = (c.v - F(2) * prev(c.v) + prev(c.v, 2)) / (ts * ts)
    rate = np.maximum(np.abs(c.tau_r - prev(c.tau_r)), np.abs(c.tau_l - prev(c.tau_l))) / ts
    forward = (prev(c.v) > 0) & (c.v > 0)
    flips = (c.v_r * prev(c.v_r) < 0) | (c.v_l * prev(c.v_l) < 0)
    tol = F(1) + F(lim["tolerance"])

    def over(x: np.ndarray, limit: float) -> np.ndarray:
        return np.abs(x) > F(limit) * tol

    bad = (over(c.v, lim["v_max"]) | over(acc, lim["a_max"]) | over(c.w, lim["w_max"])
           | over(alpha, lim["alpha_max"]) | over(c.v_r, lim["wheel_max"])
           | over(c.v_l, lim["wheel_max"]))
    if "wheel_torque_max" in lim:  # each wheel's torque (Eqs. 29-30), the robot's limit
        bad |= over(np.maximum(np.abs(c.tau_r), np.abs(c.tau_l)), lim["wheel_torque_max"])
    return {"max_angular_acceleration": float(np.abs(alpha).max()),
            "max_linear_acceleration": float(np.abs(acc).max()),
            "max_jerk": float(np.abs(jerk).max()),
            "max_wheel_torque": float(np.maximum(np.abs(c.tau_r), np.abs(c.tau_l)).max()),
            "max_torque_rate": float(rate.max()),
            "wheel_reversals": int((forward & flips).sum()),
            "limit_violations": int(bad.sum())}


def run(amr_sim: str, tmp_path, args: list[str], name: str) -> tuple[dict, str]:
    log = str(tmp_path / f"{name}.lcm")
    p = subprocess.run([amr_sim, "run", *args, "--lcm-url", "none", "--log", log],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout), log


def check_against_log(summary: dict, cmds: Commands) -> None:
    lim = summary["limits"]
    mine = metrics(cmds, lim["ts"], lim)
    for k in METRICS:
        assert summary[k] == pytest.approx(mine[k], rel=1e-5, abs=1e-6), k
    assert summary["wheel_reversals"] == mine["wheel_reversals"]
    assert summary["limit_violations"] == mine["limit_violations"]
    # the acceleration logged is the real one: a stop or a hold logs its step to rest
    ts = F(lim["ts"])
    prev_v = np.concatenate([[F(0)], cmds.v[:-1]])
    prev_w = np.concatenate([[F(0)], cmds.w[:-1]])
    sent = ~np.isnan(cmds.acc_lin)
    np.testing.assert_allclose(cmds.acc_lin[sent], ((cmds.v - prev_v) / ts)[sent], atol=1e-4)
    np.testing.assert_allclose(cmds.acc_ang[sent], ((cmds.w - prev_w) / ts)[sent], atol=1e-3)


def test_case_a_metrics_match_the_log(amr_sim, tmp_path):
    out, log = run(amr_sim, tmp_path, CASE_A, "case_a")
    assert out["limits"] == pytest.approx({"v_max": 0.4, "a_max": 0.5, "w_max": 4.8,
                                           "alpha_max": 2.0, "wheel_max": 0.6,
                                           "wheel_hw_max": 1.0, "force_max": 1.13 * 0.5,
                                           "torque_max": 0.36 * 2.0,
                                           "wheel_torque_max": 1.0,  # robots/paper.yaml's
                                           "ts": 0.2, "tolerance": 1e-3})
    check_against_log(out, read_commands(log)[0])


def test_case_b_metrics_match_the_log_per_robot(amr_sim, tmp_path):
    out, log = run(amr_sim, tmp_path, CASE_B, "case_b")
    cmds = read_commands(log)
    assert len(out["robots"]) == 2
    for r in out["robots"]:
        check_against_log(r, cmds[r["id"]])
    # the robot that holds for the other brakes to rest along its path within the limits
    # (issue 15 item 5; before, it stopped from speed in one period, |a| = v / Ts = 2 m/s^2)
    assert max(r["max_linear_acceleration"] for r in out["robots"]) <= 0.5 * (1 + 1e-3)
    assert sum(r["limit_violations"] for r in out["robots"]) == 0
    assert sum(r["peer_holds"] for r in out["robots"]) > 0


def synthetic(v: list[float], w: list[float], L: float = 0.25) -> Commands:
    v_a, w_a = np.array(v, dtype=F), np.array(w, dtype=F)
    z = np.zeros_like(v_a)
    return Commands(v_a, w_a, v_a + w_a * F(L / 2), v_a - w_a * F(L / 2), z, z, z, z)


LIM = {"v_max": 0.4, "a_max": 0.5, "w_max": 4.8, "alpha_max": 2.0, "wheel_max": 0.6,
       "tolerance": 1e-3}


def test_recomputation_counts_what_exceeds_a_limit():
    # within every limit: 0.1 m/s steps (0.5 m/s^2), a gentle turn
    ok = metrics(synthetic([0.1, 0.2, 0.3, 0.3, 0.2, 0.1, 0.0], [0, 0.2, 0.4, 0.4, 0.2, 0, 0]),
                 0.2, LIM)
    assert ok["limit_violations"] == 0 and ok["wheel_reversals"] == 0
    assert ok["max_linear_acceleration"] == pytest.approx(0.5, rel=1e-5)
    # a stop from 0.4 m/s in one period (-2 m/s^2), then a turn rate step of 1 rad/s (5 rad/s^2)
    seq = synthetic([0.1, 0.2, 0.3, 0.4, 0.0, 0.0], [0, 0, 0, 0, 0, 1.0])
    m = metrics(seq, 0.2, LIM)
    assert m["max_linear_acceleration"] == pytest.approx(2.0, rel=1e-5)
    assert m["max_angular_acceleration"] == pytest.approx(5.0, rel=1e-5)
    assert m["max_jerk"] == pytest.approx(0.5 / 0.04, rel=1e-5)  # |0 - 0.8 + 0.3| / Ts^2
    assert m["limit_violations"] == 2
    # a tight arc: the inner wheel turns backwards while the robot drives forward
    arc = metrics(synthetic([0.2, 0.2, 0.2], [0.0, 0.4, 2.0]), 0.2, LIM)
    assert arc["wheel_reversals"] == 1  # v_l 0.2 -> 0.15 -> -0.05
    # the start from rest (1 m/s^2) and the step to 2 rad/s (8 rad/s^2); 2 rad/s^2 is the limit
    assert arc["limit_violations"] == 2


def test_amr_plot_draws_the_summary_limits(amr_sim, tmp_path):
    from amrtools import amr_plot
    out, log = run(amr_sim, tmp_path, CASE_A, "plot")
    summary = tmp_path / "run.json"
    summary.write_text(json.dumps(out))
    lim = amr_plot.read_limits(str(summary))
    assert lim["v_max"] == [pytest.approx(0.4)] and lim["wheel_hw_max"] == [1.0]
    assert amr_plot.main([log, "--summary", str(summary), "--out", str(tmp_path / "fig")]) == 0
    assert (tmp_path / "fig" / "fig07_wheel_speeds.png").stat().st_size > 0
    # the lines themselves: +-v_max on the V axes of Fig. 8
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    amr_plot.draw_limits(ax, lim, ["v_max"])
    ys = sorted(line.get_ydata()[0] for line in ax.get_lines())
    assert ys == pytest.approx([-0.4, 0.4])
    plt.close(fig)


def test_amr_plot_refuses_a_summary_without_limits(tmp_path, capsys):
    from amrtools import amr_plot
    bad = tmp_path / "plan.json"
    bad.write_text(json.dumps({"robots": [{"id": 0}]}))
    assert amr_plot.main([str(bad), "--summary", str(bad), "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "robots[0].limits" in err[0]
