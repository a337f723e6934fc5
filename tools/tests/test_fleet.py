"""Scenario runs of the real amr_sim (issue 8): Case B with two robots at once, in one process
and as two processes over LCM on loopback; the dynamic scenarios (an obstacle appears, the
mission replans). Separation and collisions are computed here, independently of amr_sim, from
the plant's true poses in the LCM logs (AMR<id>/TRUTH) and the exact checker of refpath.py."""
from __future__ import annotations

import json
import math
import os
import random
import subprocess
import sys

import numpy as np
import pytest

from amrtools import amrlog, amrmap, refpath, sim
from amrtools.fleet_bench import min_separation, truth_tracks

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCN = os.path.join(REPO, "maps", "scenarios")


def _msgs():  # the generated Python types (AMR_LCMTYPES, or the host build's)
    try:
        return amrlog.import_msgs().state_t
    except amrlog.AmrLogError as e:  # pragma: no cover - environment
        pytest.skip(f"lcm Python types not importable: {e}")


def run_scenario(amr_sim: str, name: str, tmp_path, extra: list[str] | None = None) -> tuple[dict, str]:
    log = str(tmp_path / f"{name}.lcm")
    p = sim.run(amr_sim, "run", ["--scenario", os.path.join(SCN, name + ".yaml"), "--log", log]
                + (extra or []), timeout=300)
    assert p.returncode in (0, 2), p.stderr
    return p.json(), log


def test_case_b_one_process(amr_sim: str, tmp_path) -> None:
    s, log = run_scenario(amr_sim, "case_b", tmp_path)
    assert [r["id"] for r in s["robots"]] == [0, 1]
    for r in s["robots"]:
        assert r["state"] == "arrived" and r["success"], r
        assert "replans" in r
    tracks = truth_tracks(log)
    sep = min_separation(tracks)
    assert sep >= 0.30, sep
    assert abs(sep - s["min_separation"]) < 1e-5
    # one of the two reached the shared goal; the other stopped short of it, apart
    errs = sorted(r["final_error"] for r in s["robots"])
    assert errs[0] <= 0.02 and errs[1] >= 0.30
    assert s["success"] is True


@pytest.mark.parametrize("name", ["case_b", "fleet_corridor_swap"])
def test_clearance_zero_keeps_the_bodies_apart(amr_sim: str, tmp_path, name: str) -> None:
    """Issue 18: at clearance 0 the peer separation was 2 x 0 and two robots passed
    0.044 m apart reporting success. The bodies (radius L/2 = 0.125 m) keep 0.25 m."""
    s, log = run_scenario(amr_sim, name, tmp_path, ["--clearance", "0"])
    assert s["required_separation"] == pytest.approx(0.25)
    sep = min_separation(truth_tracks(log))
    assert sep >= 0.25, sep
    assert abs(sep - s["min_separation"]) < 1e-5


