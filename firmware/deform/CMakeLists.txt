# The deformation module (paper §3.1, §3.4), in two libraries so that dependencies point one way:
#   mimic_deform_base  the reduced space and its cache: eigenfields, isolines, two-level
#                      interpolation, the cache file, X = W R (what the board needs to load and blend)
#   mimic_deform       the solvers and the bake (which calls the solvers' precomputation); globbed so
#                      the bake and the solver work grow side by side.
set(base_sources blend.cpp cache.cpp eigenfields.cpp isolines.cpp reduced_space.cpp split_ldlt.cpp)
mimic_add_library(mimic_deform_base
  SOURCES ${base_sources}
  DEPS mimic_geometry mimic_core Eigen3::Eigen Spectra::Spectra PkgConfig::XXHASH fmt::fmt Threads::Threads)
# X = W R runs every frame over every vertex: let the compiler vectorize it fully.
set_source_files_properties(blend.cpp PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")

file(GLOB deform_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(TRANSFORM base_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM deform_sources ${base_sources})
mimic_add_library(mimic_deform
  SOURCES ${deform_sources}
  DEPS mimic_deform_base mimic_geometry mimic_core Eigen3::Eigen PkgConfig::XXHASH fmt::fmt)
