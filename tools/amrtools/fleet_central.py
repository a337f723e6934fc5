"""A centralised reference for the fleet scenarios (issue 19, item 6): prioritised planning
with full knowledge, in one process, to price the robots' decentralised policy.

Method (Erdmann & Lozano-Perez 1987; Silver 2005, "Cooperative pathfinding"): the robots are
planned one after another in a priority order; each is planned by a space-time search around
the space-time reservations of the robots planned before it, which it knows exactly, for the
whole run. Several orders are tried (id order, reverse id order, longest and shortest
single-robot trip first, two seeded random orders); the best (smallest makespan, then sum of
arrival times) is the reference, and which order it was is reported.

Discretisation (stated, not tuned per scenario):

- time: steps of Ts = 0.2 s (the firmware's control period, AMR_CONTROL_PERIOD_S);
- space: each robot moves on a square lattice of cell h = v_max Ts / 3 = 0.0267 m anchored at
  its own start (so the start is exact), v_max = 0.4 m/s (amr_traj_limits_default; the
  mission's wheel limit, (1 - 0.2) x 1.0 m/s, does not lower it);
- moves: in one step a robot moves by any lattice vector of at most 3 cells (29 moves with
  waiting), in a straight line at constant speed: never more than v_max Ts per step. The last
  step goes from a lattice node within v_max Ts of the goal straight to the exact goal. So a
  robot's top speed depends on its heading (the convex hull of the moves): v_max along the
  axes, 0.943 v_max on the diagonals, 0.894 v_max at worst (26.6 degrees off an axis); on this
  lattice a plan can be up to 11 % slower than the same route driven at v_max;
- the map: a lattice node is free when it is at least the clearance from every occupied cell
  (and the map's border), a move when its whole segment is (exact segment-to-square distance);
- the other robots: a move of robot i from tick k to k+1 is allowed when, against every robot
  planned before it, the two simultaneous straight motions stay at least the required
  separation (2 x max(clearance, 0.125 m), as amr_sim's) apart at every instant of the step;
  a robot that has arrived stays at its goal for ever (a later robot cannot pass there);
- the search: breadth-first over time (every lattice node reachable at tick k, then at k+1),
  so each robot gets its earliest possible arrival given the robots before it: the optimum of
  each robot in turn, not of the fleet (that is prioritised planning's price, and why several
  orders are tried). A robot arrives at tick k when its goal stays clear of the robots before
  it from k on, for ever.
- a goal held for ever by a robot planned before (closer than the separation to that robot's
  goal: Case B's shared goal, fleet_parked_goal's parked robot) cannot be reached; then the
  robot's goal is the lattice node nearest to it that is free, at least the separation from
  the goals of the robots before it, and connected to the robot's start (it stops beside the
  goal, as our robots do with arrived_short / arrived_aside). Reported as "beside".

What the reference ignores, i.e. why it is optimistic: accelerations (our robots accelerate at
0.5 m/s^2 and turn in place at 2 rad/s^2; the reference starts, stops and turns at once),
heading and turning (a point robot that moves in any lattice direction), the trajectory's
fillets and wheel limits on arcs, the tracking (it drives exactly its plan), the policy's
margins (it keeps exactly the separation, where our robots keep 2 v_max Ts + 0.02 m more)
and every delay of communication (it knows every robot's whole future at t = 0). Only the
lattice's headings make it slower than a continuous plan (above).

Every plan is checked independently of the planner (check_plans): starts and goals, every
step at most v_max Ts, every segment collision-free at the clearance by refpath.check_path
(exact), and every pair of robots at least the separation apart at every tick and between
ticks (the distance of the two simultaneous straight motions, in closed form).

Run: python -m amrtools.fleet_central maps/scenarios/fleet_corridor_swap.yaml (or amr-fleet-central)
"""
from __future__ import annotations

import argparse
import json
import math
import os
import random
import sys
import time
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import yaml

from amrtools import amrmap, refpath

V_MAX = 0.4          # m/s: amr_traj_limits_default (firmware/include/amr/trajectory.h)
TS = 0.2             # s: AMR_CONTROL_PERIOD_S (firmware/include/amr/config.h)
BODY_RADIUS = 0.125  # m: L / 2, the body radius in amr_mission_peer_separation
CELLS_PER_STEP = 3   # lattice cells per v_max Ts
STEP = V_MAX * TS    # m: the longest move of one step
H = STEP / CELLS_PER_STEP
TOL = 1e-9           # m: rounding of the lattice's coordinates
MAX_TICKS = 3000     # 600 s, amr_sim's --max-time default with --scenario
MOVES = np.array([(di, dj) for di in range(-CELLS_PER_STEP, CELLS_PER_STEP + 1)
                  for dj in range(-CELLS_PER_STEP, CELLS_PER_STEP + 1)
                  if di * di + dj * dj <= CELLS_PER_STEP ** 2], dtype=int)   # (row, col) steps
