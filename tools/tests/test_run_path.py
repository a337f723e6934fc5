"""One path (issue 15, item 7): `amr_sim plan --tracking-margin M` plans as a run's mission
does (amr_mission_plan_path), and `amr_sim run --path PLAN.json` drives the path a plan printed
(amr_mission_set_path) instead of planning one. With the run's margin (0.05 m) the two agree
point for point, and a run of that path drives exactly what a plain run drives. A path that
collides, a malformed file or too many points are refused with one line, exit 1."""
from __future__ import annotations

import json
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAP = os.path.join(ROOT, "maps", "case_a.yaml")
CASE_A = ["--map", MAP, "--start", "0.75,7.5", "--goal", "4.7,3.0"]
RUN_MARGIN = "0.05"  # amr_mission_config_default's tracking_margin


def sim(amr_sim: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([amr_sim, *args], capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def planned(amr_sim, tmp_path_factory) -> tuple[dict, str]:
    p = sim(amr_sim, "plan", *CASE_A, "--tracking-margin", RUN_MARGIN)
    assert p.returncode == 0, p.stderr
    path = str(tmp_path_factory.mktemp("plan") / "plan.json")
    with open(path, "w", encoding="utf-8") as f:
        f.write(p.stdout)
    return json.loads(p.stdout), path


def test_plan_with_the_margin_is_the_path_run_drives(amr_sim, planned):
    plan, _ = planned
    run = sim(amr_sim, "run", *CASE_A, "--lcm-url", "none")
    assert run.returncode == 0, run.stderr
    r = json.loads(run.stdout)
    assert plan["waypoints"] == r["waypoints"]  # point for point
    assert plan["length"] == r["planned_length"]
    assert plan["tracking_margin"] == pytest.approx(0.05)
    assert plan["planning_clearance"] >= r["clearance"]
    # without the margin, plan answers another question (a shorter path, its arcs unmerged)
    plain = json.loads(sim(amr_sim, "plan", *CASE_A).stdout)
    assert plain["waypoints"] != r["waypoints"]


def test_run_path_drives_what_a_plain_run_drives(amr_sim, planned):
    _, path = planned
    # planning in one period (--plan-units 0), as a given path takes one
    plain = json.loads(sim(amr_sim, "run", *CASE_A, "--plan-units", "0", "--lcm-url", "none").stdout)
    p = sim(amr_sim, "run", "--map", MAP, "--path", path, "--lcm-url", "none")
    assert p.returncode == 0, p.stderr
    given = json.loads(p.stdout)
    assert given["path"] == path and plain["path"] is None
    assert given["planning_periods"] == plain["planning_periods"] == 1
    keys = ("waypoints", "final_pose", "duration_s", "driven_length", "planned_length",
            "max_cross_track", "max_angular_acceleration", "limit_violations")
    for k in keys:
        assert given[k] == plain[k], k
    # planning in slices (the default): the same drive, later by the periods it planned
    sliced = json.loads(sim(amr_sim, "run", *CASE_A, "--lcm-url", "none").stdout)
    assert sliced["planning_periods"] > 1
    for k in keys:
        if k != "duration_s":
            assert sliced[k] == plain[k], k
    assert sliced["ticks"] - plain["ticks"] == sliced["planning_periods"] - 1
    # --start and --goal, when given, are the path's ends
    same = sim(amr_sim, "run", *CASE_A, "--path", path, "--lcm-url", "none")
    assert same.returncode == 0 and json.loads(same.stdout)["final_pose"] == plain["final_pose"]


def refused(amr_sim: str, *args: str) -> str:
    p = sim(amr_sim, "run", *args, "--lcm-url", "none")
    assert p.returncode == 1 and p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    return lines[0]


def write(tmp_path, name: str, text: str) -> str:
    f = tmp_path / name
    f.write_text(text)
    return str(f)


def test_a_colliding_path_is_refused(amr_sim, tmp_path):
    # straight from start to goal: through the obstacles of Case A
    f = write(tmp_path, "straight.json", json.dumps({"waypoints": [[0.75, 7.5], [4.7, 3.0]]}))
    line = refused(amr_sim, "--map", MAP, "--path", f)
    assert f in line and "waypoints[0]" in line and "clearance" in line


@pytest.mark.parametrize("points, end", [([[0.75, 7.5], [1e30, 7.0]], "last"),
                                         ([[-50.0, 7.5], [4.7, 3.0]], "first")])
def test_an_end_off_the_map_is_named_as_the_files(amr_sim, tmp_path, points, end):
    """The path's ends are its start and goal, but the line names the file and the point,
    not --start or --goal, which were not given."""
    f = write(tmp_path, "off.json", json.dumps({"waypoints": points}))
    line = refused(amr_sim, "--map", MAP, "--path", f)
    assert f in line and "'waypoints'" in line and f"its {end} point" in line and "outside the map" in line
    assert "--goal" not in line and "--start" not in line


def test_malformed_or_unfit_paths_are_refused_with_one_line(amr_sim, tmp_path, planned):
    plan, path = planned
    cases = {
        "broken.json": ('{"waypoints": [[0.75, 7.5], [4.7, 3.0]', "not a JSON file"),
        "list.json": ("[1, 2]", "not a JSON object"),
        "nowp.json": ('{"success": true}', "field 'waypoints': missing"),
        "failed.json": ('{"success": false, "waypoints": []}', "field 'success'"),
        "text.json": ('{"waypoints": [[0.75, "a"], [4.7, 3.0]]}', "field 'waypoints[0][1]'"),
        "triple.json": ('{"waypoints": [[0.75, 7.5, 0], [4.7, 3.0]]}', "field 'waypoints[0]'"),
        "one.json": ('{"waypoints": [[0.75, 7.5]]}', "1 points"),
        "many.json": (json.dumps({"waypoints": [[0.75 + 0.01 * i, 7.5] for i in range(35)]}),
                      "35 points"),
        "twice.json": (json.dumps({"waypoints": [plan["waypoints"][0], *plan["waypoints"]]}),
                       "repeats the point before it"),
    }
    for name, (text, what) in cases.items():
        f = write(tmp_path, name, text)
        line = refused(amr_sim, "--map", MAP, "--path", f)
        assert f in line and what in line, (name, line)
    assert "--start" in refused(amr_sim, "--map", MAP, "--path", path, "--start", "0.8,7.5")
    assert "--scenario" in refused(amr_sim, "--scenario",
                                   os.path.join(ROOT, "maps", "scenarios", "case_b.yaml"),
                                   "--path", path)
    assert "missing --map" in refused(amr_sim, "--path", path)


def test_plan_margin_takes_only_a_mission_planner_and_a_range(amr_sim):
    for bad, what in ((["--algo", "astar"], "--tracking-margin"),
                      (["--tracking-margin", "-1"], "--tracking-margin: '-1'")):
        args = [*CASE_A, "--tracking-margin", RUN_MARGIN, *bad] if bad[0] == "--algo" else \
            [*CASE_A, *bad]
        p = sim(amr_sim, "plan", *args)
        assert p.returncode == 1 and what in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_plan_takes_the_robot_run_drives(amr_sim, tmp_path):
    """plan --tracking-margin --robot-model plans with that robot's wheel base, as run does
    with the same model: the same waypoints; the model is echoed."""
    text = open(os.path.join(os.path.dirname(MAP), "..", "robots", "paper.yaml")).read()
    wide = write(tmp_path, "wide.yaml", text.replace("axle_length: 0.25", "axle_length: 0.45")
                 .replace("angular_speed: 4.8", "angular_speed: 2.6"))
    p = sim(amr_sim, "plan", *CASE_A, "--tracking-margin", RUN_MARGIN, "--robot-model", wide)
    assert p.returncode == 0, p.stderr
    planned = json.loads(p.stdout)
    assert planned["robot_model"]["file"] == wide
    r = sim(amr_sim, "run", *CASE_A, "--lcm-url", "none", "--robot-model", wide)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["waypoints"] == planned["waypoints"]
