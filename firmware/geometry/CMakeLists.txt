mimic_add_library(mimic_geometry
  SOURCES laplacian.cpp adjacency.cpp mesh_check.cpp mesh_clean.cpp mesh_io.cpp subdivide.cpp
  DEPS mimic_core Eigen3::Eigen fmt::fmt)

# Host-only: reading OBJ/PLY/OFF/STL/glTF/FBX through assimp (the board reads the cache only).
if(MIMIC_HOST_TOOLS)
  mimic_add_library(mimic_import
    SOURCES import.cpp import_limits.cpp
    DEPS mimic_geometry assimp::assimp)
endif()
