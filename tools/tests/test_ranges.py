"""Value ranges (issue 18 item 5; sim_host/ranges.h, firmware/include/amr/map.h,
docs/architecture.md "Value ranges"): a value outside its stated range, in a
map, a scenario or on the command line, is exit 1 with one line naming the
file and field, or the option, and the value; terms and fault kinds given
twice are refused; overlapping starts are refused at load time; a bad
--lcm-url is one line; --paper where it is not an option says so. The
values at the bounds still load, and so does every shipped map and
scenario."""
from __future__ import annotations

import glob
import os

import pytest

from amrtools import sim
from test_malformed import assert_bad

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CASE_A = os.path.join(ROOT, "maps", "case_a.yaml")
CASE_B = os.path.join(ROOT, "maps", "case_b.yaml")
PROBLEM = ["--map", CASE_A, "--start", "0.75,7.5", "--goal", "4.7,3.0"]


def run(amr_sim: str, *args: str, timeout: float = 60.0) -> sim.Result:
    return sim.run_command([amr_sim, *args], timeout=timeout)


def map_yaml(tmp_path, resolution: str, origin: str = "0.0, 0.0") -> str:
    with open(tmp_path / "m.pgm", "wb") as f:
        f.write(b"P5\n20 10\n255\n" + bytes([254]) * 200)
    path = tmp_path / "m.yaml"
    path.write_text(f"image: m.pgm\nresolution: {resolution}\norigin: [{origin}, 0.0]\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n")
    return str(path)


# --- map geometry ---------------------------------------------------------

@pytest.mark.parametrize("res", ["1e-40", "1e-30", "0.00099", "100.001", "1e28"])
def test_resolution_outside_mm_to_100m_is_refused(amr_sim: str, tmp_path, res: str) -> None:
    """1e-40 overflowed an int32 in collide.c (UBSan), 1e-30 gave length 0
    between distinct points, 1e28 "length": inf."""
    y = map_yaml(tmp_path, res)
    assert_bad(run(amr_sim, "plan", "--map", y, "--start", "0,0", "--goal", "1e-30,1e-30",
                   "--clearance", "0"), "m.yaml", "'resolution'", f"'{res}'", "[0.001, 100]")


@pytest.mark.parametrize("origin,elem", [("1e30, 0.0", "x"), ("0.0, -3276.9", "y")])
def test_origin_beyond_32768_cells_is_refused(amr_sim: str, tmp_path, origin: str, elem: str) -> None:
    y = map_yaml(tmp_path, "0.1", origin)
    assert_bad(run(amr_sim, "plan", "--map", y, "--start", "0.5,0.5", "--goal", "1.5,0.5"),
               "m.yaml", "'origin'", f"element {elem}", "32768 cells")


def test_geometry_at_the_bounds_loads(amr_sim: str, tmp_path) -> None:
    """1 mm cells with the origin 32768 cells away (32.768 m), and 100 m cells."""
    y = map_yaml(tmp_path, "0.001", "-32.768, 32.768")
    p = run(amr_sim, "plan", "--map", y, "--start", "-32.7675,32.7685", "--goal", "-32.7605,32.7685",
            "--clearance", "0")
    assert p.returncode == 0, p.stderr
    y = map_yaml(tmp_path, "100")
    p = run(amr_sim, "plan", "--map", y, "--start", "50,50", "--goal", "1950,950", "--clearance", "0")
    assert p.returncode == 0, p.stderr
    assert p.json()["length"] == pytest.approx(((1900 ** 2) + (900 ** 2)) ** 0.5, rel=1e-6)


SHIPPED_MAPS = sorted(glob.glob(os.path.join(ROOT, "maps", "*.yaml"))
                      + glob.glob(os.path.join(ROOT, "maps", "ros", "*.yaml"))
                      + glob.glob(os.path.join(ROOT, "maps", "movingai", "*.map"))
                      + glob.glob("/work/shared/data/movingai/*.map"))


@pytest.mark.parametrize("path", SHIPPED_MAPS, ids=os.path.basename)
def test_every_shipped_map_still_loads(amr_sim: str, path: str) -> None:
    """A start far outside any map: the map loads (the message is about
    --start, not the map)."""
    p = run(amr_sim, "plan", "--map", path, "--start", "-1e6,-1e6", "--goal", "0,0")
    assert p.returncode == 1 and "--start" in p.stderr and "outside the map" in p.stderr, p.stderr


