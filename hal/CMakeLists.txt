# The HAL contract and its ports (STYLE.md 1-2): AMR_PORT selects the port
# the firmware links; the template port is built everywhere as a compile
# check.
add_library(amr_hal_headers INTERFACE)
target_include_directories(amr_hal_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(amr_hal_template STATIC ports/template/hal_template.c)
target_link_libraries(amr_hal_template PUBLIC amr_hal_headers)
target_include_directories(amr_hal_template PRIVATE ${PROJECT_SOURCE_DIR}/firmware/include)
amr_strict(amr_hal_template)

if(AMR_PORT STREQUAL "host")
  add_library(amr_hal_host STATIC ports/host/hal_host.c)
  target_include_directories(amr_hal_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ports/host)
  target_link_libraries(amr_hal_host PUBLIC amr_hal_headers amr_core)
  amr_strict(amr_hal_host)
endif()

if(AMR_PORT STREQUAL "cortex_m")
  add_subdirectory(ports/cortex_m)
endif()
