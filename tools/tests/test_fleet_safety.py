"""Fleet safety and scale (issue 19, items 3 and 4). False peer messages on the bus: Case B as two processes over LCM on
loopback while a third party publishes on the robots' STATE and TRAJ channels: bytes that
do not decode, STATEs and TRAJs from far in the future, NaN poses and samples, a TRAJ faster
than a robot drives, and each true STATE again with the same time but the pose of the other
robot (a second stream on one id). No process crashes or
hangs, no driven step breaks the map's clearance, the robots stay 2 x clearance apart by their true poses (the TRUTH logs), and the host counts
what it rejected (peer_messages_rejected). Which false STATEs reach the firmware's peer guard
depends on their timing on the bus; tests/test_peers.c checks the guard itself, report by
report. Dropped STATEs (--peer-drop), in one process and with ten robots as ten processes."""
from __future__ import annotations

import json
import math
import os
import random
import subprocess
import threading

import pytest

from amrtools import amrlog
from amrtools.fleet_bench import min_separation, truth_tracks
from test_fleet import SCN, _msgs


def _lcm():
    import lcm
    return lcm, _msgs()


def false_trajs(like) -> list[bytes]:
    """TRAJs no robot sent: garbage, NaN, a teleport between samples, the far future."""
    from amrtools import amrlog
    traj_t = amrlog.import_msgs().traj_t
    out = [b"\x01junk traj"]
    for kind in ("nan", "fast", "future"):
        t = traj_t()
        # the seq the STATE claims: delivered in place of the true TRAJ of that seq
        t.utime, t.seq, t.n_points, t.dt, t.duration = like.utime, like.traj_seq, 3, 0.2, 0.4
        t.x = [1.0, 3.0, 5.5] + [0.0] * 29
        t.y = [3.0, 3.0, 6.5] + [0.0] * 29
        if kind == "nan":
            t.x[1] = float("nan")
        if kind == "future":
            t.utime = 10**13
        out.append(t.encode())
    return out


def spoof(url: str, stop: threading.Event, sent: list[int]) -> None:
    """Publish false STATEs and TRAJs until stop is set."""
    lcm, state_t = _lcm()
    lc = lcm.LCM(url)
    last: dict[int, state_t] = {}

    def on_state(channel: str, data: bytes) -> None:
        rid = int(channel[3:].split("/")[0])
        try:
            s = state_t.decode(data)
        except ValueError:
            return  # one of ours
        if s.utime in (10**13,) or s.x != s.x:
            return  # one of ours
        last[rid] = s

    lc.subscribe("AMR[01]/STATE", on_state)
    while not stop.is_set():
        lc.handle_timeout(5)
        for rid in (0, 1):
            ch = f"AMR{rid}/STATE"
            lc.publish(ch, b"\x00garbage\xff")
            lc.publish(f"AMR{rid}/TICK", b"\x00garbage\xff")
            fut = state_t()
            fut.utime, fut.x, fut.y, fut.mission_state = 10**13, 1.0, 1.0, 2
            lc.publish(ch, fut.encode())
            lc.publish(f"AMR{rid}/TICK", fut.encode() + fut.encode())  # a tick from far on
            other = last.get(1 - rid)
            mine = last.get(rid)
            if mine is not None:
                nan = state_t.decode(mine.encode())
                nan.x = float("nan")
                lc.publish(ch, nan.encode())
            if mine is not None and other is not None:
                # the same time, the other robot's place: a second stream on this id
                tele = state_t.decode(mine.encode())
                tele.x, tele.y = other.x + 0.5, other.y
                lc.publish(ch, tele.encode())
            if mine is not None:
                for data in false_trajs(mine):
                    lc.publish(f"AMR{rid}/TRAJ", data)
            sent[0] += 8


