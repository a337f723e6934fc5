"""Robot descriptions (issue 15 item 1; robots/README.md, sim_host/robot_load.h):
robots/paper.yaml is the built-in model bit for bit, so the default and the
explicit file give the results of before; every bad file is exit 1 with one
line naming the file, the field and the value; --robot-model overrides a
scenario's robot_model, which is relative to the scenario; the run JSON
echoes the model; the target's generated constant (robot2c) holds the
YAML's floats; a plausible inertia changes the torques and nothing else."""
from __future__ import annotations

import csv
import json
import os
import re
import struct

import numpy as np
import pytest
import yaml

from amrtools import robot2c, sim
from test_malformed import assert_bad

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PAPER = os.path.join(ROOT, "robots", "paper.yaml")
DISC = os.path.join(ROOT, "robots", "disc_0p125.yaml")
CASE_A = ["--map", os.path.join(ROOT, "maps", "case_a.yaml"), "--start", "0.75,7.5",
          "--goal", "4.7,3.0", "--lcm-url", "none"]
CASE_B_MAP = os.path.join(ROOT, "maps", "case_b.yaml")
CASE_B = os.path.join(ROOT, "maps", "scenarios", "case_b.yaml")
LIMIT_KEYS = ("speed", "acceleration", "angular_speed", "angular_acceleration", "wheel_speed",
              "wheel_torque", "jerk")


def run(amr_sim: str, *args: str) -> sim.Result:
    return sim.run_command([amr_sim, *args], timeout=120.0)


def run_json(amr_sim: str, *args: str) -> dict:
    p = run(amr_sim, "run", *args)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def strip(o: object) -> object:
    """A summary without what differs between two identical runs (wall
    time) and the model's file name."""
    if isinstance(o, dict):
        return {k: strip(v) for k, v in o.items() if k not in ("wall_ms", "plan_ms", "file")}
    if isinstance(o, list):
        return [strip(v) for v in o]
    return o


def f32(x: float) -> float:
    return float(np.float32(x))


def yaml_values(path: str) -> dict[str, float]:
    """The file's numbers as the host reads them: text -> double -> float32."""
    with open(path, encoding="utf-8") as f:
        d = yaml.load(f, Loader=yaml.BaseLoader)
    out = {k: f32(float(d[k])) for k in ("wheel_radius", "axle_length", "mass", "inertia")}
    out.update({k: f32(float(v)) for k, v in d["limits"].items()})
    return out


def echoed(j: dict) -> dict[str, float]:
    m = j["robot_model"]
    out = {k: f32(m[k]) for k in ("wheel_radius", "axle_length", "mass", "inertia")}
    out.update({k: f32(v) for k, v in m["limits"].items()})
    return out


def bad_file(tmp_path, text: str) -> str:
    p = tmp_path / "robot.yaml"
    p.write_text(text)
    return str(p)


with open(PAPER, encoding="utf-8") as _f:
    PAPER_TEXT = _f.read()


# --- the default is the paper's file, bit for bit --------------------------

def test_paper_yaml_is_the_builtin_bit_for_bit(amr_sim: str) -> None:
    default = run_json(amr_sim, *CASE_A)
    explicit = run_json(amr_sim, *CASE_A, "--robot-model", PAPER)
    assert default["robot_model"]["file"] == "built-in"
    assert explicit["robot_model"]["file"] == PAPER
    assert strip(default) == strip(explicit)
    assert echoed(default) == echoed(explicit) == yaml_values(PAPER)
    assert default["robot_model"]["not_enforced"] == ["jerk"]


def test_scenario_default_and_paper_identical(amr_sim: str) -> None:
    a = run_json(amr_sim, "--scenario", CASE_B)
    b = run_json(amr_sim, "--scenario", CASE_B, "--robot-model", PAPER)
    assert strip(a) == strip(b)
    assert a["robot_model"]["file"] == "built-in"


def test_target_constant_holds_the_yaml_floats() -> None:
    """robot2c's hex literals are the float32 of the YAML's text: the
    numbers the host reads (and, by the test above, the built-in's)."""
    text = robot2c.generate(PAPER)
    got = dict(re.findall(r"\.(\w+) = (0x[0-9a-fA-Fp.+-]+|0\.0)f", text))
    want = yaml_values(PAPER)
    for key, c in list(robot2c.C_BODY.items()) + list(robot2c.C_LIMITS.items()):
        v = float.fromhex(got[c]) if got[c] != "0.0" else 0.0
        assert struct.pack("<f", v) == struct.pack("<f", want.get(key, 0.0)), key
    assert 'amr_rom_robot_name[] = "paper"' in text


def test_robot2c_refuses_a_bad_file(tmp_path) -> None:
    out = str(tmp_path / "r.c")
    assert robot2c.main([bad_file(tmp_path, PAPER_TEXT.replace("mass: 1.130", "mass: -1")),
                         "-o", out]) == 1
    assert robot2c.main([bad_file(tmp_path, PAPER_TEXT.replace("  speed:", "  sped:")),
                         "-o", out]) == 1
    assert not os.path.exists(out)
    assert robot2c.main([DISC, "-o", out]) == 0


