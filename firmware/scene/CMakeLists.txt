# mimic_scene: the one set-up from a character config to the renderer's inputs, and the
# allocation-free frame (skeleton -> transforms) that mimicd, `mimic render` and the tests run.
mimic_add_library(mimic_scene
  SOURCES scene.cpp
  DEPS mimic_motion mimic_config mimic_deform_runtime mimic_render mimic_geometry mimic_core
       Eigen3::Eigen fmt::fmt)
