# mimic_app: the daemon's logic apart from any device (buttons, the kiosk's states and idle
# motion, text pictures, latest-value hand-offs, caches at start, run figures); tested directly.
mimic_add_library(mimic_app
  SOURCES buttons.cpp kiosk.cpp text_image.cpp caches.cpp bake_process.cpp run_stats.cpp
  DEPS mimic_config mimic_deform_runtime mimic_core Eigen3::Eigen fmt::fmt)

# mimicd, the board's program: the frame thread (scene set-up and skeleton fit), the render
# thread and the control thread over the platform adapters.
# Added from the top-level CMakeLists.txt after platform/, as a program is.
add_executable(mimicd main.cpp daemon.cpp pipeline.cpp render_loop.cpp)
target_link_libraries(mimicd PRIVATE mimic_app mimic_scene mimic_tracking mimic_render
  mimic_kinect mimic_display mimic_gpio mimic_system mimic_config mimic_core fmt::fmt
  Threads::Threads mimic_warnings)
target_include_directories(mimicd PRIVATE ${PROJECT_SOURCE_DIR})

# mimic-bake: a character's bake on the board, a process of its own that mimicd starts when a
# shipped cache cannot be used (app/bake_process.hpp); mimicd itself links no bake code.
add_executable(mimic-bake bake_main.cpp)
target_link_libraries(mimic-bake PRIVATE mimic_deform_bake mimic_config mimic_core mimic_warnings)
target_include_directories(mimic-bake PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(mimicd mimic-bake)
