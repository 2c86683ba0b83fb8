#include "firmware/geometry/laplacian.hpp"

#include <algorithm>
#include <vector>

#include <Eigen/Geometry>

namespace mimic::geometry {

Eigen::VectorXd face_areas(const TriMesh& mesh) {
  Eigen::VectorXd A(mesh.face_count());
  for (int f = 0; f < mesh.face_count(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0));
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1));
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2));
    A(f) = 0.5 * (b - a).cross(c - a).norm();
  }
  return A;
}

Eigen::MatrixX3d cotangent_weights(const TriMesh& mesh) {
  Eigen::MatrixX3d C(mesh.face_count(), 3);
  for (int f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = mesh.V.row(mesh.F(f, k));
      const Eigen::Vector3d u = Eigen::Vector3d(mesh.V.row(mesh.F(f, (k + 1) % 3))) - p;
      const Eigen::Vector3d v = Eigen::Vector3d(mesh.V.row(mesh.F(f, (k + 2) % 3))) - p;
      const double s = u.cross(v).norm();
      // A degenerate corner contributes nothing rather than infinity; the importer rejects
      // zero-area faces, so this only guards against round-off.
      C(f, k) = s > 0.0 ? 0.5 * u.dot(v) / s : 0.0;
    }
  }
  return C;
}

SparseMatrix laplacian_pattern(const TriMesh& mesh) {
  const auto nv = static_cast<std::size_t>(mesh.vertex_count());
  std::vector<int> start(nv + 1, 0);
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) start[static_cast<std::size_t>(mesh.F(f, k)) + 1] += 3;
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<int> raw(static_cast<std::size_t>(start[nv]));
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int f = 0; f < mesh.face_count(); ++f)
      for (int k = 0; k < 3; ++k) {
        const auto v = static_cast<std::size_t>(mesh.F(f, k));
        for (int e = 0; e < 3; ++e) raw[static_cast<std::size_t>(fill[v]++)] = mesh.F(f, e);
      }
  }
  SparseMatrix P(mesh.vertex_count(), mesh.vertex_count());
  std::vector<int> outer(nv + 1, 0), inner;
  inner.reserve(raw.size() / 2);
  for (std::size_t v = 0; v < nv; ++v) {
    const auto first = raw.begin() + start[v], last = raw.begin() + start[v + 1];
    std::sort(first, last);
    inner.insert(inner.end(), first, std::unique(first, last));
    outer[v + 1] = static_cast<int>(inner.size());
  }
  P.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), P.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), P.innerIndexPtr());
  std::fill(P.valuePtr(), P.valuePtr() + inner.size(), 0.0);
  return P;
}

// Assembled into its final compressed pattern (laplacian_pattern) instead of through
// setFromTriplets over 12 triplets a face: the bake builds this matrix on every run and this is
// several times faster at 100k vertices.
SparseMatrix cotangent_matrix(const TriMesh& mesh) {
  const Eigen::MatrixX3d C = cotangent_weights(mesh);
  SparseMatrix L = laplacian_pattern(mesh);
  const int* outer = L.outerIndexPtr();
  auto at = [&](int row, int col) -> double& {
    const int* b = L.innerIndexPtr() + outer[col];
    const int* e = L.innerIndexPtr() + outer[col + 1];
    return L.valuePtr()[std::lower_bound(b, e, row) - L.innerIndexPtr()];
  };
  for (int f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.F(f, (k + 1) % 3);
      const int j = mesh.F(f, (k + 2) % 3);
      const double w = C(f, k);
      at(i, j) += w;
      at(j, i) += w;
      at(i, i) -= w;
      at(j, j) -= w;
    }
  }
  return L;
}

SparseMatrix mass_matrix(const TriMesh& mesh) {
  const Eigen::VectorXd A = face_areas(mesh);
  Eigen::VectorXd m = Eigen::VectorXd::Zero(mesh.vertex_count());
  for (int f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) m(mesh.F(f, k)) += A(f) / 3.0;
  }
  SparseMatrix M(mesh.vertex_count(), mesh.vertex_count());
  M.reserve(Eigen::VectorXi::Ones(mesh.vertex_count()));
  for (int i = 0; i < mesh.vertex_count(); ++i) M.insert(i, i) = m(i);
  M.makeCompressed();
  return M;
}

}  // namespace mimic::geometry
