// The full-space ARAP reference (firmware/deform/arap_reference.hpp) and its file cache.
#include <gtest/gtest.h>

#include <fstream>

#include <fmt/format.h>

#include <Eigen/Geometry>

#include "firmware/core/error.hpp"
#include "firmware/deform/arap_reference.hpp"
#include "firmware/deform/handles.hpp"
#include "firmware/deform/quality.hpp"
#include "firmware/geometry/laplacian.hpp"
#include "tests/solve/test_meshes.hpp"

namespace mimic::deform {
namespace {

struct Bend {
  geometry::TriMesh mesh = testing::elongated_sphere(3);
  std::vector<Handle> handles = extremity_handles(mesh, 2, 0.08);
  Targets targets = handle_centroids(mesh.V, handles);
  Bend() {
    // Lift one end by 20 % of the diagonal: a bend.
    targets(0, 1) += 0.2 * geometry::bbox_diagonal(mesh.V);
  }
};

TEST(ArapReference, ConvergesOnASmallBend) {
  const Bend b;
  const ArapReferenceResult r = arap_reference(b.mesh, b.handles, b.targets);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.iterations, 1000);
  EXPECT_GT(r.iterations, 2);
  EXPECT_LT(handle_residual(b.mesh, r.X, b.handles, b.targets), 1e-5);
  EXPECT_NEAR(r.energy, arap_energy(b.mesh, arap_spokes(b.mesh), r.X), 1e-9 * r.energy);
  // Converged: ten more iterations from the result barely change the energy, and an early stop
  // is clearly worse.
  ArapReferenceOptions few;
  few.max_iterations = 3;
  const ArapReferenceResult early = arap_reference(b.mesh, b.handles, b.targets, {}, few);
  EXPECT_FALSE(early.converged);
  EXPECT_GT(early.energy, 1.02 * r.energy);
  ArapReferenceOptions more;
  more.max_iterations = 10;
  more.tolerance = 0.0;
  const ArapReferenceResult again = arap_reference(b.mesh, b.handles, b.targets, r.X, more);
  EXPECT_NEAR(again.energy, r.energy, 1e-3 * r.energy);
}

TEST(ArapReference, RestTargetsKeepTheRestPose) {
  const Bend b;
  const Targets rest = handle_centroids(b.mesh.V, b.handles);
  const ArapReferenceResult r = arap_reference(b.mesh, b.handles, rest);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(rms_to(b.mesh, r.X, b.mesh.V), 1e-9);
}

TEST(ArapReference, RigidTargetsGiveARigidMotion) {
  const geometry::TriMesh mesh = testing::elongated_sphere(3);
  const std::vector<Handle> handles = extremity_handles(mesh, 3, 0.08);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::RowVector3d t(0.3, 0.1, -0.2);
  const geometry::Vertices moved = (mesh.V * R.transpose()).rowwise() + t;
  const Targets targets = handle_centroids(moved, handles);
  const ArapReferenceResult r = arap_reference(mesh, handles, targets);
  EXPECT_LT(rms_to(mesh, r.X, moved), 1e-4);
  EXPECT_LT(r.energy, 1e-8);
}

TEST(ArapReference, RejectsBadProblems) {
  const Bend b;
  EXPECT_THROW(arap_reference(b.mesh, {}, Targets(0, 3)), Error);
  EXPECT_THROW(arap_reference(b.mesh, b.handles, Targets::Zero(1, 3)), Error);
}

TEST(ArapReference, FileCacheRoundTripAndCorruption) {
  const Bend b;
  const std::filesystem::path dir =
      std::filesystem::path(MIMIC_BINARY_DIR) / "tests" / "solve" / "reference-cache-test";
  std::filesystem::remove_all(dir);
  const ArapReferenceResult first = cached_arap_reference(dir, b.mesh, b.handles, b.targets);
  const std::uint64_t key = arap_reference_key(b.mesh, b.handles, b.targets);
  const std::filesystem::path file = dir / fmt::format("arap-{:016x}.ref", key);
  ASSERT_TRUE(std::filesystem::exists(file));
  const ArapReferenceResult second = cached_arap_reference(dir, b.mesh, b.handles, b.targets);
  EXPECT_EQ(second.X, first.X);
  EXPECT_EQ(second.iterations, first.iterations);
  // A flipped byte in the positions: detected by the checksum, recomputed, replaced.
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x5a');
  }
  const ArapReferenceResult third = cached_arap_reference(dir, b.mesh, b.handles, b.targets);
  EXPECT_EQ(third.X, first.X);
  // Another pose is another key.
  Targets other = b.targets;
  other(1, 0) += 0.01;
  EXPECT_NE(arap_reference_key(b.mesh, b.handles, other), key);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mimic::deform
