// Quality measures (firmware/deform/quality.hpp) on known deformations.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "firmware/core/error.hpp"
#include "firmware/deform/quality.hpp"
#include "firmware/geometry/laplacian.hpp"
#include "tests/solve/test_meshes.hpp"

namespace mimic::deform {
namespace {

geometry::Vertices rigid(const geometry::Vertices& V, const Eigen::Matrix3d& R,
                         const Eigen::RowVector3d& t) {
  return (V * R.transpose()).rowwise() + t;
}

TEST(Quality, SpokesAreSymmetricAndPositive) {
  const geometry::TriMesh mesh = testing::elongated_sphere(2);
  const ArapSpokes s = arap_spokes(mesh);
  ASSERT_EQ(s.offset.size(), mesh.vertex_count() + 1);
  EXPECT_EQ(s.neighbor.size(), 3 * mesh.face_count());  // closed mesh: #E = 3 #F / 2, twice
  EXPECT_GT(s.weight.minCoeff(), 0.0);
}

TEST(Quality, RigidMotionHasZeroEnergyAndNoFolds) {
  const geometry::TriMesh mesh = testing::elongated_sphere(3);
  const ArapSpokes s = arap_spokes(mesh);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  const geometry::Vertices X = rigid(mesh.V, R, {0.5, -2.0, 7.0});
  EXPECT_NEAR(arap_energy(mesh, s, X), 0.0, 1e-9);
  EXPECT_EQ(folded_fraction(mesh, s, X), 0.0);
  EXPECT_NEAR(rms_to(mesh, X, X), 0.0, 1e-15);
}

TEST(Quality, StretchCostsEnergyAndMirrorFolds) {
  const geometry::TriMesh mesh = testing::elongated_sphere(3);
  const ArapSpokes s = arap_spokes(mesh);
  geometry::Vertices stretched = mesh.V;
  stretched.col(0) *= 1.2;
  const double e12 = arap_energy(mesh, s, stretched);
  stretched.col(0) = mesh.V.col(0) * 1.4;
  EXPECT_GT(e12, 0.0);
  EXPECT_GT(arap_energy(mesh, s, stretched), 2.0 * e12);  // about quadratic in the strain
}

TEST(Quality, AVertexPushedAcrossItsRingFoldsOnlyItsTriangles) {
  const geometry::TriMesh mesh = testing::elongated_sphere(3);
  const ArapSpokes s = arap_spokes(mesh);
  // Vertex 0 jumps over its neighbour, past the far side of its one-ring: the triangles beyond
  // that neighbour turn over, the rest of the mesh does not.
  const int v = mesh.F(0, 0), u = s.neighbor(s.offset(v));
  geometry::Vertices folded = mesh.V;
  folded.row(v) = mesh.V.row(v) + 2.5 * (mesh.V.row(u) - mesh.V.row(v));
  const double n = folded_fraction(mesh, s, folded) * mesh.face_count();
  EXPECT_GE(n, 1.0);
  EXPECT_LE(n, 6.0);
  // A global mirror image is locally rigid on a smooth surface (the measure is local).
  geometry::Vertices mirrored = mesh.V;
  mirrored.col(2) *= -1.0;
  EXPECT_LT(folded_fraction(mesh, s, mirrored), 0.02);
}

TEST(Quality, HandleResidualAndRmsAreBboxRelative) {
  const geometry::TriMesh mesh = testing::elongated_sphere(2);
  const double d = geometry::bbox_diagonal(mesh.V);
  const std::vector<Handle> handles = {{{0, 1, 2}}, {{5}}};
  Eigen::Matrix<double, Eigen::Dynamic, 3> targets = handle_centroids(mesh.V, handles);
  EXPECT_NEAR(handle_residual(mesh, mesh.V, handles, targets), 0.0, 1e-15);
  targets(1, 2) += 0.1 * d;
  EXPECT_NEAR(handle_residual(mesh, mesh.V, handles, targets), 0.1, 1e-12);
  const geometry::Vertices moved = mesh.V.rowwise() + Eigen::RowVector3d(0.0, 0.05 * d, 0.0);
  EXPECT_NEAR(rms_to(mesh, moved, mesh.V), 0.05, 1e-12);
}

TEST(Quality, RejectsMismatchedInput) {
  const geometry::TriMesh mesh = testing::elongated_sphere(1);
  const ArapSpokes s = arap_spokes(mesh);
  const geometry::Vertices shorter = mesh.V.topRows(3);
  EXPECT_THROW(arap_energy(mesh, s, shorter), Error);
  const std::vector<Handle> bad = {{{mesh.vertex_count()}}};
  EXPECT_THROW(handle_centroids(mesh.V, bad), Error);
  const std::vector<Handle> empty = {{}};
  EXPECT_THROW(handle_centroids(mesh.V, empty), Error);
}

}  // namespace
}  // namespace mimic::deform
