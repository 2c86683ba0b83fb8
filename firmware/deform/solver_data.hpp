#pragma once
// What the runtime solvers need, precomputed at bake time and stored in the character cache, so
// that a handle set is factorized in milliseconds and no frame ever touches all vertices.
//
// Both solvers minimize, per output coordinate c, a quadratic in the reduced unknowns R (4T by 3):
//   E(R) = tr(R^T A0 R) - 2 tr(R^T K r) + h |Phi W R - C|^2
// where r (3k by 3) stacks k rotations (block j = R_j^T), Phi W (m by 4T) averages the W rows of
// each handle's vertices, C (m by 3) are the targets and h = w^2 / bbox_diagonal^2. The local step
// fits each rotation R_j to S_j = G_j^T R (3 by 3, block j of G^T R):
//   paper  A0 = (L W)^T (L W) / |delta|^2, K = (L W)^T D / |delta|^2 with D(v, 3j+a) =
//          W_delta(v, j) delta_v[a]: Eq. 8-9's Laplacian least squares, the rest Laplacian
//          coordinates delta = L V rotated by W_delta R_delta. A rotation j belongs to one
//          isovalue (the paper's isoline) and is fitted on the crossed triangles of its controls;
//          W_delta interpolates them to the vertices with the skin weights (Eq. 2-3's scheme).
//   arap   A0 = W^T Lpos W / E0, K = G / 2 / E0 with G_j = sum_{i in cluster j} sum_k w_ik
//          (W_i - W_k)^T e_ik^T: the ARAP energy (clamped cotangent weights) in the reduced
//          space with rotated edges sum_k w_ik (R_i + R_k) / 2 e_ik on the right; rotations live on
//          k geodesic rotation clusters (FAST, Jacobson et al. 2012), E0 = sum w |e|^2.
//
// Sections (f64, row-major): solver.<name>.A0 4T by 4T, solver.<name>.K 4T by 3k,
// solver.<name>.G 4T by 3k.
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "firmware/deform/cache_writer.hpp"
#include "firmware/deform/reduced_space.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct SolverData {
  RowMatrixXd A0;  // 4T by 4T, symmetric positive semi-definite
  RowMatrixXd K;   // 4T by 3k
  RowMatrixXd G;   // 4T by 3k
  int transform_count() const { return static_cast<int>(A0.rows() / 4); }
  int rotation_count() const { return static_cast<int>(K.cols() / 3); }
};

struct SolverDataOptions {
  int arap_clusters = 48;  // k rotation clusters of the arap solver
};

// Inputs: mesh  V #V by 3, F #F by 3; space  its reduced space (same mesh).
SolverData paper_solver_data(const geometry::TriMesh& mesh, const ReducedSpace& space);
SolverData arap_solver_data(const geometry::TriMesh& mesh, const ReducedSpace& space,
                            const SolverDataOptions& options = {});
// The same with the mesh's cotangent matrix (geometry::cotangent_matrix) already at hand.
SolverData paper_solver_data(const geometry::TriMesh& mesh, const ReducedSpace& space,
                             const Eigen::SparseMatrix<double>& cotangent);
SolverData arap_solver_data(const geometry::TriMesh& mesh, const ReducedSpace& space,
                            const Eigen::SparseMatrix<double>& cotangent,
                            const SolverDataOptions& options = {});

// The arap solver's k rotation clusters: geodesic Voronoi regions of k farthest-point samples,
// cluster  #V (0 .. k-1). Needs only the mesh, so the bake computes it beside the eigensolve.
// Throws mimic::Error for a mesh of more than one component.
Eigen::VectorXi arap_rotation_clusters(const geometry::TriMesh& mesh, int count);
SolverData arap_solver_data(const geometry::TriMesh& mesh, const ReducedSpace& space,
                            const Eigen::SparseMatrix<double>& cotangent,
                            const Eigen::VectorXi& clusters);

// Adds both solvers' sections to `writer` (called by the bake).
void add_solver_sections(const geometry::TriMesh& mesh, const ReducedSpace& space,
                         CacheWriter& writer, const SolverDataOptions& options = {});
//   cotangent  geometry::cotangent_matrix(mesh); clusters  arap_rotation_clusters(mesh, k)
void add_solver_sections(const geometry::TriMesh& mesh, const ReducedSpace& space,
                         const Eigen::SparseMatrix<double>& cotangent,
                         const Eigen::VectorXi& clusters, CacheWriter& writer);

}  // namespace mimic::deform
