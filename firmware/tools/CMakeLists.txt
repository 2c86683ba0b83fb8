# The host-side `mimic` tool. Each subcommand lives in cmd_<name>.cpp and defines
#   void mimic::tools::register_<name>(CLI::App& app);
# main.cpp registers the commands listed here, in this order (the order of `mimic --help`).
set(MIMIC_COMMANDS bake bench check frames mesh record render sheet simulate track train)
set(command_list "")
set(command_sources "")
foreach(name IN LISTS MIMIC_COMMANDS)
  string(APPEND command_list "MIMIC_COMMAND(${name})\n")
  list(APPEND command_sources cmd_${name}.cpp)
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/commands.inc CONTENT "${command_list}")

add_executable(mimic main.cpp ${command_sources} cli_policy.cpp support_canvas.cpp)
target_include_directories(mimic PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# What the commands use: bake (deform_bake, import), bench (deform_quality), check (config, the
# cache loader), mesh (import), record (capture, the Kinect adapter), render (scene, the offscreen
# display), sheet (config, libpng through support_canvas), simulate (simulate), track (tracking,
# its truth reader, render's PNG writer), train (the tracker's forest training).
target_link_libraries(mimic PRIVATE mimic_warnings CLI11::CLI11 PkgConfig::PNG
  mimic_core mimic_geometry mimic_import mimic_deform_runtime mimic_deform_bake
  mimic_deform_quality mimic_capture mimic_simulate mimic_tracking mimic_tracking_truth mimic_tracking_training
  mimic_config mimic_motion mimic_render mimic_scene mimic_display mimic_kinect)
install(TARGETS mimic RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
