# Render tests: golden images under Mesa (llvmpipe), GPU blend vs CPU reconstruction, errors.
# Mesa's llvmpipe keeps some allocations for the life of the process; LeakSanitizer would report
# them as leaks of ours, so leak checks are off for these tests (ASan's other checks stay on).
add_library(mimic_render_test_support STATIC render_support.cpp)
target_include_directories(mimic_render_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(mimic_render_test_support PRIVATE
  MIMIC_SAMPLES_DIR="${MIMIC_SAMPLES_DIR}"
  MIMIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MIMIC_BINARY_DIR="${CMAKE_BINARY_DIR}")
target_link_libraries(mimic_render_test_support PUBLIC mimic_render mimic_geometry PRIVATE mimic_warnings)

mimic_add_test(render_test
  SOURCES renderer_test.cpp render_errors_test.cpp render_units_test.cpp kms_surface_test.cpp
          frame_check_test.cpp overlay_test.cpp opaque_target_test.cpp
  DEPS mimic_render_test_support mimic_display)
# The program render_errors_test starts with Mesa's environment changed (one per case).
add_executable(render_error_child render_error_child.cpp)
target_link_libraries(render_error_child PRIVATE mimic_render_test_support mimic_display
                                                 mimic_warnings)
add_dependencies(render_test render_error_child)
target_compile_definitions(render_test PRIVATE
  RENDER_ERROR_CHILD="$<TARGET_FILE:render_error_child>")

# `mimic render` run as a user runs it: argument and truth.csv errors, a baked truth sequence.
if(MIMIC_HOST_TOOLS)
  mimic_add_test(cmd_render_test
    SOURCES cmd_render_test.cpp
    DEPS mimic_render fmt::fmt
    LABELS host)
  target_compile_definitions(cmd_render_test PRIVATE MIMIC_TOOL="$<TARGET_FILE:mimic>")
  add_dependencies(cmd_render_test mimic)
endif()
