mimic_add_library(mimic_geometry
  SOURCES laplacian.cpp
  DEPS mimic_core Eigen3::Eigen)
