"""Every loop of amr_sim is bounded by its input, not by a value in it
(issue 18 item 3): a huge heading, an event rectangle of 1e7 m, a FIFO
where a file is expected, a peer that never sends. Each case runs under a
timeout far below what the unbounded loop took (minutes, hours, forever)."""
from __future__ import annotations

import json
import os
import random

import pytest

from amrtools import sim

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CASE_A = os.path.join(ROOT, "maps", "case_a.yaml")
PLAN = ["--map", CASE_A, "--start", "0.75,7.5", "--goal", "4.7,3.0"]


def run(amr_sim: str, *args: str, timeout: float = 30.0) -> sim.Result:
    return sim.run_command([amr_sim, *args], timeout=timeout)


# -- headings: amr_wrap_pi stepped by 2 pi, which never ends from 2^27 on --

@pytest.mark.parametrize("heading", ["1.4e8", "-1.4e8", "134217728", "1e30", "3.4e38"])
def test_run_huge_heading_terminates(amr_sim, heading):
    """Either run with the wrapped heading or refuse it (exit 1, one
    line): never a hang or a signal."""
    p = run(amr_sim, "run", *PLAN, "--heading", heading, "--lcm-url", "memq://")
    assert p.returncode in (0, 1, 2), (p.returncode, p.stderr)
    if p.returncode == 1:
        assert p.stdout == "" and len(p.stderr.splitlines()) == 1, p.stderr


def test_scenario_start_theta_1e30_terminates(amr_sim, tmp_path):
    scn = tmp_path / "theta.yaml"
    scn.write_text(f"name: theta\nmap: {CASE_A}\nclearance: 0.15\nrobots:\n"
                   "  - id: 0\n    start: [0.75, 7.50, 1.0e30]\n    goal: [4.70, 3.00]\n")
    p = run(amr_sim, "run", "--scenario", str(scn))
    assert p.returncode in (0, 1, 2), (p.returncode, p.stderr)


# -- event rectangles: walked cell by cell before clipping to the map ------

def event_scenario(tmp_path, rect: str, action: str = "appear") -> str:
    scn = tmp_path / f"events_{abs(hash(rect))}.yaml"
    scn.write_text(f"name: events\nmap: {CASE_A}\nclearance: 0.15\nrobots:\n"
                   "  - id: 0\n    start: [0.75, 7.50]\n    goal: [4.70, 3.00]\n"
                   f"events:\n  - t: 1.0\n    action: {action}\n    rect: [{rect}]\n")
    return str(scn)


def outcome(p: sim.Result) -> tuple:
    d = json.loads(p.stdout)
    return (p.returncode, d["success"], d["events_applied"], d["ticks"],
            [(r["state"], r["final_pose"]) for r in d["robots"]])


# the loader's range is |x|, |y| <= 1e7 m (docs/architecture.md; 1e30 is refused,
# test_ranges.py): 1e7 m at 0.05 m is 2e8 cells a side, a walk of 4e16 cells unclipped
@pytest.mark.parametrize("rect", ["-1.0e7, -1.0e7, 1.0e7, 1.0e7",
                                  "-1.0e4, -1.0e4, 1.0e4, 1.0e4",
                                  "-1.0e6, -1.0e7, 1.0e7, 1.0e6"])
def test_event_rect_huge_is_clipped_to_the_map(amr_sim, tmp_path, rect):
    """A rectangle far larger than the map does what the map-sized one
    does (here: every cell occupied at t = 1 s, the mission faults), at
    once: no walk over 1e10 cells, no float->int overflow."""
    want = run(amr_sim, "run", "--scenario", event_scenario(tmp_path, "0.0, 0.0, 6.0, 8.0"))
    got = run(amr_sim, "run", "--scenario", event_scenario(tmp_path, rect), timeout=20.0)
    assert outcome(got) == outcome(want), got.stderr
    assert outcome(got)[2] == 1


def test_event_rect_huge_vanish_frees_the_map(amr_sim, tmp_path):
    p = run(amr_sim, "run", "--scenario",
            event_scenario(tmp_path, "-1.0e7, -1.0e7, 1.0e7, 1.0e7", "vanish"), timeout=20.0)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["events_applied"] == 1


@pytest.mark.parametrize("rect", ["1.0e6, 1.0e6, 1.0e7, 1.0e7",
                                  "-1.0e7, -1.0e7, -1.0e6, -1.0e6",
                                  "-1.0e7, 100.0, 1.0e7, 1.0e7"])
def test_event_rect_outside_the_map_changes_nothing(amr_sim, tmp_path, rect):
    p = run(amr_sim, "run", "--scenario", event_scenario(tmp_path, rect), timeout=20.0)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["events_applied"] == 1


# -- FIFOs: open(2) of a FIFO waits for a writer (a reader) forever --------

SCN_A = os.path.join(ROOT, "maps", "scenarios", "case_a.yaml")
BENCH = ["bench", "--algos", "astar", "--seeds", "1", "--lstar", "none"]
GOOD_YAML = "resolution: 0.1\norigin: [0.0, 0.0, 0.0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n"


def fifo(d, name: str) -> str:
    path = os.path.join(str(d), name)
    os.mkfifo(path)
    return path


def write(d, name: str, text: str) -> str:
    path = os.path.join(str(d), name)
    with open(path, "w") as f:
        f.write(text)
    return path


def assert_not_regular(p: sim.Result, path: str) -> None:
    assert p.returncode == 1, (p.returncode, p.stderr)
    assert p.stdout == ""
    lines = p.stderr.splitlines()
    assert len(lines) == 1, p.stderr
    assert "not a regular file" in lines[0] and os.path.basename(path) in lines[0], lines[0]


