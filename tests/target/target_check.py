#!/usr/bin/env python3
"""Target tests (ctest -L target): the firmware image under QEMU mps2-an386
against the host build, bit for bit.

  plan     one plan on the target and with the host's `amr_sim plan`: the
           same path, length, cost and counters, every float compared by its
           IEEE-754 bits (the target prints bits; the host prints %.9g, which
           round-trips a float exactly)
  run      the whole mission on the target, its UART telemetry decoded by
           amrtools.uart_bridge, against `amr_sim run --log`: every PATH,
           CONVERGENCE, TRAJ, WHEEL_CMD, STATE and EVENT message identical except
           utime (the target's clock is SysTick; the host's is simulated)
  errors   bad command lines: exit 1 and one "error:" line, never a hang
  noheap   the ELF links no allocator and no stdio
  alone    the port's image without the application (tests/target/port_alone.c)
           prints its line and exits 0: the port links and ends a program alone

The maps the image links and their default missions come from
apps/fw/rom_maps.txt (--rom-maps), the list the image is built from.

Exit status 0 pass, 1 fail (with the first difference printed).
"""
from __future__ import annotations

import argparse
import json
import os
import re
import struct
import subprocess
import sys
import tempfile
from typing import Sequence

from amrtools import sim

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))

ROM_MAPS = os.path.join(REPO, "apps", "fw", "rom_maps.txt")


def read_rom_maps(path: str) -> dict[str, tuple[str, str, str]]:
    """apps/fw/rom_maps.txt -> {map name: (YAML path, start text, goal text)};
    the name is the YAML's base name, as map2c names it."""
    maps = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            fields = line.split()
            if not fields or fields[0].startswith("#"):
                continue
            yaml_path, start, goal = fields
            maps[os.path.splitext(os.path.basename(yaml_path))[0]] = (yaml_path, start, goal)
    return maps


MAPS: dict[str, tuple[str, str, str]] = {}


def f32_bits(v: float) -> int:
    """IEEE-754 single bits of v (v must be exactly a float32, as %.9g gives)."""
    return struct.unpack("<I", struct.pack("<f", v))[0]


def qemu_cmd(args: argparse.Namespace, fw_args: str, serial: str) -> list[str]:
    """The QEMU command line; serial is 'file:PATH' or 'stdio'."""
    return [args.qemu, "-machine", "mps2-an386", "-nographic", "-monitor", "none",
            "-semihosting-config", "enable=on,target=native",
            "-icount", "shift=0,sleep=off", "-serial", serial,
            "-kernel", args.elf, "-append", fw_args]


def qemu(args: argparse.Namespace, fw_args: str, uart: str) -> tuple[int, str]:
    """Runs the ELF under QEMU, the UART into a file; returns (exit status, console)."""
    p = subprocess.run(qemu_cmd(args, fw_args, f"file:{uart}"), capture_output=True, text=True,
                       timeout=args.timeout)
    return p.returncode, p.stdout + p.stderr


def parse_kv(line: str) -> dict[str, str]:
    """'plan a=1 b=2' -> {'a': '1', 'b': '2'}."""
    out = {}
    for tok in line.split()[1:]:
        k, _, v = tok.partition("=")
        out[k] = v
    return out


def target_lines(text: str) -> dict[str, str]:
    """Each kind of line (plan, run, insn, budget) of the output; the "path"
    lines (a long path takes several) joined into one."""
    lines: dict[str, str] = {}
    for ln in text.splitlines():
        if not ln.strip():
            continue
        kind = ln.split()[0]
        if kind == "path" and "path" in lines:
            lines["path"] += " " + " ".join(ln.split()[1:])
        elif kind not in lines:
            lines[kind] = ln
    return lines


