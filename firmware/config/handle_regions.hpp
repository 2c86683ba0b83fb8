#pragma once
// Handle regions of a character made concrete on its mesh: each [[handle]] becomes the set of
// vertices the deformation solver constrains (deform::Handle), and its rest centroid.
//
//   mesh       V #V by 3, F #F by 3 (the character's rest mesh)
//   regions    per handle of character.handles, its vertex indices, ascending
//   centroids  #handles by 3 rest centroids of those sets (model units)
#include <vector>

#include <Eigen/Core>

#include "firmware/config/config.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::config {

using Region = std::vector<int>;

// Geodesic extrema of the mesh (as Plagemann et al. 2010 and Skeltrack find body extremities):
// starting from the vertex nearest the centroid, repeatedly the vertex farthest, along mesh
// edges, from that middle and from every extremity found so far. Stops at `count`, or when the
// farthest is nearer than 15 % of the bbox diagonal. Farthest first; deterministic.
std::vector<int> geodesic_extrema(const geometry::TriMesh& mesh, int count);

// Resolves every handle of `character` on `mesh`. Problems (an empty region, a vertex file that
// cannot be read or names vertices out of range, an automatic handle with no extremity, regions
// that overlap) go to `diag` at the handle's file:line:column; their regions may be empty.
std::vector<Region> resolve_handle_regions(const Character& character,
                                           const geometry::TriMesh& mesh, Diagnostics& diag);

// The throwing form (daemon, tools): mimic::Error holding every diagnostic.
std::vector<Region> resolve_handle_regions(const Character& character,
                                           const geometry::TriMesh& mesh);

// Rest centroids of the regions: #regions by 3 (an empty region gives 0).
Eigen::Matrix<double, Eigen::Dynamic, 3> region_centroids(const geometry::TriMesh& mesh,
                                                          const std::vector<Region>& regions);

}  // namespace mimic::config
