# The host-side `mimic` tool. Each subcommand lives in cmd_<name>.cpp and defines
#   void mimic::tools::register_<name>(CLI::App& app);
# the list below is generated from the files present, so adding a command is adding a file.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
set(command_list "")
foreach(src IN LISTS command_sources)
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "^cmd_" "" name ${stem})
  string(APPEND command_list "MIMIC_COMMAND(${name})\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/commands.inc CONTENT "${command_list}")

file(GLOB tool_support CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support_*.cpp)
add_executable(mimic main.cpp ${command_sources} ${tool_support})
target_include_directories(mimic PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(mimic PRIVATE mimic_warnings CLI11::CLI11 mimic_core PkgConfig::PNG)
# Modules the commands use are linked when they exist (each helper's folder adds its library).
foreach(lib mimic_geometry mimic_import mimic_deform_runtime mimic_deform_bake
            mimic_deform_quality mimic_capture mimic_kinect mimic_simulate
            mimic_tracking mimic_tracking_truth mimic_motion mimic_config mimic_render
            mimic_scene mimic_display)
  if(TARGET ${lib})
    target_link_libraries(mimic PRIVATE ${lib})
  endif()
endforeach()
install(TARGETS mimic RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
