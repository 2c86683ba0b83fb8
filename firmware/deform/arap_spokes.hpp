#pragma once
// The ARAP energy's edge weights on a rest mesh (Sorkine & Alexa 2007), shared by the bake (the
// arap solver's sections, solver_data.hpp) and the quality measures (quality.hpp).
//   rest  V #V by 3, F #F by 3
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

// The one-ring "spokes" of every vertex with clamped cotangent weights, in CSR form:
// the neighbours of vertex i are neighbor[offset[i] .. offset[i+1]) with weight[...] > 0.
// Raw cotangent weights are negative on obtuse pairs (9 % of armadillo's edges); with them the
// ARAP energy can go negative, so they are clamped to a small positive floor (1e-6 times the mean
// positive weight), which also keeps the graph connected for the reference solve.
struct ArapSpokes {
  Eigen::VectorXi offset;    // #V + 1
  Eigen::VectorXi neighbor;  // 2 #E (each undirected edge once from each end)
  Eigen::VectorXd weight;    // 2 #E, weight of the undirected edge
};
ArapSpokes arap_spokes(const geometry::TriMesh& rest);
// The same from the rest mesh's cotangent matrix (geometry::cotangent_matrix), when it is at hand.
ArapSpokes arap_spokes(const Eigen::SparseMatrix<double>& cotangent);

}  // namespace mimic::deform
