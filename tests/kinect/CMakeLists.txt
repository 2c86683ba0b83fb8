# The libfreenect adapter run against libfreenect's own fakenect: every test of this executable
# gets the fakenect library first on LD_LIBRARY_PATH (found beside the libfreenect that pkg-config
# names), and each test runs in its own process (fakenect keeps its playback state in globals).
set(fakenect_dir ${FREENECT_LIBDIR}/fakenect)
if(NOT EXISTS ${fakenect_dir}/libfreenect.so)
  message(FATAL_ERROR "fakenect not found in ${fakenect_dir}: the Kinect adapter tests need it. "
          "Install libfreenect-dev (toolchains/install-deps).")
endif()
add_executable(test_kinect kinect_fakenect_test.cpp)
target_link_libraries(test_kinect PRIVATE mimic_kinect mimic_capture mimic_simulate mimic_geometry GTest::gtest
  GTest::gtest_main GTest::gmock mimic_warnings)
# The simulated dumps need man.off (fetched: sample_meshes); `mimic record` runs as the installer
# would run it.
add_dependencies(test_kinect sample_meshes)
if(MIMIC_HOST_TOOLS)
  add_dependencies(test_kinect mimic)
endif()
target_include_directories(test_kinect PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_kinect PRIVATE
  MIMIC_SHARED_DATA_DIR="${MIMIC_SHARED_DATA_DIR}"
  MIMIC_BINARY_DIR="${CMAKE_BINARY_DIR}"
  MIMIC_SAMPLES_DIR="${MIMIC_SAMPLES_DIR}"
  MIMIC_FAKENECT_LIBRARY_DIR="${fakenect_dir}"
  MIMIC_REQUIRE_TEST_DATA=$<BOOL:${MIMIC_REQUIRE_TEST_DATA}>)
gtest_discover_tests(test_kinect DISCOVERY_TIMEOUT 60 TEST_LIST kinect_tests
  PROPERTIES TIMEOUT 120 ENVIRONMENT "LD_LIBRARY_PATH=${fakenect_dir}")
# Labels: host (it runs the mimic tool) and threaded (the adapter's event thread: the tsan preset
# runs these). gtest_discover_tests splits a list given as PROPERTIES, so the labels are set by a
# script ctest reads after the discovered tests.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/kinect_labels.cmake
  "if(kinect_tests)\n  set_tests_properties(\${kinect_tests} PROPERTIES LABELS \"host;threaded\")\nendif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/kinect_labels.cmake)
