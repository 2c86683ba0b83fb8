// The solvers' frame kernels: the three-column dense product (dense_product.hpp) against Eigen's,
// and the warm-started rotation fit (solver_rotation.hpp) against the exact SVD fit.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "firmware/core/error.hpp"
#include "firmware/deform/dense_product.hpp"
#include "firmware/deform/solver_rotation.hpp"

namespace mimic::deform {
namespace {

TEST(DenseProduct, MatchesEigenAtEverySizeRemainder) {
  // Odd and even row counts, column counts below, at and past the 8-lane width.
  for (const int rows : {1, 2, 3, 7, 16, 145}) {
    for (const int cols : {1, 5, 8, 9, 17, 144, 243}) {
      const RowMatrixXfD A = RowMatrixXfD::Random(rows, cols);
      const MatrixX3fD b = MatrixX3fD::Random(cols, 3);
      MatrixX3fD out;
      multiply_three_columns(A, b, out);
      const MatrixX3fD expected = (A.cast<double>() * b.cast<double>()).cast<float>();
      ASSERT_EQ(out.rows(), rows);
      EXPECT_LT((out - expected).cwiseAbs().maxCoeff(), 1e-5f * static_cast<float>(cols))
          << rows << " by " << cols;
    }
  }
}

TEST(DenseProduct, RefusesMismatchedShapes) {
  const RowMatrixXfD A = RowMatrixXfD::Zero(4, 6);
  const MatrixX3fD b = MatrixX3fD::Zero(5, 3);
  MatrixX3fD out;
  EXPECT_THROW(multiply_three_columns(A, b, out), Error);
}

TEST(RotationFit, WarmStartedIterationReachesThePolarRotation) {
  // Covariances of a rotation times a stretch (what a local step sees), started from the identity
  // and from a nearby rotation: the iteration lands on the SVD's rotation.
  std::srand(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Quaterniond truth = Eigen::Quaterniond::UnitRandom();
    const Eigen::Vector3d stretch =
        Eigen::Vector3d::Constant(1.0) + 0.3 * Eigen::Vector3d::Random().cwiseAbs();
    const Eigen::Matrix3d A = truth.toRotationMatrix() * stretch.asDiagonal();
    const Eigen::Matrix3d exact = fit_rotation(A);
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    refine_rotation(A, q, 50);
    EXPECT_LT((q.toRotationMatrix() - exact).norm(), 1e-8) << "from the identity, trial " << trial;
    Eigen::Quaterniond near =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX())) * truth;
    refine_rotation(A, near, 8);  // linear convergence: about a third of the error per step here
    EXPECT_LT((near.toRotationMatrix() - exact).norm(), 5e-4) << "warm start, trial " << trial;
  }
}

}  // namespace
}  // namespace mimic::deform