MOVE_XY = MOVES[:, ::-1] * H          # (dx, dy) of each move in metres
WAIT = int(np.flatnonzero((MOVES == 0).all(axis=1))[0])


class CentralError(Exception):
    """A one-line message for the user."""


@dataclass
class Robot:
    id: int
    start: tuple[float, float]
    goal: tuple[float, float]


@dataclass
class Problem:
    """A scenario as the reference sees it."""

    name: str
    gmap: amrmap.GridMap
    clearance: float
    robots: list[Robot]

    @property
    def separation(self) -> float:
        """amr_sim's required_separation: 2 x max(clearance, body radius)."""
        return 2.0 * max(self.clearance, BODY_RADIUS)


def load_problem(path: str) -> Problem:
    """A scenario file (maps/scenarios/*.yaml): its map, clearance, starts and goals."""
    try:
        with open(path, encoding="utf-8") as f:
            scn = yaml.safe_load(f)
        robots = [Robot(int(r["id"]), (float(r["start"][0]), float(r["start"][1])),
                        (float(r["goal"][0]), float(r["goal"][1]))) for r in scn["robots"]]
        gmap = amrmap.load_map(os.path.join(os.path.dirname(path), scn["map"]))
        clearance = float(scn.get("clearance", 0.15))
    except (OSError, KeyError, TypeError, IndexError, ValueError, yaml.YAMLError) as e:
        raise CentralError(f"{path}: {e}") from e
    name = str(scn.get("name", os.path.splitext(os.path.basename(path))[0]))
    return Problem(name, gmap, clearance, robots)


# --------------------------------------------------------------------------
# Geometry, vectorised: distances of points and segments to closed squares

def _point_rect(px: np.ndarray, py: np.ndarray, x0, y0, x1, y1) -> np.ndarray:
    dx = np.maximum(np.maximum(x0 - px, 0.0), px - x1)
    dy = np.maximum(np.maximum(y0 - py, 0.0), py - y1)
    return np.sqrt(dx * dx + dy * dy)


def _segment_rect(px, py, qx, qy, x0, y0, x1, y1) -> np.ndarray:
    """Exact distance of segments P->Q to closed rectangles, elementwise."""
    d = np.minimum(_point_rect(px, py, x0, y0, x1, y1), _point_rect(qx, qy, x0, y0, x1, y1))
    ux, uy = qx - px, qy - py
    uu = ux * ux + uy * uy
    s = []
    for cx, cy in ((x0, y0), (x1, y0), (x0, y1), (x1, y1)):
        wx, wy = cx - px, cy - py
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(uu > 0, np.clip((wx * ux + wy * uy) / np.where(uu > 0, uu, 1.0), 0.0, 1.0), 0.0)
        ex, ey = wx - t * ux, wy - t * uy
        d = np.minimum(d, np.sqrt(ex * ex + ey * ey))
        s.append(ux * wy - uy * wx)
    box = ((np.minimum(px, qx) <= x1) & (np.maximum(px, qx) >= x0)
           & (np.minimum(py, qy) <= y1) & (np.maximum(py, qy) >= y0))
    smin = np.minimum(np.minimum(s[0], s[1]), np.minimum(s[2], s[3]))
    smax = np.maximum(np.maximum(s[0], s[1]), np.maximum(s[2], s[3]))
    return np.where(box & (smin <= 0) & (smax >= 0), 0.0, d)


def _swept_blocked(ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray,
                   sep: float) -> np.ndarray:
    """True where the relative motion a + tau b, tau in [0, 1], comes closer than sep to 0."""
    bb = bx * bx + by * by
    with np.errstate(divide="ignore", invalid="ignore"):
        tau = np.where(bb > 0, np.clip(-(ax * bx + ay * by) / np.where(bb > 0, bb, 1.0), 0.0, 1.0), 0.0)
    ex, ey = ax + tau * bx, ay + tau * by
    return ex * ex + ey * ey < sep * sep


# --------------------------------------------------------------------------
# The lattice of one robot (anchored at its start) on the map