def test_case_b_two_processes_over_lcm(amr_sim: str, tmp_path) -> None:
    url = f"udpm://239.255.76.67:{random.randint(7700, 7999)}?ttl=0"
    scn = os.path.join(SCN, "case_b.yaml")
    procs = []
    for rid in (0, 1):
        procs.append(subprocess.Popen(
            [amr_sim, "run", "--scenario", scn, "--robot", str(rid), "--lcm-url", url,
             "--log", str(tmp_path / f"r{rid}.lcm")],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
    outs = [p.communicate(timeout=300) for p in procs]
    for p, (out, err) in zip(procs, outs):
        assert p.returncode == 0, (out, err)
    summaries = [json.loads(o) for o, _ in outs]
    for rid, s in enumerate(summaries):
        assert s["process_robot"] == rid and len(s["robots"]) == 1
        assert s["robots"][0]["state"] == "arrived"
        assert s["peer_timeouts"] == 0
    tracks: dict[int, list] = {}
    for rid in (0, 1):
        tracks.update({k: v for k, v in truth_tracks(str(tmp_path / f"r{rid}.lcm")).items() if k == rid})
    assert set(tracks) == {0, 1}
    assert min_separation(tracks) >= 0.30
    # lock-step on the simulated time: the same motions as in one process
    one, _ = run_scenario(amr_sim, "case_b", tmp_path)
    for rid in (0, 1):
        assert summaries[rid]["robots"][0]["final_pose"] == one["robots"][rid]["final_pose"]


def map_at(base: np.ndarray, res: float, origin, events: list[dict], t: float) -> np.ndarray:
    """The grid after the events due at time t: a rectangle's cells are those whose square
    overlaps its interior."""
    g = base.copy()
    for e in events:
        if e["t"] <= t + 1e-4:
            x0, y0, x1, y1 = e["rect"]
            c0 = math.floor((x0 - origin[0]) / res)
            c1 = math.ceil((x1 - origin[0]) / res)
            r0 = math.floor((y0 - origin[1]) / res)
            r1 = math.ceil((y1 - origin[1]) / res)
            g[max(r0, 0):max(r1, 0), max(c0, 0):max(c1, 0)] = e["action"] == "appear"
    return g


@pytest.mark.parametrize("name", ["dynamic_door", "dynamic_box"])
def test_dynamic_scenario_replans_and_arrives_clear(amr_sim: str, tmp_path, name: str) -> None:
    yaml = pytest.importorskip("yaml")
    with open(os.path.join(SCN, name + ".yaml")) as fh:
        scn = yaml.safe_load(fh)
    gm = amrmap.load_map(os.path.normpath(os.path.join(SCN, scn["map"])))
    s, log = run_scenario(amr_sim, name, tmp_path)
    r = s["robots"][0]
    assert r["state"] == "arrived" and r["final_error"] <= 0.02
    assert r["replans"] >= 1 and r["blocked_replans"] >= 1
    track = truth_tracks(log)[0]
    ts = 0.2
    pts = [(0, scn["robots"][0]["start"][0], scn["robots"][0]["start"][1])] + track
    c = float(scn["clearance"])
    worst = 0.0
    for (u0, x0, y0), (u1, x1, y1) in zip(pts, pts[1:]):
        # the motion that ends at u1 happened during [u1 - Ts, u1], on the map of that period
        g = map_at(gm.occ, gm.resolution, gm.origin, scn["events"], u1 * 1e-6 - ts)
        ok, viol = refpath.check_path(g, gm.resolution, gm.origin, c, [[x0, y0], [x1, y1]])
        worst = max(worst, viol)
    assert worst <= 1e-5, worst
    # and the first path really was blocked: it crosses the obstacle of the first event
    first = map_at(gm.occ, gm.resolution, gm.origin, scn["events"][:1], 1e9)
    p0 = subprocess.run([amr_sim, "plan", "--map", os.path.normpath(os.path.join(SCN, scn["map"])),
                         "--start", "{},{}".format(*scn["robots"][0]["start"]),
                         "--goal", "{},{}".format(*scn["robots"][0]["goal"]),
                         "--clearance", str(c + 0.03)], capture_output=True, text=True, timeout=60)
    ok, _ = refpath.check_path(first, gm.resolution, gm.origin, c, json.loads(p0.stdout)["waypoints"])
    assert not ok


def test_scenario_bad_inputs(amr_sim: str, tmp_path) -> None:
    scn = os.path.join(SCN, "case_b.yaml")
    for args, needle in [(["--robot", "5", "--lcm-url", "udpm://239.255.76.67:7799?ttl=0"], "no robot with id 5"),
                         (["--robot", "0"], "--lcm-url"),
                         (["--cost", "speed=1"], "unknown term 'speed'"),
                         (["--cost", "energy=-1"], "negative"),
                         (["--cost", "length=0"], "no positive weight")]:
        p = subprocess.run([amr_sim, "run", "--scenario", scn] + args, capture_output=True,
                           text=True, timeout=60)
        assert p.returncode == 1 and needle in p.stderr and p.stderr.count("\n") == 1, (args, p.stderr)
    p = subprocess.run([amr_sim, "run", "--scenario", str(tmp_path / "none.yaml")],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 1 and p.stderr.count("\n") == 1


# --- one drive loop (issue 17): run --map is a one-robot scenario ------------------------------

def _run(amr_sim: str, args: list[str], timeout: float = 300) -> tuple[int, dict | None, str]:
    p = sim.run(amr_sim, "run", ["--lcm-url", "none"] + args, timeout=timeout)
    return p.returncode, p.json() if p.stdout.strip() else None, p.stderr


def _one_robot_scenario(tmp_path, name: str, start: str, goal: str, extra: str = "") -> str:
    path = tmp_path / "one.yaml"
    path.write_text(f"name: {name}\nmap: {os.path.join(REPO, 'maps', 'case_a.yaml')}\n"
                    f"clearance: 0.15\nrobots:\n  - id: 0\n    start: [{start}]\n"
                    f"    goal: [{goal}]\n{extra}")
    return str(path)


@pytest.mark.parametrize("extra", [[], ["--algo", "ga"], ["--paper", "--algo", "pso", "--seed", "3"],
                                   ["--fault", "noise=0.01", "--fault-seed", "4", "--tracker-gain", "0.5"],
                                   ["--cost", "length=1,energy=30"], ["--heading", "1.0", "--max-time", "8"]])
def test_run_map_is_a_one_robot_scenario(amr_sim: str, tmp_path, extra: list[str]) -> None:
    """Every option of run works with --scenario, and a one-robot scenario drives exactly as
    run --map does: the robot's summary is the same, field for field (timing aside)."""
    scn = _one_robot_scenario(tmp_path, "one", "0.75, 7.5", "4.7, 3.0")
    rc_m, j_m, err_m = _run(amr_sim, ["--map", os.path.join(REPO, "maps", "case_a.yaml"),
                                      "--start", "0.75,7.5", "--goal", "4.7,3.0"] + extra)
    rc_s, j_s, err_s = _run(amr_sim, ["--scenario", scn] + extra)
    assert rc_m in (0, 2) and rc_s == rc_m, (err_m, err_s)
    robot = j_s["robots"][0]
    timing = {"plan_ms", "wall_ms"}
    run_level = {"path", "robot_model"}  # of the run as a whole: the scenario's summary has them once
    for key, value in j_m.items():
        if key in timing or key in run_level or key.startswith("telemetry_"):
            continue
        assert robot[key] == value, key
    assert j_s["robot_model"] == j_m["robot_model"] and j_m["path"] is None
    assert j_s["ticks"] == j_m["ticks"] and j_s["success"] == j_m["success"]
    if "--paper" in extra:
        assert robot["paper"] is True and robot["algorithm"] == "pso"
    if "--algo" in extra and "ga" in extra:
        assert robot["algorithm"] == "ga"
    if "--fault" in extra:
        assert robot["faults"]["noise"] == pytest.approx(0.01) and robot["faults"]["seed"] == 4


@pytest.mark.parametrize("quoted", [r'case \"a\"', r'back\\slash \\\"', "café → 🤖"])
def test_summary_is_valid_json_for_any_name(amr_sim: str, tmp_path, quoted: str) -> None:
    """A scenario name with quotes, backslashes or any Unicode comes out escaped: the summary
    parses and carries the name as the YAML file spelled it (YAML's escapes \\" and \\\\
    are JSON's)."""
    scn = _one_robot_scenario(tmp_path, '"' + quoted + '"', "0.75, 7.5", "4.7, 3.0")
    rc, j, err = _run(amr_sim, ["--scenario", scn, "--max-time", "2"])
    assert rc in (0, 2), err
    assert j["scenario"] == json.loads('"' + quoted + '"')


def test_control_characters_in_a_name_are_refused(amr_sim: str, tmp_path) -> None:
    """Control characters never reach the JSON: the loader refuses them with one line naming
    the file and the field (json_out.c escapes them anyway: test_cli's json case)."""
    scn = _one_robot_scenario(tmp_path, '"tab\\there"', "0.75, 7.5", "4.7, 3.0")
    rc, j, err = _run(amr_sim, ["--scenario", scn])
    assert rc == 1 and j is None and err.count("\n") == 1
    assert "field 'name'" in err and "control character" in err


def test_run_options_checked_once(amr_sim: str) -> None:
    """One option table: the same messages with and without --scenario."""
    scn = os.path.join(SCN, "case_b.yaml")
    m = ["--map", os.path.join(REPO, "maps", "case_a.yaml"), "--start", "0.75,7.5", "--goal", "4.7,3.0"]
    for args, needle in [(["--algo", "astar"], "--algo: unknown algorithm 'astar' (pso, cpso, mcpso, fa, hfamcpso, ga)"),
                         (["--tracker-gain", "2"], "--tracker-gain: '2' is not in (0, 1]"),
                         (["--fault", "slip=0.9"], "slip must be in [0, 0.5]"),
                         (["--paper=1"], "--paper: takes no value"),
                         (["--trac", "0.5"], "unknown option '--trac'"),
                         (["--max-time"], "--max-time: missing value")]:
        for base in (m, ["--scenario", scn]):
            rc, _, err = _run(amr_sim, base + args, timeout=60)
            assert rc == 1 and needle in err and err.count("\n") == 1, (base, args, err)
    rc, _, err = _run(amr_sim, ["--scenario", scn] + m[:2], timeout=60)
    assert rc == 1 and "--scenario names the map" in err
