# The deformation module (paper §3.1, §3.4): bake, cache, blend, solvers. Sources are globbed so the
# bake and the solver work can grow side by side; host-only sources (none yet) would be listed apart.
file(GLOB deform_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(deform_sources)
mimic_add_library(mimic_deform
  SOURCES ${deform_sources}
  DEPS mimic_geometry mimic_core Eigen3::Eigen Spectra::Spectra PkgConfig::XXHASH)
endif()
