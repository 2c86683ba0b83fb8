// The two-thread LDLT solve of the eigensolve (split_ldlt.hpp) against Eigen's own solve, on
// factors whose elimination trees split well (a sphere), not at all (a path) or are forests.
#include "firmware/deform/split_ldlt.hpp"

#include <gtest/gtest.h>

#include "firmware/geometry/laplacian.hpp"
#include "tests/geometry/test_meshes.hpp"

namespace mimic::deform {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

void expect_same_solve(const SparseMatrix& S, const char* what) {
  const SplitLdltSolve::Ldlt ldlt(S);
  ASSERT_EQ(ldlt.info(), Eigen::Success) << what;
  const SplitLdltSolve split(ldlt);
  const Eigen::Index n = S.rows();
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
    Eigen::VectorXd x(n);
    split.solve(b.data(), x.data());
    const Eigen::VectorXd expected = ldlt.solve(b);
    EXPECT_LT((x - expected).norm(), 1e-12 * expected.norm()) << what;
    EXPECT_LT((S * x - b).norm(), 1e-9 * b.norm()) << what;
    // The same right-hand side gives the same bits (the cut and the orders are fixed).
    Eigen::VectorXd again(n);
    split.solve(b.data(), again.data());
    EXPECT_EQ(x, again) << what;
  }
}

SparseMatrix shifted_laplacian(const geometry::TriMesh& mesh) {
  const SparseMatrix L = geometry::cotangent_matrix(mesh);
  const SparseMatrix M = geometry::mass_matrix(mesh);
  return SparseMatrix(-L + 1e-2 * M);
}

TEST(SplitLdlt, MatchesEigenOnAMeshAndSplitsItsTree) {
  const SparseMatrix S = shifted_laplacian(test::icosphere(4));  // 2562 vertices
  expect_same_solve(S, "icosphere");
  const SplitLdltSolve::Ldlt ldlt(S);
  const SplitLdltSolve split(ldlt);
  EXPECT_LT(split.serial_share(), 0.2);
  EXPECT_LT(split.larger_group_share(), 0.6);
  EXPECT_GT(split.larger_group_share(), 0.3);
}

TEST(SplitLdlt, MatchesEigenOnTreesThatDoNotSplit) {
  // A path: its elimination tree can be one chain (no two independent subtrees).
  const int n = 200;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.5);
    if (i + 1 < n) {
      t.emplace_back(i, i + 1, -1.0);
      t.emplace_back(i + 1, i, -1.0);
    }
  }
  SparseMatrix path(n, n);
  path.setFromTriplets(t.begin(), t.end());
  expect_same_solve(path, "path");
  // A diagonal matrix: a forest of single nodes.
  SparseMatrix diagonal(n, n);
  for (int i = 0; i < n; ++i) diagonal.insert(i, i) = 1.0 + i;
  expect_same_solve(diagonal, "diagonal");
  // A star (every unknown coupled to the last): the elimination tree is one root with n - 1
  // leaves, cut at once into two balanced bins.
  std::vector<Eigen::Triplet<double>> star_entries;
  const int m = 3000;
  for (int i = 0; i < m; ++i) {
    star_entries.emplace_back(i, i, i + 1 < m ? 2.0 : 2.0 * m);
    if (i + 1 < m) {
      star_entries.emplace_back(i, m - 1, -1.0);
      star_entries.emplace_back(m - 1, i, -1.0);
    }
  }
  SparseMatrix star(m, m);
  star.setFromTriplets(star_entries.begin(), star_entries.end());
  expect_same_solve(star, "star");
  const SplitLdltSolve::Ldlt star_ldlt(star);
  const SplitLdltSolve star_split(star_ldlt);
  EXPECT_LT(star_split.larger_group_share(), 0.55);  // the 2999 leaves share the two threads
  // One unknown.
  SparseMatrix one(1, 1);
  one.insert(0, 0) = 4.0;
  expect_same_solve(one, "1 by 1");
}

}  // namespace
}  // namespace mimic::deform
