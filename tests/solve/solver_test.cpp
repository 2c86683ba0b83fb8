// The reduced solvers (firmware/deform/solver.hpp) on a small baked mesh: rest pose, handles
// reaching targets, rigid motions, the cache sections and bad input.
#include <unistd.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "firmware/core/error.hpp"
#include "firmware/deform/bake.hpp"
#include "firmware/deform/blend.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/handles.hpp"
#include "firmware/deform/quality.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/deform/solver_data.hpp"
#include "firmware/deform/solver_quality.hpp"
#include "firmware/geometry/laplacian.hpp"
#include "tests/solve/test_meshes.hpp"

namespace mimic::deform {
namespace {

// One bake shared by the tests of this file.
class Solvers : public ::testing::TestWithParam<const char*> {
 protected:
  static void SetUpTestSuite() {
    mesh_ = new geometry::TriMesh(testing::elongated_sphere(4));
    path_ = new std::filesystem::path(std::filesystem::path(MIMIC_BINARY_DIR) / "tests" / "solve" /
                                      ("ellipsoid-test-" + std::to_string(getpid()) + ".mimic"));
    std::filesystem::create_directories(path_->parent_path());
    bake(*mesh_, ReducedSpaceOptions{}, 1234, *path_);
    cache_ = new CharacterCache(CharacterCache::open(*path_));
  }
  static void TearDownTestSuite() {
    delete cache_;
    std::filesystem::remove(*path_);
    delete path_;
    delete mesh_;
  }

  // Solves `frames` frames towards `targets` and returns the reconstructed pose.
  static geometry::Vertices pose(Solver& s, const Targets& targets, int frames = 1) {
    std::vector<float> T(static_cast<std::size_t>(cache_->transform_count()) * kTransformFloats);
    for (int f = 0; f < frames; ++f) s.solve(targets, T);
    std::vector<float> X(static_cast<std::size_t>(cache_->vertex_count()) * 3);
    blend_vertices(cache_->skin(), T, X);
    return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(
               X.data(), cache_->vertex_count(), 3)
        .cast<double>();
  }