class Lattice:
    """Nodes x0 + j H, y0 + i H inside the map shrunk by the clearance; which nodes are free
    and which moves (MOVES) from each node are collision-free at the clearance."""

    def __init__(self, gmap: amrmap.GridMap, clearance: float, anchor: tuple[float, float]):
        xmin, ymin, xmax, ymax = gmap.bounds()
        c = clearance
        ax, ay = anchor
        j0 = math.floor((ax - (xmin + c)) / H + 1e-9)
        i0 = math.floor((ay - (ymin + c)) / H + 1e-9)
        nx = j0 + math.floor(((xmax - c) - ax) / H + 1e-9) + 1
        ny = i0 + math.floor(((ymax - c) - ay) / H + 1e-9) + 1
        if nx <= 0 or ny <= 0 or j0 < 0 or i0 < 0:
            raise CentralError(f"start {anchor} is not inside the map at the clearance")
        self.x0, self.y0 = ax - j0 * H, ay - i0 * H
        self.shape = (ny, nx)
        self.X, self.Y = np.meshgrid(self.x0 + np.arange(nx) * H, self.y0 + np.arange(ny) * H)
        self.gmap, self.c = gmap, c
        res = gmap.resolution
        self.pad = math.ceil((c + STEP) / res) + 2
        self.occ = np.pad(np.asarray(gmap.occ, dtype=bool), self.pad, constant_values=True)
        self.oxp, self.oyp = gmap.origin[0] - self.pad * res, gmap.origin[1] - self.pad * res
        dist = self._distance(self.X.ravel(), self.Y.ravel(), c + STEP / 2).reshape(self.shape)
        self.dist = dist
        self.free = dist >= c
        self.edge_ok = np.zeros((len(MOVES),) + self.shape, dtype=bool)
        index = {tuple(m): k for k, m in enumerate(MOVES)}
        for k, (di, dj) in enumerate(MOVES):
            back = index[(-di, -dj)]
            if back < k:   # the same segment, driven the other way
                self.edge_ok[k] = self.shifted(self.edge_ok[back], di, dj)
            else:
                self.edge_ok[k] = self._edges(k)
        self._component: dict[tuple[int, int], np.ndarray] = {}

    def _near(self, x: np.ndarray, y: np.ndarray, K: int) -> np.ndarray:
        """Points whose map cell has an occupied cell within K cells (a box filter)."""
        occ = self.occ.astype(np.int32)
        S = np.pad(occ.cumsum(0).cumsum(1), ((1, 0), (1, 0)))
        res = self.gmap.resolution
        ci = np.floor((y - self.oyp) / res).astype(int)
        cj = np.floor((x - self.oxp) / res).astype(int)
        r0, r1 = np.clip(ci - K, 0, occ.shape[0]), np.clip(ci + K + 1, 0, occ.shape[0])
        c0, c1 = np.clip(cj - K, 0, occ.shape[1]), np.clip(cj + K + 1, 0, occ.shape[1])
        return (S[r1, c1] - S[r0, c1] - S[r1, c0] + S[r0, c0]) > 0

    def _pairs_min(self, px, py, qx, qy, lo: int, hi: int, chunk: int = 2048) -> np.ndarray:
        """Per segment P->Q (point P when Q is None): the distance to the nearest occupied square among
        the cells lo..hi rows and columns from the cell of min(P, Q) (inf when none)."""
        res = self.gmap.resolution
        ci = np.floor(((py if qy is None else np.minimum(py, qy)) - self.oyp) / res).astype(int)
        cj = np.floor(((px if qx is None else np.minimum(px, qx)) - self.oxp) / res).astype(int)
        dr, dc = (a.ravel() for a in np.meshgrid(np.arange(lo, hi + 1), np.arange(lo, hi + 1), indexing="ij"))
        out = np.full(len(px), np.inf)
        for a in range(0, len(px), chunk):
            b = slice(a, a + chunk)
            r = np.clip(ci[b, None] + dr[None, :], 0, self.occ.shape[0] - 1)
            q = np.clip(cj[b, None] + dc[None, :], 0, self.occ.shape[1] - 1)
            m = self.occ[r, q]
            n, o = np.nonzero(m)
            if len(n) == 0:
                continue
            rr, qq = r[n, o], q[n, o]
            rect = (self.oxp + qq * res, self.oyp + rr * res, self.oxp + (qq + 1) * res, self.oyp + (rr + 1) * res)
            if qx is None:
                d = _point_rect(px[b][n], py[b][n], *rect)
            else:
                d = _segment_rect(px[b][n], py[b][n], qx[b][n], qy[b][n], *rect)
            best = np.full(m.shape, np.inf)
            best[n, o] = d
            out[b] = best.min(axis=1)
        return out

    def _distance(self, x: np.ndarray, y: np.ndarray, cap: float) -> np.ndarray:
        """Distance of each point to the nearest occupied square (or outside), capped at cap."""
        K = math.ceil(cap / self.gmap.resolution) + 1
        D = np.full(x.shape, cap)
        near = np.flatnonzero(self._near(x, y, K))
        if len(near):
            D[near] = np.minimum(cap, self._pairs_min(x[near], y[near], None, None, -K, K))
        return D

    def _edges(self, k: int) -> np.ndarray:
        di, dj = MOVES[k]
        ok = self.free & self.shifted(self.free, di, dj)
        length = math.hypot(di, dj) * H
        # the distance to the obstacles is 1-Lipschitz: a segment whose two ends are far
        # enough cannot come closer than c; the others are measured exactly
        far = self.dist + self.shifted(self.dist, di, dj, fill=0.0) - length >= 2 * self.c
        unsure = np.argwhere(ok & ~far)
        if len(unsure):
            ii, jj = unsure[:, 0], unsure[:, 1]
            ok[ii, jj] = self.segments_clear(self.X[ii, jj], self.Y[ii, jj], self.X[ii + di, jj + dj],
                                             self.Y[ii + di, jj + dj])
        return ok

    def segments_clear(self, px, py, qx, qy) -> np.ndarray:
        """Segments P->Q (length <= STEP) at least the clearance from every occupied square."""
        K = math.ceil((self.c + STEP) / self.gmap.resolution) + 1
        return self._pairs_min(np.asarray(px, float), np.asarray(py, float), np.asarray(qx, float),
                               np.asarray(qy, float), -K, K + 1) >= self.c

    @staticmethod
    def shifted(a: np.ndarray, di: int, dj: int, fill=False) -> np.ndarray:
        """b[i, j] = a[i + di, j + dj] (fill outside)."""
        b = np.full_like(a, fill)
        ny, nx = a.shape
        b[max(0, -di):ny - max(0, di), max(0, -dj):nx - max(0, dj)] = \
            a[max(0, di):ny - max(0, -di), max(0, dj):nx - max(0, -dj)]
        return b

    def node(self, p: Sequence[float]) -> tuple[int, int] | None:
        """The lattice index of point p, if p is a node."""
        j, i = (p[0] - self.x0) / H, (p[1] - self.y0) / H
        ri, rj = round(i), round(j)
        if abs(i - ri) > 1e-6 or abs(j - rj) > 1e-6 or not (0 <= ri < self.shape[0] and 0 <= rj < self.shape[1]):
            return None
        return ri, rj

    def window(self, x: float, y: float, rad: float) -> tuple[slice, slice]:
        i0 = max(0, math.floor((y - rad - self.y0) / H))
        i1 = min(self.shape[0], math.ceil((y + rad - self.y0) / H) + 1)
        j0 = max(0, math.floor((x - rad - self.x0) / H))
        j1 = min(self.shape[1], math.ceil((x + rad - self.x0) / H) + 1)
        return slice(i0, max(i0, i1)), slice(j0, max(j0, j1))

    def component(self, start: tuple[int, int]) -> np.ndarray:
        """The lattice nodes connected to start by collision-free moves (the static map)."""
        if start not in self._component:
            comp = np.zeros(self.shape, dtype=bool)
            comp[start] = True
            while True:
                nxt = comp.copy()
                for k, (di, dj) in enumerate(MOVES):
                    nxt |= self.shifted(comp & self.edge_ok[k], -di, -dj)
                if (nxt == comp).all():
                    break
                comp = nxt
            self._component[start] = comp
        return self._component[start]


