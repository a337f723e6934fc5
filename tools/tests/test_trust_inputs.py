"""The inputs of tests/data/trust (issue 18): each once made amr_sim hang, crash or
print a lie (tests/data/trust/README.md); each has its outcome now."""
from __future__ import annotations

import json
import os

import pytest

from amrtools import sim
from amrtools.fleet_bench import min_separation, truth_tracks
from test_malformed import assert_bad

TRUST = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                     "tests", "data", "trust")


def path(name: str) -> str:
    return os.path.join(TRUST, name)


def run(amr_sim: str, *args: str) -> sim.Result:
    return sim.run_command([amr_sim, *args], timeout=120)


def test_name_injection_parses_as_failure(amr_sim: str) -> None:
    p = run(amr_sim, "run", "--scenario", path("name_injection.yaml"), "--lcm-url", "none",
            "--max-time", "2")
    assert p.returncode == 2, p.stderr
    s = json.loads(p.stdout)
    assert s["success"] is False
    assert s["scenario"] == 'x", "success": true, "y": "'


@pytest.mark.parametrize("name,words", [
    ("theta_1e30.yaml", ("theta_1e30.yaml", "1e30")),
    ("event_rect_1e30.yaml", ("event_rect_1e30.yaml", "rect")),
    ("overlapping_starts.yaml", ("overlapping_starts.yaml", "robots[1]", "robots[0]")),
])
def test_scenario_refused_at_load(amr_sim: str, name: str, words: tuple[str, ...]) -> None:
    assert_bad(run(amr_sim, "run", "--scenario", path(name), "--lcm-url", "none"), *words)


@pytest.mark.parametrize("name", ["resolution_1e-40.yaml", "resolution_1e28.yaml"])
def test_resolution_refused(amr_sim: str, name: str) -> None:
    assert_bad(run(amr_sim, "plan", "--map", path(name), "--start", "1,1", "--goal", "2,2"),
               name, "resolution", "out of range")


def test_huge_event_rectangle_is_clipped(amr_sim: str) -> None:
    p = run(amr_sim, "run", "--scenario", path("event_rect_1e6.yaml"), "--lcm-url", "none")
    assert p.returncode == 0, p.stderr
    s = p.json()
    assert s["events_applied"] == 1 and s["success"] is True
    assert p.wall_s < 60


def test_clearance_zero_keeps_bodies_apart(amr_sim: str, tmp_path) -> None:
    log = str(tmp_path / "c0.lcm")
    p = run(amr_sim, "run", "--scenario", path("clearance_zero_swap.yaml"), "--lcm-url", "none",
            "--log", log)
    assert p.returncode in (0, 2), p.stderr
    s = p.json()
    assert s["required_separation"] == pytest.approx(0.25)
    assert min_separation(truth_tracks(log)) >= 0.25
