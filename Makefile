# Front door. Every target does its own set-up on a fresh Debian machine:
# apt packages, the project .venv, configure, build. Re-runs are quick.
#
#   make demo     plan Case A with the paper's five optimizers, print Table 3,
#                 drive Case A, run Case B with both robots; figures in out/demo, with
#                 the five side by side (fig06a_five, fig06b_five, fig19a_five, fig19bc_five,
#                 bench_lengths)
#   make test     every test: ctest suites (release, ASan+UBSan, and with the
#                 small capacities of tests/config/small_config.h), fuzzers
#                 briefly, the firmware under QEMU against the host, pytest
#   make build    build the host tree (build/host-release)
#   make fuzz     each libFuzzer harness for FUZZ_SECONDS (default 60)
#   make quality  default planner (and the paper's five) vs the exact optimum
#                 on generated maps (docs/planner_quality*.md)
#   make bench-maps  the planners on public maps (MovingAI benchmark .scen
#                 entries, ROS map_server maps) vs L*, A*, the octile optimum,
#                 every path checked with shapely (docs/reports/planner_real_maps.md)
#   make results  the paper's Tables 3-8 beside our runs (docs/reports/results.md)
#   make reproduce  every claim of the paper tested in three settings, with a verdict
#                 (docs/reproduction.md; the reference-curve section of maps/README.md)
#   make robustness  Case A under plant faults (docs/reports/robustness.md)
#   make motion-report  the motion against issue 15's targets: limits per period and at
#                 1 kHz, TOPP-RA, errors, clearance (docs/reports/motion.md)
#   make target   the Cortex-M4F firmware images (build/cortex-m4)
#   make test-target  the images under QEMU mps2-an386 against the host
#   make target-report  flash, RAM, stack, instructions (docs/reports/target_budget.md)
#   make bench    core performance: Case A per algorithm, callgrind counts,
#                 growth with map size, particles, waypoints
#                 (docs/reports/performance_core.md)
#   make bench-peers  our PSO/FA and planners beside mealpy, pyswarms and
#                 OMPL (docs/reports/performance.md)

SHELL        := /bin/bash
PRESET       ?= host-release
BUILD        := build/$(PRESET)
AMR_SIM      := $(BUILD)/sim_host/amr_sim
VENV         := .venv
PY           := $(VENV)/bin/python
APT_PACKAGES := build-essential cmake ninja-build pkg-config check libyaml-dev libpng-dev \
                zlib1g-dev libjansson-dev cppcheck python3-venv
SUDO         := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps venv configure build test test-asan test-small test-fuzz fuzz fuzz-build demo quality results robustness clean distclean

all: build

# $(call apt_install,PACKAGES) in a stamp's recipe: installs those of the
# Debian PACKAGES that are missing (apt-get, via sudo when not root), then
# touches the stamp; quick when all are there.
define apt_install
	@missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "apt: installing$$missing"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi
	@mkdir -p .deps && touch $@
endef

# apt packages: install only what is missing.
.deps/apt.stamp: Makefile
	$(call apt_install,$(APT_PACKAGES))

deps: .deps/apt.stamp

$(VENV)/.stamp: tools/requirements.txt .deps/apt.stamp
	@test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -r tools/requirements.txt
	@touch $@

# The tools' own package, amrtools (tools/pyproject.toml), editable: its
# modules are used from tools/amrtools as they are, so only a change of
# pyproject.toml (an entry point, say) installs it again. --no-deps: its
# dependencies are the pins above; --no-build-isolation: it builds with the
# pinned setuptools of .venv, so nothing unpinned is fetched.
# $(call install_tools,PYTHON) in a stamp's recipe.
define install_tools
	$(1) -m pip install -q --disable-pip-version-check --no-deps --no-build-isolation -e tools
	@touch $@
endef

$(VENV)/.stamp-tools: tools/pyproject.toml $(VENV)/.stamp
	$(call install_tools,$(PY))

venv: $(VENV)/.stamp $(VENV)/.stamp-tools

# The build needs the .venv: LCM (C library, lcm-gen, CMake package) comes
# from the lcm wheel on PyPI, one LCM for C and Python.
configure: .deps/apt.stamp $(VENV)/.stamp-tools
	@test -f $(BUILD)/build.ninja || cmake --preset $(PRESET) >/dev/null

