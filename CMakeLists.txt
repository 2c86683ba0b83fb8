cmake_minimum_required(VERSION 3.25)
project(mimic VERSION 0.1.0 LANGUAGES C CXX)

# mimic: firmware for a Kinect-driven mesh-animation kiosk (see README.md, docs/architecture.md).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MIMIC_WERROR "Treat warnings as errors" OFF)
option(MIMIC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(MIMIC_SANITIZE_THREAD "Build with ThreadSanitizer (the threaded tests: label threaded)" OFF)
option(MIMIC_HOST_TOOLS "Build host-only parts (assimp import, the mimic tool)" ON)
option(MIMIC_BUILD_TESTS "Build tests" ON)
option(MIMIC_BUILD_BENCHMARKS "Build Google Benchmark suites" ON)
option(MIMIC_FUZZ "Build the libFuzzer targets (tests/fuzz, tests/fuzz/run; clang, with MIMIC_SANITIZE)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/toolchains/cmake)
include(MimicOptions)
include(MimicDependencies)

# Modules, then the adapters that implement their interfaces, then the programs that link both.
add_subdirectory(firmware)
add_subdirectory(platform)
add_subdirectory(firmware/app)  # mimicd, the board's program
if(MIMIC_HOST_TOOLS)
  add_subdirectory(firmware/tools)
endif()
include(MimicSamples)
include(MimicInstall)  # before the tests: tests/package installs the .deb it makes
if(MIMIC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MIMIC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

mimic_require_warnings()
