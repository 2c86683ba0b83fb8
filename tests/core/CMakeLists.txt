mimic_add_test(test_core SOURCES atomic_file_test.cpp file_policy_test.cpp json_test.cpp laplacian_test.cpp
  DEPS mimic_core mimic_geometry)
# The host tools' heap tuning (core/huge_pages.hpp): only the host tools use it, so the cross
# presets leave it out ("host"); under qemu-user the restarted child inherits qemu's view.
mimic_add_test(test_core_huge_pages SOURCES huge_pages_test.cpp
  DEPS mimic_core
  LABELS host)
# The program huge_pages_test runs (it must restart itself, so it is a program of its own).
add_executable(huge_pages_child huge_pages_child.cpp)
target_link_libraries(huge_pages_child PRIVATE mimic_core mimic_warnings)
target_include_directories(huge_pages_child PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_core_huge_pages huge_pages_child)
target_compile_definitions(test_core_huge_pages PRIVATE HUGE_PAGES_CHILD="$<TARGET_FILE:huge_pages_child>")
# write_file_atomic with a failing close(): a binary of its own, as it wraps close() for the
# whole process.
mimic_add_test(test_atomic_file_close SOURCES atomic_file_close_test.cpp DEPS mimic_core)
