"""Is `amr_sim run --robot` (one process per robot, lock-step over LCM) the one-process run?

Runs a scenario once in one process (the reference) and N times as one process per
robot on LCM loopback (udpm, ttl=0, a port of its own per run), with the same options
(e.g. --peer-drop 0.1 --fault-seed 3), and counts per scenario: runs whose every
robot's final pose equals the one-process run's bit for bit (the printed %.9g floats)
(and those whose every robot summary field but the wall-clock times is equal),
runs with a robot still under way (planning or tracking) when --max-time ended it
(a deadlock or livelock), and the runs' peer timeouts. Issue 19 (docs/fleet.md).

Run: python -m amrtools.lockstep_check [--runs 12] [--scenario fleet_warehouse_10 ...]
[-- extra amr_sim options]; exit 1 when a run differs from the reference.
"""
from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from typing import Sequence

from amrtools.paths import REPO

SCN_DIR = os.path.join(REPO, "maps", "scenarios")
UNDER_WAY = ("plan", "track")


@dataclass
class Tally:
    scenario: str
    runs: int = 0
    identical: int = 0
    summaries: int = 0
    deadlocked: int = 0
    timeouts: int = 0
    failed: list[str] = field(default_factory=list)


def n_robots(scn: str) -> int:
    import yaml
    with open(scn, encoding="utf-8") as f:
        return len(yaml.safe_load(f)["robots"])


def timeless(robot: dict) -> dict:
    """A robot's summary without its wall-clock fields."""
    return {k: v for k, v in robot.items() if k not in ("plan_ms", "wall_ms", "late_periods")}


def one_process(amr_sim: str, scn: str, extra: Sequence[str]) -> dict:
    p = subprocess.run([amr_sim, "run", "--scenario", scn, "--lcm-url", "none", *extra],
                       capture_output=True, text=True, timeout=600)
    if p.returncode not in (0, 2):
        raise RuntimeError(f"one process: exit {p.returncode}: {p.stderr.strip()}")
    return json.loads(p.stdout)


def processes(amr_sim: str, scn: str, extra: Sequence[str], port: int, timeout: float) -> list[dict]:
    """One process per robot on one LCM URL; their summaries, robot by robot."""
    url = f"udpm://239.255.76.67:{port}?ttl=0"
    with tempfile.TemporaryDirectory() as tmp:
        procs = [subprocess.Popen([amr_sim, "run", "--scenario", scn, "--robot", str(rid), "--lcm-url", url,
                                   *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp)
                 for rid in range(n_robots(scn))]
        try:
            outs = [p.communicate(timeout=timeout) for p in procs]
        finally:
            for p in procs:
                if p.poll() is None:
                    p.kill()
                    p.wait()
    res = []
    for p, (out, err) in zip(procs, outs):
        if p.returncode not in (0, 2):
            raise RuntimeError(f"--robot: exit {p.returncode}: {err.strip()}")
        res.append(json.loads(out))
    return res


def check(amr_sim: str, scenario: str, runs: int, extra: Sequence[str], port0: int,
          timeout: float) -> Tally:
    scn = scenario if os.path.exists(scenario) else os.path.join(SCN_DIR, scenario + ".yaml")
    ref = one_process(amr_sim, scn, extra)
    t = Tally(os.path.basename(scn))
    for i in range(runs):
        many = processes(amr_sim, scn, extra, port0 + i, timeout)
        t.runs += 1
        poses = [s["robots"][0]["final_pose"] for s in many]
        same = poses == [r["final_pose"] for r in ref["robots"]]
        t.identical += same
        t.summaries += all(timeless(s["robots"][0]) == timeless(r) for s, r in zip(many, ref["robots"]))
        t.deadlocked += any(s["robots"][0]["state"] in UNDER_WAY for s in many)
        t.timeouts += sum(s["peer_timeouts"] for s in many)
        if not same:
            t.failed.append(f"run {i}: " + ", ".join(
                f"r{rid}" for rid, (a, b) in enumerate(zip(poses, ref["robots"])) if a != b["final_pose"]))
    return t


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--amr-sim", default=os.environ.get("AMR_SIM",
                    os.path.join(REPO, "build", "host-release", "sim_host", "amr_sim")))
    ap.add_argument("--scenario", action="append", help="name in maps/scenarios or a file (repeatable; "
                    "default fleet_warehouse_10)")
    ap.add_argument("--runs", type=int, default=12, help="process runs per scenario (default 12)")
    ap.add_argument("--port", type=int, default=None, help="first LCM port (one per run; default random)")
    ap.add_argument("--timeout", type=float, default=900.0, help="wall seconds per process run")
    ap.add_argument("extra", nargs="*", help="amr_sim run options for both ways (after --)")
    a = ap.parse_args(argv)
    if a.runs < 1:
        ap.error("--runs must be >= 1")
    port = a.port if a.port is not None else random.randint(9500, 9899)
    bad = False
    for scenario in a.scenario or ["fleet_warehouse_10"]:
        try:
            t = check(a.amr_sim, scenario, a.runs, a.extra, port, a.timeout)
        except (RuntimeError, subprocess.TimeoutExpired, OSError, ValueError) as e:
            print(f"amr-lockstep-check: {scenario}: {e}", file=sys.stderr)
            return 1
        port += a.runs
        print(f"{t.scenario} {' '.join(a.extra)}: {t.identical}/{t.runs} identical to one process "
              f"({t.summaries} with every robot's summary field equal), "
              f"{t.deadlocked} deadlocked, {t.timeouts} peer timeouts" +
              (f" ({'; '.join(t.failed)})" if t.failed else ""), flush=True)
        bad = bad or t.identical < t.runs
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
