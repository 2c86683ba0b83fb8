// Properties of the cotangent Laplacian and the lumped mass beyond tests/core/laplacian_test.cpp.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include "firmware/geometry/laplacian.hpp"
#include "tests/geometry/test_meshes.hpp"

using mimic::geometry::TriMesh;

TEST(LaplacianProperties, SymmetricZeroRowSumsAndNegativeDiagonalOnASphere) {
  const TriMesh m = mimic::test::icosphere(3);
  const auto L = mimic::geometry::cotangent_matrix(m);
  const Eigen::SparseMatrix<double> Lt = L.transpose();
  EXPECT_LT((L - Lt).norm(), 1e-12);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(m.vertex_count());
  EXPECT_LT((L * ones).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(L.diagonal().maxCoeff(), 0.0);
  // Delaunay sphere: every off-diagonal weight is positive.
  for (int k = 0; k < L.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it)
      if (it.row() != it.col()) {
        EXPECT_GT(it.value(), 0.0);
      }
}

TEST(LaplacianProperties, MassSumsToAreaAndLaplacianOfXIsTheMeanCurvatureNormal) {
  const TriMesh m = mimic::test::icosphere(4);
  const auto L = mimic::geometry::cotangent_matrix(m);
  const auto M = mimic::geometry::mass_matrix(m);
  const double area = Eigen::VectorXd(M.diagonal()).sum();
  EXPECT_NEAR(area, 4.0 * 3.14159265358979, 0.02 * area);
  EXPECT_NEAR(area, mimic::geometry::face_areas(m).sum(), 1e-9);
  // M^-1 L x = -2 H n = -2 x on the unit sphere (libigl sign convention: L negative).
  const Eigen::MatrixXd HN = M.diagonal().cwiseInverse().asDiagonal() * (L * m.V);
  const Eigen::MatrixXd expected = -2.0 * m.V;
  // Barycentric mass is exact only on average: irregular (valence 5) vertices are off by more.
  EXPECT_LT((HN - expected).rowwise().norm().mean(), 0.05);
  EXPECT_LT((HN - expected).rowwise().norm().maxCoeff(), 0.4);
}

TEST(LaplacianProperties, ScaleBehaviour) {
  // Cotangent weights are scale invariant; the mass scales with the square.
  TriMesh m = mimic::test::standing_torus(16, 8);
  const double d1 = mimic::geometry::bbox_diagonal(m.V);
  const auto L1 = mimic::geometry::cotangent_matrix(m);
  const auto M1 = mimic::geometry::mass_matrix(m);
  m.V *= 3.0;
  const auto L3 = mimic::geometry::cotangent_matrix(m);
  const auto M3 = mimic::geometry::mass_matrix(m);
  EXPECT_LT((L1 - L3).norm(), 1e-10);
  EXPECT_LT((9.0 * M1 - M3).norm(), 1e-10);
  EXPECT_NEAR(mimic::geometry::bbox_diagonal(m.V), 3.0 * d1, 1e-12);
  EXPECT_GT(d1, 3.0);
}

TEST(LaplacianProperties, MatchesTheTripletAssemblyOfTheCotangentWeights) {
  // The fast assembly against the textbook one: 4 triplets per half-edge, duplicates summed.
  for (const TriMesh& m : {mimic::test::standing_torus(12, 7), mimic::test::icosphere(2)}) {
    const Eigen::MatrixX3d C = mimic::geometry::cotangent_weights(m);
    std::vector<Eigen::Triplet<double>> t;
    for (int f = 0; f < m.face_count(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int i = m.F(f, (k + 1) % 3), j = m.F(f, (k + 2) % 3);
        t.emplace_back(i, j, C(f, k));
        t.emplace_back(j, i, C(f, k));
        t.emplace_back(i, i, -C(f, k));
        t.emplace_back(j, j, -C(f, k));
      }
    Eigen::SparseMatrix<double> expected(m.vertex_count(), m.vertex_count());
    expected.setFromTriplets(t.begin(), t.end());
    const auto L = mimic::geometry::cotangent_matrix(m);
    EXPECT_EQ(L.nonZeros(), expected.nonZeros());
    EXPECT_LT((L - expected).norm(), 1e-12 * expected.norm());
    EXPECT_TRUE(L.isCompressed());
  }
}
