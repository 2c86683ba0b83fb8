# The scene set-up (firmware/scene) on shipped characters baked in the test, and the frame's
# allocations. mimic_scene_test_support bakes a shipped character for these and the motion tests.
add_library(mimic_scene_test_support STATIC shipped_character.cpp)
target_include_directories(mimic_scene_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(mimic_scene_test_support PRIVATE
  MIMIC_SAMPLES_DIR="${MIMIC_SAMPLES_DIR}"
  MIMIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MIMIC_BINARY_DIR="${CMAKE_BINARY_DIR}")
target_link_libraries(mimic_scene_test_support PUBLIC mimic_config PRIVATE mimic_deform_bake
  mimic_warnings)

mimic_add_test(test_scene
  SOURCES scene_test.cpp
  DEPS mimic_scene mimic_scene_test_support)

# The sanitizers replace the allocator themselves: the counting one would fight theirs.
if(NOT MIMIC_SANITIZE AND NOT MIMIC_SANITIZE_THREAD)
  mimic_add_test(test_frame_allocations
    SOURCES frame_allocation_test.cpp
    DEPS mimic_scene mimic_scene_test_support mimic_counting_allocator)
endif()
