# mimic_app: the daemon's logic apart from any device (buttons, the kiosk's states and idle
# motion, text pictures, latest-value hand-offs, caches at start, run figures); tested directly.
mimic_add_library(mimic_app
  SOURCES buttons.cpp kiosk.cpp text_image.cpp caches.cpp run_stats.cpp
  DEPS mimic_config mimic_deform mimic_core Eigen3::Eigen fmt::fmt)