# --- strict validation ------------------------------------------------------

BAD = [
    ("mass: 1.130", "mass: -1", ["'mass'", "'-1'", "(0, 1000] kg"]),
    ("mass: 1.130", "mass: 0", ["'mass'", "'0'", "out of range"]),
    ("wheel_radius: 0.035", "wheel_radius: 1.5", ["'wheel_radius'", "'1.5'", "(0, 1] m"]),
    ("axle_length: 0.25", "axle_length: 6", ["'axle_length'", "'6'", "(0, 5] m"]),
    ("inertia: 0.36", "inertia: 1001", ["'inertia'", "'1001'", "kg m^2"]),
    ("inertia: 0.36", "inertia: .nan", ["'inertia'", "'.nan'", "not a finite number"]),
    ("inertia: 0.36", "inertia: .inf", ["'inertia'", "not a finite number"]),
    ("inertia: 0.36", "inertia: heavy", ["'inertia'", "'heavy'", "not a number"]),
    ("mass: 1.130", "mass: 1e39", ["'mass'", "'1e39'", "out of range"]),
    ("axle_length: 0.25", "axle_length: 1e-44", ["'axle_length'", "'1e-44'", "too small"]),
    ("mass: 1.130", "mass: 1e-300", ["'mass'", "'1e-300'", "too small"]),
    ("  speed: 0.4", "  speed: 0", ["'limits.speed'", "'0'", "(0, 10] m/s"]),
    ("  speed: 0.4", "  speed: 0.7", ["'limits.speed'", "'0.7'", "limits.wheel_speed '0.6'"]),
    ("  angular_speed: 4.8", "  angular_speed: 5",
     ["'limits.angular_speed'", "'5'", "2 limits.wheel_speed / axle_length"]),
    ("  wheel_torque: 1.0", "  wheel_torque: -2", ["'limits.wheel_torque'", "'-2'", "N m"]),
    ("  acceleration: 0.5", "  acceleration: 101", ["'limits.acceleration'", "'101'"]),
    ("  angular_acceleration: 2.0", "  angular_acceleration: nan",
     ["'limits.angular_acceleration'", "'nan'"]),
    ("  wheel_torque: 1.0", "  wheel_torque: 1.0\n  jerk: 0", ["'limits.jerk'", "'0'", "m/s^3"]),
    ("mass: 1.130", "mass: 1.130\nmass: 2", ["duplicate field 'mass'"]),
    ("mass: 1.130", "mass: 1.130\ncolour: red", ["unknown field 'colour'", "expected name"]),
    ("  wheel_torque: 1.0", "  wheel_torque: 1.0\n  torque: 2", ["unknown field 'limits.torque'"]),
    ("mass: 1.130", "", ["missing field 'mass'"]),
    ("  wheel_speed: 0.6", "", ["missing field 'limits.wheel_speed'"]),
    ("name: paper", "name: [paper]", ["'name'", "expected a string"]),
]


@pytest.mark.parametrize("old,new,words", BAD, ids=[b[1].strip()[:30] or b[0] for b in BAD])
def test_bad_description_is_one_line(amr_sim: str, tmp_path, old: str, new: str,
                                     words: list[str]) -> None:
    assert old in PAPER_TEXT
    path = bad_file(tmp_path, PAPER_TEXT.replace(old, new, 1))
    assert_bad(run(amr_sim, "run", *CASE_A, "--robot-model", path), "robot.yaml", *words)


@pytest.mark.parametrize("text,words", [
    ("", ["robot.yaml"]),
    ("limits: 3\n", ["'limits'"]),
    ("- 1\n", ["robot.yaml"]),
])
def test_malformed_description(amr_sim: str, tmp_path, text: str, words: list[str]) -> None:
    assert_bad(run(amr_sim, "run", *CASE_A, "--robot-model", bad_file(tmp_path, text)), *words)


def test_missing_file_and_bench_too(amr_sim: str, tmp_path) -> None:
    assert_bad(run(amr_sim, "run", *CASE_A, "--robot-model", str(tmp_path / "none.yaml")),
               "none.yaml", "cannot open")
    bad = bad_file(tmp_path, PAPER_TEXT.replace("mass: 1.130", "mass: -1"))
    assert_bad(run(amr_sim, "bench", "--scenario", CASE_B, "--seeds", "1", "--algos", "astar",
                   "--robot-model", bad), "robot.yaml", "'mass'")


def test_jerk_is_optional_and_echoed(amr_sim: str, tmp_path) -> None:
    path = bad_file(tmp_path, PAPER_TEXT.replace("  wheel_torque: 1.0", "  wheel_torque: 1.0\n  jerk: 5"))
    j = run_json(amr_sim, *CASE_A, "--robot-model", path)
    assert j["robot_model"]["limits"]["jerk"] == 5.0
    assert "jerk" not in run_json(amr_sim, *CASE_A)["robot_model"]["limits"]


# --- scenario field and precedence ----------------------------------------