  static geometry::TriMesh* mesh_;
  static std::filesystem::path* path_;
  static CharacterCache* cache_;
};
geometry::TriMesh* Solvers::mesh_ = nullptr;
std::filesystem::path* Solvers::path_ = nullptr;
CharacterCache* Solvers::cache_ = nullptr;

TEST_P(Solvers, CacheHoldsTheSolverSections) {
  const int n4 = 4 * cache_->transform_count();
  EXPECT_NO_THROW(cache_->section_f64(solver_section(GetParam(), "A0"), n4, n4));
  const SectionView& K = cache_->section(solver_section(GetParam(), "K"));
  EXPECT_EQ(K.rows, n4);
  EXPECT_EQ(K.cols % 3, 0);
  EXPECT_EQ(cache_->section(solver_section(GetParam(), "G")).cols, K.cols);
}

TEST_P(Solvers, RestTargetsGiveTheRestPose) {
  const auto s = make_solver(GetParam(), *cache_);
  const std::vector<Handle> handles = extremity_handles(*mesh_, 3);
  s->set_handles(handles);
  const geometry::Vertices X = pose(*s, handle_centroids(mesh_->V, handles), 3);
  EXPECT_LT(rms_to(*mesh_, X, mesh_->V), 1e-5);
}

TEST_P(Solvers, HandlesReachTheirTargets) {
  const auto s = make_solver(GetParam(), *cache_);
  const std::vector<Handle> handles = extremity_handles(*mesh_, 2, 0.05);
  s->set_handles(handles);
  Targets targets = handle_centroids(mesh_->V, handles);
  targets(0, 1) += 0.15 * geometry::bbox_diagonal(mesh_->V);
  const geometry::Vertices X = pose(*s, targets, 10);
  EXPECT_LT(handle_residual(*mesh_, X, handles, targets), 0.01);
  // The bend happened: the moved end went up most of the way, the other stayed.
  const Targets c = handle_centroids(X, handles);
  EXPECT_GT(c(0, 1) - mesh_->V.col(1).mean(), 0.12 * geometry::bbox_diagonal(mesh_->V));
}

TEST_P(Solvers, RigidTargetsMoveTheMeshRigidly) {
  SolverOptions options;
  options.iterations = 20;
  const auto s = make_solver(GetParam(), *cache_, options);
  const std::vector<Handle> handles = extremity_handles(*mesh_, 4);
  s->set_handles(handles);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.6, Eigen::Vector3d(0, 1, 1).normalized()).matrix();
  const Eigen::RowVector3d t(0.4, -0.3, 0.2);
  const geometry::Vertices moved = (mesh_->V * R.transpose()).rowwise() + t;
  const geometry::Vertices X = pose(*s, handle_centroids(moved, handles), 10);
  EXPECT_LT(rms_to(*mesh_, X, moved), 2e-3);
  EXPECT_LT(handle_residual(*mesh_, X, handles, handle_centroids(moved, handles)), 2e-3);
}

TEST_P(Solvers, ResetRestartsFromTheRestPose) {
  const auto s = make_solver(GetParam(), *cache_);
  const std::vector<Handle> handles = extremity_handles(*mesh_, 2);
  s->set_handles(handles);
  Targets bent = handle_centroids(mesh_->V, handles);
  bent(0, 2) += 0.1 * geometry::bbox_diagonal(mesh_->V);
  const geometry::Vertices first = pose(*s, bent, 1);
  pose(*s, bent, 5);
  s->reset();
  EXPECT_LT(rms_to(*mesh_, pose(*s, bent, 1), first), 1e-7);
}

TEST_P(Solvers, RejectsBadInput) {
  EXPECT_THROW(make_solver("nonsense", *cache_), Error);
  const auto s = make_solver(GetParam(), *cache_);
  std::vector<float> T(static_cast<std::size_t>(cache_->transform_count()) * kTransformFloats);
  EXPECT_THROW(s->solve(Targets::Zero(1, 3), T), Error);  // before set_handles
  const std::vector<Handle> out_of_range = {{{cache_->vertex_count()}}};
  EXPECT_THROW(s->set_handles(out_of_range), Error);
  const std::vector<Handle> handles = extremity_handles(*mesh_, 2);
  s->set_handles(handles);
  EXPECT_THROW(s->solve(Targets::Zero(3, 3), T), Error);
  std::vector<float> short_T(5);
  EXPECT_THROW(s->solve(Targets::Zero(2, 3), short_T), Error);
  SolverOptions negative;
  negative.iterations = -1;
  EXPECT_THROW(make_solver(GetParam(), *cache_, negative), Error);
  // 0 is the solver's own default.
  EXPECT_EQ(default_iterations("paper"), 8);
  EXPECT_EQ(default_iterations("arap"), 16);
  EXPECT_NO_THROW(make_solver(GetParam(), *cache_, SolverOptions{}));
}

INSTANTIATE_TEST_SUITE_P(Both, Solvers, ::testing::Values("paper", "arap"));

// The scripted run of `mimic bench deform`, on a coarser mesh so the converged references stay
// cheap: every key pose is measured, and no solver beats the converged full ARAP optimum.
TEST(ScriptedRun, ReportsEveryKeyPoseForBothSolvers) {
  const geometry::TriMesh mesh = testing::elongated_sphere(3);
  const std::filesystem::path dir = std::filesystem::path(MIMIC_BINARY_DIR) / "tests" / "solve";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / ("scripted-test-" + std::to_string(getpid()) + ".mimic");
  bake(mesh, ReducedSpaceOptions{}, 99, path);
  const CharacterCache cache = CharacterCache::open(path);
  const std::vector<Handle> handles = extremity_handles(mesh, 4);
  ScriptedRunOptions options;
  options.frames = 16;
  options.reference_dir = dir / ("scripted-test-" + std::to_string(getpid()) + ".ref");
  for (const char* solver : {"paper", "arap"}) {
    const ScriptedRun run = run_scripted(cache, mesh, solver, handles, options);
    ASSERT_EQ(run.poses.size(), 3u);
    EXPECT_EQ(run.solve_ms.size(), 16u);
    EXPECT_EQ(run.reconstruct_ms.size(), 16u);
    for (const PoseQuality& p : run.poses) {
      EXPECT_TRUE(p.reference_converged) << solver << " " << p.pose;
      EXPECT_GE(p.arap_energy_ratio, 0.99) << solver << " " << p.pose;
      EXPECT_GT(p.rms_to_arap, 0.0) << solver << " " << p.pose;
      EXPECT_LT(p.handle_residual, 0.01) << solver << " " << p.pose;
    }
  }
  // Times alone: no references needed, no key-pose figures.
  options.quality = false;
  options.reference_dir.clear();
  const ScriptedRun times = run_scripted(cache, mesh, "arap", handles, options);
  EXPECT_TRUE(times.poses.empty());
  EXPECT_EQ(times.solve_ms.size(), 16u);
  std::filesystem::remove_all(dir / ("scripted-test-" + std::to_string(getpid()) + ".ref"));
  std::filesystem::remove(path);
}

TEST(ScriptedPoses, MoveAtMostThirtyPercentAndHitEveryKeyPose) {
  const geometry::TriMesh mesh = testing::elongated_sphere(3);
  const std::vector<Handle> handles = extremity_handles(mesh, 6);
  const std::vector<ScriptedPose> poses = scripted_poses(mesh, handles);
  ASSERT_EQ(poses.size(), 3u);
  const Targets rest = handle_centroids(mesh.V, handles);
  const double d = geometry::bbox_diagonal(mesh.V);
  for (const ScriptedPose& p : poses) {
    const double longest = (p.targets - rest).rowwise().norm().maxCoeff();
    EXPECT_LE(longest, 0.30 * d + 1e-12) << p.name;
    EXPECT_GE(longest, 0.15 * d) << p.name;
  }
  std::vector<int> seen;
  for (int f = 0; f < 20; ++f) {
    int k = -1;
    const Targets t = scripted_targets(rest, poses, f, 20, &k);
    if (f == 0 || f == 19) {
      EXPECT_TRUE(t.isApprox(rest));
    }
    if (k >= 0) {
      EXPECT_TRUE(t.isApprox(poses[static_cast<std::size_t>(k)].targets));
      seen.push_back(k);
    }
  }
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2}));
}

TEST(ExtremityHandles, AreDeterministicAndAtTheEnds) {
  const geometry::TriMesh mesh = testing::elongated_sphere(3);
  const std::vector<Handle> a = extremity_handles(mesh, 2);
  const std::vector<Handle> b = extremity_handles(mesh, 2);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].vertices, b[0].vertices);
  const Targets c = handle_centroids(mesh.V, a);
  // The two farthest points of a 3:1:1 ellipsoid are its tips on the x axis.
  EXPECT_GT(std::abs(c(0, 0)), 2.8);
  EXPECT_GT(std::abs(c(1, 0)), 2.8);
  EXPECT_LT(c(0, 0) * c(1, 0), 0.0);
  EXPECT_THROW(extremity_handles(mesh, 0), Error);
}

}  // namespace
}  // namespace mimic::deform
