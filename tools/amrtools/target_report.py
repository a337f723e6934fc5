"""Budget report of the firmware images (docs/reports/target_budget.md, `make target-report`).

Measured, not estimated:

* flash and RAM from the linked images' own symbols (``_flash_used``,
  ``_sdata`` .. ``_ebss``, the stack region) and arm-none-eabi-size, for the
  QEMU image and the STM32F4 layout;
* the largest RAM objects (arm-none-eabi-nm);
* stack: the deepest use measured by stack painting on the target during
  each run, beside the largest frames the compiler reports (-fstack-usage);
* instructions per plan and per control step: SysTick cycles under
  ``qemu-system-arm -icount shift=0`` (one instruction per nanosecond of
  emulated time, 40 per cycle of the 25 MHz clock), for Case A with each
  optimizer (default pipeline and paper mode) and for the 256 x 256
  budget map;
* the period kept while planning (issue 15 item 6): every period of a
  mission, planning slices included, against 168 MHz x Ts, on Case A with
  a replan (asked for at step 40, ``replan_at=40``), the port counting the
  periods over it; the same run planning in one period for contrast; the
  longest slice of sliced plans.

Exit status: 0 written (whether or not every budget is met: the report
says), 1 an image is missing or QEMU failed.
"""
from __future__ import annotations

import argparse
import glob
import os
import statistics
import subprocess
import sys
import tempfile
from typing import Sequence

FLASH_BUDGET = 128 * 1024
RAM_BUDGET = 64 * 1024
PLAN_BUDGET = 150_000_000
STEP_BUDGET = 5_000
PERIOD_BUDGET = 33_600_000  # 168 MHz x Ts (0.2 s): what one period allows
ALGOS = ("pso", "cpso", "mcpso", "fa", "hfamcpso")
# Missions measured period by period (planning slices included) against
# PERIOD_BUDGET; the first is the summary's: Case A with a replan.
PERIOD_RUNS = (
    ("case_a, replan asked for at step 40", "map=case_a algo=hfamcpso seed=1 replan_at=40"),
    ("case_a", "map=case_a algo=hfamcpso seed=1"),
    ("warehouse_256", "map=warehouse_256 algo=hfamcpso seed=1"),
    ("case_a, replan at step 40, plan in one period (plan_units=0)",
     "map=case_a algo=hfamcpso seed=1 replan_at=40 plan_units=0"),
)
# Plans in slices of the mission's budget (500 units): the longest slice.
SLICED_PLANS = (
    ("case_a, default pipeline", "map=case_a algo=hfamcpso seed=1 slice=500"),
    ("case_a, HFAMCPSO paper mode", "map=case_a algo=hfamcpso seed=1 paper=1 slice=500"),
    ("case_a, FA paper mode", "map=case_a algo=fa seed=1 paper=1 slice=500"),
    ("case_a, GA polished", "map=case_a algo=ga seed=2 slice=500"),
    ("warehouse_256, default pipeline", "map=warehouse_256 algo=hfamcpso seed=1 slice=500"),
    ("fallback_maze (the flood)", "map=fallback_maze clearance=0 slice=500"),
)


def nm_symbols(nm: str, elf: str) -> dict[str, tuple[int, int, str]]:
    """name -> (address, size, type) from nm -S."""
    out = subprocess.run([nm, "-S", elf], capture_output=True, text=True, check=True).stdout
    syms: dict[str, tuple[int, int, str]] = {}
    for ln in out.splitlines():
        parts = ln.split()
        if len(parts) == 4:
            syms[parts[3]] = (int(parts[0], 16), int(parts[1], 16), parts[2])
        elif len(parts) == 3:
            syms[parts[2]] = (int(parts[0], 16), 0, parts[1])
    return syms


def image_sizes(nm: str, elf: str) -> dict[str, int]:
    s = nm_symbols(nm, elf)
    return {"flash": s["_flash_used"][0], "ram": s["_ebss"][0] - s["_sdata"][0],
            "data": s["_edata"][0] - s["_sdata"][0], "bss": s["_ebss"][0] - s["_sbss"][0],
            "stack": s["_estack"][0] - s["_sstack"][0]}


def top_ram(nm: str, elf: str, n: int = 8) -> list[tuple[str, int]]:
    s = nm_symbols(nm, elf)
    ram = [(k, v[1]) for k, v in s.items() if v[2] in "bBdD" and v[1] > 0]
    return sorted(ram, key=lambda kv: -kv[1])[:n]


def stack_frames(build: str, n: int = 8) -> list[tuple[str, int, str]]:
    rows = []
    for su in glob.glob(os.path.join(build, "**", "*.su"), recursive=True):
        with open(su, encoding="utf-8") as f:
            for ln in f:
                loc, size, kind = ln.rstrip("\n").split("\t")
                func = loc.rsplit(":", 1)[-1]
                src = os.path.basename(loc.split(":", 1)[0])
                rows.append((f"{func} ({src})", int(size), kind))
    return sorted(rows, key=lambda r: -r[1])[:n]