build: configure
	cmake --build --preset $(PRESET)

test: build test-asan test-small test-fuzz test-target
	ctest --preset $(PRESET)
	AMR_SIM=$(abspath $(AMR_SIM)) AMR_LCMTYPES=$(abspath $(BUILD))/lcmtypes $(PY) -m pytest -q tools/tests

# Every Check suite again under AddressSanitizer + UndefinedBehaviorSanitizer.
test-asan: configure
	@test -f build/asan/build.ninja || cmake --preset asan >/dev/null
	cmake --build --preset asan
	ctest --preset asan

# The Check suites again with a small user configuration of the capacities
# (AMR_CONFIG_USER_H = tests/config/small_config.h, preset host-small;
# firmware/include/amr/config.h), as lwIP's unit tests bring their own
# lwipopts.h: no suite may assume a default capacity.
test-small: configure
	@test -f build/host-small/build.ninja || cmake --preset host-small >/dev/null
	cmake --build --preset host-small
	ctest --preset host-small

# libFuzzer harnesses of the loaders (tests/fuzz/README.md), built with clang.
# make test runs each briefly (ctest -L fuzz); make fuzz runs each for
# FUZZ_SECONDS.
FUZZ_SECONDS      ?= 60
FUZZ_APT_PACKAGES := clang libclang-rt-14-dev
FUZZ_TARGETS      := map_yaml map_png movingai_map movingai_scen scenario uart_frame peer_state
FUZZ_WORK         := build/fuzz/tests/fuzz/work

.deps/fuzz-apt.stamp: Makefile
	$(call apt_install,$(FUZZ_APT_PACKAGES))

fuzz-build: configure .deps/fuzz-apt.stamp
	@test -f build/fuzz/build.ninja || cmake --preset fuzz >/dev/null
	cmake --build --preset fuzz

test-fuzz: fuzz-build
	ctest --preset fuzz

fuzz: fuzz-build
	@for t in $(FUZZ_TARGETS); do \
	  echo "== fuzz_$$t: $(FUZZ_SECONDS) s"; \
	  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  cmake -DMODE=fuzz -DFUZZER=build/fuzz/tests/fuzz/fuzz_$$t \
	    -DSEEDS=tests/fuzz/corpus/$$t -DREGRESSIONS=tests/fuzz/regressions/$$t \
	    -DWORK=$(FUZZ_WORK)/$$t -DSECONDS=$(FUZZ_SECONDS) -DDICT=tests/fuzz/dict/$$t.dict \
	    -P tests/fuzz/run_fuzz.cmake || exit 1; \
	done

# The firmware on a Cortex-M4F: the cross toolchain and QEMU from Debian,
# the cortex-m4 preset (cmake/arm-none-eabi-cortex-m4f.cmake), the
# application apps/fw on the port hal/ports/cortex_m, images in
# build/cortex-m4/apps/fw. The target tests compare with the
# host build, so they need it first.
TARGET_APT_PACKAGES := gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
TARGET_BUILD        := build/cortex-m4

.deps/target-apt.stamp: Makefile
	$(call apt_install,$(TARGET_APT_PACKAGES))

target: configure .deps/target-apt.stamp
	@test -f $(TARGET_BUILD)/build.ninja || cmake --preset cortex-m4 >/dev/null
	cmake --build --preset cortex-m4

test-target: build target
	ctest --preset cortex-m4 -L target

target-report: build target
	$(PY) -m amrtools.target_report --build $(TARGET_BUILD) --out docs/reports/target_budget.md

.PHONY: target test-target target-report

CASE_A := --map maps/case_a.yaml --start 0.75,7.5 --goal 4.7,3.0

