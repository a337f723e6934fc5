"""amr_sim --set NAME=VALUE (the named parameters, docs/equations.md "Named parameters"): the
errors, --help, the defaults of each mode, and the parameters only the command line reaches
(K, eq5) or that a run shows as a whole: each test fails when its parameter is ignored."""
from __future__ import annotations

import json
import subprocess

import pytest

CASE_A = ["--map", "maps/case_a.yaml", "--start", "0.75,7.5", "--goal", "4.7,3.0"]
NAMES = ["vmax", "walls", "alpha", "alpha_final", "alpha_scale", "r1", "r2", "penalty_segment",
         "penalty_cell", "K", "eq7", "eq18", "eq21"]


def sim(amr_sim, *args):
    return subprocess.run([amr_sim, *args], capture_output=True, text=True, timeout=120,
                          cwd=_root())


def _root():
    import pathlib
    return str(pathlib.Path(__file__).resolve().parents[2])


def plan(amr_sim, *args, keep_set: bool = False):
    """The plan's JSON without its time (and, unless keep_set, the echo of --set: the
    comparisons are of what was planned)."""
    r = sim(amr_sim, "plan", *CASE_A, *args)
    assert r.returncode in (0, 2), r.stderr
    d = json.loads(r.stdout)
    d.pop("plan_ms", None)
    if not keep_set:
        d.pop("set", None)
    return d


@pytest.mark.parametrize("value, words", [
    ("vmax=2", ["--set vmax", "'2'", "[0, 1]"]),
    ("nope=1", ["--set", "unknown name 'nope'", "vmax"]),
    ("vmax=0.1,vmax=0.2", ["--set vmax", "given twice", "'0.2'"]),
    ("walls=bounce", ["--set walls", "'bounce'", "stop, clamp, none"]),
    ("eq7=maybe", ["--set eq7", "'maybe'", "printed, corrected"]),
    ("eq5=printed", ["--set eq5", "'printed'", "run"]),
    ("alpha_final=0", ["--set alpha_final", "'0'", "(0, 1]"]),
    ("r1=2", ["--set r1", "'2'"]),
    ("K=0", ["--set K", "'0'"]),
    ("vmax", ["--set", "'vmax'", "NAME=VALUE"]),
])
def test_bad_values_one_line_exit_1(amr_sim, value, words):
    r = sim(amr_sim, "plan", *CASE_A, "--paper", "--set", value)
    assert r.returncode == 1
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])


def test_duplicates_across_options_and_k_with_waypoints(amr_sim):
    r = sim(amr_sim, "plan", *CASE_A, "--set", "alpha=0.1", "--set", "alpha=0.2")
    assert r.returncode == 1 and "given twice" in r.stderr
    r = sim(amr_sim, "plan", *CASE_A, "--paper", "--set", "K=3", "--waypoints", "3")
    assert r.returncode == 1 and "--set K" in r.stderr


@pytest.mark.parametrize("cmd", ["plan", "run", "bench"])
def test_help_lists_every_name_with_both_values(amr_sim, cmd):
    r = sim(amr_sim, cmd, "--help")
    assert r.returncode == 0
    text = r.stdout
    for name in NAMES + (["eq5"] if cmd == "run" else []):
        assert f"  {name}=" in text, name
    assert text.count("--paper: ") >= len(NAMES) and text.count("default: ") >= len(NAMES)
    part = text[text.index("--set NAME=VALUE[,NAME=VALUE...] (repeatable"):]
    assert all(len(line) <= 80 for line in part.splitlines())


def test_paper_defaults_spelled_out_are_paper_mode(amr_sim):
    """--paper alone equals --paper with every named parameter at its documented paper value:
    the table in --help and docs/equations.md is what the core does."""
    paper = ("vmax=0,walls=none,alpha=0.5,alpha_final=1,alpha_scale=0.01,r1=uniform,"
             "r2=uniform,penalty_segment=1,penalty_cell=1,K=6,eq7=corrected,eq18=corrected,"
             "eq21=corrected")
    for algo in ("pso", "fa", "hfamcpso"):
        a = plan(amr_sim, "--paper", "--algo", algo, "--seed", "3")
        b = plan(amr_sim, "--paper", "--algo", algo, "--seed", "3", "--set", paper)
        assert a == b