# --------------------------------------------------------------------------
# One robot around the reservations of the robots before it

@dataclass
class RobotPlan:
    id: int
    path: np.ndarray            # (T + 1, 2): position at each tick; parked at path[-1] after
    goal: tuple[float, float]   # the goal it stops at (its own, or beside a held one)
    beside: bool                # its goal was held by a robot planned before it

    @property
    def arrival(self) -> float:
        return (len(self.path) - 1) * TS


class _Reservations:
    """The robots planned before: position at tick t (parked at the end for ever)."""

    def __init__(self, plans: Sequence[RobotPlan]):
        self.T = max((len(p.path) - 1 for p in plans), default=0)
        self.P = np.zeros((len(plans), self.T + 2, 2))
        self.end = [len(p.path) - 1 for p in plans]    # arrival tick: parked from then on
        for n, p in enumerate(plans):
            m = len(p.path)
            self.P[n, :m] = p.path
            self.P[n, m:] = p.path[-1]

    def at(self, t: int) -> tuple[np.ndarray, np.ndarray]:
        """Positions at t and their displacement from t to t + 1."""
        t = min(t, self.T)
        return self.P[:, t], self.P[:, t + 1] - self.P[:, t]

    def point_clear(self, p: Sequence[float], t: int, sep: float) -> bool:
        """A robot standing at p from t to t + 1 keeps sep from all of them."""
        q, dq = self.at(t)
        return not _swept_blocked(p[0] - q[:, 0], p[1] - q[:, 1], -dq[:, 0], -dq[:, 1], sep).any()

    def move_clear(self, a: Sequence[float], b: Sequence[float], t: int, sep: float) -> bool:
        q, dq = self.at(t)
        return not _swept_blocked(a[0] - q[:, 0], a[1] - q[:, 1], (b[0] - a[0]) - dq[:, 0],
                                  (b[1] - a[1]) - dq[:, 1], sep).any()


