"""Every loop of amr_sim is bounded by its input, not by a value in it
(issue 18 item 3): a huge heading, an event rectangle of 1e30 m, a FIFO
where a file is expected, a peer that never sends. Each case runs under a
timeout far below what the unbounded loop took (minutes, hours, forever)."""
from __future__ import annotations

import json
import os
import subprocess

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


@pytest.mark.parametrize("rect", ["-1.0e30, -1.0e30, 1.0e30, 1.0e30",
                                  "-1.0e4, -1.0e4, 1.0e4, 1.0e4",
                                  "-3.0e38, -3.0e38, 3.0e38, 3.0e38"])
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
            event_scenario(tmp_path, "-1.0e30, -1.0e30, 1.0e30, 1.0e30", "vanish"), timeout=20.0)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["events_applied"] == 1


@pytest.mark.parametrize("rect", ["1.0e29, 1.0e29, 1.0e30, 1.0e30",
                                  "-1.0e30, -1.0e30, -1.0e29, -1.0e29",
                                  "-1.0e30, 100.0, 1.0e30, 1.0e30"])
def test_event_rect_outside_the_map_changes_nothing(amr_sim, tmp_path, rect):
    p = run(amr_sim, "run", "--scenario", event_scenario(tmp_path, rect), timeout=20.0)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["events_applied"] == 1
