# Compiler flags shared by every mimic target: warnings, -O2 for release, sanitizers.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")

add_library(mimic_warnings INTERFACE)
target_compile_options(mimic_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-psabi)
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
