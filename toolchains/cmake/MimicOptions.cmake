# Compiler flags shared by every mimic target: warnings, -O2 for release, sanitizers.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")

# Every mimic target links mimic_warnings (modules through mimic_add_library, tests through
# mimic_add_test, the few plain executables and libraries by name; mimic_require_warnings checks).
# Conversions and shadowing are warned about too (errors with MIMIC_WERROR, as in the presets):
# the code keeps its indices' types straight, with core/index.hpp at the boundary between
# Eigen's signed indices and std::size_t, rather than converting silently.
add_library(mimic_warnings INTERFACE)
target_compile_options(mimic_warnings INTERFACE -Wall -Wextra -Wpedantic -Wconversion
  -Wsign-conversion -Wshadow -Wno-psabi)
if(MIMIC_WERROR)
  target_compile_options(mimic_warnings INTERFACE -Werror)
endif()

if(MIMIC_SANITIZE AND MIMIC_SANITIZE_THREAD)
  message(FATAL_ERROR "MIMIC_SANITIZE (ASan) and MIMIC_SANITIZE_THREAD (TSan) exclude each other")
endif()
if(MIMIC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MIMIC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MIMIC_FUZZ needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MIMIC_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# mimic_add_library(NAME SOURCES... [DEPS targets...]): a firmware/platform module library.
function(mimic_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE mimic_warnings)
endfunction()

# mimic_require_warnings(): fails the configure when one of our targets that compiles code does not
# link mimic_warnings (a plain add_executable or add_library would build without the flags).
function(mimic_require_warnings)
  set(dirs ${PROJECT_SOURCE_DIR})
  while(dirs)
    list(POP_FRONT dirs dir)
    get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    list(APPEND dirs ${subdirs})
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(target IN LISTS targets)
      get_target_property(type ${target} TYPE)
      if(type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY)$")
        get_target_property(links ${target} LINK_LIBRARIES)
        if(NOT "mimic_warnings" IN_LIST links)
          message(FATAL_ERROR "${target} (${dir}) does not link mimic_warnings")
        endif()
      endif()
    endforeach()
  endwhile()
endfunction()