demo: build
	@mkdir -p out/demo
	@$(AMR_SIM) demo $(CASE_A)
	@echo
	@echo "Case A end to end (plan, smooth, track on the kinematic plant at Ts = 0.2 s):"
	@$(AMR_SIM) run $(CASE_A) --polish --lcm-url none --log out/demo/case_a.lcm > out/demo/case_a_run.json
	@$(PY) -c 'import json; d = json.load(open("out/demo/case_a_run.json")); \
	  print("  success %s, planned %.3f m, driven %.3f m, final error %.4f m, max cross-track %.4f m, %.1f s" % \
	  (d["success"], d["planned_length"], d["driven_length"], d["final_error"], d["max_cross_track"], d["duration_s"]))'
	@AMR_LCMTYPES=$(abspath $(BUILD))/lcmtypes $(PY) -m amrtools.amr_plot out/demo/case_a.lcm --map maps/case_a.yaml --summary out/demo/case_a_run.json --out out/demo
	@AMR_LCMTYPES=$(abspath $(BUILD))/lcmtypes $(PY) -m amrtools.amr_log2mcap out/demo/case_a.lcm -o out/demo/case_a.mcap --map maps/case_a.yaml >/dev/null
	@echo "  out/demo/case_a.mcap: open it in Foxglove (Open local file), then Layout -> Import from file: tools/foxglove/amr_layout.json"
	@echo
	@echo "Case B, both robots at once (maps/scenarios/case_b.yaml, docs/fleet.md):"
	@$(AMR_SIM) run --scenario maps/scenarios/case_b.yaml --polish --lcm-url none --log out/demo/case_b.lcm > out/demo/case_b_run.json
	@$(PY) -c 'import json; d = json.load(open("out/demo/case_b_run.json")); \
	  print("  min separation %.3f m; " % d["min_separation"] + "; ".join("robot %d %s%s, final error %.3f m" % \
	  (i, r["state"], " (short of the occupied goal)" if r.get("arrived_short") else " (aside: the goal is held)" if r.get("arrived_aside") else "", r["final_error"]) \
	  for i, r in enumerate(d["robots"])))'
	@mkdir -p out/demo/case_b
	@AMR_LCMTYPES=$(abspath $(BUILD))/lcmtypes $(PY) -m amrtools.amr_plot out/demo/case_b.lcm --map maps/case_b.yaml --summary out/demo/case_b_run.json --out out/demo/case_b >/dev/null
	@echo
	@echo "The five side by side (Figs. 6(a, b) and 19 for PSO, CPSO, MCPSO, FA, HFAMCPSO in paper mode, and the default planner):"
	@$(PY) -m amrtools.reproduce figures --amr-sim $(AMR_SIM) --seeds 10 --work out/demo/five --out out/demo
	@$(AMR_SIM) bench --scenario maps/scenarios/case_a.yaml --paper --algos pso,cpso,mcpso,fa,hfamcpso,ga,default \
	  --seeds 10 --csv out/demo/case_a_bench.csv --md /dev/null
	@$(PY) -m amrtools.amr_plot --bench out/demo/case_a_bench.csv --out out/demo
	@echo "Figures and the LCM logs are in out/demo/ (Case B: out/demo/case_b/)"


quality: build
	$(PY) -m amrtools.eval_planner --amr-sim $(AMR_SIM) --out docs/reports/planner_quality.md
	$(PY) -m amrtools.eval_planner --amr-sim $(AMR_SIM) --maps-per-kind 10 --seeds 4 \
	  --algo pso:paper --algo cpso:paper --algo mcpso:paper --algo fa:paper --algo hfamcpso:paper \
	  --suite-dir out/quality_suite_paper --out docs/reports/planner_quality_paper.md
	$(PY) -m amrtools.eval_planner --amr-sim $(AMR_SIM) --seeds 1 \
	  --algo visgraph --algo astar --algo thetastar --out docs/reports/baselines_quality.md
	$(PY) -m amrtools.eval_planner --amr-sim $(AMR_SIM) --seeds 3 --algo ga --out docs/reports/baselines_quality_ga.md

results: build
	$(PY) -m amrtools.make_results --amr-sim $(AMR_SIM) --out docs/reports/results.md

# Every claim of the paper, >= 30 seeds per algorithm in each of three settings (as printed,
# + clamp, our default planner), scipy statistics, a verdict per claim (amrtools.reproduce ->
# docs/reproduction.md, figures in docs/img; rewrites the generated section of maps/README.md).
REPRODUCE_SEEDS ?= 100
reproduce: build
	$(PY) -m amrtools.reproduce --amr-sim $(AMR_SIM) --seeds $(REPRODUCE_SEEDS) --jobs 2 \
	  --out docs/reproduction.md

.PHONY: reproduce

# The planners on public maps (amrtools.bench_maps -> docs/reports/planner_real_maps.md),
# about 15 min: every entry of the maps/movingai .scen files, random queries on
# the maps/ros maps.
bench-maps: build
	$(PY) -m amrtools.bench_maps --amr-sim $(AMR_SIM) --out docs/reports/planner_real_maps.md

