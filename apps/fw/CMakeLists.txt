# The firmware application (the mission of `amr_sim run`, or one plan, on
# the board; fw_main.c) and its images on the cortex_m port:
#
#   amr_fw.elf          the QEMU image: held to 128 KiB flash / 64 KiB RAM
#                       (.data + .bss) by mps2_an386.ld; run by ctest -L target
#   amr_fw_stm32f4.elf  the same objects in an STM32F4 layout (512 KiB flash,
#                       128 KiB RAM): the link shows it fits the chip
#
# An application is not a port (STYLE.md 13): the port (hal/ports/cortex_m)
# gives the HAL, the start-up and the board layouts; this directory gives
# main and the maps it links.
set(AMR_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH
    "Python with the tools' package amrtools installed (make venv), for amrtools.map2c")

# Maps in flash, generated from the repository's maps, with each map's
# default mission: both from one list, rom_maps.txt (also read by the
# target tests).
set(AMR_FW_ROM_MAPS_LIST ${CMAKE_CURRENT_SOURCE_DIR}/rom_maps.txt CACHE INTERNAL
    "The firmware's maps and their default missions")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${AMR_FW_ROM_MAPS_LIST})
file(STRINGS ${AMR_FW_ROM_MAPS_LIST} _lines REGEX "^[ \t]*[^# \t]")
set(_maps)
set(_missions)
set(_inputs)
foreach(_line IN LISTS _lines)
  string(REGEX MATCHALL "[^ \t]+" _f "${_line}")
  list(LENGTH _f _n)
  if(NOT _n EQUAL 3)
    message(FATAL_ERROR "${AMR_FW_ROM_MAPS_LIST}: '${_line}': expected MAP START_X,Y GOAL_X,Y")
  endif()
  list(GET _f 0 _yaml)
  list(GET _f 1 _start)
  list(GET _f 2 _goal)
  set(_yaml ${PROJECT_SOURCE_DIR}/${_yaml})
  # the image the YAML names, so that editing it regenerates the table
  file(STRINGS ${_yaml} _image REGEX "^image:")
  string(REGEX REPLACE "^image:[ \t]*[\"']?([^\"']*)[\"']?[ \t]*$" "\\1" _image "${_image}")
  get_filename_component(_dir ${_yaml} DIRECTORY)
  list(APPEND _maps ${_yaml})
  list(APPEND _missions --mission ${_start},${_goal})
  list(APPEND _inputs ${_yaml} ${_dir}/${_image})
endforeach()
set(AMR_ROM_MAPS_C ${CMAKE_CURRENT_BINARY_DIR}/rom_maps.c)
add_custom_command(
  OUTPUT ${AMR_ROM_MAPS_C}
  COMMAND ${AMR_PYTHON} -m amrtools.map2c ${_maps} ${_missions} --table
          -o ${AMR_ROM_MAPS_C}
  DEPENDS ${PROJECT_SOURCE_DIR}/tools/amrtools/map2c.py ${PROJECT_SOURCE_DIR}/tools/amrtools/amrmap.py
          ${AMR_FW_ROM_MAPS_LIST} ${_inputs}
  COMMENT "map2c: maps into flash"
  VERBATIM)

# The robot in flash, generated from its description (robots/README.md) as
# the maps are: the numbers amr_sim run reads from the same file.
set(AMR_FW_ROBOT ${PROJECT_SOURCE_DIR}/robots/paper.yaml CACHE FILEPATH
    "The robot description linked into the firmware images")
set(AMR_ROM_ROBOT_C ${CMAKE_CURRENT_BINARY_DIR}/rom_robot.c)
add_custom_command(
  OUTPUT ${AMR_ROM_ROBOT_C}
  COMMAND ${AMR_PYTHON} -m amrtools.robot2c ${AMR_FW_ROBOT} -o ${AMR_ROM_ROBOT_C}
  DEPENDS ${PROJECT_SOURCE_DIR}/tools/amrtools/robot2c.py ${PROJECT_SOURCE_DIR}/tools/amrtools/map2c.py
          ${AMR_FW_ROBOT}
  COMMENT "robot2c: the robot into flash"
  VERBATIM)

add_library(amr_app_fw OBJECT fw_main.c ${AMR_ROM_MAPS_C} ${AMR_ROM_ROBOT_C})
target_link_libraries(amr_app_fw PRIVATE amr_port_cortex_m amr_core amr_hal_headers)
amr_strict(amr_app_fw)
target_compile_options(amr_app_fw PRIVATE -fstack-usage)

amr_cortex_m_image(amr_fw mps2_an386.ld amr_app_fw)
amr_cortex_m_image(amr_fw_stm32f4 stm32f4.ld amr_app_fw)
