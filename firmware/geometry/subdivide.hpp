#pragma once
// Loop subdivision (Loop 1987): every triangle split in four, new edge points at 3/8, 3/8, 1/8,
// 1/8 of the edge's and the opposite vertices, old vertices smoothed with Warren's beta
// (3/16 for valence 3, else 3/(8n)); boundary edges and vertices use the 1/2 and 1/8-3/4-1/8
// curve rules. One step turns #V vertices and #E edges into #V + #E vertices and 4 #F faces.
#include "firmware/geometry/mesh.hpp"

namespace mimic::geometry {

// Input: a manifold mesh (check_mesh). Output: the once-subdivided mesh; the first #V vertices are
// the smoothed old ones, then one per edge in order of first appearance.
TriMesh loop_subdivide(const TriMesh& mesh);

}  // namespace mimic::geometry