def host_args(mapname: str, kv: dict[str, str]) -> list[str]:
    yaml_path, start, goal = MAPS[mapname]
    # the firmware plans in the core's fixed memory: the host the same way
    # the default mission as the same text: the host reads it as the
    # image's map2c table holds it
    a = ["--map", os.path.join(REPO, yaml_path),
         "--start", kv.get("start", start), "--goal", kv.get("goal", goal),
         "--memory", "firmware"]
    for k in ("algo", "seed", "clearance", "particles", "iterations", "waypoints"):
        if k in kv:
            a += [f"--{k}", kv[k]]
    if kv.get("paper") == "1":
        a.append("--paper")
    # run: the mission's knobs (plan: slice=N plans in slices on the
    # target only, and must give the host's one-shot plan bit for bit)
    for k in ("plan_units", "replan_at"):
        if k in kv:
            a += ["--" + k.replace("_", "-"), kv[k]]
    return a


def fail(msg: str) -> int:
    print("FAIL: " + msg)
    return 1


def check_plan(args: argparse.Namespace, fw: str) -> int:
    kv = dict(t.split("=", 1) for t in fw.split() if "=" in t)
    mapname = kv.get("map", next(iter(MAPS)))  # the image's default: the list's first
    # expect_KEY=VALUE: what this test requires of the target's answer
    fw = " ".join(t for t in fw.split() if not t.startswith("expect_"))
    with tempfile.TemporaryDirectory() as tmp:
        rc_t, out = qemu(args, "plan " + fw, os.path.join(tmp, "uart.bin"))
    lines = target_lines(out)
    if "plan" not in lines or "path" not in lines:
        return fail(f"target printed no result (exit {rc_t}):\n{out}")
    t = parse_kv(lines["plan"])
    tpath = [tuple(int(c, 16) for c in p.split(",")) for p in lines["path"].split()[1:]]
    if len(tpath) != int(t["n_points"]):
        return fail(f"the target printed {len(tpath)} path points of n_points={t['n_points']}")
    h = sim.run(args.host_sim, "plan", host_args(mapname, kv), timeout=args.timeout)
    if h.returncode not in (0, 2):
        return fail(f"host amr_sim plan exit {h.returncode}: {h.stderr.strip()}")
    hj = json.loads(h.stdout)
    print(f"target: {lines['plan']}")
    print(f"host:   success {hj['success']} length {hj['length']} evaluations {hj['evaluations']}")
    if rc_t != h.returncode:
        return fail(f"exit status: target {rc_t}, host {h.returncode}")
    if (t["success"] == "1") != hj["success"]:
        return fail(f"success: target {t['success']}, host {hj['success']}")
    for k_t, k_h in (("length", "length"), ("best_cost", "best_cost")):
        if int(t[k_t], 16) != f32_bits(hj[k_h]):
            return fail(f"{k_t}: target {t[k_t]}, host {hj[k_h]} = 0x{f32_bits(hj[k_h]):08x}")
    for k_t, k_h in (("evaluations", "evaluations"), ("iterations", "iterations"),
                     ("best_iteration", "best_iteration"), ("search_checks", "search_checks"),
                     ("waypoints", "optimizer_waypoints")):
        if int(t[k_t]) != int(hj[k_h]):
            return fail(f"{k_t}: target {t[k_t]}, host {hj[k_h]}")
    for k in ("seed_search", "proof"):
        if t[k] != hj.get(k, "none"):
            return fail(f"{k}: target {t[k]}, host {hj.get(k, 'none')}")
    want = kv.get("expect_seed")
    if want is not None and t["seed_search"] != want:
        return fail(f"seed_search {t['seed_search']}, this test expects {want}")
    want = kv.get("expect_proof")
    if want is not None and t["proof"] != want:
        return fail(f"proof {t['proof']}, this test expects {want}")
    hpath = [(f32_bits(x), f32_bits(y)) for x, y in hj["waypoints"]]
    if tpath != hpath:
        return fail(f"path differs:\n target {tpath}\n host   {hpath}")
    if "slice" in kv:
        print("target: " + lines.get("slices", "(no slices line)"))
        if "slices" not in lines:
            return fail("plan slice=N printed no slices line")
    print(f"PASS: {len(tpath)} path points bit-identical; {int(t['insn']):,} instructions on the target")
    return 0


