"""Outputs that cannot lie (DESIGN.md 3): a write that fails is exit 1 with one
line on stderr naming the output -- stdout of every amr_sim command, --csv,
the LCM log, the Python tools' outputs -- never exit 0 with the data gone;
text from files and the command line comes back from the JSON and the CSV
exactly as it went in. Files are made here, in tmp_path; /dev/full and a
file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored, so write says EFBIG) make
the writes fail."""
from __future__ import annotations

import csv
import json
import os
import resource
import shutil
import signal
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CASE_A = os.path.join(ROOT, "maps", "case_a.yaml")
ROUTE = ["--map", CASE_A, "--start", "0.75,7.5", "--goal", "4.7,3.0"]
LIMIT = 4096  # bytes a file may grow to in the limited runs


def small_files() -> None:
    """preexec_fn: files may not grow beyond LIMIT; write fails (EFBIG) instead of a signal."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (LIMIT, LIMIT))


def run(cmd: list[str], full_stdout: bool = False, limited: bool = False,
        timeout: float = 120) -> subprocess.CompletedProcess:
    """cmd with stdout captured, or on /dev/full; with the file-size limit when asked."""
    if full_stdout:
        with open("/dev/full", "w") as full:
            return subprocess.run(cmd, stdout=full, stderr=subprocess.PIPE, text=True,
                                  timeout=timeout, preexec_fn=small_files if limited else None)
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                          preexec_fn=small_files if limited else None)


def one_line(p: subprocess.CompletedProcess, *words: str) -> str:
    """p exited 1 with exactly one line on stderr holding every word; that line."""
    assert p.returncode == 1, f"exit {p.returncode}: {p.stderr!r}"
    lines = p.stderr.splitlines()
    assert len(lines) == 1, p.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


needs_dev_full = pytest.mark.skipif(not os.path.exists("/dev/full"), reason="no /dev/full")

# ----------------------------------------------------------------------------- stdout


@needs_dev_full
@pytest.mark.parametrize("args", [
    pytest.param(["plan", *ROUTE], id="plan"),
    pytest.param(["plan", *ROUTE, "--clearance", "1.2"], id="plan_no_path_exit_2"),
    pytest.param(["run", *ROUTE, "--lcm-url", "none"], id="run"),
    pytest.param(["demo", *ROUTE, "--seeds", "1"], id="demo_table"),
    pytest.param(["bench", *ROUTE, "--seeds", "1", "--algos", "astar"], id="bench_markdown"),
    pytest.param(["bench", "--sizes"], id="bench_sizes"),
    pytest.param(["plan", "--help"], id="help_text"),
])
def test_stdout_to_dev_full_is_exit_1(amr_sim, args):
    one_line(run([amr_sim, *args], full_stdout=True),
             "amr_sim: write to stdout failed: No space left on device")


@pytest.mark.parametrize("cmd", [
    pytest.param(["plan", *ROUTE], id="amr_sim_plan"),
    pytest.param(["bench", *ROUTE, "--seeds", "1", "--algos", "astar"], id="amr_sim_bench"),
])
def test_stdout_pipe_without_reader_is_exit_1_not_sigpipe(amr_sim, cmd):
    """The reader is gone before amr_sim writes (read end closed first): EPIPE, one line."""
    r, w = os.pipe()
    os.close(r)
    try:
        p = subprocess.run([amr_sim, *cmd], stdout=w, stderr=subprocess.PIPE, text=True, timeout=120)
    finally:
        os.close(w)
    one_line(p, "amr_sim: write to stdout failed: Broken pipe")


@needs_dev_full
def test_stdout_to_dev_full_after_bad_input_stays_one_line(amr_sim):
    """A bad option is its own line; the failed stdout adds none."""
    one_line(run([amr_sim, "plan", *ROUTE, "--seed", "x"], full_stdout=True), "--seed")


# ----------------------------------------------------------------------------- files


@pytest.mark.parametrize("max_time", [
    pytest.param("3", id="lost_in_the_last_flush_at_close"),
    pytest.param(None, id="lost_in_an_event_write"),
])
def test_log_over_the_file_size_limit_is_exit_1(amr_sim, tmp_path, max_time):
    """The log outgrows the limit: the run finishes, its summary is printed, then exit 1
    naming the log. With --max-time 3 the log is ~5 KB: every event write fits the
    buffer and only the flush at close fails (that ended in exit 2 and silence)."""
    log = tmp_path / "run.lcm"
    args = [amr_sim, "run", *ROUTE, "--lcm-url", "none", "--log", str(log)]
    p = run(args + (["--max-time", max_time] if max_time else []), limited=True)
    one_line(p, "--log", str(log), "File too large")
    assert json.loads(p.stdout)["planned_length"] > 0  # the run itself finished
    # without the limit the same run writes its whole log and keeps its status
    q = run(args + (["--max-time", max_time] if max_time else []))
    assert q.returncode in (0, 2) and q.stderr.count("\n") <= 1 and os.path.getsize(log) > LIMIT


def test_bench_csv_over_the_file_size_limit_is_exit_1(amr_sim, tmp_path):
    out = tmp_path / "runs.csv"
    p = run([amr_sim, "bench", *ROUTE, "--seeds", "30", "--algos", "astar,thetastar",
             "--csv", str(out), "--md", os.devnull], limited=True)
    one_line(p, "--csv", str(out), "File too large")


@pytest.mark.parametrize("opt", ["--csv", "--paths"])
def test_bench_movingai_outputs_over_the_file_size_limit_are_exit_1(amr_sim, tmp_path, opt):
    scen = os.path.join(ROOT, "maps", "movingai", "ht_chantry-random-1.scen")
    if not os.path.isfile(scen):
        pytest.skip(f"{scen} is missing")
    out = tmp_path / f"out_{opt[2:]}"
    p = run([amr_sim, "bench", "--movingai", scen, "--limit", "60", "--algos", "astar",
             "--lstar", "none", opt, str(out)], limited=True)
    one_line(p, opt, str(out), "File too large")
    assert p.stdout == ""  # no summary of a bench whose rows were lost


# ----------------------------------------------------------------------------- text comes back


def copy_case_a(d) -> str:
    """Case A's YAML and image in directory d; the YAML's path."""
    os.makedirs(d, exist_ok=True)
    for f in ("case_a.yaml", "case_a.pgm"):
        shutil.copy(os.path.join(ROOT, "maps", f), os.path.join(d, f))
    return os.path.join(str(d), "case_a.yaml")


def test_bench_csv_map_path_with_comma_quote_and_newline(amr_sim, tmp_path):
    """RFC 4180: the map and problem columns hold the path as it is."""
    m = copy_case_a(tmp_path / 'a,b "c"\nd')
    out = tmp_path / "runs.csv"
    p = run([amr_sim, "bench", "--map", m, "--start", "0.75,7.5", "--goal", "4.7,3.0", "--seeds", "2",
             "--algos", "astar,thetastar", "--csv", str(out), "--md", os.devnull])
    assert p.returncode == 0, p.stderr
    with open(out, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4
    for r in rows:
        assert None not in r and len(r) == 17, r  # no field spilled into extra columns
        assert r["map"] == m and r["problem"] == "case_a.yaml"
        assert r["algorithm"] in ("astar", "thetastar") and r["solved"] == "1"
        assert float(r["length"]) > 0


def scenario(d, name: str, map_path: str, goal: str = "[4.70, 3.00]") -> str:
    path = os.path.join(str(d), "s.yaml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(f"name: {json.dumps(name)}\nmap: {json.dumps(map_path)}\nclearance: 0.15\n"
                f"robots:\n  - id: 0\n    start: [0.75, 7.50]\n    goal: {goal}\n")
    return path


def test_scenario_name_that_looks_like_json_cannot_turn_a_failure_into_success(amr_sim, tmp_path):
    """A failing run (exit 2: --max-time too short to arrive) whose name tries to close the
    string and add "success": true parses with success false and the name intact."""
    name = 'x", "success": true, "y": "'
    s = scenario(tmp_path, name, copy_case_a(tmp_path / "m"))
    p = run([amr_sim, "run", "--scenario", s, "--lcm-url", "none", "--max-time", "2"])
    assert p.returncode == 2, p.stderr
    j = json.loads(p.stdout)
    assert j["success"] is False and j["scenario"] == name and "y" not in j


def test_scenario_name_and_map_path_with_quote_backslash_and_control_characters(amr_sim, tmp_path):
    """JSON-escaped by amr_sim, parsed back to the original text. The scenario loader
    refuses control characters in its fields, so they come from the command line:
    the scenario's directory, which its relative map: path is resolved against."""
    name = 'q"uote \\back\\slash caf\u00e9 \u2192'
    d = tmp_path / 'dir "q" \\b\tt\x01\x1f'
    m = copy_case_a(d)
    p = run([amr_sim, "run", "--scenario", scenario(d, name, "case_a.yaml"), "--lcm-url", "none",
             "--max-time", "2"])
    assert p.returncode == 2, p.stderr
    j = json.loads(p.stdout)
    assert j["scenario"] == name and j["map"] == m