.PHONY: bench-maps

# The fleet scenarios in one process and one process per robot, with and
# without dropped STATEs, and ten robots at 5 Hz (amrtools.fleet_bench ->
# docs/reports/fleet_bench.md, about 2 min).
bench-fleet: build
	$(PY) -m amrtools.fleet_bench --amr-sim $(AMR_SIM) --out docs/reports/fleet_bench.md

.PHONY: bench-fleet

# Case A under each plant fault, 20 seeds (docs/reports/robustness.md, about 1 min).
robustness: build
	AMR_LCMTYPES=$(abspath $(BUILD))/lcmtypes $(PY) -m amrtools.robustness --amr-sim $(AMR_SIM) --out docs/reports/robustness.md

# Where the motion stands against issue 15's targets (amrtools.motion_report ->
# docs/reports/motion.md): Case A, Case B, the dynamic door and box, 60 generated maps, each run
# with --log and --reference-csv; limits per control period and on the reference at 1 kHz,
# TOPP-RA's time-optimal duration, final error, cross-track, clearance (about 1-2 min, 2 processes).
motion-report: build
	AMR_LCMTYPES=$(abspath $(BUILD))/lcmtypes $(PY) -m amrtools.motion_report --amr-sim $(AMR_SIM) --out docs/reports/motion.md

.PHONY: motion-report

# Core performance (amrtools.bench_core -> docs/reports/performance_core.md): Case A
# per algorithm (process and plan times, callgrind instruction counts) and
# growth against map size, particles and waypoints. valgrind has its own
# apt stamp, so the other targets never need it. A few minutes.
BENCH_APT_PACKAGES := valgrind

.deps/bench-apt.stamp: Makefile
	$(call apt_install,$(BENCH_APT_PACKAGES))

bench: build .deps/bench-apt.stamp
	$(PY) -m amrtools.bench_core --amr-sim $(AMR_SIM) --work out/bench_core --out docs/reports/performance_core.md

.PHONY: bench

# Our optimizers and planners beside mealpy, pyswarms and OMPL in one run
# (amrtools.bench_peers -> docs/reports/performance.md). Its own apt stamp, its own
# venv (.venv-peers: mealpy 3.0.3 needs numpy <= 1.26, .venv pins 2.4) and
# its own CMake project (bench/peers), so make test never needs any of it.
PEERS_APT_PACKAGES := libompl-dev g++
PEERS_VENV         := .venv-peers
PEERS_PY           := $(PEERS_VENV)/bin/python
PEERS_BUILD        := build/bench-peers

.deps/peers-apt.stamp: Makefile
	$(call apt_install,$(PEERS_APT_PACKAGES))

$(PEERS_VENV)/.stamp: tools/requirements-peers.txt .deps/apt.stamp
	@test -x $(PEERS_PY) || python3 -m venv $(PEERS_VENV)
	$(PEERS_PY) -m pip install -q --disable-pip-version-check -r tools/requirements-peers.txt
	@touch $@

$(PEERS_VENV)/.stamp-tools: tools/pyproject.toml $(PEERS_VENV)/.stamp
	$(call install_tools,$(PEERS_PY))

bench-peers-build: .deps/apt.stamp .deps/peers-apt.stamp
	@test -f $(PEERS_BUILD)/build.ninja || cmake -S bench/peers -B $(PEERS_BUILD) -G Ninja >/dev/null
	cmake --build $(PEERS_BUILD)

bench-peers: build bench-peers-build $(PEERS_VENV)/.stamp-tools
	AMR_SIM=$(abspath $(AMR_SIM)) AMR_PEERS_BUILD=$(abspath $(PEERS_BUILD)) \
	  $(PEERS_PY) -m pytest -q tools/tests/test_bench_peers.py
	$(PEERS_PY) -m amrtools.bench_peers --amr-sim $(AMR_SIM) --peers-build $(PEERS_BUILD) \
	  --out docs/reports/performance.md

bench-peers-clean:
	rm -rf $(PEERS_VENV) $(PEERS_BUILD) .deps/peers-apt.stamp

distclean: bench-peers-clean

.PHONY: bench-peers bench-peers-build bench-peers-clean

clean:
	rm -rf build out

distclean: clean
	rm -rf $(VENV) .deps
