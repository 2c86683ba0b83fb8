#pragma once
// What the deformation method needs of a mesh, checked before a bake (and on the board before a
// cache is trusted): valid indices, no zero-area faces, manifold edges, one connected component.
#include <string>

#include "firmware/geometry/mesh.hpp"

namespace mimic::geometry {

struct MeshCheckOptions {
  // A face is zero-area when its area is below this fraction of the squared bbox diagonal.
  double min_relative_area = 1e-12;
  bool allow_several_components = false;
};

// Throws mimic::Error "where: problem" for the first problem found: an empty mesh, an index out
// of range, a face repeating a vertex or of zero area (naming the face), an edge shared by more
// than two faces (naming the edge), more than one connected component (giving their sizes), or a
// vertex used by no face.
void check_mesh(const TriMesh& mesh, const std::string& where,
                const MeshCheckOptions& options = {});

}  // namespace mimic::geometry
