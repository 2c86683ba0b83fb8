# firmware/: the appliance's logic, one library per module folder (mimic_<folder>); no hardware
# header is included below this folder. Dependencies point one way (docs/architecture.md has the
# table): modules -> geometry -> core here, then the adapters (platform/), then the programs
# (firmware/tools, added from the top-level CMakeLists.txt after platform/).
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(deform)
add_subdirectory(capture)
add_subdirectory(tracking)
add_subdirectory(config)
add_subdirectory(motion)
add_subdirectory(render)
add_subdirectory(scene)
add_subdirectory(simulate)
