#include "firmware/deform/quality.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/deform/solver_rotation.hpp"
#include "firmware/geometry/laplacian.hpp"

namespace mimic::deform {

using geometry::TriMesh;
using geometry::Vertices;

Eigen::Matrix3d one_ring_covariance(const TriMesh& rest, const ArapSpokes& s, const Vertices& X,
                                    int i) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  for (int k = s.offset(i); k < s.offset(i + 1); ++k) {
    const int j = s.neighbor(k);
    const Eigen::Vector3d e = (rest.V.row(i) - rest.V.row(j)).transpose();
    const Eigen::Vector3d d = (X.row(i) - X.row(j)).transpose();
    a.noalias() += s.weight(k) * d * e.transpose();
  }
  return a;
}

namespace {

void check_same_size(const TriMesh& rest, const Vertices& X, const char* what) {
  if (X.rows() != rest.vertex_count()) {
    throw error_at(what, "deformed pose has " + std::to_string(X.rows()) +
                             " vertices, the rest mesh " + std::to_string(rest.vertex_count()));
  }
}

// A_i = sum_j w_ij e'_ij e_ij^T for every vertex: 3 #V by 3.
Eigen::MatrixX3d one_ring_covariances(const TriMesh& rest, const ArapSpokes& s, const Vertices& X) {
  Eigen::MatrixX3d A = Eigen::MatrixX3d::Zero(3 * rest.vertex_count(), 3);
  for (int i = 0; i < rest.vertex_count(); ++i) {
    A.block<3, 3>(3 * i, 0) = one_ring_covariance(rest, s, X, i);
  }
  return A;
}

}  // namespace

Eigen::MatrixX3d best_fit_rotations(const TriMesh& rest, const ArapSpokes& spokes,
                                    const Vertices& X) {
  check_same_size(rest, X, "best_fit_rotations");
  Eigen::MatrixX3d A = one_ring_covariances(rest, spokes, X);
  for (int i = 0; i < rest.vertex_count(); ++i) {
    A.block<3, 3>(3 * i, 0) = fit_rotation(A.block<3, 3>(3 * i, 0));
  }
  return A;
}

double arap_energy(const TriMesh& rest, const ArapSpokes& spokes, const Vertices& X) {
  const Eigen::MatrixX3d R = best_fit_rotations(rest, spokes, X);
  double energy = 0.0;
  for (int i = 0; i < rest.vertex_count(); ++i) {
    const Eigen::Matrix3d Ri = R.block<3, 3>(3 * i, 0);
    for (int k = spokes.offset(i); k < spokes.offset(i + 1); ++k) {
      const int j = spokes.neighbor(k);
      const Eigen::Vector3d e = (rest.V.row(i) - rest.V.row(j)).transpose();
      const Eigen::Vector3d d = (X.row(i) - X.row(j)).transpose();
      energy += spokes.weight(k) * (d - Ri * e).squaredNorm();
    }
  }
  return energy;
}

Eigen::Matrix<double, Eigen::Dynamic, 3> handle_centroids(const Vertices& X,
                                                          std::span<const Handle> handles) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> C(static_cast<Eigen::Index>(handles.size()), 3);
  for (std::size_t h = 0; h < handles.size(); ++h) {
    if (handles[h].vertices.empty()) {
      throw error_at("handle " + std::to_string(h), "has no vertices");
    }
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    for (const int v : handles[h].vertices) {
      if (v < 0 || v >= X.rows()) {
        throw error_at(
            "handle " + std::to_string(h),
            "vertex " + std::to_string(v) + " outside 0.." + std::to_string(X.rows() - 1));
      }
      sum += X.row(v);
    }
    C.row(static_cast<Eigen::Index>(h)) = sum / static_cast<double>(handles[h].vertices.size());
  }
  return C;
}

double handle_residual(const TriMesh& rest, const Vertices& X, std::span<const Handle> handles,
                       const Eigen::Matrix<double, Eigen::Dynamic, 3>& targets) {
  check_same_size(rest, X, "handle_residual");
  if (targets.rows() != static_cast<Eigen::Index>(handles.size())) {
    throw error_at("handle_residual", "targets has " + std::to_string(targets.rows()) +
                                          " rows for " + std::to_string(handles.size()) +
                                          " handles");
  }
  if (handles.empty()) return 0.0;
  const auto C = handle_centroids(X, handles);
  return (C - targets).rowwise().norm().maxCoeff() / geometry::bbox_diagonal(rest.V);
}

double rms_to(const TriMesh& rest, const Vertices& X, const Vertices& Y) {
  check_same_size(rest, X, "rms_to");
  check_same_size(rest, Y, "rms_to");
  if (X.rows() == 0) return 0.0;
  const double mean = (X - Y).rowwise().squaredNorm().mean();
  return std::sqrt(mean) / geometry::bbox_diagonal(rest.V);
}

double folded_fraction(const TriMesh& rest, const ArapSpokes& spokes, const Vertices& X) {
  check_same_size(rest, X, "folded_fraction");
  if (rest.face_count() == 0) return 0.0;
  const Eigen::MatrixX3d A = one_ring_covariances(rest, spokes, X);
  long folded = 0;
  for (int f = 0; f < rest.face_count(); ++f) {
    const int a = rest.F(f, 0), b = rest.F(f, 1), c = rest.F(f, 2);
    const Eigen::Matrix3d R =
        fit_rotation(A.block<3, 3>(3 * a, 0) + A.block<3, 3>(3 * b, 0) + A.block<3, 3>(3 * c, 0));
    const Eigen::Vector3d n0 = (rest.V.row(b) - rest.V.row(a))
                                   .transpose()
                                   .cross((rest.V.row(c) - rest.V.row(a)).transpose());
    const Eigen::Vector3d n1 =
        (X.row(b) - X.row(a)).transpose().cross((X.row(c) - X.row(a)).transpose());
    if (n1.dot(R * n0) < 0.0) ++folded;
  }
  return static_cast<double>(folded) / rest.face_count();
}

}  // namespace mimic::deform