def load_messages(path: str, lcmtypes: str | None) -> tuple[list[tuple[str, bytes]], int]:
    """(channel, payload with utime zeroed) of every amr_msgs event of a log,
    and the number of events of no amr_msgs type (the host's TRUTH is a
    state_t, so a healthy log has none)."""
    import lcm
    from amrtools import amrlog  # the tools' package, installed in .venv (make venv)
    msgs = amrlog.import_msgs(lcmtypes)
    types = {}
    for name in amrlog.EXPECTED_TYPES:
        cls = getattr(msgs, name)
        types[cls._get_packed_fingerprint()] = cls
    out = []
    unknown = 0
    for ev in lcm.EventLog(path, "r"):
        cls = types.get(ev.data[:8])
        if cls is None:
            unknown += 1
            continue
        msg = cls.decode(ev.data)
        if hasattr(msg, "utime"):
            msg.utime = 0
        out.append((ev.channel, msg.encode()))
    return out, unknown


def check_run(args: argparse.Namespace, fw: str) -> int:
    kv = dict(t.split("=", 1) for t in fw.split() if "=" in t)
    mapname = kv.get("map", next(iter(MAPS)))  # the image's default: the list's first
    bridge_cmd = [sys.executable, "-m", "amrtools.uart_bridge"]
    with tempfile.TemporaryDirectory() as tmp:
        uart = os.path.join(tmp, "uart.bin")
        tlog = os.path.join(tmp, "target.lcm")
        if args.pipe:
            # QEMU's UART on its stdout, piped into the bridge (semihosting
            # goes to QEMU's stderr)
            cmd = qemu_cmd(args, "run " + fw, "stdio")
            with open(os.path.join(tmp, "console.txt"), "w+", encoding="utf-8") as console:
                q = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                     stderr=console)
                try:
                    b = subprocess.run(bridge_cmd + ["-", "--log", tlog], stdin=q.stdout,
                                       capture_output=True, text=True, timeout=args.timeout)
                    q.stdout.close()
                    rc_t = q.wait(timeout=args.timeout)
                finally:
                    if q.poll() is None:
                        q.kill()
                        q.wait()
                console.seek(0)
                out = console.read()
        else:
            rc_t, out = qemu(args, "run " + fw, uart)
            b = subprocess.run(bridge_cmd + [uart, "--log", tlog], capture_output=True, text=True,
                               timeout=args.timeout)
        lines = target_lines(out)
        if "run" not in lines:
            return fail(f"target printed no summary (exit {rc_t}):\n{out}")
        print("target: " + lines["run"])
        print("target: " + lines.get("insn", ""))
        if b.returncode != 0:
            return fail(f"uart_bridge exit {b.returncode}: {b.stdout}{b.stderr}")
        bridge = json.loads(b.stdout)
        print("bridge: " + b.stdout.strip())
        if bridge["bytes_skipped"] or bridge["crc_errors"]:
            return fail("the UART stream had damaged frames")
        hlog = os.path.join(tmp, "host.lcm")
        h = sim.run(args.host_sim, "run", host_args(mapname, kv) + ["--lcm-url", "none", "--log", hlog],
                    timeout=args.timeout)
        if h.returncode not in (0, 2):
            return fail(f"host amr_sim run exit {h.returncode}: {h.stderr.strip()}")
        hj = json.loads(h.stdout)
        t = parse_kv(lines["run"])
        if (rc_t == 0) != (h.returncode == 0) or t["state"] != hj["state"]:
            return fail(f"outcome: target {t['state']} (exit {rc_t}), host {hj['state']} "
                        f"(exit {h.returncode})")
        if int(t["ticks"]) != hj["ticks"]:
            return fail(f"ticks: target {t['ticks']}, host {hj['ticks']}")
        # the same per-period steps and statistics on both (amr/drive.h)
        for key in ("final_error", "driven_length", "max_cross_track", "max_tracking_error"):
            if int(t[key], 16) != f32_bits(hj[key]):
                return fail(f"{key}: target {t[key]}, host {hj[key]}")
        # the robot linked into the image (robot2c) is the host's
        if "robot" not in lines:
            return fail("target printed no robot line")
        tr, hr = parse_kv(lines["robot"]), hj["robot_model"]
        for key, hv in [(k, hr[k]) for k in ("wheel_radius", "axle_length", "mass", "inertia")] + \
                [(k, hr["limits"].get(k, 0.0)) for k in ("speed", "acceleration", "angular_speed",
                                                          "angular_acceleration", "wheel_speed",
                                                          "wheel_torque", "jerk")]:
            if int(tr[key], 16) != f32_bits(hv):
                return fail(f"robot {key}: target {tr[key]}, host {hv}")
        print("target: " + lines["robot"])
        if bridge["frames"] != int(t["frames"]):
            return fail(f"the bridge decoded {bridge['frames']} frames, the target sent {t['frames']}")
        tm, t_unknown = load_messages(tlog, args.lcmtypes)
        hm, h_unknown = load_messages(hlog, args.lcmtypes)
        hm = [m for m in hm if not m[0].endswith("/TRUTH")]
    if t_unknown or h_unknown:
        return fail(f"events of unknown type: {t_unknown} from the target, {h_unknown} from the host")
    if not tm or len(tm) != int(t["frames"]):
        return fail(f"{len(tm)} messages decoded from the target's {t['frames']} frames")
    if len(tm) != len(hm):
        from collections import Counter
        return fail(f"{len(tm)} messages from the target, {len(hm)} from the host: "
                    f"{Counter(c for c, _ in tm)} vs {Counter(c for c, _ in hm)}")
    for i, (a, b) in enumerate(zip(tm, hm)):
        if a != b:
            return fail(f"message {i} differs: target {a[0]}, host {b[0]}")
    # planning in slices keeps the period: no step beyond 168 MHz x Ts
    # (plan_units=0 plans in one period, and may overrun)
    if kv.get("plan_units") != "0" and int(t.get("budget_overruns", "0")) != 0:
        return fail(f"{t['budget_overruns']} periods overran 168 MHz x Ts: {lines.get('insn', '')}")
    print(f"PASS: {len(tm)} telemetry messages identical (utime aside); {t['ticks']} ticks, "
          f"state {t['state']}, {t.get('budget_overruns')} periods over 168 MHz x Ts")
    return 0