def _blocks(lat: Lattice, res: _Reservations, t: int, sep: float, region: tuple[slice, slice],
            cur: np.ndarray, parked: dict[int, tuple[tuple[slice, slice], np.ndarray]]
            ) -> list[tuple[tuple[slice, slice], np.ndarray]]:
    """Per robot before, near the reachable nodes: a window (in REGION's coordinates) and the
    moves (window x MOVES) it forbids from t to t + 1. A parked robot's are kept in PARKED."""
    out = []
    q, dq = res.at(t)
    for n in range(len(q)):
        if n in parked:
            win, blk = parked[n]
        else:
            rad = sep + math.hypot(dq[n, 0], dq[n, 1]) + STEP + H
            win = lat.window(q[n, 0], q[n, 1], rad)
            X, Y = lat.X[win][..., None], lat.Y[win][..., None]
            blk = _swept_blocked(X - q[n, 0], Y - q[n, 1], MOVE_XY[:, 0] - dq[n, 0],
                                 MOVE_XY[:, 1] - dq[n, 1], sep)
            if t >= res.end[n]:
                parked[n] = (win, blk)
        r0, r1 = max(win[0].start, region[0].start), min(win[0].stop, region[0].stop)
        c0, c1 = max(win[1].start, region[1].start), min(win[1].stop, region[1].stop)
        if r0 >= r1 or c0 >= c1 or not cur[r0:r1, c0:c1].any():
            continue
        out.append(((slice(r0 - region[0].start, r1 - region[0].start),
                     slice(c0 - region[1].start, c1 - region[1].start)),
                    blk[r0 - win[0].start:r1 - win[0].start, c0 - win[1].start:c1 - win[1].start]))
    return out


def _step(lat: Lattice, res: _Reservations, t: int, sep: float, cur: np.ndarray,
          parked: dict) -> np.ndarray:
    """The nodes reachable at t + 1 from the nodes CUR reachable at t."""
    ny, nx = lat.shape
    rows, cols = np.flatnonzero(cur.any(axis=1)), np.flatnonzero(cur.any(axis=0))
    C = CELLS_PER_STEP
    region = (slice(max(0, rows[0] - C), min(ny, rows[-1] + C + 1)),
              slice(max(0, cols[0] - C), min(nx, cols[-1] + C + 1)))
    blocks = _blocks(lat, res, t, sep, region, cur, parked)
    sub = cur[region]
    my, mx = sub.shape
    out = np.zeros_like(sub)
    for k, (di, dj) in enumerate(MOVES):
        src = sub & lat.edge_ok[k][region]
        for win, blk in blocks:
            src[win] &= ~blk[:, :, k]
        out[max(0, di):my - max(0, -di), max(0, dj):mx - max(0, -dj)] |= \
            src[max(0, -di):my - max(0, di), max(0, -dj):mx - max(0, dj)]
    nxt = np.zeros_like(cur)
    nxt[region] = out
    return nxt


def _move_ok(lat: Lattice, res: _Reservations, t: int, node: tuple[int, int], k: int, sep: float) -> bool:
    """The same test as the search's, for one move (the same arithmetic, elementwise)."""
    if not lat.edge_ok[k][node]:
        return False
    q, dq = res.at(t)
    x, y = lat.X[node], lat.Y[node]
    return not _swept_blocked(np.array([x]) - q[:, 0], np.array([y]) - q[:, 1],
                              MOVE_XY[k, 0] - dq[:, 0], MOVE_XY[k, 1] - dq[:, 1], sep).any()


def _beside(lat: Lattice, robot: Robot, before: Sequence[RobotPlan], sep: float) -> np.ndarray:
    """When a robot before holds the goal: the places to stop beside it, (n, 2) lattice indices:
    the free nodes connected to the start, at least the separation from the goals of the robots
    before, nearest to the goal (within 2 cells of the nearest)."""
    ok = lat.component(lat.node(robot.start)).copy()
    for p in before:
        ok &= (lat.X - p.goal[0]) ** 2 + (lat.Y - p.goal[1]) ** 2 >= (sep + TOL) ** 2
    if not ok.any():
        return np.zeros((0, 2), dtype=int)
    d = np.hypot(lat.X - robot.goal[0], lat.Y - robot.goal[1])
    dmin = d[ok].min()
    return np.argwhere(ok & (d <= dmin + 2 * H))


def _goal_moves(lat: Lattice, goal: tuple[float, float]) -> list[tuple[int, int]]:
    """Nodes within one step of the goal whose segment to it is collision-free."""
    wi, wj = lat.window(goal[0], goal[1], STEP)
    cand = [(i, j) for i in range(wi.start, wi.stop) for j in range(wj.start, wj.stop)
            if lat.free[i, j] and math.dist((lat.X[i, j], lat.Y[i, j]), goal) <= STEP + TOL]
    if not cand:
        return []
    ci = np.array(cand)
    px, py = lat.X[ci[:, 0], ci[:, 1]], lat.Y[ci[:, 0], ci[:, 1]]
    keep = lat.segments_clear(px, py, np.full(len(cand), goal[0]), np.full(len(cand), goal[1]))
    return [c for c, k in zip(cand, keep) if k]