def scenario(tmp_path, robot_model: str | None, starts=((1.35, 3.7), (5.8, 2.5))) -> str:
    lines = ["name: rm", f"map: {CASE_B_MAP}"]
    if robot_model is not None:
        lines.append(f"robot_model: {robot_model}")
    lines.append("robots:")
    for i, s in enumerate(starts):
        lines += [f"  - id: {i}", f"    start: [{s[0]}, {s[1]}]", "    goal: [4.5, 6.5]"]
    p = tmp_path / "scn" / "s.yaml"
    p.parent.mkdir(exist_ok=True)
    p.write_text("\n".join(lines) + "\n")
    return str(p)


def test_scenario_field_relative_and_option_overrides(amr_sim: str, tmp_path) -> None:
    (tmp_path / "robots").mkdir()
    disc = tmp_path / "robots" / "disc.yaml"
    with open(DISC, encoding="utf-8") as f:
        disc.write_text(f.read())
    scn = scenario(tmp_path, "../robots/disc.yaml")  # relative to the scenario's directory
    j = run_json(amr_sim, "--scenario", scn)
    assert j["robot_model"]["file"].endswith("robots/disc.yaml")
    assert j["robot_model"]["inertia"] == pytest.approx(0.009)
    o = run_json(amr_sim, "--scenario", scn, "--robot-model", PAPER)
    assert o["robot_model"]["file"] == PAPER and o["robot_model"]["inertia"] == pytest.approx(0.36)
    plain = run_json(amr_sim, "--scenario", scenario(tmp_path, None))
    assert strip(plain) == strip(o)
    # the body's inertia changes the torques, not the motion
    assert [r["final_pose"] for r in j["robots"]] == [r["final_pose"] for r in o["robots"]]
    # the disc's I is 40 x smaller; the linear part of the torque (r M a / 2 = 0.0099 N m
    # at a_max) is the same for both
    assert j["robots"][0]["peak_wheel_torque"][0] < o["robots"][0]["peak_wheel_torque"][0] / 5


def test_scenario_field_bad_path_and_bad_model(amr_sim: str, tmp_path) -> None:
    assert_bad(run(amr_sim, "run", "--scenario", scenario(tmp_path, "nowhere.yaml")),
               "nowhere.yaml", "cannot open")
    bad = tmp_path / "scn" / "bad.yaml"
    scn = scenario(tmp_path, "bad.yaml")
    bad.write_text(PAPER_TEXT.replace("inertia: 0.36", "inertia: 0"))
    assert_bad(run(amr_sim, "run", "--scenario", scn), "bad.yaml", "'inertia'", "'0'")
    assert_bad(run(amr_sim, "run", "--scenario", scenario(tmp_path, "[a]")), "'robot_model'")


def test_a_wider_body_refuses_starts_too_close(amr_sim: str, tmp_path) -> None:
    """Starts 0.5 m apart keep 2 x 0.15 m, but not two 0.6 m axles."""
    wide = bad_file(tmp_path, PAPER_TEXT.replace("axle_length: 0.25", "axle_length: 0.6")
                    .replace("angular_speed: 4.8", "angular_speed: 2"))
    scn = scenario(tmp_path, None, starts=((1.35, 3.7), (1.85, 3.7)))
    assert run(amr_sim, "run", "--scenario", scn, "--max-time", "1").returncode in (0, 2)
    assert_bad(run(amr_sim, "run", "--scenario", scn, "--robot-model", wide),
               "s.yaml", "'robots[1].start'", "body radius 0.3")


# --- the measured effect of a plausible inertia, and bench -----------------

def test_plausible_inertia_lowers_the_peak_torque(amr_sim: str) -> None:
    paper = run_json(amr_sim, *CASE_A)
    disc = run_json(amr_sim, *CASE_A, "--robot-model", DISC)
    assert disc["final_pose"] == paper["final_pose"]
    assert disc["duration_s"] == paper["duration_s"]
    assert max(disc["peak_wheel_torque"]) < max(paper["peak_wheel_torque"]) / 10


def bench_csv(amr_sim: str, tmp_path, name: str, *extra: str) -> list[dict[str, str]]:
    out = str(tmp_path / name)
    p = run(amr_sim, "bench", "--scenario", CASE_B, "--seeds", "2", "--algos", "hfamcpso,astar",
            "--csv", out, *extra)
    assert p.returncode == 0, p.stderr
    with open(out, encoding="utf-8") as f:
        return [{k: v for k, v in r.items() if k != "time_ms"} for r in csv.DictReader(f)]


def test_bench_robot_model(amr_sim: str, tmp_path) -> None:
    default = bench_csv(amr_sim, tmp_path, "a.csv")
    assert bench_csv(amr_sim, tmp_path, "b.csv", "--robot-model", PAPER) == default
    disc = bench_csv(amr_sim, tmp_path, "c.csv", "--robot-model", DISC)
    assert [r["length"] for r in disc] == [r["length"] for r in default]
    assert all(float(d["term_energy"]) < float(p["term_energy"]) for d, p in zip(disc, default))
