# The libgpiod adapter against the stand-in libgpiod.so.2 (platform/gpio/standin): ctest puts the
# stand-in first on LD_LIBRARY_PATH, and each test runs in its own process (the stand-in reads its
# script once a process, as fakenect reads its dump).
add_executable(test_gpio gpio_standin_test.cpp)
target_link_libraries(test_gpio PRIVATE mimic_gpio mimic_app PkgConfig::GPIOD GTest::gtest
  GTest::gtest_main GTest::gmock mimic_warnings)
add_dependencies(test_gpio mimic_gpiod_standin)
target_include_directories(test_gpio PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_gpio PRIVATE
  MIMIC_BINARY_DIR="${CMAKE_BINARY_DIR}"
  MIMIC_GPIOD_STANDIN_DIR="${MIMIC_GPIOD_STANDIN_DIR}")
gtest_discover_tests(test_gpio DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 60 ENVIRONMENT "LD_LIBRARY_PATH=${MIMIC_GPIOD_STANDIN_DIR}")