# --- command line ---------------------------------------------------------

CLI_CASES = [
    ("plan", ["--clearance", "10.5"], "--clearance", "'10.5'"),
    ("plan", ["--clearance", "1e30"], "--clearance", "'1e30'"),
    ("plan", ["--cost", "length=1e30"], "--cost", "'1e30'"),
    ("plan", ["--cost", "energy=1000.5"], "--cost", "energy"),
    ("run", ["--heading", "1.4e8"], "--heading", "'1.4e8'"),
    ("run", ["--heading", "-6.3"], "--heading", "'-6.3'"),
    ("run", ["--max-time", "1e9"], "--max-time", "'1e9'"),
    ("run", ["--peer-timeout", "36001"], "--peer-timeout", "'36001'"),
]


@pytest.mark.parametrize("cmd,extra,opt,value", CLI_CASES)
def test_option_outside_its_range(amr_sim: str, cmd: str, extra: list[str], opt: str, value: str) -> None:
    tail = ["--lcm-url", "none"] if cmd == "run" else []
    assert_bad(run(amr_sim, cmd, *PROBLEM, *extra, *tail), opt, value)


def test_options_at_their_bounds_are_taken(amr_sim: str) -> None:
    p = run(amr_sim, "plan", *PROBLEM, "--cost", "length=1000,energy=0")
    assert p.returncode == 0, p.stderr
    p = run(amr_sim, "run", *PROBLEM, "--heading", "-6.2832", "--max-time", "30", "--lcm-url", "none")
    assert p.returncode in (0, 2) and len(p.stderr.splitlines()) == 0, p.stderr


@pytest.mark.parametrize("spec,term", [("length=1,length=2", "length"),
                                       ("energy=30,length=1,energy=30", "energy")])
def test_cost_term_given_twice(amr_sim: str, spec: str, term: str) -> None:
    assert_bad(run(amr_sim, "plan", *PROBLEM, "--cost", spec), "--cost", f"'{term}'", "twice")


@pytest.mark.parametrize("faults,kind", [(["drop=0.1", "drop=0.2"], "drop"),
                                         (["delay=1", "noise=0.01", "delay=1"], "delay")])
def test_fault_kind_given_twice(amr_sim: str, faults: list[str], kind: str) -> None:
    argv = [a for f in faults for a in ("--fault", f)]
    assert_bad(run(amr_sim, "run", *PROBLEM, *argv, "--lcm-url", "none"), "--fault", f"'{kind}'",
               "twice")


@pytest.mark.parametrize("url,why", [("udpm://999.1.1.1:7667", "Bad multicast IP address"),
                                     ("udpm://239.255.76.67:99999", "port"),
                                     ("file:///nonexistent-dir/x.lcm", "/nonexistent-dir/x.lcm")])
def test_bad_lcm_url_is_one_line(amr_sim: str, url: str, why: str) -> None:
    """liblcm printed its own 1-3 lines before ours."""
    assert_bad(run(amr_sim, "run", *PROBLEM, "--lcm-url", url), "--lcm-url", f"'{url}'", why)


def test_paper_on_demo_says_it_is_not_an_option_of_demo(amr_sim: str) -> None:
    for argv in (["demo", "--paper"], ["demo", *PROBLEM, "--paper"]):
        assert_bad(run(amr_sim, *argv), "--paper", "not an option of demo", "paper mode")


def test_paper_is_a_flag_of_run_scenario(amr_sim: str) -> None:
    scn = os.path.join(ROOT, "maps", "scenarios", "case_a.yaml")
    p = run(amr_sim, "run", "--scenario", scn, "--paper", "--lcm-url", "none")
    # the printed optimizer (docs/equations.md, "Named parameters") may find no path: 2
    assert p.returncode in (0, 2), p.stderr
    assert p.json()["robots"][0]["paper"] is True
    q = run(amr_sim, "run", "--scenario", scn, "--paper", "--lcm-url", "none",
            "--set", "vmax=0.2,walls=stop")
    assert q.returncode in (0, 2), q.stderr
    assert q.json()["robots"][0]["paper"] is True


def test_option_of_another_command_is_named_as_such(amr_sim: str) -> None:
    assert_bad(run(amr_sim, "plan", *PROBLEM, "--max-time", "5"), "--max-time",
               "not an option of plan")


# --- scenarios ------------------------------------------------------------

