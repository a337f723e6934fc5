# Target tests (ctest -L target, in the cortex-m4 build): the firmware image
# under QEMU mps2-an386, compared bit for bit with the host build's amr_sim
# (AMR_HOST_SIM; `make test` builds the host first). tests/target/README.md.
find_program(AMR_QEMU qemu-system-arm REQUIRED)
find_program(AMR_ARM_NM arm-none-eabi-nm REQUIRED)
set(AMR_HOST_SIM "${PROJECT_SOURCE_DIR}/build/host-release/sim_host/amr_sim" CACHE FILEPATH
    "The host build's amr_sim the target is compared with")

set(_check ${AMR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/target_check.py)
set(_common --elf $<TARGET_FILE:amr_fw> --qemu ${AMR_QEMU} --nm ${AMR_ARM_NM} --host-sim ${AMR_HOST_SIM}
    --lcmtypes ${PROJECT_BINARY_DIR}/lcmtypes --rom-maps ${AMR_FW_ROM_MAPS_LIST})

function(amr_target_test name)
  add_test(NAME ${name} COMMAND ${_check} ${ARGN} ${_common})
  set_tests_properties(${name} PROPERTIES LABELS target TIMEOUT 900)
endfunction()

# Case A: the default planner (as amr_sim plan), the paper's five in paper
# mode, the whole mission with its telemetry; the 256 x 256 budget map.
amr_target_test(target_plan_case_a plan algo=hfamcpso seed=1)
foreach(algo pso cpso mcpso fa hfamcpso)
  amr_target_test(target_plan_case_a_paper_${algo} plan algo=${algo} seed=3 paper=1)
endforeach()
amr_target_test(target_plan_case_a_ga plan algo=ga seed=2)
amr_target_test(target_plan_warehouse_256 plan map=warehouse_256 algo=hfamcpso seed=1)
# Completeness in the firmware's memory (issue 14): on the maze fixture the
# coarse lattice loses the corridor, the flood finds the path; a goal in the
# walled-off part is proved not connected (exit 2), the host agreeing.
amr_target_test(target_plan_flood_fallback plan map=fallback_maze clearance=0 expect_seed=flood)
amr_target_test(target_plan_not_connected plan map=fallback_maze clearance=0 goal=2.15,3.15
                expect_proof=not_connected)
amr_target_test(target_run_case_a run algo=hfamcpso seed=1)
# Planning in slices (issue 15 item 6): a replan asked for at step 40 of
# Case A, planned in slices while the robot holds, no period over 168 MHz x
# Ts; plans in slices on the target equal the host's one-shot plans.
amr_target_test(target_run_case_a_replan run algo=hfamcpso seed=1 replan_at=40)
amr_target_test(target_plan_case_a_sliced plan algo=hfamcpso seed=1 slice=1)
amr_target_test(target_plan_case_a_paper_sliced plan algo=mcpso seed=3 paper=1 slice=120)
amr_target_test(target_plan_ga_sliced plan algo=ga seed=2 slice=77)
amr_target_test(target_plan_warehouse_256_sliced plan map=warehouse_256 algo=hfamcpso seed=1 slice=1)
amr_target_test(target_run_warehouse_256 run map=warehouse_256 algo=hfamcpso seed=1 --pipe)
amr_target_test(target_bad_command_lines errors)
amr_target_test(target_no_heap noheap)
add_test(NAME target_no_heap_stm32f4 COMMAND ${_check} noheap --elf $<TARGET_FILE:amr_fw_stm32f4>
         --nm ${AMR_ARM_NM})
set_tests_properties(target_no_heap_stm32f4 PROPERTIES LABELS target)

# The port links and runs without the application: an image of nothing but
# a main that prints and returns (board_exit and board_fault are the
# port's, not apps/fw's).
add_library(amr_port_alone_app OBJECT port_alone.c)
target_link_libraries(amr_port_alone_app PRIVATE amr_port_cortex_m)
amr_strict(amr_port_alone_app)
amr_cortex_m_image(amr_port_alone mps2_an386.ld amr_port_alone_app)
add_test(NAME target_port_alone COMMAND ${_check} alone --elf $<TARGET_FILE:amr_port_alone>
         --qemu ${AMR_QEMU})
set_tests_properties(target_port_alone PROPERTIES LABELS target TIMEOUT 60)
