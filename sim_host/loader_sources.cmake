# The map and scenario loaders of amr_sim and what they need, nothing more
# (no planners, no LCM): one list for the fuzz harnesses (tests/fuzz), the
# OMPL peers' build (bench/peers) and tools/amrtools/peers/harness.py, which
# reads the file names below.
set(AMR_LOADER_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/map_load.c
  ${CMAKE_CURRENT_LIST_DIR}/map_image.c
  ${CMAKE_CURRENT_LIST_DIR}/map_pgm.c
  ${CMAKE_CURRENT_LIST_DIR}/map_png.c
  ${CMAKE_CURRENT_LIST_DIR}/map_any.c
  ${CMAKE_CURRENT_LIST_DIR}/movingai.c
  ${CMAKE_CURRENT_LIST_DIR}/yaml_ev.c
  ${CMAKE_CURRENT_LIST_DIR}/host_text.c
  ${CMAKE_CURRENT_LIST_DIR}/file_open.c)
