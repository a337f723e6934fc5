# libFuzzer harnesses for the host loaders (tests/fuzz/README.md). Added by
# the top-level CMakeLists.txt when configured with -DAMR_FUZZ=ON and clang
# (the "fuzz" preset). Each harness links its own copy of the loader sources,
# compiled with the fuzzer's coverage instrumentation and ASan + UBSan; the
# rest of the tree is built as usual.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AMR_FUZZ needs clang (libFuzzer): configure with the 'fuzz' preset "
                      "or CC=clang (Debian: apt-get install clang libclang-rt-14-dev)")
endif()

set(AMR_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)

# The loaders and what they need, nothing more: no planners, no LCM.
include(${PROJECT_SOURCE_DIR}/sim_host/loader_sources.cmake)
add_library(amr_fuzz_loaders STATIC
  ${AMR_LOADER_SOURCES}
  ${PROJECT_SOURCE_DIR}/sim_host/scenario_load.c
  ${PROJECT_SOURCE_DIR}/firmware/src/map.c
  ${PROJECT_SOURCE_DIR}/firmware/src/err.c
  ${PROJECT_SOURCE_DIR}/firmware/src/kinematics.c
  ${PROJECT_SOURCE_DIR}/firmware/src/mathf.c
  ${PROJECT_SOURCE_DIR}/firmware/src/frame.c)
target_include_directories(amr_fuzz_loaders PUBLIC
  ${PROJECT_SOURCE_DIR}/sim_host ${PROJECT_SOURCE_DIR}/firmware/include
  ${PROJECT_SOURCE_DIR}/tests)
# FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION: map_png.c skips CRC checks so
# that mutated PNG chunks reach the decoder.
target_compile_definitions(amr_fuzz_loaders PRIVATE _POSIX_C_SOURCE=200809L
                           FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
target_compile_options(amr_fuzz_loaders PRIVATE -fsanitize=fuzzer-no-link ${AMR_FUZZ_SANITIZE})
target_link_libraries(amr_fuzz_loaders PUBLIC PkgConfig::YAML PNG::PNG ZLIB::ZLIB m)
amr_strict(amr_fuzz_loaders)

# The peer guard, the shared-trajectory checks (aside.c) and lcm-gen's
# STATE and TRAJ decoders (their generated sources, built with the fuzzer's
# instrumentation; the amr_msgs target generates them); the rest of the core
# (collide, flood, which aside.c calls) from amr_core.
add_library(amr_fuzz_peers STATIC
  ${PROJECT_SOURCE_DIR}/firmware/src/peers.c
  ${PROJECT_SOURCE_DIR}/firmware/src/aside.c
  ${PROJECT_SOURCE_DIR}/firmware/src/mathf.c
  ${PROJECT_BINARY_DIR}/lcmtypes/amr_msgs_state_t.c
  ${PROJECT_BINARY_DIR}/lcmtypes/amr_msgs_traj_t.c)
add_dependencies(amr_fuzz_peers amr_msgs)
target_include_directories(amr_fuzz_peers PUBLIC ${PROJECT_BINARY_DIR}/lcmtypes)
target_compile_options(amr_fuzz_peers PRIVATE -fsanitize=fuzzer-no-link ${AMR_FUZZ_SANITIZE})
target_link_libraries(amr_fuzz_peers PUBLIC amr_fuzz_loaders amr_hal_headers lcm-coretypes amr_core)

# The robot description loader (its JSON echo needs jansson) and the firmware's model
# check (robot_model.c, in amr_core).
add_library(amr_fuzz_robot STATIC
  ${PROJECT_SOURCE_DIR}/sim_host/robot_load.c
  ${PROJECT_SOURCE_DIR}/sim_host/json_out.c
  ${PROJECT_SOURCE_DIR}/sim_host/output.c)
target_compile_definitions(amr_fuzz_robot PRIVATE _POSIX_C_SOURCE=200809L)
target_compile_options(amr_fuzz_robot PRIVATE -fsanitize=fuzzer-no-link ${AMR_FUZZ_SANITIZE})
target_link_libraries(amr_fuzz_robot PUBLIC amr_fuzz_loaders amr_hal_headers amr_core
                      PkgConfig::JANSSON)

set(AMR_FUZZ_TARGETS map_yaml map_png movingai_map movingai_scen scenario uart_frame peer_state
    robot_model)
set(AMR_FUZZ_SECONDS 8 CACHE STRING "Seconds each ctest fuzz_<target> run fuzzes for")
# All harnesses (the "fuzz" build preset builds this target only).
add_custom_target(amr_fuzz)

foreach(target ${AMR_FUZZ_TARGETS})
  set(exe fuzz_${target})
  add_executable(${exe} ${exe}.c)
  target_compile_definitions(${exe} PRIVATE _POSIX_C_SOURCE=200809L)
  target_compile_options(${exe} PRIVATE -fsanitize=fuzzer ${AMR_FUZZ_SANITIZE})
  target_link_options(${exe} PRIVATE -fsanitize=fuzzer ${AMR_FUZZ_SANITIZE})
  target_link_libraries(${exe} PRIVATE amr_fuzz_loaders)
  if(target STREQUAL "peer_state")
    target_link_libraries(${exe} PRIVATE amr_fuzz_peers)
  elseif(target STREQUAL "robot_model")
    target_link_libraries(${exe} PRIVATE amr_fuzz_robot)
  endif()
  amr_strict(${exe})
  target_compile_options(${exe} PRIVATE -Wno-double-promotion)
  add_dependencies(amr_fuzz ${exe})

  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${target})
  set(dict ${CMAKE_CURRENT_SOURCE_DIR}/dict/${target}.dict)
  if(NOT EXISTS ${dict})
    set(dict "")
  endif()

  # Every seed and regression input once.
  add_test(NAME fuzz_${target}_replay
    COMMAND ${CMAKE_COMMAND} -DMODE=replay -DFUZZER=$<TARGET_FILE:${exe}>
            -DSEEDS=${seeds} -DREGRESSIONS=${regressions} -DWORK=${work}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.cmake)
  # A short bounded fuzzing run on a copy of the seeds (the copy in the build
  # tree grows across runs; the source corpus is never written).
  add_test(NAME fuzz_${target}
    COMMAND ${CMAKE_COMMAND} -DMODE=fuzz -DFUZZER=$<TARGET_FILE:${exe}>
            -DSEEDS=${seeds} -DREGRESSIONS=${regressions} -DWORK=${work}
            -DSECONDS=${AMR_FUZZ_SECONDS} -DDICT=${dict}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.cmake)
  set_tests_properties(fuzz_${target}_replay PROPERTIES LABELS fuzz TIMEOUT 300)
  set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz TIMEOUT 300
                       DEPENDS fuzz_${target}_replay)
  set_property(TEST fuzz_${target}_replay fuzz_${target} PROPERTY ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endforeach()
