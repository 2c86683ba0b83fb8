// The solvers' precomputation (firmware/deform/solver_data.hpp), assembled from W's structure,
// against the same matrices formed with generic sparse products of W, L and the covariance maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <Eigen/SparseCore>

#include "firmware/core/index.hpp"
#include "firmware/deform/bake.hpp"
#include "firmware/deform/geodesic.hpp"
#include "firmware/deform/handles.hpp"
#include "firmware/deform/quality.hpp"
#include "firmware/deform/solver_data.hpp"
#include "firmware/geometry/laplacian.hpp"
#include "tests/solve/test_meshes.hpp"

namespace mimic::deform {
namespace {

using Sparse = Eigen::SparseMatrix<double>;
using Triplets = std::vector<Eigen::Triplet<double>>;

void add_edge(Triplets& B, const geometry::TriMesh& mesh, int i, int j, int g, double w) {
  for (int a = 0; a < 3; ++a) {
    const double e = w * (mesh.V(i, a) - mesh.V(j, a));
    B.emplace_back(i, 3 * g + a, e);
    B.emplace_back(j, 3 * g + a, -e);
  }
}

Sparse from(Triplets& t, Eigen::Index rows, Eigen::Index cols) {
  Sparse S(rows, cols);
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

double relative_error(const RowMatrixXd& a, const RowMatrixXd& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

class SolverData_ : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = testing::elongated_sphere(3);
    space_ = build_reduced_space(mesh_, ReducedSpaceOptions{});
    W_ = blend_matrix(mesh_, space_);
  }
  geometry::TriMesh mesh_;
  ReducedSpace space_;
  Sparse W_;
};

TEST_F(SolverData_, PaperMatricesMatchTheSparseProducts) {
  const SolverData d = paper_solver_data(mesh_, space_);
  const int nv = mesh_.vertex_count(), n_iso = space_.isoline_count();
  const int groups = space_.field_count() * n_iso;
  auto group_of = [&](int c) {
    return space_.controls[static_cast<std::size_t>(c)].field * n_iso +
           space_.controls[static_cast<std::size_t>(c)].isovalue;
  };
  const Sparse L = geometry::cotangent_matrix(mesh_);
  const Sparse LW = L * W_;
  const Eigen::MatrixX3d delta = L * mesh_.V;
  const double scale = 1.0 / delta.squaredNorm();
  Triplets D, B;
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < space_.slots(); ++k) {
      const double w = space_.skin_weight(v, k);
      if (w == 0.0) continue;
      for (int a = 0; a < 3; ++a)
        D.emplace_back(v, 3 * group_of(space_.skin_index(v, k)) + a, w * delta(v, a));
    }
  for (int c = 0; c < space_.crossed_count(); ++c) {
    std::vector<int> seen;
    for (const std::int32_t control : csr_row(space_.crossed_offsets, space_.crossed_controls, c)) {
      const int g = group_of(control);
      if (std::find(seen.begin(), seen.end(), g) != seen.end()) continue;
      seen.push_back(g);
      const int f = space_.crossed(c);
      for (int e = 0; e < 3; ++e)
        add_edge(B, mesh_, mesh_.F(f, e), mesh_.F(f, (e + 1) % 3), g, 1.0);
    }
  }
  const RowMatrixXd A0 = RowMatrixXd(Sparse(LW.transpose() * LW)) * scale;
  const RowMatrixXd K = RowMatrixXd(Sparse(LW.transpose() * from(D, nv, 3 * groups))) * scale;
  const RowMatrixXd G = RowMatrixXd(Sparse(W_.transpose() * from(B, nv, 3 * groups)));
  ASSERT_EQ(d.A0.rows(), A0.rows());
  ASSERT_EQ(d.K.cols(), K.cols());
  EXPECT_LT(relative_error(d.A0, A0), 1e-12);
  EXPECT_LT(relative_error(d.K, K), 1e-12);
  EXPECT_LT(relative_error(d.G, G), 1e-12);
}

TEST_F(SolverData_, ArapMatricesMatchTheSparseProducts) {
  SolverDataOptions options;
  options.arap_clusters = 12;
  const SolverData d = arap_solver_data(mesh_, space_, options);
  const int nv = mesh_.vertex_count();
  const Eigen::VectorXi cluster = geodesic_voronoi(mesh_, farthest_point_samples(mesh_, 12));
  const ArapSpokes s = arap_spokes(mesh_);
  Triplets Lt, B;
  double rest_energy = 0.0;
  for (int i = 0; i < nv; ++i) {
    double diag = 0.0;
    for (int q = s.offset(i); q < s.offset(i + 1); ++q) {
      const int j = s.neighbor(q);
      Lt.emplace_back(i, j, -s.weight(q));
      diag += s.weight(q);
      add_edge(B, mesh_, i, j, cluster(i), s.weight(q));
      rest_energy += 0.5 * s.weight(q) * (mesh_.V.row(i) - mesh_.V.row(j)).squaredNorm();
    }
    Lt.emplace_back(i, i, diag);
  }
  const Sparse Lpos = from(Lt, nv, nv);
  const RowMatrixXd A0 = RowMatrixXd(Sparse(W_.transpose() * Sparse(Lpos * W_))) / rest_energy;
  const RowMatrixXd G = RowMatrixXd(Sparse(W_.transpose() * from(B, nv, 3 * 12)));
  ASSERT_EQ(d.A0.rows(), A0.rows());
  ASSERT_EQ(d.G.cols(), 36);
  EXPECT_LT(relative_error(d.A0, A0), 1e-12);
  EXPECT_LT(relative_error(d.G, G), 1e-12);
  EXPECT_LT(relative_error(d.K, G * (0.5 / rest_energy)), 1e-12);
  // A0 is the ARAP Laplacian's quadratic form in the reduced space: symmetric, and zero on a
  // common translation of all transforms (the rows of W sum to one, up to the float weights).
  EXPECT_LT(relative_error(d.A0.transpose(), d.A0), 1e-12);
  Eigen::VectorXd shift = Eigen::VectorXd::Zero(d.A0.rows());
  for (Eigen::Index t = 0; t < d.A0.rows() / 4; ++t) shift(4 * t + 3) = 1.0;
  EXPECT_LT((d.A0 * shift).norm(), 1e-6 * d.A0.norm());
}

}  // namespace
}  // namespace mimic::deform
