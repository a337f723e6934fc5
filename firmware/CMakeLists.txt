# Message types (firmware/msgs/*.lcm): lcm-gen generates C (encode only,
# no pub/sub) for the firmware and Python for the tools, in the build tree.
file(GLOB AMR_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msgs/*.lcm)
lcm_wrap_types(
  C_HEADERS AMR_MSG_HEADERS C_SOURCES AMR_MSG_SOURCES C_NOPUBSUB
  PYTHON_SOURCES AMR_MSG_PY
  DESTINATION ${PROJECT_BINARY_DIR}/lcmtypes
  ${AMR_LCM_TYPES})
add_library(amr_msgs STATIC ${AMR_MSG_SOURCES})
target_include_directories(amr_msgs PUBLIC ${PROJECT_BINARY_DIR}/lcmtypes)
target_link_libraries(amr_msgs PUBLIC lcm-coretypes)
target_compile_options(amr_msgs PRIVATE -ffunction-sections -fdata-sections -ffp-contract=off)
add_custom_target(amr_msgs_py ALL DEPENDS ${AMR_MSG_PY})

# The portable C99 core: no heap, no stdio, no globals with state. The
# mission state machine calls the HAL (hal.h); a port library provides it.
file(GLOB AMR_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(amr_core STATIC ${AMR_CORE_SOURCES})
target_include_directories(amr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(amr_core PUBLIC amr_hal_headers amr_msgs)
amr_strict(amr_core)
# sqrtf is the only libm function the core uses (IEEE correctly rounded on
# both x86-64 SSE and the Cortex-M4F VSQRT); exp, log, sin, cos, atan2 are
# our own (amr/mathf.h).
target_link_libraries(amr_core PUBLIC m)
# On the target: per-function stack frames (.su files) for the budget report.
if(CMAKE_CROSSCOMPILING)
  target_compile_options(amr_core PRIVATE -fstack-usage)
endif()