def test_map_path_not_utf8_is_refused_naming_the_field(amr_sim, tmp_path):
    """JSON strings are Unicode: a map path with bytes that are not UTF-8 (from the
    scenario's directory) is exit 1 naming the field, not U+FFFD in its place."""
    d = os.path.join(os.fsencode(str(tmp_path)), b"bad\xff\xfe")
    os.makedirs(d)
    m = copy_case_a(os.fsdecode(d))
    s = scenario(os.fsdecode(d), "not_utf8", "case_a.yaml")
    assert os.path.isfile(m)
    p = run([amr_sim, "run", "--scenario", s, "--lcm-url", "none", "--max-time", "1"])
    line = one_line(p, "amr_sim: map: ", "bad\\xff\\xfe", "is not UTF-8")
    assert p.stdout == "", line


def test_single_robot_min_separation_is_null_not_minus_one(amr_sim, tmp_path):
    """No pair of robots: unknown, said as null (documented), not a made-up -1."""
    s = scenario(tmp_path, "alone", copy_case_a(tmp_path / "m"))
    p = run([amr_sim, "run", "--scenario", s, "--lcm-url", "none", "--max-time", "2"])
    j = json.loads(p.stdout)
    assert j["min_separation"] is None and j["robots"][0]["arrival_s"] is None


