# What the board links. The board's programs (mimicd, and board_probe) link the
# runtime alone: the test below fails when one of them holds code of a host-only library (the
# bake, the converged-ARAP reference and quality measures, the importer, the simulator and its
# file formats, the tracker's truth reader) or of Google Benchmark, read from the linked symbols
# (nm). board_probe runs the scene, the renderer and the offscreen surface used as the daemon
# will use them.
add_executable(board_probe board_probe.cpp)
target_include_directories(board_probe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(board_probe PRIVATE mimic_scene mimic_display mimic_warnings)

set(board_programs board_probe mimicd)
set(host_only_libraries mimic_deform_bake mimic_deform_quality mimic_simulate
                        mimic_simulate_files mimic_tracking_truth)
if(MIMIC_HOST_TOOLS)
  list(APPEND host_only_libraries mimic_import)
endif()
set(host_only_files "")
foreach(library IN LISTS host_only_libraries)
  list(APPEND host_only_files $<TARGET_FILE:${library}>)
endforeach()
set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_linked_symbols)
foreach(program IN LISTS board_programs)
  add_test(NAME board_links_no_host_code.${program}
           COMMAND ${check} ${CMAKE_NM} $<TARGET_FILE:${program}> ${host_only_files})
endforeach()

if(MIMIC_HOST_TOOLS)
  # The check can fail: the host tool links the bake and the reference, and is caught.
  add_test(NAME board_links_no_host_code.catches_the_host_tool
           COMMAND ${check} ${CMAKE_NM} $<TARGET_FILE:mimic> ${host_only_files})
  set_tests_properties(board_links_no_host_code.catches_the_host_tool PROPERTIES
    WILL_FAIL TRUE LABELS host)
  # The probe runs: the shipped cow baked by the host tool, then 60 frames with a preset switch.
  set(probe_dir ${CMAKE_CURRENT_BINARY_DIR}/probe)
  file(MAKE_DIRECTORY ${probe_dir})
  add_test(NAME board_probe.bake
           COMMAND mimic bake ${MIMIC_SAMPLES_DIR}/meshes/cow.off -o ${probe_dir}/cow.cache)
  set_tests_properties(board_probe.bake PROPERTIES FIXTURES_SETUP board_probe_cache LABELS host)
  add_test(NAME board_probe.runs_the_scene
           COMMAND board_probe ${PROJECT_SOURCE_DIR}/configs/characters/cow.toml 60)
  set_tests_properties(board_probe.runs_the_scene PROPERTIES
    FIXTURES_REQUIRED board_probe_cache LABELS host
    # (LeakSanitizer off: Mesa's llvmpipe keeps allocations for the life of the process.)
    ENVIRONMENT "MIMIC_SAMPLES=${MIMIC_SAMPLES_DIR};MIMIC_CACHE=${probe_dir};ASAN_OPTIONS=detect_leaks=0;EGL_LOG_LEVEL=fatal"
    PASS_REGULAR_EXPRESSION "cow, 2 presets, 60 frames drawn")
endif()
