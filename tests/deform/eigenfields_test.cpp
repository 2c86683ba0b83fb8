#include "firmware/deform/eigenfields.hpp"

#include <gtest/gtest.h>

#include "firmware/core/error.hpp"
#include "firmware/geometry/laplacian.hpp"
#include "tests/geometry/test_meshes.hpp"

namespace {

struct Problem {
  mimic::geometry::SparseMatrix L, M;
  mimic::deform::Eigenfields fields;
};

Problem solve(const mimic::geometry::TriMesh& m, int count) {
  Problem p;
  p.L = mimic::geometry::cotangent_matrix(m);
  p.M = mimic::geometry::mass_matrix(m);
  p.fields = mimic::deform::eigenfields(p.L, p.M, count);
  return p;
}

}  // namespace

TEST(Eigenfields, ResidualsAreSmallAndVectorsMOrthonormal) {
  const Problem p = solve(mimic::test::standing_torus(48, 16), 8);
  const auto& E = p.fields.E;
  ASSERT_EQ(E.cols(), 8);
  for (int i = 0; i < 8; ++i) {
    const Eigen::VectorXd r = -(p.L * E.col(i)) - p.fields.eigenvalues(i) * (p.M * E.col(i));
    EXPECT_LT(r.norm(), 1e-7 * (p.M * E.col(i)).norm() * std::max(1.0, p.fields.eigenvalues(i)))
        << i;
  }
  const Eigen::MatrixXd G = E.transpose() * (p.M * E);
  EXPECT_LT((G - Eigen::MatrixXd::Identity(8, 8)).cwiseAbs().maxCoeff(), 1e-8);
  // The constant eigenvector is dropped: each kept field is M-orthogonal to the constant.
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(E.rows());
  EXPECT_LT((E.transpose() * (p.M * ones)).cwiseAbs().maxCoeff(), 1e-8);
  for (int i = 1; i < 8; ++i)
    EXPECT_LE(p.fields.eigenvalues(i - 1), p.fields.eigenvalues(i) + 1e-12);
  EXPECT_GT(p.fields.eigenvalues(0), 1e-3);
}

TEST(Eigenfields, SphereSpectrumIsLTimesLPlusOne) {
  // Unit sphere: eigenvalues l (l + 1) with multiplicity 2l + 1: 2 (x3), then 6 (x5).
  const Problem p = solve(mimic::test::icosphere(3), 8);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.fields.eigenvalues(i), 2.0, 0.03) << i;
  for (int i = 3; i < 8; ++i) EXPECT_NEAR(p.fields.eigenvalues(i), 6.0, 0.1) << i;
}

TEST(Eigenfields, SignConventionMakesBakesReproducible) {
  const auto mesh = mimic::test::standing_torus(40, 12);
  const Problem a = solve(mesh, 6);
  const Problem b = solve(mesh, 6);
  EXPECT_EQ(a.fields.E, b.fields.E);  // bit for bit
  for (int i = 0; i < 6; ++i) {
    // The first entry within round-off of the largest magnitude is positive (a symmetric shape
    // has mirrored entries of equal magnitude and opposite sign).
    const double top = a.fields.E.col(i).cwiseAbs().maxCoeff();
    Eigen::Index r = 0;
    while (std::abs(a.fields.E(r, i)) < top * (1.0 - 1e-8)) ++r;
    EXPECT_GT(a.fields.E(r, i), 0.0) << i;
  }
}

TEST(Eigenfields, RefusesMoreFieldsThanTheMeshCanHold) {
  const auto m = mimic::test::tetrahedron();
  EXPECT_THROW(solve(m, 8), mimic::Error);
  EXPECT_THROW(solve(m, 0), mimic::Error);
}

TEST(Eigenfields, ASymbolicAnalysisMadeBeforehandGivesTheSameBits) {
  // The bake analyses L's pattern beside the Laplacian's values (EigenfieldsSymbolic): the fields
  // must not depend on whether it did.
  const mimic::geometry::TriMesh m = mimic::test::standing_torus(40, 14);
  const Problem p = solve(m, 8);
  mimic::deform::EigenfieldsSymbolic symbolic(mimic::geometry::laplacian_pattern(m));
  const mimic::deform::Eigenfields again = mimic::deform::eigenfields(p.L, p.M, 8, &symbolic);
  EXPECT_EQ(again.E, p.fields.E);
  EXPECT_EQ(again.eigenvalues, p.fields.eigenvalues);

  // An analysis of another size, or a mass matrix that is not diagonal, is refused.
  mimic::deform::EigenfieldsSymbolic other(
      mimic::geometry::laplacian_pattern(mimic::test::icosphere(1)));
  EXPECT_THROW(mimic::deform::eigenfields(p.L, p.M, 8, &other), mimic::Error);
  mimic::geometry::SparseMatrix M = p.M;
  M.coeffRef(0, 1) = 0.5;
  EXPECT_THROW(mimic::deform::eigenfields(p.L, M, 8), mimic::Error);
}
