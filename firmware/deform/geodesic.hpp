#pragma once
// Geodesic distances on a mesh's edge graph (Dijkstra), for the arap solver's rotation clusters
// (the bake, solver_data.hpp) and the benchmarks' automatic handles (handles.hpp).
//   mesh  V #V by 3, F #F by 3
#include <vector>

#include <Eigen/Core>

#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

// `count` geodesic farthest-point samples (vertex indices; edge-graph Dijkstra), the first the
// vertex farthest (straight-line) from the centroid: an extremity. Deterministic.
std::vector<int> farthest_point_samples(const geometry::TriMesh& mesh, int count);

// The geodesic Voronoi regions of `seeds` on the edge graph: region  #V, index into seeds
// (-1 for vertices in components without a seed).
Eigen::VectorXi geodesic_voronoi(const geometry::TriMesh& mesh, const std::vector<int>& seeds);

// For each seed, the vertices within `radius` (model units) of it along the edge graph,
// ascending.
std::vector<std::vector<int>> geodesic_balls(const geometry::TriMesh& mesh,
                                             const std::vector<int>& seeds, double radius);

}  // namespace mimic::deform
