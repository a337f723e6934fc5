"""The motion a reference asks of the robot, against its limits, and the time-optimal reference.

Written from the paper's equations (docs/equations.md; /work/shared/reference/paper.txt,
Eqs. 23-30) and the robot file (robots/paper.yaml), independently of the firmware's
implementation (firmware/src/kinematics.c), so that each can check the other.

* ``inverse_dynamics``: a sequence of platform speeds v_k and turn rates w_k at times t_k
  (Eqs. 23/24 give them from the path; the reference and the commands carry them) into
  accelerations (Eqs. 25, 26), force and torque (Eqs. 27, 28), the wheel torques (Eqs. 29,
  30) and the wheel rim speeds v +- w L / 2 (the kinematics of Eqs. 3-5: v = (v_r + v_l) / 2,
  w = (v_r - v_l) / L).
* ``violations``: samples beyond each limit, with a relative tolerance.
* ``topp_duration``: the time-optimal duration of the same geometric path under the same
  limits, by TOPP-RA (PyPI ``toppra``, the reference, not a dependency of the firmware), each
  stop-to-stop leg on its own and each turn in place by its closed-form bang-bang.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import yaml

#: relative tolerance of a limit (sim_host/motion.h SIM_MOTION_TOL: 0.1 % of the limit)
TOL = 1e-3
#: TOPP-RA's grid along a leg: this spacing in arc length (m), at least MIN_GRID intervals;
#: where TOPP-RA finds a leg infeasible on it (a tight fillet's curvature jump under
#: alpha_max), the finer ones after it are tried
TOPP_DS = 0.005
TOPP_DS_RETRY = (0.0025, 0.001)
MIN_GRID = 100
GRID_DKAPPA = 0.25  # 1/m: the most the curvature may change between two gridpoints
GRID_KAPPA_DS = 5e-4  # m: the spacing the curvature is measured on for that
#: samples closer than this in arc length are one point of the geometric path (m)
PATH_EPS = 1e-6
#: a turn in place moves the heading by more than this (rad) without moving along the path
TURN_EPS = 1e-6


@dataclass(frozen=True)
class Robot:
    """The body of robots/*.yaml: wheel radius r, axle length L (m), mass M (kg), inertia I."""

    r: float
    L: float
    M: float
    I: float


@dataclass(frozen=True)
class Limits:
    """The limits checked: platform speed, acceleration, turn rate, angular acceleration,
    each wheel's rim speed and each wheel's torque (None: the robot file has none)."""

    v_max: float
    a_max: float
    w_max: float
    alpha_max: float
    wheel_max: float
    wheel_torque: float | None = None


def robot_from_yaml(path: str) -> tuple[Robot, Limits]:
    """Body and limits of a robot file (robots/README.md); w_max = 2 wheel_speed / L."""
    with open(path, encoding="utf-8") as f:
        d = yaml.safe_load(f)
    rb = Robot(float(d["wheel_radius"]), float(d["axle_length"]), float(d["mass"]),
               float(d["inertia"]))
    lim = d["limits"]
    wheel = float(lim["wheel_speed"])
    return rb, Limits(float(lim["speed"]), float(lim["acceleration"]), 2.0 * wheel / rb.L,
                      float(lim["angular_acceleration"]), wheel,
                      float(lim["wheel_torque"]) if "wheel_torque" in lim else None)


def robot_from_run(js: dict) -> tuple[Robot, Limits]:
    """Body and limits of an `amr_sim run` summary: its robot_model, and the mission's limits
    (`limits`: the ones it plans its reference under) with the robot file's wheel torque."""
    rm = js["robot_model"]
    rb = Robot(float(rm["wheel_radius"]), float(rm["axle_length"]), float(rm["mass"]),
               float(rm["inertia"]))
    lim = js["limits"]
    tau = rm.get("limits", {}).get("wheel_torque")
    return rb, Limits(float(lim["v_max"]), float(lim["a_max"]), float(lim["w_max"]),
                      float(lim["alpha_max"]), float(lim["wheel_max"]),
                      None if tau is None else float(tau))


def inverse_dynamics(t: np.ndarray, v: np.ndarray, w: np.ndarray, rb: Robot,
                     v0: float = 0.0, w0: float = 0.0) -> dict[str, np.ndarray]:
    """Eqs. 25-30 along samples (t_k, v_k, w_k); the sample before the first is (v0, w0) one
    step before it (the robot at rest). T_s is each step t_k - t_{k-1} (the first: t_1 - t_0,
    or 1 for a single sample)."""
    t, v, w = (np.asarray(x, dtype=float) for x in (t, v, w))
    dt = np.diff(t)
    first = dt[0] if len(dt) else 1.0
    ts = np.concatenate([[first], dt])
    vp = np.concatenate([[v0], v[:-1]])
    wp = np.concatenate([[w0], w[:-1]])
    acc_lin = (v - vp) / ts                          # Eq. 25
    acc_ang = (w - wp) / ts                          # Eq. 26
    force = acc_lin * rb.M                           # Eq. 27
    torque = acc_ang * rb.I                          # Eq. 28
    k = 2.0 * rb.r / rb.L
    tau_r = (rb.r * force + k * torque) / 2.0        # Eq. 29
    tau_l = (rb.r * force - k * torque) / 2.0        # Eq. 30
    v_r = v + w * rb.L / 2.0                         # Eqs. 3-5: v = (v_r + v_l) / 2,
    v_l = v - w * rb.L / 2.0                         #           w = (v_r - v_l) / L
    return {"v": v, "w": w, "acc_lin": acc_lin, "acc_ang": acc_ang, "force": force,
            "torque": torque, "tau_r": tau_r, "tau_l": tau_l, "v_r": v_r, "v_l": v_l}


#: the checked quantity -> (its value from inverse_dynamics' output, the limit's field)
CHECKS = ("speed", "acceleration", "angular_speed", "angular_acceleration", "wheel_speed",
          "wheel_torque")


def magnitudes(q: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """|v|, |a|, |w|, |dw/dt|, max wheel |speed|, max wheel |torque| per sample."""
    return {"speed": np.abs(q["v"]), "acceleration": np.abs(q["acc_lin"]),
            "angular_speed": np.abs(q["w"]), "angular_acceleration": np.abs(q["acc_ang"]),
            "wheel_speed": np.maximum(np.abs(q["v_r"]), np.abs(q["v_l"])),
            "wheel_torque": np.maximum(np.abs(q["tau_r"]), np.abs(q["tau_l"]))}


def limit_of(lim: Limits, name: str) -> float | None:
    """The limit of a checked quantity."""
    return {"speed": lim.v_max, "acceleration": lim.a_max, "angular_speed": lim.w_max,
            "angular_acceleration": lim.alpha_max, "wheel_speed": lim.wheel_max,
            "wheel_torque": lim.wheel_torque}[name]


def violations(q: dict[str, np.ndarray], lim: Limits, tol: float = TOL
               ) -> tuple[dict[str, int], int, dict[str, float]]:
    """Samples beyond each limit by more than tol of it, samples beyond any, and each
    quantity's peak."""
    mag = magnitudes(q)
    per: dict[str, int] = {}
    peak: dict[str, float] = {}
    anyv = np.zeros(len(q["v"]), dtype=bool)
    for name in CHECKS:
        m = mag[name]
        peak[name] = float(m.max()) if len(m) else 0.0
        cap = limit_of(lim, name)
        if cap is None:
            continue
        bad = m > cap * (1.0 + tol)
        per[name] = int(bad.sum())
        anyv |= bad
    return per, int(anyv.sum()), peak


# --------------------------------------------------------------------------
# The time-optimal reference

def turn_time(angle: float, w_max: float, alpha: float) -> float:
    """Time-optimal turn in place by |angle| from rest to rest under |w| <= w_max and
    |dw/dt| <= alpha: bang-bang, a triangle or a trapezoid in w."""
    a = abs(angle)
    if a * alpha <= w_max * w_max:
        return 2.0 * math.sqrt(a / alpha)
    return a / w_max + w_max / alpha


def trapezoid_time(length: float, v_max: float, a_max: float) -> float:
    """Time-optimal straight move from rest to rest under v_max and a_max (closed form)."""
    if length * a_max <= v_max * v_max:
        return 2.0 * math.sqrt(length / a_max)
    return length / v_max + v_max / a_max


@dataclass
class Segment:
    """A stop-to-stop leg of the geometric path (s strictly increasing, heading theta(s)) or a
    turn in place by angle."""

    kind: str                       # "move" or "turn"
    s: np.ndarray | None = None
    theta: np.ndarray | None = None
    angle: float = 0.0


def segments(s: Sequence[float], theta: Sequence[float]) -> list[Segment]:
    """The geometric path of a sampled reference: runs where the arc length grows are legs,
    runs where it stays and the heading changes are turns in place."""
    s = np.asarray(s, dtype=float)
    th = np.unwrap(np.asarray(theta, dtype=float))
    moving = np.diff(s) > PATH_EPS          # step k: sample k -> k + 1
    out: list[Segment] = []
    i, n = 0, len(moving)
    while i < n:
        j = i
        while j < n and moving[j] == moving[i]:
            j += 1                           # steps i .. j-1 alike: samples i .. j
        if moving[i]:
            out.append(Segment("move", s[i:j + 1], th[i:j + 1]))
        elif abs(th[j] - th[i]) > TURN_EPS:
            out.append(Segment("turn", angle=float(th[j] - th[i])))
        i = j
    return out


def _quiet_toppra() -> None:
    for name in ("toppra", "toppra.algorithm", "toppra.solverwrapper"):
        logging.getLogger(name).setLevel(logging.ERROR)


def topp_move(s: np.ndarray, theta: np.ndarray, rb: Robot, lim: Limits, full: bool,
              ds: float = TOPP_DS) -> float:
    """TOPP-RA's time-optimal duration of one leg, from rest to rest.

    The path handed to TOPP-RA (a cubic spline through the samples, toppra.SplineInterpolator)
    has six joints, all linear in (s, theta(s)), so that every limit is a box on a joint's
    velocity or acceleration (with sd = ds/dt, q' = dq/ds):
      q0 = s                              q0-dot = v               |v| <= v_max, |a| <= a_max
      q1 = theta                          q1-dot = w               |w| <= w_max, |dw/dt| <= alpha_max
      q2, q3 = s +- (L/2) theta           wheel rim speeds         |v_r|, |v_l| <= wheel_max
      q4, q5 = (r M s +- (2r/L) I theta) / 2                       (full only)
                                          q4-ddot, q5-ddot = tau_R, tau_L of Eqs. 27-30
                                                                   |tau| <= wheel_torque
    full=False drops the angular acceleration and the torques along the leg: the limits the
    present generator (trajectory.h) plans its legs under."""
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint
    _quiet_toppra()
    L, big = rb.L, 1e9
    q = np.stack([s, theta, s + 0.5 * L * theta, s - 0.5 * L * theta,
                  0.5 * (rb.r * rb.M * s + 2.0 * rb.r / L * rb.I * theta),
                  0.5 * (rb.r * rb.M * s - 2.0 * rb.r / L * rb.I * theta)], axis=1)
    path = toppra.SplineInterpolator(s - s[0], q)
    vel = np.array([lim.v_max, lim.w_max, lim.wheel_max, lim.wheel_max, big, big])
    tau = lim.wheel_torque if (full and lim.wheel_torque is not None) else big
    acc = np.array([lim.a_max, lim.alpha_max if full else big, big, big, tau, tau])
    length = float(s[-1] - s[0])
    grid = topp_grid(s - s[0], theta, length, ds)
    inst = algo.TOPPRA([constraint.JointVelocityConstraint(np.stack([-vel, vel], axis=1)),
                        constraint.JointAccelerationConstraint(np.stack([-acc, acc], axis=1))],
                       path, gridpoints=grid, parametrizer="ParametrizeConstAccel")
    _, sd, _ = inst.compute_parameterization(0.0, 0.0)
    if sd is None or not np.all(np.isfinite(sd)):
        return math.inf
    sd = np.asarray(sd, dtype=float)  # the path speed ds/dt at the gridpoints
    mean = sd[:-1] + sd[1:]
    if np.any(mean <= 0.0):
        return math.inf
    return float(np.sum(2.0 * np.diff(grid) / mean))


def topp_grid(s: np.ndarray, theta: np.ndarray, length: float, ds: float) -> np.ndarray:
    """TOPP-RA's gridpoints over [0, length]: every ds at most, and closer where the curvature
    changes fast, so that no stretch between two of them turns its curvature by more than
    GRID_DKAPPA (TOPP-RA checks its constraints at the gridpoints only: a corner curve a few
    millimetres long between two of them would be driven as if it were not there)."""
    uniform = np.linspace(0.0, length, max(MIN_GRID, int(math.ceil(length / ds))) + 1)
    if len(s) < 3 or length < 3 * GRID_KAPPA_DS:
        return uniform
    # the curvature on a grid of its own (samples at rest, microns apart at a leg's ends,
    # would turn the float rounding of theta into curvature)
    fine = np.linspace(0.0, length, int(math.ceil(length / GRID_KAPPA_DS)) + 1)
    kappa = np.gradient(np.interp(fine, s, np.unwrap(theta)), fine)
    variation = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(kappa)))])
    n = int(variation[-1] / GRID_DKAPPA)
    if n == 0:
        return uniform
    extra = np.interp(np.linspace(0.0, variation[-1], n + 1), variation, fine)
    return np.unique(np.concatenate([uniform, np.clip(extra, 0.0, length)]))


def turn_alpha(rb: Robot, lim: Limits, full: bool) -> float:
    """The angular acceleration a turn in place may use: alpha_max, and with full also what
    the wheel torque allows (Eqs. 29, 30 at F = 0: tau = (r/L) I alpha)."""
    if full and lim.wheel_torque is not None:
        return min(lim.alpha_max, lim.wheel_torque * rb.L / (rb.r * rb.I))
    return lim.alpha_max


def topp_duration(s: Sequence[float], theta: Sequence[float], rb: Robot, lim: Limits,
                  full: bool = True) -> tuple[float, int, int]:
    """The time-optimal duration of a sampled reference's geometric path: TOPP-RA on each leg
    plus each turn in place's bang-bang; also the numbers of legs and turns."""
    total, legs, turns = 0.0, 0, 0
    for seg in segments(s, theta):
        if seg.kind == "turn":
            total += turn_time(seg.angle, lim.w_max, turn_alpha(rb, lim, full))
            turns += 1
        else:
            assert seg.s is not None and seg.theta is not None
            for ds in (TOPP_DS, *TOPP_DS_RETRY):
                t = topp_move(seg.s, seg.theta, rb, lim, full, ds)
                if math.isfinite(t):
                    break
            total += t
            legs += 1
    return total, legs, turns
