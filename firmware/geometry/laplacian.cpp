#include "firmware/geometry/laplacian.hpp"

#include <vector>

#include <Eigen/Geometry>

namespace mimic::geometry {

double bbox_diagonal(const Vertices& V) {
  if (V.rows() == 0) return 0.0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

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

SparseMatrix cotangent_matrix(const TriMesh& mesh) {
  const Eigen::MatrixX3d C = cotangent_weights(mesh);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(mesh.face_count()) * 12);
  for (int f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.F(f, (k + 1) % 3);
      const int j = mesh.F(f, (k + 2) % 3);
      const double w = C(f, k);
      t.emplace_back(i, j, w);
      t.emplace_back(j, i, w);
      t.emplace_back(i, i, -w);
      t.emplace_back(j, j, -w);
    }
  }
  SparseMatrix L(mesh.vertex_count(), mesh.vertex_count());
  L.setFromTriplets(t.begin(), t.end());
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
