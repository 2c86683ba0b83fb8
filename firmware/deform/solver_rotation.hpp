#pragma once
// Rotation fitting for the local steps of ARAP-like solvers: given A = sum_k w_k e'_k e_k^T
// (deformed times rest edge vectors), the rotation R maximizing tr(R^T A), i.e. the rotational
// part of A's polar decomposition.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace mimic::deform {

// Exact, through the SVD A = U S V^T: R = U diag(1, 1, det(U V^T)) V^T (never a reflection).
inline Eigen::Matrix3d fit_rotation(const Eigen::Matrix3d& A) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0.0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

// Warm-started iteration of Mueller et al. 2016 ("A robust method to extract the rotational part of
// deformations"): q is the previous rotation and is refined in place. A few iterations from a
// nearby start reach the polar rotation; per call it costs a few dozen flops instead of an SVD,
// which is what keeps the reduced solvers' local step cheap.
inline void refine_rotation(const Eigen::Matrix3d& A, Eigen::Quaterniond& q, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d omega =
        R.col(0).cross(A.col(0)) + R.col(1).cross(A.col(1)) + R.col(2).cross(A.col(2));
    const double denom =
        std::abs(R.col(0).dot(A.col(0)) + R.col(1).dot(A.col(1)) + R.col(2).dot(A.col(2))) + 1e-12;
    const Eigen::Vector3d step = omega / denom;
    if (step.squaredNorm() < 1e-20) break;
    // The turn by `step` as the unnormalized quaternion (1, step / 2): the exact exp map's first
    // order, without its sine and cosine. It has the same fixed point (omega = 0, the polar
    // rotation); a large step turns by 2 atan(|step| / 2) instead of |step|.
    const Eigen::Quaterniond turn(1.0, 0.5 * step.x(), 0.5 * step.y(), 0.5 * step.z());
    q = turn * q;
    q.normalize();
  }
}

}  // namespace mimic::deform
