# mimic_geometry_mesh: the triangle mesh, OFF reading, checks and repair, adjacency; what the
# importer and the cache loader need (their fuzz targets link it without the Laplacian's sparse
# algebra). mimic_geometry adds the cotangent Laplacian, the mass matrix and subdivision.
mimic_add_library(mimic_geometry_mesh
  SOURCES adjacency.cpp mesh_check.cpp mesh_clean.cpp mesh_io.cpp
  DEPS mimic_core Eigen3::Eigen fmt::fmt)
mimic_add_library(mimic_geometry
  SOURCES laplacian.cpp subdivide.cpp
  DEPS mimic_geometry_mesh mimic_core Eigen3::Eigen fmt::fmt)

# Host-only: reading OBJ/PLY/OFF/STL/glTF/FBX through assimp (the board reads the cache only).
if(MIMIC_HOST_TOOLS)
  mimic_add_library(mimic_import
    SOURCES import.cpp import_limits.cpp
    DEPS mimic_geometry_mesh assimp::assimp)
endif()
