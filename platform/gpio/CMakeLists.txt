# platform/gpio: the buttons' GPIO lines through libgpiod 1.6 (the v1 C API), and its stand-in.
mimic_add_library(mimic_gpio
  SOURCES gpio_lines.cpp
  DEPS mimic_core PkgConfig::GPIOD fmt::fmt)
# Its private state holds members of file-local types (-Wsubobject-linkage in a unity build).
set_source_files_properties(gpio_lines.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# The stand-in: a libgpiod.so.2 of its own (same SONAME, the v1 functions the adapter calls) that
# replays a scripted chip (standin/gpiod_standin.cpp documents the script). Put its folder first
# on LD_LIBRARY_PATH (MIMIC_GPIOD_STANDIN_DIR) and the production code runs against it. Only
# gpiod.h is used from the real package: the stand-in must not link the library it replaces.
add_library(mimic_gpiod_standin SHARED standin/gpiod_standin.cpp)
set_target_properties(mimic_gpiod_standin PROPERTIES
  OUTPUT_NAME gpiod VERSION 2.2.2 SOVERSION 2
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/standin
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(mimic_gpiod_standin PRIVATE ${GPIOD_INCLUDE_DIRS})
target_link_libraries(mimic_gpiod_standin PRIVATE mimic_warnings)
set(MIMIC_GPIOD_STANDIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/standin CACHE INTERNAL
    "The folder of the libgpiod stand-in (put first on LD_LIBRARY_PATH)")
