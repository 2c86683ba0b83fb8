# The deformation module (paper §3.1, §3.4), in three libraries by who runs them:
#   mimic_deform_runtime  what the board links: the cache loader, the solver's frame and its
#                         handle precomputation, X = W R (the loader and X = W R are
#                         mimic_deform_cache, which it links: the cache's fuzz target links that
#                         alone, without the solver's dense algebra)
#   mimic_deform_bake     the host's bake: eigenfields, isolines, the reduced space, the solvers'
#                         sections, the cache writer
#   mimic_deform_quality  the yardsticks (benchmarks, `mimic bench`, tests): the converged full
#                         ARAP reference, quality measures, scripted handles and poses
mimic_add_library(mimic_deform_cache
  SOURCES cache.cpp blend.cpp
  DEPS mimic_geometry_mesh mimic_core Eigen3::Eigen PkgConfig::XXHASH fmt::fmt Threads::Threads)
mimic_add_library(mimic_deform_runtime
  SOURCES dense_product.cpp solver.cpp
  DEPS mimic_deform_cache mimic_geometry mimic_core Eigen3::Eigen PkgConfig::XXHASH fmt::fmt
       Threads::Threads)
# X = W R runs every frame over every vertex: let the compiler vectorize it fully.
set_source_files_properties(blend.cpp PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
# The cache's private state holds members of file-local types, which GCC's -Wsubobject-linkage
# rejects inside a unity build's combined file: the loader is compiled on its own.
set_source_files_properties(cache.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

mimic_add_library(mimic_deform_bake
  SOURCES bake.cpp cache_writer.cpp eigenfields.cpp split_ldlt.cpp isolines.cpp reduced_space.cpp
          geodesic.cpp arap_spokes.cpp solver_data.cpp
  DEPS mimic_deform_runtime mimic_geometry mimic_core Eigen3::Eigen Spectra::Spectra
       PkgConfig::XXHASH fmt::fmt Threads::Threads)

mimic_add_library(mimic_deform_quality
  SOURCES quality.cpp arap_reference.cpp handles.cpp solver_quality.cpp
  DEPS mimic_deform_bake mimic_deform_runtime mimic_geometry mimic_core Eigen3::Eigen
       PkgConfig::XXHASH fmt::fmt Threads::Threads)