def test_plain_plan_without_set_is_unchanged_by_a_default_valued_set(amr_sim):
    a = plan(amr_sim, "--algo", "hfamcpso", "--seed", "2", "--polish")
    b = plan(amr_sim, "--algo", "hfamcpso", "--seed", "2", "--polish",
             "--set", "walls=stop,vmax=0.2,alpha_scale=range,r1=uniform,penalty_cell=1")
    assert a == b


def test_k_sets_the_waypoints(amr_sim):
    d = plan(amr_sim, "--paper", "--algo", "pso", "--set", "K=3")
    assert len(d["waypoints"]) == 5
    d = plan(amr_sim, "--paper", "--algo", "pso")
    assert len(d["waypoints"]) == 8


@pytest.mark.parametrize("value", ["vmax=0.2", "walls=stop", "alpha_scale=range", "r1=0.9",
                                   "penalty_cell=20", "eq21=printed", "alpha_final=0.5"])
def test_each_parameter_changes_the_hybrid_plan(amr_sim, value):
    a = plan(amr_sim, "--paper", "--algo", "hfamcpso", "--seed", "1", "--history")
    b = plan(amr_sim, "--paper", "--algo", "hfamcpso", "--seed", "1", "--history",
             "--set", value)
    if value == "r1=0.9":  # Eq. 21 has no r1: the hybrid must ignore it
        assert a == b
    else:
        assert a["history"] != b["history"]


def test_bench_takes_set(amr_sim):
    def table(*extra):
        r = sim(amr_sim, "bench", *CASE_A, "--paper", "--seeds", "3", "--algos", "pso", *extra)
        assert r.returncode == 0, r.stderr
        return [l for l in r.stdout.splitlines() if l.startswith("| pso")][0].split("|")[2:6]
    assert table() != table("--set", "vmax=0.2,walls=stop")


def test_eq5_printed_drives_the_wrong_way(amr_sim):
    """run: the plant of Eq. 5 as printed turns clockwise for v_r > v_l: the tracker, built on
    the corrected model, cannot follow the path (it stops on a fault), where the corrected
    plant arrives."""
    def run(*extra):
        r = sim(amr_sim, "run", *CASE_A, "--lcm-url", "none", "--seed", "2", *extra)
        assert r.returncode in (0, 2), r.stderr
        return json.loads(r.stdout)
    good, bad = run(), run("--set", "eq5=printed")
    assert good["success"] and good["state"] == "arrived"
    assert not bad["success"]
    assert run("--set", "eq5=corrected") == good or run("--set", "eq5=corrected")["success"]


def test_the_json_says_what_was_set(amr_sim) -> None:
    """plan and run echo --set as given (every --set joined by ','), null without it."""
    assert plan(amr_sim, "--paper", "--iterations", "5", keep_set=True)["set"] is None
    d = plan(amr_sim, "--paper", "--iterations", "5", "--set", "vmax=0.2", "--set", "walls=stop,r1=0.9",
             keep_set=True)
    assert d["set"] == "vmax=0.2,walls=stop,r1=0.9" and d["paper"] is True
    r = sim(amr_sim, "run", *CASE_A, "--lcm-url", "none", "--set", "alpha=0.5")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["set"] == "alpha=0.5"


@pytest.mark.parametrize("value, words", [("vmax=1e40", ["'1e40'", "out of range"]),
                                          ("vmax= 0.1", ["' 0.1'", "not a finite number"]),
                                          ("vmax=1e-400", ["'1e-400'", "underflows"])])
def test_a_number_out_of_float_is_named_as_such(amr_sim, value, words) -> None:
    r = sim(amr_sim, "plan", *CASE_A, "--set", value)
    assert r.returncode == 1 and len(r.stderr.strip().splitlines()) == 1
    assert all(w in r.stderr for w in words), r.stderr