def check_errors(args: argparse.Namespace) -> int:
    # (command line, what the one line must name)
    bad = [("fly", "unknown command (plan, run) 'fly'"),
           ("plan algo=nope", "bad value 'algo=nope'"),
           ("plan seed=-1", "bad value 'seed=-1'"),
           ("plan seed=4294967296", "bad value 'seed=4294967296'"),
           ("plan map=mars", "bad value 'map=mars'"),
           ("run start=1,x", "bad value 'start=1,x'"),
           ("run goal=1", "bad value 'goal=1'"),
           ("plan clearance=nan", "bad value 'clearance=nan'"),
           ("plan clearance=-0.1", "bad value 'clearance=-0.1'"),
           ("plan particles=99999999", "bad value 'particles=99999999'"),
           ("plan paper=2", "bad value 'paper=2'"),
           ("plan what", "expected key=value, got 'what'"),
           ("plan colour=red", "unknown key 'colour'"),
           ("", "missing command (plan, run)")]
    with tempfile.TemporaryDirectory() as tmp:
        for fw, want in bad:
            rc, out = qemu(args, fw, os.path.join(tmp, "uart.bin"))
            lines = [ln for ln in out.splitlines() if ln.strip()]
            if rc != 1 or len(lines) != 1 or lines[0] != "error: " + want:
                return fail(f"'{fw}': exit {rc}, output {out!r}, wanted 'error: {want}'")
            print(f"'{fw}': {lines[0]}")
    print(f"PASS: {len(bad)} bad command lines, exit 1 and one line each")
    return 0