def test_false_peer_messages_on_the_bus(amr_sim: str, tmp_path) -> None:
    _lcm()
    url = f"udpm://239.255.76.67:{random.randint(8000, 8299)}?ttl=0"
    scn = os.path.join(SCN, "case_b.yaml")
    stop, sent = threading.Event(), [0]
    t = threading.Thread(target=spoof, args=(url, stop, sent), daemon=True)
    t.start()
    procs = [subprocess.Popen([amr_sim, "run", "--scenario", scn, "--robot", str(rid), "--lcm-url", url,
                               "--log", str(tmp_path / f"r{rid}.lcm")],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for rid in (0, 1)]
    try:
        outs = [p.communicate(timeout=300) for p in procs]
    finally:
        stop.set()
        t.join(timeout=10)
    assert sent[0] > 100
    # no crash and no hang (the bar under spoofing); arrival is not promised: a
    # rejected report leaves a peer stale, and a stale peer is kept away from, grown
    for p, (out, err) in zip(procs, outs):
        assert p.returncode in (0, 2), err
    summaries = [json.loads(o) for o, _ in outs]
    for rid, s in enumerate(summaries):
        r = s["robots"][0]
        assert r["driven_collision_free"], r
        assert s["peer_messages_rejected"] > 10, s  # garbage and the future
    tracks: dict[int, list] = {}
    for rid in (0, 1):
        tracks.update({k: v for k, v in truth_tracks(str(tmp_path / f"r{rid}.lcm")).items() if k == rid})
    assert min_separation(tracks) >= 0.30


def _timeless(s: dict) -> dict:
    drop = {"wall_ms", "plan_ms", "late_periods"}
    if isinstance(s, dict):
        return {k: _timeless(v) for k, v in s.items() if k not in drop}
    if isinstance(s, list):
        return [_timeless(v) for v in s]
    return s


def test_dropped_states_in_one_process(amr_sim: str, tmp_path) -> None:
    """--peer-drop 0.3: robots miss peer STATEs, grow those peers by their reach, and stay
    apart and arrive; the drops are seeded (the same run twice is the same run)."""
    runs = []
    for i in range(2):
        log = str(tmp_path / f"drop{i}.lcm")
        p = subprocess.run([amr_sim, "run", "--scenario", os.path.join(SCN, "case_b.yaml"), "--peer-drop", "0.3",
                            "--fault-seed", "5", "--lcm-url", "none", "--log", log],
                           capture_output=True, text=True, timeout=300)
        assert p.returncode == 0, p.stderr
        runs.append((json.loads(p.stdout), log))
    s, log = runs[0]
    assert _timeless(s) == _timeless(runs[1][0])
    n = len(s["robots"])
    assert s["peer_messages_dropped"] > 0 and s["peer_messages_received"] > 0
    # from the second period on, each robot's STATE of the period before goes to each other robot
    sent = (s["ticks"] - 1) * n * (n - 1)
    assert s["peer_messages_dropped"] + s["peer_messages_received"] == sent
    assert 0.2 < s["peer_messages_dropped"] / sent < 0.4
    assert all(r["state"] == "arrived" and r["driven_collision_free"] for r in s["robots"])
    assert sum(r["peer_stale_periods"] for r in s["robots"]) > 0
    assert min_separation(truth_tracks(log)) >= 0.30
    bad = subprocess.run([amr_sim, "run", "--scenario", os.path.join(SCN, "case_b.yaml"), "--peer-drop", "0.95"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 1 and "--peer-drop: '0.95' is not in [0, 0.9]" in bad.stderr


def run_processes(amr_sim: str, scn: str, tmp_path, n: int, extra: list[str],
                  url: str | None = None, ok: tuple[int, ...] = (0,)) -> list[dict]:
    url = url or f"udpm://239.255.76.67:{random.randint(8300, 8599)}?ttl=0"
    procs = [subprocess.Popen([amr_sim, "run", "--scenario", scn, "--robot", str(rid), "--lcm-url", url,
                               "--log", str(tmp_path / f"p{rid}.lcm")] + extra,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for rid in range(n)]
    outs = [p.communicate(timeout=600) for p in procs]
    for p, (out, err) in zip(procs, outs):
        assert p.returncode in ok, (out, err)
    return [json.loads(o) for o, _ in outs]


def one_process(amr_sim: str, scn: str, extra: list[str]) -> dict:
    p = subprocess.run([amr_sim, "run", "--scenario", scn, "--lcm-url", "none"] + extra,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode in (0, 2), p.stderr
    return json.loads(p.stdout)


def _robot(r: dict) -> dict:
    return {k: v for k, v in r.items() if k != "plan_ms"}


def assert_as_one_process(many: list[dict], one: dict) -> None:
    """Each process's robot is one process's robot, every summary field but wall time (the
    final pose bit for bit as printed), and the drops of all processes are one process's."""
    for rid, s in enumerate(many):
        assert _robot(s["robots"][0]) == _robot(one["robots"][rid]), rid
        assert s["ticks"] == one["ticks"], rid
    for key in ("peer_messages_dropped", "peer_messages_received"):
        assert sum(s[key] for s in many) == one[key], key


def test_ten_robots_as_ten_processes(amr_sim: str, tmp_path) -> None:
    """fleet_warehouse_10 as ten processes over LCM on loopback, in lock-step on the simulated
    time: every robot arrives, each drives bit for bit as in one process (issue 19: about one
    run in six deadlocked, since a STATE or TRAJ could reach a robot a period later than in
    one process), no collision (the TRUTH logs), no peer timed out, every TRAJ a robot sent
    reached the nine others; the same with 10 % of the STATEs dropped, which drops the same
    STATEs as one process with that --peer-drop and --fault-seed."""
    scn = os.path.join(SCN, "fleet_warehouse_10.yaml")
    many = run_processes(amr_sim, scn, tmp_path, 10, ["--max-time", "120"])
    tracks: dict[int, list] = {}
    for rid, s in enumerate(many):
        assert s["peer_timeouts"] == 0 and s["peer_messages_rejected"] == 0
        assert s["robots"][0]["state"] == "arrived" and s["robots"][0]["driven_collision_free"], rid
        tracks.update({k: v for k, v in truth_tracks(str(tmp_path / f"p{rid}.lcm")).items() if k == rid})
    assert min_separation(tracks) >= 0.30
    assert_as_one_process(many, one_process(amr_sim, scn, ["--max-time", "120"]))
    # a robot keeps each TRAJ of a peer once: every trajectory the nine others built
    built = [s["robots"][0]["trajectories"] for s in many]
    for rid, s in enumerate(many):
        assert s["peer_trajs_received"] == sum(built) - built[rid], rid
    drop = ["--peer-drop", "0.1", "--fault-seed", "3", "--max-time", "120"]
    dropped = run_processes(amr_sim, scn, tmp_path, 10, drop)
    assert sum(s["peer_messages_dropped"] for s in dropped) > 0
    tracks = {}
    for rid, s in enumerate(dropped):
        assert s["robots"][0]["state"] == "arrived" and s["robots"][0]["driven_collision_free"], rid
        tracks.update({k: v for k, v in truth_tracks(str(tmp_path / f"p{rid}.lcm")).items() if k == rid})
    assert len(tracks) == 10
    assert min_separation(tracks) >= 0.30
    assert_as_one_process(dropped, one_process(amr_sim, scn, drop))


@pytest.mark.parametrize("name", ["case_b", "fleet_door_cross", "fleet_corridor_swap", "fleet_parked_goal"])
def test_processes_with_drops_and_parked_robots_equal_one_process(amr_sim: str, tmp_path, name: str) -> None:
    """One process per robot with --peer-drop 0.3 (robots parked early, arrived short or aside,
    missions ending while peers are still under way: the settle's final STATE at rest is the
    one delivered): every robot's summary is one process's with the same drops."""
    scn = os.path.join(SCN, f"{name}.yaml")
    extra = ["--peer-drop", "0.3", "--fault-seed", "7", "--max-time", "120"]
    one = one_process(amr_sim, scn, extra)
    many = run_processes(amr_sim, scn, tmp_path, len(one["robots"]), extra, ok=(0, 2))
    assert one["peer_messages_dropped"] > 0
    assert_as_one_process(many, one)


def test_channel_names_are_exact(amr_sim: str, tmp_path) -> None:
    """A STATE on AMR00/STATE or AMR+1/STATE is nobody's (issue 18: it was taken as robot 0's),
    and a BYE that is not the robot's last TICK is not its BYE (any bytes ended the lock-step):
    rejected and counted, and Case B as two processes drives bit for bit as in one process."""
    lcm, state_t = _lcm()
    url = f"udpm://239.255.76.67:{random.randint(8600, 8699)}?ttl=0"
    stop, going = threading.Event(), threading.Event()

    def alias() -> None:
        lc = lcm.LCM(url)
        s = state_t()
        s.utime, s.x, s.y, s.mission_state = 0, 4.5, 6.5, 3  # parked on the shared goal
        while not stop.is_set():
            for ch in ("AMR00/STATE", "AMR+1/STATE", "AMR01/TRAJ", "AMR0/BYE", "AMR1/BYE"):
                lc.publish(ch, s.encode())  # on BYE: a STATE older than any heard
            for ch in ("AMR0/BYE", "AMR1/BYE"):
                lc.publish(ch, b"")  # any bytes on BYE ended the lock-step
            going.set()
            # 1400 messages a second, not a flood: that would drop the robots' own last
            # messages (test_injection_parked_fake_past_utimes_flood floods)
            stop.wait(0.005)

    t = threading.Thread(target=alias, daemon=True)
    t.start()
    assert going.wait(30)
    try:
        many = run_processes(amr_sim, os.path.join(SCN, "case_b.yaml"), tmp_path, 2, [], url)
    finally:
        stop.set()
        t.join(timeout=10)
    p = subprocess.run([amr_sim, "run", "--scenario", os.path.join(SCN, "case_b.yaml"), "--lcm-url", "none"],
                       capture_output=True, text=True, timeout=300)
    one = json.loads(p.stdout)
    for rid, s in enumerate(many):
        assert s["peer_messages_rejected"] > 0, s
        assert s["robots"][0]["final_pose"] == one["robots"][rid]["final_pose"], rid


def injector(url: str, stop: threading.Event, sent: list[int], ready: threading.Event) -> None:
    """A third party on the bus: robot 1 parked on the shared goal of Case B (the same
    times as robot 1's true STATEs, and a period ahead), robot 1's STATEs of 5 s ago
    again (past utimes), and a flood of garbage on every robot channel."""
    lcm, state_t = _lcm()
    lc = lcm.LCM(url)
    true1: list = []

    def on_state(channel: str, data: bytes) -> None:
        try:
            s = state_t.decode(data)
        except ValueError:
            return
        if not (abs(s.x - 4.5) < 1e-6 and abs(s.y - 6.5) < 1e-6):  # not one of ours
            true1.append(s)

    ticks: list = []

    def on_tick(channel: str, data: bytes) -> None:
        try:
            head = state_t.decode(data)
            s = state_t.decode(data[len(head.encode()):])
        except ValueError:
            return
        if not (abs(s.x - 4.5) < 1e-6 and abs(s.y - 6.5) < 1e-6):  # not one of ours
            ticks.append((head, s))

    lc.subscribe("AMR1/STATE", on_state)
    lc.subscribe("AMR1/TICK", on_tick)
    period_us = 200_000
    while not stop.is_set():
        lc.handle_timeout(2)
        if ticks:  # the same forgeries on the lock-step's TICK (the tick and the one after)
            head, last = ticks[-1]
            for dt in (0, period_us):
                h, fake = state_t.decode(head.encode()), state_t.decode(last.encode())
                h.utime += dt
                fake.utime, fake.x, fake.y, fake.v, fake.mission_state = h.utime, 4.5, 6.5, 0.0, 3
                lc.publish("AMR1/TICK", h.encode() + fake.encode())
        if true1:
            last = true1[-1]
            for dt in (0, period_us):
                fake = state_t.decode(last.encode())
                fake.utime, fake.x, fake.y, fake.v, fake.mission_state = last.utime + dt, 4.5, 6.5, 0.0, 3
                lc.publish("AMR1/STATE", fake.encode())
            old = [s for s in true1 if s.utime <= last.utime - 25 * period_us]
            if old:
                lc.publish("AMR1/STATE", old[-1].encode())
            sent[0] += 3
        for _ in range(20):  # the flood
            for ch in ("AMR0/STATE", "AMR1/STATE", "AMR0/TICK", "AMR1/TICK", "AMR0/TRAJ", "AMR1/TRAJ",
                       "AMR1/BYE"):
                lc.publish(ch, b"\xde\xad" * 8)
        sent[0] += 100
        ready.set()


def test_injection_parked_fake_past_utimes_flood(amr_sim: str, tmp_path) -> None:
    """Issue 18: a fake robot 1 parked on the shared goal (as a second stream on robot 1's
    id), replays of robot 1's old STATEs and a garbage flood (thousands of messages a
    second). No crash, no hang, no collision by the TRUTH logs, and no false success:
    a robot that reports success with arrived_short has the TRUE robot 1 parked at the
    goal, and every other success is at the goal."""
    _lcm()
    url = f"udpm://239.255.76.67:{random.randint(8700, 8799)}?ttl=0"
    scn = os.path.join(SCN, "case_b.yaml")
    stop, ready, sent = threading.Event(), threading.Event(), [0]
    t = threading.Thread(target=injector, args=(url, stop, sent, ready), daemon=True)
    t.start()
    assert ready.wait(30)
    try:
        many = run_processes(amr_sim, scn, tmp_path, 2, ["--max-time", "120"], url, ok=(0, 2))
    finally:
        stop.set()
        t.join(timeout=10)
    assert sent[0] > 1000
    tracks: dict[int, list] = {}
    for rid in (0, 1):
        tracks.update({k: v for k, v in truth_tracks(str(tmp_path / f"p{rid}.lcm")).items() if k == rid})
    assert min_separation(tracks) >= 0.30
    goal = (4.5, 6.5)
    end1 = tracks[1][-1]
    for rid, s in enumerate(many):
        r = s["robots"][0]
        assert r["driven_collision_free"], r
        assert s["peer_messages_rejected"] > 100, s  # the flood, counted
        # what the peer guard rejected is in the log too: one EVENT a period, code = how many
        log = amrlog.load(str(tmp_path / f"p{rid}.lcm"))
        ev = [e.msg for e in log.channel_records(f"AMR{rid}/EVENT") if e.msg.kind == 4]
        assert sum(e.code for e in ev) == r["peer_reports_rejected"], (len(ev), r)
        assert all(e.detail.startswith("peer report rejected: ") for e in ev)
        if not s["success"]:
            continue
        if r["arrived_short"]:
            assert rid == 0 and math.dist(end1[1:], goal) <= 0.02, (r, end1)
        elif not r["arrived_aside"]:
            assert r["final_error"] <= 0.02, r


def lagging_peer(url: str, stop: threading.Event, in_step: int, lag: int) -> None:
    """A robot 1 that answers robot 0's TICKs in step for in_step ticks, standing at its
    start under way, then falls silent for 1.5 s (robot 0's --peer-timeout 1 runs out) and
    from then on answers each TICK of robot 0 with one of its own lag ticks behind."""
    import time
    lcm, state_t = _lcm()
    lc = lcm.LCM(url)
    seen: list[int] = []
    lc.subscribe("AMR0/TICK", lambda ch, data: seen.append(state_t.decode(data).utime))
    answered = 0
    silent_until = None
    while not stop.is_set():
        lc.handle_timeout(5)
        while seen and not stop.is_set():
            t = seen.pop(0)
            if answered == in_step and silent_until is None:
                silent_until = time.monotonic() + 1.5
            if silent_until is not None and time.monotonic() < silent_until:
                continue
            k = t - (lag * 200_000 if answered >= in_step else 0)
            if k < 0:
                continue
            s = state_t()
            s.utime, s.x, s.y, s.theta, s.v, s.mission_state, s.traj_seq = k, 5.8, 2.5, 0.0, 0.0, 2, 0
            lc.publish("AMR1/TICK", s.encode() + s.encode())
            answered += 1


def test_lagging_peer_is_stale_not_news(amr_sim: str) -> None:
    """Issue 18/19: an absent robot's TICKs from ticks behind were handed to the peer guard as
    news (each its own clock), at a place the robot had since left, and each new one made
    robot 0 wait a --peer-timeout again (one a tick). Now only a TICK in step is handed over:
    robot 1 stays stale (grown by v_max times its age) from the tick it fell behind; and
    after three timeouts it is waited for only when it is back in step. --realtime: robot 0
    runs at 5 Hz, so the lagging TICKs arrive while it runs."""
    url = f"udpm://239.255.76.67:{random.randint(8800, 8899)}?ttl=0"
    stop = threading.Event()
    t = threading.Thread(target=lagging_peer, args=(url, stop, 20, 10), daemon=True)
    t.start()
    try:
        p = subprocess.run([amr_sim, "run", "--scenario", os.path.join(SCN, "case_b.yaml"), "--robot", "0",
                            "--lcm-url", url, "--peer-timeout", "1", "--max-time", "10", "--realtime"],
                           capture_output=True, text=True, timeout=300)
    finally:
        stop.set()
        t.join(timeout=10)
    assert p.returncode in (0, 2), p.stderr
    s = json.loads(p.stdout)
    r = s["robots"][0]
    # a peer that keeps falling behind is waited for three times, then only when in step
    assert s["peer_timeouts"] == 3, s["peer_timeouts"]
    # from about tick 20 on, robot 1 was never in step again: stale every period
    assert r["peer_stale_periods"] >= s["ticks"] - 25, (r["peer_stale_periods"], s["ticks"])
    assert r["driven_collision_free"]
