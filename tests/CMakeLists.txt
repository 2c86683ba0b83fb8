# Tests: one GoogleTest executable per folder (tests/<area>), labels "slow" (excluded under ASan)
# and "host" (needs host-only tools; excluded on cross builds).
include(GoogleTest)

# Where tests find sample data: the build tree's samples (scripts/fetch-samples) and, for tests
# that say so and skip without it, the team's ../shared/data.
set(MIMIC_SAMPLES_DIR ${CMAKE_BINARY_DIR}/samples CACHE PATH "Sample meshes fetched at build time")
get_filename_component(MIMIC_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)

# Where ../shared is beside the checkout (CI has it), a test whose data is missing fails instead
# of skipping (tests/support/test_data.hpp); in a fresh clone the skips stay, each saying why.
if(IS_DIRECTORY ${MIMIC_SHARED_DATA_DIR})
  set(require_test_data_default ON)
else()
  set(require_test_data_default OFF)
endif()
option(MIMIC_REQUIRE_TEST_DATA "A test without its data fails instead of skipping"
       ${require_test_data_default})
message(STATUS "Test data required: ${MIMIC_REQUIRE_TEST_DATA} (../shared/data: ${MIMIC_SHARED_DATA_DIR})")

# What the tests need at run time beside the libraries they link: Mesa's EGL and its software
# rasterizers (the render tests, the scene's board probe). Missing, the configure fails here
# rather than a suite failing or vanishing later.
find_file(MIMIC_MESA_EGL NAMES libEGL_mesa.so.0 PATH_SUFFIXES ${CMAKE_LIBRARY_ARCHITECTURE}
          PATHS /usr/lib NO_CACHE)
find_file(MIMIC_MESA_SWRAST NAMES swrast_dri.so PATH_SUFFIXES ${CMAKE_LIBRARY_ARCHITECTURE}/dri
          PATHS /usr/lib NO_CACHE)
if(NOT MIMIC_MESA_EGL OR NOT MIMIC_MESA_SWRAST)
  message(FATAL_ERROR "Mesa's EGL and software rasterizer not found (libEGL_mesa.so.0: "
          "'${MIMIC_MESA_EGL}', dri/swrast_dri.so: '${MIMIC_MESA_SWRAST}'): the render tests need "
          "them. Install libegl-mesa0 and libgl1-mesa-dri (toolchains/install-deps).")
endif()

# On a cross build the tests run under the toolchain's emulator (qemu-user). A test that starts a
# program of its own must start it through the same emulator: MIMIC_TEST_EMULATOR is that command
# line ("" on a native build). Mesa's llvmpipe JIT crashes under qemu-user on this host kind
# (SIGSEGV in its first draw), so emulated tests draw with softpipe: the same EGL/GLES path,
# Mesa's reference rasterizer, checked against its own goldens (tests/render/golden/softpipe/).
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " MIMIC_TEST_EMULATOR)
  set(MIMIC_TEST_ENVIRONMENT "GALLIUM_DRIVER=softpipe")
else()
  set(MIMIC_TEST_EMULATOR "")
  set(MIMIC_TEST_ENVIRONMENT "")
endif()

# mimic_add_test(NAME SOURCES ... DEPS ... [LABELS label] [TIMEOUT s] [COST c])
# COST: ctest starts the costlier tests first (on a fresh clone it has no timings of its own), so
# a long one runs beside the others instead of alone at the end.
function(mimic_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;COST" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock mimic_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    MIMIC_SAMPLES_DIR="${MIMIC_SAMPLES_DIR}"
    MIMIC_SHARED_DATA_DIR="${MIMIC_SHARED_DATA_DIR}"
    MIMIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MIMIC_BINARY_DIR="${CMAKE_BINARY_DIR}"
    MIMIC_TEST_EMULATOR="${MIMIC_TEST_EMULATOR}"
    MIMIC_REQUIRE_TEST_DATA=$<BOOL:${MIMIC_REQUIRE_TEST_DATA}>)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  # PROPERTIES is a flat key/value list: an empty LABELS value would vanish (and shift the pairs),
  # and gtest_discover_tests splits a list of labels into stray arguments: one label at most
  # ("slow" is excluded on the cross presets as well as under ASan, so none needs two).
  list(LENGTH ARG_LABELS label_count)
  if(label_count GREATER 1)
    message(FATAL_ERROR "mimic_add_test(${name}): one label at most, got '${ARG_LABELS}'")
  endif()
  set(properties TIMEOUT ${ARG_TIMEOUT})
  if(ARG_COST)
    list(APPEND properties COST ${ARG_COST})
  endif()
  if(ARG_LABELS)
    list(APPEND properties LABELS ${ARG_LABELS})
  endif()
  if(MIMIC_TEST_ENVIRONMENT)
    list(APPEND properties ENVIRONMENT ${MIMIC_TEST_ENVIRONMENT})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

# The counting allocator of the tests that require a frame to allocate nothing
# (tests/support/counting_allocator.hpp). An object library, so that its malloc and free always
# replace the C library's in the binary that links it. The sanitizers own the allocator: not there.
if(NOT MIMIC_SANITIZE AND NOT MIMIC_SANITIZE_THREAD)
  add_library(mimic_counting_allocator OBJECT support/counting_allocator.cpp)
  target_include_directories(mimic_counting_allocator PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(mimic_counting_allocator PRIVATE mimic_warnings)
endif()

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(deform)
add_subdirectory(solve)
add_subdirectory(capture)
add_subdirectory(kinect)
add_subdirectory(simulate)
add_subdirectory(tracking)
add_subdirectory(config)
add_subdirectory(tools)
add_subdirectory(motion)
add_subdirectory(render)
add_subdirectory(scene)
add_subdirectory(app)
add_subdirectory(gpio)
add_subdirectory(daemon)
add_subdirectory(package)
add_subdirectory(board)
add_subdirectory(system)
add_subdirectory(benchmarks)