def plan_robot(lat: Lattice, robot: Robot, before: Sequence[RobotPlan], sep: float,
               max_ticks: int = MAX_TICKS) -> tuple[RobotPlan | None, str]:
    """The earliest arrival of ROBOT on its lattice around the robots BEFORE it (plan, '') or
    (None, why not)."""
    res = _Reservations(before)
    s = lat.node(robot.start)
    if s is None or not lat.free[s]:
        return None, f"robot {robot.id}: start not free at the clearance"
    if not res.point_clear(robot.start, 0, sep):
        return None, f"robot {robot.id}: start within the separation of a robot before it at t = 0"
    held = any(math.dist(p.goal, robot.goal) < sep for p in before)
    if held:
        G = _beside(lat, robot, before, sep)
        if len(G) == 0:
            return None, f"robot {robot.id}: no free place beside its held goal"
        gx, gy = lat.X[G[:, 0], G[:, 1]], lat.Y[G[:, 0], G[:, 1]]
        clear = np.empty((len(G), res.T + 1), dtype=bool)
        for u in range(res.T + 1):
            q, dq = res.at(u)
            clear[:, u] = ~_swept_blocked(gx[:, None] - q[None, :, 0], gy[:, None] - q[None, :, 1],
                                          -dq[None, :, 0], -dq[None, :, 1], sep).any(axis=1)
        g_clear = np.flip(np.logical_and.accumulate(np.flip(clear, axis=1), axis=1), axis=1)
    else:
        cand = _goal_moves(lat, robot.goal)
        if not cand:
            return None, f"robot {robot.id}: goal not reachable at the clearance"
        clear1 = np.array([res.point_clear(robot.goal, u, sep) for u in range(res.T + 1)], dtype=bool)
        goal_clear = np.flip(np.logical_and.accumulate(np.flip(clear1)))
        gnode = lat.node(robot.goal)    # a goal on the lattice is reached by standing on it
        if gnode is not None and not lat.free[gnode]:
            gnode = None
    cur = np.zeros(lat.shape, dtype=bool)
    cur[s] = True
    layers = [np.packbits(cur)]
    parked: dict = {}
    last = None        # (tick, node) of the last lattice node of the plan
    for t in range(max_ticks):
        if held:
            hit = np.flatnonzero(cur[G[:, 0], G[:, 1]] & g_clear[:, min(t, res.T)])
            if len(hit):
                last = (t, tuple(int(v) for v in G[hit[0]]))
                break
        elif gnode is not None and cur[gnode] and goal_clear[min(t, res.T)]:
            last = (t, gnode)
            break
        elif goal_clear[min(t + 1, res.T)]:
            for c in cand:
                if cur[c] and res.move_clear((lat.X[c], lat.Y[c]), robot.goal, t, sep):
                    last = (t, c)
                    break
            if last is not None:
                break
        nxt = _step(lat, res, t, sep, cur, parked)
        if t >= res.T and (nxt == cur).all():
            return None, f"robot {robot.id}: no way to its goal around the robots before it"
        cur = nxt
        layers.append(np.packbits(cur))
    if last is None:
        return None, f"robot {robot.id}: not arrived within {max_ticks * TS:.0f} s"
    # back from the last node, one predecessor per tick (one exists: that is how cur was made)
    nodes = [last[1]]
    prev_k = WAIT
    for t in range(last[0], 0, -1):
        reach = np.unpackbits(layers[t - 1], count=cur.size).reshape(lat.shape).astype(bool)
        n = nodes[-1]
        for k in [prev_k, WAIT] + list(range(len(MOVES))):
            m = (n[0] - MOVES[k][0], n[1] - MOVES[k][1])
            if 0 <= m[0] < lat.shape[0] and 0 <= m[1] < lat.shape[1] and reach[m] \
                    and _move_ok(lat, res, t - 1, m, k, sep):
                nodes.append(m)
                prev_k = k
                break
        else:
            raise AssertionError(f"robot {robot.id}: no predecessor at tick {t}")
    nodes.reverse()
    pts = [(float(lat.X[n]), float(lat.Y[n])) for n in nodes]
    on_node = held or last[1] == gnode
    goal = pts[-1] if held else robot.goal
    path = np.array(pts if on_node else pts + [goal], dtype=float)
    path[0] = robot.start
    path[-1] = goal
    return RobotPlan(robot.id, path, goal, held), ""


# --------------------------------------------------------------------------
# The independent check of a fleet's plans

def segment_pair_distance(a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray) -> np.ndarray:
    """Smallest distance between two points moving at constant velocity from a0 to a1 and b0 to
    b1 over the same interval (arrays (n, 2): one interval a row)."""
    w0 = a0 - b0
    dw = (a1 - a0) - (b1 - b0)
    den = np.einsum("ij,ij->i", dw, dw)
    num = -np.einsum("ij,ij->i", w0, dw)
    s = np.divide(num, den, out=np.zeros_like(num), where=den > 0)
    s = np.clip(s, 0.0, 1.0)
    return np.linalg.norm(w0 + s[:, None] * dw, axis=1)


