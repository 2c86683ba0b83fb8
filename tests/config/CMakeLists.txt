# The configuration: every reader and validation diagnostic, handle regions, and `mimic check`
# run as a tool (it needs the `mimic` binary; the shipped-config check bakes the sample caches),
# and `mimic sheet`'s PNG.
add_library(mimic_config_test_support STATIC config_test_support.cpp)
target_include_directories(mimic_config_test_support PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(mimic_config_test_support PRIVATE MIMIC_BINARY_DIR="${CMAKE_BINARY_DIR}")
target_link_libraries(mimic_config_test_support PUBLIC mimic_geometry GTest::gtest PRIVATE mimic_warnings)

mimic_add_test(test_config
  SOURCES config_errors_test.cpp handle_regions_test.cpp toml_limits_test.cpp
  DEPS mimic_config mimic_config_test_support fmt::fmt)

# The tool's tests: a host build (the cross builds make no host tools).
if(MIMIC_HOST_TOOLS)
  mimic_add_test(test_check_tool
    SOURCES check_tool_test.cpp
    DEPS mimic_config_test_support mimic_geometry fmt::fmt
    LABELS host)
  add_dependencies(test_check_tool mimic)
  mimic_add_test(test_check_shipped
    SOURCES check_shipped_test.cpp
    DEPS mimic_config_test_support fmt::fmt
    LABELS slow)
  add_dependencies(test_check_shipped mimic)
  # mimic_render's PNG reader reads the sheet back.
  mimic_add_test(test_sheet_tool
    SOURCES sheet_tool_test.cpp
    DEPS mimic_config_test_support mimic_render Eigen3::Eigen
    LABELS host)
  add_dependencies(test_sheet_tool mimic)
endif()