def scenario(tmp_path, body: str, clearance: str = "0.15") -> str:
    path = tmp_path / "s.yaml"
    path.write_text(f"map: {CASE_B}\nclearance: {clearance}\n{body}")
    return str(path)


TWO = "robots:\n  - {{id: 0, start: [{a}], goal: [4.5, 6.5]}}\n  - {{id: 3, start: [{b}], goal: [5.8, 2.5]}}\n"

SCENARIO_CASES = {
    "start_theta_1e30": ("robots:\n  - {id: 0, start: [1.35, 3.7, 1e30], goal: [4.5, 6.5]}\n",
                         "robots[0].start[2]", "'1e30'"),
    "start_x_1e8": ("robots:\n  - {id: 0, start: [1e8, 3.7], goal: [4.5, 6.5]}\n",
                    "robots[0].start[0]", "'1e8'"),
    "goal_y_minus_1e8": ("robots:\n  - {id: 0, start: [1.35, 3.7], goal: [4.5, -1e8]}\n",
                         "robots[0].goal[1]", "'-1e8'"),
    "event_time_beyond_10h": (TWO.format(a="1.35, 3.7", b="5.8, 2.5")
                              + "events:\n  - {t: 1e7, action: appear, rect: [2, 3, 2.5, 4]}\n",
                              "events[0].t", "'1e7'"),
    "event_rect_1e30": (TWO.format(a="1.35, 3.7", b="5.8, 2.5")
                        + "events:\n  - {t: 1, action: appear, rect: [-1e30, 3, 2.5, 4]}\n",
                        "events[0].rect[0]", "'-1e30'"),
    "identical_starts": (TWO.format(a="1.35, 3.7", b="1.35, 3.7"), "robots[1] (id 3)",
                         "starts 0 m from robots[0] (id 0)"),
    "starts_0.29_apart": (TWO.format(a="1.35, 3.7", b="1.64, 3.7"), "robots[1] (id 3)",
                          "closer than 0.3"),
}


@pytest.mark.parametrize("case", sorted(SCENARIO_CASES))
@pytest.mark.parametrize("cmd", ["run", "bench"])
def test_scenario_value_outside_its_range(amr_sim: str, tmp_path, case: str, cmd: str) -> None:
    body, field, value = SCENARIO_CASES[case]
    tail = ["--lcm-url", "none"] if cmd == "run" else ["--seeds", "1"]
    assert_bad(run(amr_sim, cmd, "--scenario", scenario(tmp_path, body), *tail), "s.yaml", field, value)


def test_scenario_clearance_above_10m(amr_sim: str, tmp_path) -> None:
    s = scenario(tmp_path, TWO.format(a="1.35, 3.7", b="5.8, 2.5"), clearance="11")
    assert_bad(run(amr_sim, "run", "--scenario", s, "--lcm-url", "none"), "s.yaml", "'clearance'", "'11'")


def test_starts_at_clearance_zero_still_keep_two_bodies_apart(amr_sim: str, tmp_path) -> None:
    """At clearance 0 the bodies (radius L/2 = 0.125 m) still may not overlap."""
    s = scenario(tmp_path, TWO.format(a="1.35, 3.7", b="1.55, 3.7"), clearance="0")
    assert_bad(run(amr_sim, "run", "--scenario", s, "--lcm-url", "none"), "s.yaml", "closer than 0.25")


def test_wider_clearance_option_rechecks_the_starts(amr_sim: str, tmp_path) -> None:
    s = scenario(tmp_path, TWO.format(a="1.35, 3.7", b="1.75, 3.7"))  # 0.4 m apart: fine at 0.15
    assert_bad(run(amr_sim, "run", "--scenario", s, "--clearance", "0.25", "--lcm-url", "none"),
               "s.yaml", "robots[1] (id 3)", "closer than 0.5")


@pytest.mark.parametrize("path", sorted(glob.glob(os.path.join(ROOT, "maps", "scenarios", "*.yaml"))),
                         ids=os.path.basename)
def test_every_shipped_scenario_still_loads(amr_sim: str, path: str) -> None:
    """fleet_parked_goal has a robot parked on another's goal: goals may
    meet starts. bench plans every robot once (quick); run is the fleet tests'."""
    p = run(amr_sim, "bench", "--scenario", path, "--seeds", "1", "--algos", "astar", timeout=300)
    assert p.returncode == 0, p.stderr