def qemu_run(qemu: str, elf: str, fw_args: str, timeout: float) -> dict[str, dict[str, str]]:
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [qemu, "-machine", "mps2-an386", "-nographic", "-monitor", "none",
               "-semihosting-config", "enable=on,target=native", "-icount", "shift=0,sleep=off",
               "-serial", f"file:{os.path.join(tmp, 'uart.bin')}", "-kernel", elf, "-append", fw_args]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    lines: dict[str, dict[str, str]] = {}
    # QEMU writes the semihosting console to stderr
    for ln in (p.stdout + p.stderr).splitlines():
        parts = ln.split()
        if parts and parts[0] in ("plan", "run", "insn", "budget", "slices"):
            lines[parts[0]] = dict(t.split("=", 1) for t in parts[1:] if "=" in t)
    if "budget" not in lines or p.returncode not in (0, 2):
        raise RuntimeError(f"'{fw_args}': exit {p.returncode}: {p.stdout}{p.stderr}")
    return lines


def fmt(v: float) -> str:
    return f"{v / 1e6:.1f} M" if v >= 1e6 else f"{v:,.0f}"


def mark(ok: bool) -> str:
    return "yes" if ok else "**no**"


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Flash, RAM, stack and instruction budget of the "
                                 "firmware images, measured under QEMU.")
    ap.add_argument("--build", default="build/cortex-m4", help="cortex-m4 build directory")
    ap.add_argument("--out", default="docs/reports/target_budget.md", help="Markdown report to write")
    ap.add_argument("--seeds", type=int, default=3, help="seeds per plan measurement (default 3)")
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--timeout", type=float, default=600.0)
    args = ap.parse_args(argv)
    img_dir = os.path.join(args.build, "apps", "fw")
    elf = os.path.join(img_dir, "amr_fw.elf")
    stm = os.path.join(img_dir, "amr_fw_stm32f4.elf")
    for e in (elf, stm):
        if not os.path.isfile(e):
            print(f"target_report: '{e}' not found (make target)", file=sys.stderr)
            return 1
    try:
        sizes = {"mps2-an386 (QEMU)": image_sizes(args.nm, elf),
                 "STM32F4 layout": image_sizes(args.nm, stm)}
        seeds = range(1, args.seeds + 1)
        plans: list[tuple[str, str, list[int], int]] = []
        stack_hw = 0
        for mapname in ("case_a",):
            for paper in (0, 1):
                for algo in ALGOS + (("ga",) if not paper else ()):
                    counts, ok = [], 0
                    for s in seeds:
                        r = qemu_run(args.qemu, elf, f"plan map={mapname} algo={algo} seed={s} paper={paper}",
                                     args.timeout)
                        counts.append(int(r["plan"]["insn"]))
                        ok += r["plan"]["success"] == "1"
                        stack_hw = max(stack_hw, int(r["budget"]["stack_used"]))
                    plans.append((f"{mapname}", f"{algo}{' (paper mode)' if paper else ''}", counts, ok))
        counts, ok = [], 0
        for s in seeds:
            r = qemu_run(args.qemu, elf, f"plan map=warehouse_256 algo=hfamcpso seed={s}", args.timeout)
            counts.append(int(r["plan"]["insn"]))
            ok += r["plan"]["success"] == "1"
            stack_hw = max(stack_hw, int(r["budget"]["stack_used"]))
        plans.append(("warehouse_256", "hfamcpso", counts, ok))
        runs = {m: qemu_run(args.qemu, elf, f"run map={m} algo=hfamcpso seed=1", args.timeout)
                for m in ("case_a", "warehouse_256")}
        run = runs["case_a"]
        period_runs = {label: qemu_run(args.qemu, elf, f"run {fa}", args.timeout)
                       for label, fa in PERIOD_RUNS}
        sliced = [(label, qemu_run(args.qemu, elf, f"plan {fa}", args.timeout))
                  for label, fa in SLICED_PLANS]
        stack_hw = max([stack_hw] + [int(r["budget"]["stack_used"]) for r in runs.values()])
    except (RuntimeError, subprocess.SubprocessError, KeyError, OSError) as exc:
        print(f"target_report: {exc}", file=sys.stderr)
        return 1
    ins = run["insn"]
    q = sizes["mps2-an386 (QEMU)"]
    rp_label = PERIOD_RUNS[0][0]
    rp = period_runs[rp_label]
    one = period_runs[PERIOD_RUNS[-1][0]]
    hf_paper = next(p for p in plans if p[0] == "case_a" and p[1] == "hfamcpso (paper mode)")
    hf_default = next(p for p in plans if p[0] == "case_a" and p[1] == "hfamcpso")
    wh_default = next(p for p in plans if p[0] == "warehouse_256" and p[1] == "hfamcpso")
    L = [
        "# Firmware budget on the Cortex-M4F",
        "",
        "Generated by `tools/amrtools/target_report.py` (`make target-report`): the images of the `cortex-m4`",
        "preset measured under `qemu-system-arm -machine mps2-an386 -icount shift=0` (one instruction",
        "per emulated nanosecond; SysTick on the 25 MHz clock, 40 instructions per cycle). Instruction",
        "counts are repeatable from run to run; at 168 MHz (an STM32F4) with about one instruction",
        "per cycle, 150 M instructions take about 0.9 s.",
        "",
        "## Summary",
        "",
        "| budget | limit | measured | met |",
        "|---|---|---|---|",
        f"| flash (QEMU image, maps included) | 128 KiB | {q['flash'] / 1024:.1f} KiB | {mark(q['flash'] <= FLASH_BUDGET)} |",
        f"| RAM as a 64 KiB part counts it: .data + .bss + the stack region (maps in flash, 256 x 256 linked) | 64 KiB | {(q['ram'] + q['stack']) / 1024:.1f} KiB ({q['ram']:,} + {q['stack']:,} B) | {mark(q['ram'] + q['stack'] <= RAM_BUDGET)} |",
        f"| stack, deepest measured (painted) | {q['stack'] // 1024} KiB region | {stack_hw:,} B | {mark(stack_hw < q['stack'])} |",
        f"| Case A plan, HFAMCPSO paper mode, median of {len(hf_paper[2])} seeds ({hf_paper[3]} found a path) | 150 M | {fmt(statistics.median(hf_paper[2]))} | {mark(statistics.median(hf_paper[2]) <= PLAN_BUDGET)} |",
        f"| Case A plan, HFAMCPSO default pipeline, median of {len(hf_default[2])} ({hf_default[3]} found a path) | 150 M | {fmt(statistics.median(hf_default[2]))} | {mark(statistics.median(hf_default[2]) <= PLAN_BUDGET)} |",
        f"| 256 x 256 plan (warehouse_256), default pipeline, median of {len(wh_default[2])} ({wh_default[3]} found a path) | 150 M | {fmt(statistics.median(wh_default[2]))} | {mark(statistics.median(wh_default[2]) <= PLAN_BUDGET)} |",
        f"| control step on Case A, mean / max over {ins['control_steps']} steps | 5,000 | {int(ins['control_mean']):,} / {int(ins['control_max']):,} | {mark(int(ins['control_max']) <= STEP_BUDGET)} |",
        f"| a tracking step that timed the reference and shared it (TRAJ), max over {ins['share_steps']} | 168 MHz x Ts = 33.6 M | {int(ins['share_max']):,} | {mark(int(ins['share_max']) <= PERIOD_BUDGET)} |",
        f"| the same step with its telemetry framed (CRC-16) and written to the UART | 5,000 | {int(ins['step_mean']):,} / {int(ins['step_max']):,} | {mark(int(ins['step_max']) <= STEP_BUDGET)} |",
        f"| longest step of a Case A run with a replan ({rp['run']['replans']} replan, {rp['insn']['plan_steps']} planning periods, every period counted) | 168 MHz x Ts = 33.6 M | {fmt(int(rp['insn']['longest']))} | {mark(int(rp['insn']['longest']) <= PERIOD_BUDGET)} |",
        f"| periods of that run over 168 MHz x Ts (the port's count) | 0 | {rp['run']['budget_overruns']} | {mark(int(rp['run']['budget_overruns']) == 0)} |",
        "",
        "The period is kept while planning: the mission plans in slices of its budget of work units",
        "(`amr_mission_config_t.plan_units`, 500 by default; docs/architecture.md, \"Planning in",
        "slices\"), one slice a period while it holds the motors, so no step of the run comes near",
        f"168 MHz x Ts. The same run planning in one period (`plan_units=0`) takes {fmt(int(one['insn']['longest']))} in its longest",
        f"step and overruns {one['run']['budget_overruns']} of its {one['insn']['plan_steps']} planning periods.",
        "",
        "The control step is one `amr_mission_step` while tracking: pose, reference, drift and peer",
        "checks, the tracker and the inverse dynamic model (Eqs. 23-30), the wheel command, and the",
        "LCM encoding of its STATE and WHEEL_CMD messages. The second row adds what the port does with",
        "those two messages: the frame's CRC-16 and the bytes written to the UART by polling (about",
        "160 bytes, some 20 instructions a byte); a DMA transfer would take the writing off the",
        "processor, not the CRC. The first tracking step after a plan (and any step that times the",
        "reference anew) also times the reference around the fleet and shares it on TRAJ (docs/fleet.md,",
        "\"Planning around the others\"): planning work, measured apart and held against the period",
        "(168 MHz x 0.2 s = 33.6 M instructions); the control-step rows are the other tracking steps.",
        "Paper-mode plans usually find no collision-free path on Case A (the",
        "optimizer as printed), so their count measures the paper's budget, not a usable plan.",
        f"The link itself enforces the flash and RAM budgets (`hal/ports/cortex_m/mps2_an386.ld`).",
        "",
        "## Memory",
        "",
        "| image | flash | .data | .bss | RAM (.data + .bss) | stack region |",
        "|---|---|---|---|---|---|",
    ]
    for name, z in sizes.items():
        L.append(f"| {name} | {z['flash']:,} B | {z['data']:,} B | {z['bss']:,} B | {z['ram']:,} B | {z['stack']:,} B |")
    L += ["", "Largest objects in RAM:", "", "| object | bytes |", "|---|---|"]
    L += [f"| `{k}` | {v:,} |" for k, v in top_ram(args.nm, elf)]
    L += ["", "Largest stack frames (`-fstack-usage`; the painted high-water mark above is what a",
          "whole run used, including nesting):", "", "| function | bytes | kind |", "|---|---|---|"]
    L += [f"| `{f}` | {b:,} | {k} |" for f, b, k in stack_frames(args.build)]
    L += ["", f"## Instructions per plan (seeds 1..{args.seeds})", "",
          "| map | algorithm | found a path | median | min | max |", "|---|---|---|---|---|---|"]
    for m, a, c, ok in plans:
        L.append(f"| {m} | {a} | {ok}/{len(c)} | {fmt(statistics.median(c))} | {fmt(min(c))} | {fmt(max(c))} |")
    L += ["", "## Control step per map (the mission, HFAMCPSO seed 1)", "",
          "| map | state | periods | plan in the mission | control step mean / max | with telemetry mean / max |",
          "|---|---|---|---|---|---|"]
    for m, rr in runs.items():
        i = rr["insn"]
        L.append(f"| {m} | {rr['run']['state']} | {rr['run']['ticks']} | {fmt(int(i['plan']))} | "
                 f"{int(i['control_mean']):,} / {int(i['control_max']):,} | "
                 f"{int(i['step_mean']):,} / {int(i['step_max']):,} |")
    L += ["", "## The period while planning (168 MHz x Ts = 33.6 M instructions)", "",
          "Each mission below measured period by period on the emulated board: every step, the planning",
          "slices included (`longest`), and the port's whole period of work (the step and the",
          "application's own measuring, `period_work_max`); `over budget`: the periods the port",
          "counted beyond 168 MHz x Ts (`hal_cm_set_budget`).", "",
          "| run | state | periods | replans | planning periods | longest planning slice | longest step | longest period's work | over budget |",
          "|---|---|---|---|---|---|---|---|---|"]
    for label, rr in period_runs.items():
        i = rr["insn"]
        L.append(f"| {label} | {rr['run']['state']} | {rr['run']['ticks']} | {rr['run']['replans']} | "
                 f"{i['plan_steps']} | {fmt(int(i['plan_max']))} | {fmt(int(i['longest']))} | "
                 f"{fmt(int(i['period_work_max']))} | {rr['run']['budget_overruns']} |")
    L += ["", "Plans in slices of 500 work units (`plan ... slice=500`: the plan is `amr_plan`'s, bit for",
          "bit; the target tests check it against the host's):", "",
          "| plan | slices | whole plan | longest slice | its units |", "|---|---|---|---|---|"]
    for label, rr in sliced:
        sl = rr["slices"]
        L.append(f"| {label} | {sl['count']} | {fmt(int(rr['plan']['insn']))} | {fmt(int(sl['insn_max']))} | "
                 f"{sl['units_max']} |")
    r = run["run"]
    L += ["", "## The mission on the board", "",
          f"Case A, HFAMCPSO seed 1, planned and driven on the emulated board: state `{r['state']}` after",
          f"{r['ticks']} periods, {r['frames']} telemetry frames ({int(r['uart_bytes']):,} bytes) on the UART, "
          f"{r['overruns']} overrun periods.",
          f"The plan inside the mission (clearance + tracking margin) took {fmt(int(ins['plan']))} instructions in",
          f"{ins['plan_steps']} periods, the longest {fmt(int(ins['plan_max']))}.",
          "`ctest --preset cortex-m4 -L target` checks that this run's telemetry equals the host's message",
          "for message.", ""]
    with open(args.out, "w", encoding="utf-8") as f:
        f.write("\n".join(L))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
