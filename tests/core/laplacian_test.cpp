#include "firmware/geometry/laplacian.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>

using mimic::geometry::TriMesh;

namespace {
// A regular tetrahedron's surface: closed, every cotangent weight equals cot(60)/2.
TriMesh tetrahedron() {
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  m.F.resize(4, 3);
  m.F << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;
  return m;
}
}  // namespace

TEST(Laplacian, SymmetricRowsSumToZeroNegativeSemidefinite) {
  const TriMesh m = tetrahedron();
  const Eigen::MatrixXd L = Eigen::MatrixXd(mimic::geometry::cotangent_matrix(m));
  EXPECT_LT((L - L.transpose()).norm(), 1e-12);
  EXPECT_LT(L.rowwise().sum().norm(), 1e-12);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(L).eigenvalues();
  EXPECT_LT(ev.maxCoeff(), 1e-12);
  // Each edge is shared by two faces with a 60 degree opposite angle: 2 * cot(60)/2.
  EXPECT_NEAR(L(0, 1), 1.0 / std::sqrt(3.0), 1e-12);
}

TEST(Laplacian, LinearFunctionsAreHarmonicInsideAFlatPatch) {
  // A 3x3 grid of vertices in the plane; the centre vertex has a full one-ring.
  TriMesh m;
  m.V.resize(9, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) m.V.row(y * 3 + x) << x, y * 1.3, 0;
  m.F.resize(8, 3);
  int f = 0;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      const int a = y * 3 + x;
      m.F.row(f++) << a, a + 1, a + 4;
      m.F.row(f++) << a, a + 4, a + 3;
    }
  const auto L = mimic::geometry::cotangent_matrix(m);
  const Eigen::VectorXd fx = m.V.col(0) * 2.0 + m.V.col(1) * -0.5;
  EXPECT_NEAR((L * fx)(4), 0.0, 1e-12);
  const auto M = mimic::geometry::mass_matrix(m);
  EXPECT_NEAR(Eigen::VectorXd(M.diagonal()).sum(), 2.0 * 2.6, 1e-12);
}

TEST(Laplacian, PatternIsTheCotangentMatrixStructure) {
  // laplacian_pattern gives the fill-reducing ordering its structure before any weight exists:
  // the very index arrays of cotangent_matrix, values zero.
  TriMesh m = tetrahedron();
  const auto L = mimic::geometry::cotangent_matrix(m);
  const auto P = mimic::geometry::laplacian_pattern(m);
  ASSERT_EQ(P.nonZeros(), L.nonZeros());
  ASSERT_TRUE(P.isCompressed());
  for (Eigen::Index j = 0; j <= L.outerSize(); ++j)
    EXPECT_EQ(P.outerIndexPtr()[j], L.outerIndexPtr()[j]);
  for (Eigen::Index k = 0; k < L.nonZeros(); ++k) {
    EXPECT_EQ(P.innerIndexPtr()[k], L.innerIndexPtr()[k]);
    EXPECT_EQ(P.valuePtr()[k], 0.0);
  }
}