def movingai_scen(d, map_name: str) -> str:
    return write(d, "m.scen", f"version 1\n0\t{map_name}\t4\t4\t0\t0\t3\t3\t4.24264069\n")


def input_case(d, case: str) -> tuple[list[str], str]:
    """(arguments, the FIFO they lead to) of an input case."""
    if case == "map_yaml":
        f = fifo(d, "fifo.yaml")
        return ["plan", "--map", f, "--start", "0.5,0.5", "--goal", "1.5,0.5"], f
    if case in ("pgm_image", "png_image"):
        f = fifo(d, "fifo." + case[:3])
        y = write(d, "m.yaml", f"image: {os.path.basename(f)}\n" + GOOD_YAML)
        return ["plan", "--map", y, "--start", "0.5,0.5", "--goal", "1.5,0.5"], f
    if case == "movingai_map":
        f = fifo(d, "fifo.map")
        return ["plan", "--map", f, "--start", "0.5,0.5", "--goal", "1.5,0.5"], f
    if case == "scenario":
        f = fifo(d, "fifo_scenario.yaml")
        return ["run", "--scenario", f], f
    if case == "scenario_map":
        f = fifo(d, "fifo_map.yaml")
        s = write(d, "s.yaml", f"name: s\nmap: {f}\nrobots:\n  - id: 0\n    start: [0.5, 0.5]\n"
                               "    goal: [1.5, 0.5]\n")
        return ["run", "--scenario", s], f
    if case == "movingai_scen":
        f = fifo(d, "fifo.scen")
        return ["bench", "--movingai", f], f
    if case == "movingai_scen_map":
        f = fifo(d, "fifo_entry.map")
        return ["bench", "--movingai", movingai_scen(d, "fifo_entry.map")], f
    assert case == "queries"
    f = fifo(d, "fifo_queries.csv")
    return ["bench", "--map", CASE_A, "--queries", f, "--algos", "astar"], f


@pytest.mark.parametrize("case", ["map_yaml", "pgm_image", "png_image", "movingai_map", "scenario",
                                  "scenario_map", "movingai_scen", "movingai_scen_map", "queries"])
def test_fifo_input_is_refused_not_waited_on(amr_sim, tmp_path, case):
    args, f = input_case(tmp_path, case)
    assert_not_regular(run(amr_sim, *args, timeout=10.0), f)


def output_case(d, case: str, f: str) -> list[str]:
    if case == "log":
        return ["run", *PLAN, "--lcm-url", "memq://", "--log", f]
    if case in ("csv", "md"):
        return [*BENCH, "--scenario", SCN_A, f"--{case}", f]
    q = write(d, "q.csv", "0.75,7.5,4.7,3.0\n")
    return ["bench", "--map", CASE_A, "--queries", q, "--algos", "astar",
            "--csv" if case == "queries_csv" else "--paths", f]


OUTPUTS = ["log", "csv", "md", "queries_csv", "paths"]


@pytest.mark.parametrize("case", OUTPUTS)
def test_fifo_output_without_reader_is_refused(amr_sim, tmp_path, case):
    """open(O_WRONLY) of a FIFO nobody reads blocks; non-blocking it is
    ENXIO, reported as not a regular file."""
    f = fifo(tmp_path, f"fifo_{case}")
    assert_not_regular(run(amr_sim, *output_case(tmp_path, case, f), timeout=10.0), f)


@pytest.mark.parametrize("case", OUTPUTS)
def test_fifo_output_with_reader_is_refused_too(amr_sim, tmp_path, case):
    f = fifo(tmp_path, f"fifo_{case}")
    reader = os.open(f, os.O_RDONLY | os.O_NONBLOCK)
    try:
        assert_not_regular(run(amr_sim, *output_case(tmp_path, case, f), timeout=10.0), f)
    finally:
        os.close(reader)


@pytest.mark.parametrize("case", ["log", "csv", "paths"])
def test_dev_null_output_character_device_is_fine(amr_sim, tmp_path, case):
    p = run(amr_sim, *output_case(tmp_path, case, os.devnull), timeout=60.0)
    assert p.returncode == 0, p.stderr


def test_directory_output_is_refused(amr_sim, tmp_path):
    p = run(amr_sim, *output_case(tmp_path, "csv", str(tmp_path)), timeout=10.0)
    assert_not_regular(p, str(tmp_path))


# -- peers: the wait for a silent peer was per tick (hours), now per run ---

def test_silent_peer_costs_one_timeout_per_run_not_per_tick(amr_sim):
    """Robot 0 of Case B over LCM, robot 1 never started, --peer-timeout 1:
    3000 ticks (600 s simulated) waited 1 s each before (50 min); now the
    first wait runs out, robot 1 is absent, and the run ends in seconds."""
    url = f"udpm://239.255.76.67:{random.randint(9100, 9399)}?ttl=0"
    scn = os.path.join(ROOT, "maps", "scenarios", "case_b.yaml")
    p = run(amr_sim, "run", "--scenario", scn, "--robot", "0", "--lcm-url", url,
            "--peer-timeout", "1", timeout=60.0)
    assert p.returncode == 0, (p.returncode, p.stderr)
    d = json.loads(p.stdout)
    assert d["process_robot"] == 0 and d["robots"][0]["state"] == "arrived"
    assert d["ticks"] >= 300  # enough ticks that one timeout each would not fit in 60 s
    assert d["peer_timeouts"] == 1, d["peer_timeouts"]
    assert d["peer_messages_received"] == 0
