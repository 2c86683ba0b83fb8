#pragma once
// Host-side mesh import through assimp (library mimic_import; not built for the board):
// OBJ, PLY, OFF, STL, glTF/GLB, FBX and whatever else assimp reads.
#include <filesystem>

#include "firmware/geometry/mesh_check.hpp"
#include "firmware/geometry/mesh_clean.hpp"

namespace mimic::geometry {

struct ImportResult {
  TriMesh mesh;
  CleanReport clean;  // what the import repaired
};

// Reads every triangle of every mesh in the file (node transforms applied), welds the vertices
// assimp split at normal/uv seams, drops faces that collapse and unused vertices, then check_mesh.
// Throws mimic::Error naming the file and the problem: unreadable, no triangles, or what
// check_mesh refuses (non-manifold edge, zero-area face, several components).
ImportResult import_mesh(const std::filesystem::path& path, const MeshCheckOptions& options = {});

}  // namespace mimic::geometry