def check_noheap(args: argparse.Namespace) -> int:
    nm = subprocess.run([args.nm, "-C", args.elf], capture_output=True, text=True, check=True)
    syms = {ln.split()[-1] for ln in nm.stdout.splitlines() if ln.strip()}
    # a stripped or empty image would pass vacuously
    missing = sorted({"Reset_Handler", "main", "amr_plan", "amr_mission_step"} - syms)
    if missing:
        return fail(f"{args.elf} lacks the symbols {missing}: not the firmware image, or stripped")
    # and the linker's map: no byte of an allocator or stdio object of the C
    # library in the image (the generated LCM decoders reference malloc, so
    # the archive members are loaded, but --gc-sections must drop all of them)
    link_map = os.path.splitext(args.elf)[0] + ".map"
    if not os.path.isfile(link_map):
        return fail(f"{link_map}: no link map beside the image")
    with open(link_map, encoding="utf-8", errors="replace") as f:
        text = f.read()
    layout = text[text.find("Linker script and memory map"):]
    kept = set()
    for m in re.finditer(r"0x[0-9a-f]+\s+0x([0-9a-f]+)\s+\S*lib_a-(\w+)\.o", layout):
        if int(m.group(1), 16) > 0 and re.search(r"malloc|sbrk|free|printf|stdio|fopen|findfp|impure",
                                                 m.group(2)):
            kept.add(m.group(2))
    if "Linker script and memory map" not in text:
        return fail(f"{link_map}: not a GNU ld map")
    if kept:
        return fail(f"{link_map}: the image holds code or data of {sorted(kept)}")
    banned = sorted(s for s in syms if s in {"malloc", "_malloc_r", "free", "_free_r", "calloc",
                                               "realloc", "_sbrk", "_sbrk_r", "printf", "puts",
                                               "fopen", "_impure_ptr", "__sinit"})
    if banned:
        return fail(f"{args.elf} links {banned}")
    print(f"PASS: {os.path.basename(args.elf)}: no allocator, no stdio ({len(syms)} symbols)")
    return 0


def check_alone(args: argparse.Namespace) -> int:
    want = "port alone: main returned to the port"
    with tempfile.TemporaryDirectory() as tmp:
        rc, out = qemu(args, "", os.path.join(tmp, "uart.bin"))
    lines = [ln for ln in out.splitlines() if ln.strip()]
    if rc != 0 or lines != [want]:
        return fail(f"exit {rc}, output {out!r}, wanted exit 0 and '{want}'")
    print(f"PASS: {os.path.basename(args.elf)}: '{want}', exit 0")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Firmware under QEMU against the host build.")
    ap.add_argument("check", choices=("plan", "run", "errors", "noheap", "alone"))
    ap.add_argument("fw_args", nargs="*", help="firmware key=value arguments (plan, run)")
    ap.add_argument("--elf", required=True)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--host-sim", help="the host build's amr_sim (plan, run)")
    ap.add_argument("--lcmtypes", help="directory with the generated amr_msgs Python package")
    ap.add_argument("--rom-maps", default=ROM_MAPS,
                    help="the image's maps and default missions (apps/fw/rom_maps.txt)")
    ap.add_argument("--timeout", type=float, default=300.0)
    ap.add_argument("--pipe", action="store_true",
                    help="run: pipe QEMU's UART (-serial stdio) into the bridge instead of a file")
    args = ap.parse_args(argv)
    MAPS.update(read_rom_maps(args.rom_maps))
    fw = " ".join(args.fw_args)
    if args.check in ("plan", "run") and not (args.host_sim and os.access(args.host_sim, os.X_OK)):
        return fail(f"--host-sim: '{args.host_sim}' is not an executable (build the host first: "
                    "make build)")
    try:
        if args.check == "plan":
            return check_plan(args, fw)
        if args.check == "run":
            return check_run(args, fw)
        if args.check == "errors":
            return check_errors(args)
        if args.check == "alone":
            return check_alone(args)
        return check_noheap(args)
    except subprocess.TimeoutExpired as exc:
        return fail(f"timed out: {exc.cmd[0]} after {exc.timeout} s")


if __name__ == "__main__":
    sys.exit(main())
