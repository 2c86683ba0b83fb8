#pragma once
// Quality measures of a deformation against its rest pose, the yardsticks of the solvers (issue 2):
// the as-rigid-as-possible energy (Sorkine & Alexa 2007) with cotangent weights clamped to be
// positive, handle residuals, distances to a reference pose, and local fold-overs.
//
// Shapes:
//   rest  the rest mesh, V #V by 3, F #F by 3
//   X     #V by 3 deformed vertex positions (same connectivity as rest)
#include <span>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "firmware/deform/arap_spokes.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

// The one-ring covariance of vertex i: sum_j w_ij (x'_i - x'_j) (x_i - x_j)^T, whose polar
// rotation is vertex i's best-fit rotation (the ARAP local step).
Eigen::Matrix3d one_ring_covariance(const geometry::TriMesh& rest, const ArapSpokes& spokes,
                                    const geometry::Vertices& X, int i);

// Best-fit rotations per vertex: R_i = argmin sum_j w_ij |x'_i - x'_j - R (x_i - x_j)|^2, the
// rotations of the one-rings. Output R: #V 3x3 matrices, stacked 3 #V by 3.
Eigen::MatrixX3d best_fit_rotations(const geometry::TriMesh& rest, const ArapSpokes& spokes,
                                    const geometry::Vertices& X);

// E(X) = sum_i min_R sum_j w_ij |(x'_i - x'_j) - R (x_i - x_j)|^2 with the clamped weights
// (0 for any rigid motion of the rest pose).
double arap_energy(const geometry::TriMesh& rest, const ArapSpokes& spokes,
                   const geometry::Vertices& X);

// Centroids of the handles' vertex sets in X: m by 3.
Eigen::Matrix<double, Eigen::Dynamic, 3> handle_centroids(const geometry::Vertices& X,
                                                          std::span<const Handle> handles);

// max over handles of |centroid_h(X) - target_h| / bbox diagonal of the rest pose.
double handle_residual(const geometry::TriMesh& rest, const geometry::Vertices& X,
                       std::span<const Handle> handles,
                       const Eigen::Matrix<double, Eigen::Dynamic, 3>& targets);

// sqrt(mean_i |X_i - Y_i|^2) / bbox diagonal of the rest pose.
double rms_to(const geometry::TriMesh& rest, const geometry::Vertices& X,
              const geometry::Vertices& Y);

// Fraction of triangles folded over locally: the deformed normal is more than 90 degrees from the
// rest normal turned by the best-fit rotation of the union of its three vertices' one-rings.
// (Comparing normals with another solver's result is no measure: two ARAP runs disagree on
// hundreds of triangles in twisting forearms; a fold against the triangle's own rotation is.)
double folded_fraction(const geometry::TriMesh& rest, const ArapSpokes& spokes,
                       const geometry::Vertices& X);

}  // namespace mimic::deform
