#pragma once
// Repairs an importer can make without changing the surface.
#include "firmware/geometry/mesh.hpp"

namespace mimic::geometry {

struct CleanReport {
  int welded = 0;            // vertices merged into an identical position
  int degenerate_faces = 0;  // faces dropped because they repeat a vertex after welding
  int unreferenced = 0;      // vertices dropped because no face uses them
};

// Merges vertices of bit-identical position (importers split them at normal or uv seams; a weld
// that would make an edge of more than two faces is a surface touching itself, and is undone),
// drops faces that then repeat a vertex, then drops vertices no face uses. Vertex order is kept
// (first occurrence), so a clean mesh comes back unchanged.
CleanReport clean_mesh(TriMesh& mesh);

}  // namespace mimic::geometry
