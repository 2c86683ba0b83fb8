# mimic_app: the daemon's logic apart from any device (the buttons, ...); tested directly.
mimic_add_library(mimic_app
  SOURCES buttons.cpp
  DEPS mimic_config mimic_core fmt::fmt)