# ----------------------------------------------------------------------------- Python tools


def tool(module: str, *args: str, **kw) -> subprocess.CompletedProcess:
    return run([sys.executable, "-m", f"amrtools.{module}", *args], **kw)


def uart_stream(tmp_path, frames: int = 30) -> str:
    from amrtools import uart_bridge as ub
    path = tmp_path / "uart.bin"
    path.write_bytes(b"".join(ub.encode(i, "AMR0/STATE", b"x" * 100) for i in range(frames)))
    return str(path)


@needs_dev_full
def test_uart_bridge_stdout_to_dev_full(tmp_path):
    one_line(tool("uart_bridge", uart_stream(tmp_path), full_stdout=True),
             "uart_bridge: write to stdout: No space left on device")


@needs_dev_full
def test_uart_bridge_log_to_dev_full(tmp_path):
    p = tool("uart_bridge", uart_stream(tmp_path), "--log", "/dev/full")
    one_line(p, "uart_bridge: write to /dev/full: No space left on device")
    assert p.stdout == ""


def test_uart_bridge_log_over_the_file_size_limit_at_close(tmp_path):
    """30 frames make a ~4.2 KB log: only the flush at close fails (lcm.EventLog
    said nothing there); the log holds what fitted and reads as an LCM log."""
    log = tmp_path / "out.lcm"
    one_line(tool("uart_bridge", uart_stream(tmp_path), "--log", str(log), limited=True),
             f"uart_bridge: write to {log}: File too large")
    lcm = pytest.importorskip("lcm")
    events = list(lcm.EventLog(str(log), "r"))
    assert 0 < len(events) < 30 and [e.eventnum for e in events] == list(range(len(events)))
    ok = tool("uart_bridge", uart_stream(tmp_path), "--log", str(log))
    assert ok.returncode == 0 and len(list(lcm.EventLog(str(log), "r"))) == 30


@needs_dev_full
def test_log2csv_stdout_to_dev_full_and_csv_over_the_limit(amr_sim, tmp_path):
    try:
        from amrtools import amrlog
        types = os.path.dirname(os.path.dirname(os.path.abspath(amrlog.import_msgs().__file__)))
    except Exception as exc:  # noqa: BLE001 - no lcm or no generated types
        pytest.skip(f"LCM types not available: {exc}")
    log = tmp_path / "run.lcm"
    p = run([amr_sim, "run", *ROUTE, "--lcm-url", "none", "--log", str(log)])
    assert p.returncode == 0, p.stderr
    args = [str(log), "--lcmtypes", types]
    one_line(tool("amr_log2csv", *args, "--out", str(tmp_path / "a"), full_stdout=True),
             "amr_log2csv: write to stdout: No space left on device")
    p = tool("amr_log2csv", *args, "--out", str(tmp_path / "b"), limited=True)
    one_line(p, "amr_log2csv: error: --out: write to", str(tmp_path / "b"), "File too large")