def check_plans(problem: Problem, plans: Sequence[RobotPlan]) -> list[str]:
    """Everything wrong with a fleet's plans (empty: they hold): start, goal, speed, the map at
    the clearance (refpath.check_path), the separation of every pair at and between ticks."""
    bad: list[str] = []
    sep = problem.separation
    robots = {r.id: r for r in problem.robots}
    g = problem.gmap
    for p in plans:
        r = robots[p.id]
        if math.dist(p.path[0], r.start) > 1e-9:
            bad.append(f"robot {p.id}: does not start at its start")
        if math.dist(p.path[-1], p.goal) > 1e-9 or (not p.beside and math.dist(p.goal, r.goal) > 1e-9):
            bad.append(f"robot {p.id}: does not end at its goal")
        steps = np.linalg.norm(np.diff(p.path, axis=0), axis=1)
        if len(steps) and steps.max() > STEP + 1e-9:
            bad.append(f"robot {p.id}: a step of {steps.max():.4f} m > v_max Ts")
        ok, worst = refpath.check_path(g.occ, g.resolution, g.origin, problem.clearance, p.path.tolist())
        if not ok:
            bad.append(f"robot {p.id}: breaks the clearance by {worst:.4f} m")
    T = max(len(p.path) for p in plans)
    pos = []
    for p in plans:
        q = np.empty((T + 1, 2))
        q[:len(p.path)] = p.path
        q[len(p.path):] = p.path[-1]
        pos.append(q)
    for a in range(len(plans)):
        for b in range(a + 1, len(plans)):
            d = segment_pair_distance(pos[a][:-1], pos[a][1:], pos[b][:-1], pos[b][1:])
            if d.min() < sep - 1e-9:
                t = int(np.argmin(d))
                bad.append(f"robots {plans[a].id} and {plans[b].id}: {d.min():.4f} m apart "
                           f"between t = {t * TS:.1f} and {(t + 1) * TS:.1f} s (< {sep:.2f})")
    return bad


# --------------------------------------------------------------------------
# Orders and the best of them

@dataclass
class OrderResult:
    name: str
    order: tuple[int, ...]
    plans: list[RobotPlan] | None
    reason: str = ""
    problems: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.plans is not None and not self.problems

    @property
    def makespan(self) -> float:
        return max(p.arrival for p in self.plans) if self.plans else math.inf

    @property
    def sum_arrival(self) -> float:
        return sum(p.arrival for p in self.plans) if self.plans else math.inf


@dataclass
class CentralResult:
    problem: Problem
    orders: list[OrderResult]
    lower_makespan: float | None     # each robot alone on its exact shortest path at v_max
    lower_sum: float | None
    seconds: float

    @property
    def best(self) -> OrderResult | None:
        ok = [o for o in self.orders if o.ok]
        return min(ok, key=lambda o: (o.makespan, o.sum_arrival)) if ok else None


def priority_orders(problem: Problem, alone: dict[int, float], n_random: int = 2) -> list[tuple[str, tuple[int, ...]]]:
    """The orders tried: id, reverse id, longest and shortest single-robot arrival first, random."""
    ids = [r.id for r in problem.robots]
    cand = [("id order", tuple(sorted(ids))), ("reverse id order", tuple(sorted(ids, reverse=True))),
            ("longest trip first", tuple(sorted(ids, key=lambda i: (-alone[i], i)))),
            ("shortest trip first", tuple(sorted(ids, key=lambda i: (alone[i], i))))]
    for seed in range(1, n_random + 1):
        o = list(sorted(ids))
        random.Random(seed).shuffle(o)
        cand.append((f"random (seed {seed})", tuple(o)))
    out: list[tuple[str, tuple[int, ...]]] = []
    for name, o in cand:
        if all(o != p for _, p in out):
            out.append((name, o))
    return out


def lower_bounds(problem: Problem) -> tuple[float | None, float | None]:
    """Each robot alone on its exact shortest path (refpath L*, lower bound) at v_max: no plan
    can arrive earlier. None when two goals are closer than the separation (one robot stops
    beside: the bound would need where)."""
    sep = problem.separation
    rs = problem.robots
    if any(math.dist(a.goal, b.goal) < sep for n, a in enumerate(rs) for b in rs[n + 1:]):
        return None, None
    g = problem.gmap
    times = []
    for r in rs:
        ref = refpath.reference_path(g.occ, g.resolution, g.origin, problem.clearance, r.start, r.goal)
        if ref.lower is None:
            return None, None
        times.append(ref.lower / V_MAX)
    return max(times), sum(times)


def solve(problem: Problem, n_random: int = 2, orders: Sequence[tuple[str, tuple[int, ...]]] | None = None,
          bounds: bool = True) -> CentralResult:
    """Every order planned and checked."""
    t0 = time.perf_counter()
    sep = problem.separation
    robots = {r.id: r for r in problem.robots}
    lattices: dict[tuple[int, int], Lattice] = {}

    def lattice(r: Robot) -> Lattice:
        key = tuple(round(((v - o) % H) / 1e-7) % round(H / 1e-7) for v, o in zip(r.start, problem.gmap.origin))
        if key not in lattices:
            lattices[key] = Lattice(problem.gmap, problem.clearance, r.start)
        lat = lattices[key]
        if lat.node(r.start) is None:   # the same offset, but outside the first lattice's nodes
            lat = Lattice(problem.gmap, problem.clearance, r.start)
        return lat

    memo: dict[tuple[int, ...], tuple[RobotPlan | None, str]] = {}

    def plan_prefix(order: tuple[int, ...]) -> tuple[list[RobotPlan] | None, str]:
        plans: list[RobotPlan] = []
        for n in range(len(order)):
            key = order[:n + 1]
            if key not in memo:
                r = robots[order[n]]
                memo[key] = plan_robot(lattice(r), r, plans, sep)
            p, why = memo[key]
            if p is None:
                return None, why
            plans.append(p)
        return plans, ""

    if orders is None:
        alone = {}
        for r in problem.robots:
            p, _ = plan_prefix((r.id,))
            alone[r.id] = p[0].arrival if p else math.inf
        orders = priority_orders(problem, alone, n_random)
    results = []
    for name, order in orders:
        plans, why = plan_prefix(tuple(order))
        res = OrderResult(name, tuple(order), plans, why)
        if plans is not None:
            res.problems = check_plans(problem, plans)
        results.append(res)
    lm, ls = lower_bounds(problem) if bounds else (None, None)
    return CentralResult(problem, results, lm, ls, time.perf_counter() - t0)


def fmt_s(v: float | None) -> str:
    return "-" if v is None or math.isinf(v) else f"{v:.1f}"


def order_rows(res: CentralResult) -> list[str]:
    """Markdown rows: scenario, order, makespan, sum, beside, checked."""
    rows = []
    for o in res.orders:
        if o.plans is None:
            rows.append(f"| {res.problem.name} | {o.name}: {' '.join(map(str, o.order))} | no plan ({o.reason}) "
                        "| - | - | - |")
            continue
        beside = [p.id for p in o.plans if p.beside]
        checked = "yes" if o.ok else "NO: " + "; ".join(o.problems)
        rows.append(f"| {res.problem.name} | {o.name}: {' '.join(map(str, o.order))} | {fmt_s(o.makespan)} | "
                    f"{fmt_s(o.sum_arrival)} | {', '.join(map(str, beside)) or '-'} | {checked} |")
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="The centralised reference of the fleet benchmark: prioritised "
                                             "space-time planning with full knowledge, several priority orders, "
                                             "every plan checked independently.")
    ap.add_argument("scenario", nargs="+", help="scenario files (maps/scenarios/*.yaml)")
    ap.add_argument("--order", metavar="IDS", help="one priority order, e.g. 1,0 (default: the orders of "
                                                   "priority_orders)")
    ap.add_argument("--random-orders", type=int, default=2, metavar="N", help="random orders tried (default 2)")
    ap.add_argument("--json", action="store_true", help="print the best plans as JSON (positions every Ts)")
    a = ap.parse_args(argv)
    if a.random_orders < 0:
        ap.error("--random-orders: must be >= 0")
    status = 0
    try:
        for path in a.scenario:
            prob = load_problem(path)
            orders = None
            if a.order:
                try:
                    o = tuple(int(v) for v in a.order.split(","))
                except ValueError:
                    raise CentralError(f"--order: not a list of ids: {a.order!r}") from None
                if sorted(o) != sorted(r.id for r in prob.robots):
                    raise CentralError(f"--order: {a.order} is not an order of the robots of {path}")
                orders = [("given order", o)]
            res = solve(prob, a.random_orders, orders)
            best = res.best
            if a.json:
                print(json.dumps({"scenario": prob.name, "order": list(best.order) if best else None,
                                  "ts": TS, "makespan": best.makespan if best else None,
                                  "sum_arrival": best.sum_arrival if best else None,
                                  "plans": [{"id": p.id, "beside": p.beside, "path": p.path.round(6).tolist()}
                                            for p in best.plans] if best else None}))
            else:
                print("| scenario | order | makespan s | sum of arrivals s | robots beside a held goal | checked |")
                print("|---|---|---|---|---|---|")
                print("\n".join(order_rows(res)))
                print(f"best: {best.name if best else 'none'}; lower bound makespan {fmt_s(res.lower_makespan)} s, "
                      f"sum {fmt_s(res.lower_sum)} s; {res.seconds:.1f} s", file=sys.stderr)
            if best is None:
                status = 2
    except CentralError as e:
        print(f"amr-fleet-central: {e}", file=sys.stderr)
        return 1
    return status


if __name__ == "__main__":
    raise SystemExit(main())
