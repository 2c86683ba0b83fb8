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
#include "tests/support/solver_kind_print.hpp"

namespace mimic::deform {
namespace {

// One bake shared by the tests of this file.
class Solvers : public ::testing::TestWithParam<SolverKind> {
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

  // A handle system of the parameter's kind and a state at rest.
  struct Run {
    HandleSystem system;
    SolveState state;
  };
  Run prepare(const std::vector<Handle>& handles, const SolverOptions& options = {}) const {
    Run run{precompute_handles(solver_sections(*cache_, GetParam(), options), handles), {}};
    run.state = make_solve_state(run.system);
    return run;
  }

  // Solves `frames` frames towards `targets` and returns the reconstructed pose.
  static geometry::Vertices pose(Run& run, const Targets& targets, int frames = 1) {
    std::vector<float> T(static_cast<std::size_t>(cache_->transform_count()) * kTransformFloats);
    for (int f = 0; f < frames; ++f) solve(run.system, run.state, targets, T);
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
  const std::string_view name = solver_name(GetParam());
  EXPECT_NO_THROW(cache_->section_f64(solver_section(name, "A0"), n4, n4));
  const SectionView& K = cache_->section(solver_section(name, "K"));
  EXPECT_EQ(K.rows, n4);
  EXPECT_EQ(K.cols % 3, 0);
  EXPECT_EQ(cache_->section(solver_section(name, "G")).cols, K.cols);
  const SolverSections sections = solver_sections(*cache_, GetParam());
  EXPECT_EQ(sections.rotations, K.cols / 3);
  EXPECT_EQ(sections.iterations, default_iterations(GetParam()));
  EXPECT_EQ(sections.A0.data(), cache_->section_f64(solver_section(name, "A0")).data())
      << "the sections are used in place, not copied";
}

TEST_P(Solvers, RestTargetsGiveTheRestPose) {
  const std::vector<Handle> handles = extremity_handles(*mesh_, 3);
  Run run = prepare(handles);
  const geometry::Vertices X = pose(run, handle_centroids(mesh_->V, handles), 3);
  EXPECT_LT(rms_to(*mesh_, X, mesh_->V), 1e-5);
}

TEST_P(Solvers, HandlesReachTheirTargets) {
  const std::vector<Handle> handles = extremity_handles(*mesh_, 2, 0.05);
  Run run = prepare(handles);
  Targets targets = handle_centroids(mesh_->V, handles);
  targets(0, 1) += 0.15 * geometry::bbox_diagonal(mesh_->V);
  const geometry::Vertices X = pose(run, targets, 10);
  EXPECT_LT(handle_residual(*mesh_, X, handles, targets), 0.01);
  // The bend happened: the moved end went up most of the way, the other stayed.
  const Targets c = handle_centroids(X, handles);
  EXPECT_GT(c(0, 1) - mesh_->V.col(1).mean(), 0.12 * geometry::bbox_diagonal(mesh_->V));
}

TEST_P(Solvers, RigidTargetsMoveTheMeshRigidly) {
  SolverOptions options;
  options.iterations = 20;
  const std::vector<Handle> handles = extremity_handles(*mesh_, 4);
  Run run = prepare(handles, options);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.6, Eigen::Vector3d(0, 1, 1).normalized()).matrix();
  const Eigen::RowVector3d t(0.4, -0.3, 0.2);
  const geometry::Vertices moved = (mesh_->V * R.transpose()).rowwise() + t;
  const geometry::Vertices X = pose(run, handle_centroids(moved, handles), 10);
  EXPECT_LT(rms_to(*mesh_, X, moved), 2e-3);
  EXPECT_LT(handle_residual(*mesh_, X, handles, handle_centroids(moved, handles)), 2e-3);
}

TEST_P(Solvers, ResetRestartsFromTheRestPose) {
  const std::vector<Handle> handles = extremity_handles(*mesh_, 2);
  Run run = prepare(handles);
  Targets bent = handle_centroids(mesh_->V, handles);
  bent(0, 2) += 0.1 * geometry::bbox_diagonal(mesh_->V);
  const geometry::Vertices first = pose(run, bent, 1);
  pose(run, bent, 5);
  const auto turned = [&] {
    int count = 0;
    for (const Eigen::Quaterniond& q : run.state.rotations)
      count += q.angularDistance(Eigen::Quaterniond::Identity()) > 1e-3 ? 1 : 0;
    return count;
  };
  EXPECT_GT(turned(), 0) << "the bend's rotations are the next frame's warm start";
  reset(run.state);
  EXPECT_EQ(turned(), 0);
  EXPECT_LT(rms_to(*mesh_, pose(run, bent, 1), first), 1e-7);
}

// Two states of one system run independently: the system is shared data, the state is a run's.
TEST_P(Solvers, StatesOfOneSystemAreIndependent) {
  const std::vector<Handle> handles = extremity_handles(*mesh_, 2);
  Run run = prepare(handles);
  Run other{run.system, make_solve_state(run.system)};
  Targets bent = handle_centroids(mesh_->V, handles);
  bent(1, 0) += 0.1 * geometry::bbox_diagonal(mesh_->V);
  const geometry::Vertices first = pose(run, bent, 1);
  pose(run, bent, 5);
  EXPECT_LT(rms_to(*mesh_, pose(other, bent, 1), first), 1e-7);
}

TEST_P(Solvers, RejectsBadInput) {
  const SolverSections sections = solver_sections(*cache_, GetParam());
  std::vector<float> T(static_cast<std::size_t>(cache_->transform_count()) * kTransformFloats);
  const std::vector<Handle> out_of_range = {{{cache_->vertex_count()}}};
  EXPECT_THROW(precompute_handles(sections, out_of_range), Error);
  const std::vector<Handle> empty_handle = {{{}}};
  EXPECT_THROW(precompute_handles(sections, empty_handle), Error);
  const std::vector<Handle> handles = extremity_handles(*mesh_, 2);
  const HandleSystem system = precompute_handles(sections, handles);
  SolveState state = make_solve_state(system);
  EXPECT_THROW(solve(system, state, Targets::Zero(3, 3), T), Error);
  std::vector<float> short_T(5);
  EXPECT_THROW(solve(system, state, Targets::Zero(2, 3), short_T), Error);
  const HandleSystem three = precompute_handles(sections, extremity_handles(*mesh_, 3));
  EXPECT_THROW(solve(three, state, Targets::Zero(3, 3), T), Error)  // a state of another system
      << "a state made for two handles";
  SolverOptions negative;
  negative.iterations = -1;
  EXPECT_THROW(solver_sections(*cache_, GetParam(), negative), Error);
  SolverOptions weightless;
  weightless.handle_weight = 0.0;
  EXPECT_THROW(solver_sections(*cache_, GetParam(), weightless), Error);
  // 0 is the solver's own default.
  EXPECT_EQ(default_iterations(SolverKind::paper), 8);
  EXPECT_EQ(default_iterations(SolverKind::arap), 16);
  EXPECT_NO_THROW(solver_sections(*cache_, GetParam(), SolverOptions{}));
}

// An empty handle set keeps the rest pose (the ridge makes the system solvable).
TEST_P(Solvers, NoHandlesKeepTheRestPose) {
  Run run = prepare({});
  EXPECT_LT(rms_to(*mesh_, pose(run, Targets(0, 3), 3), mesh_->V), 1e-5);
}

TEST(SolverKinds, ParseTheirNamesOnly) {
  EXPECT_EQ(parse_solver_kind("paper"), SolverKind::paper);
  EXPECT_EQ(parse_solver_kind("arap"), SolverKind::arap);
  EXPECT_EQ(parse_solver_kind("ARAP"), std::nullopt);
  EXPECT_EQ(parse_solver_kind("nonsense"), std::nullopt);
  for (const SolverKind kind : {SolverKind::paper, SolverKind::arap})
    EXPECT_EQ(parse_solver_kind(solver_name(kind)), kind);
}

INSTANTIATE_TEST_SUITE_P(Both, Solvers, ::testing::Values(SolverKind::paper, SolverKind::arap),
                         [](const auto& param_info) {
                           return std::string(solver_name(param_info.param));
                         });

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
  for (const SolverKind solver : {SolverKind::paper, SolverKind::arap}) {
    const ScriptedRun run = run_scripted(cache, mesh, solver, handles, options);
    ASSERT_EQ(run.poses.size(), 3u);
    EXPECT_EQ(run.solve_ms.size(), 16u);
    EXPECT_EQ(run.reconstruct_ms.size(), 16u);
    for (const PoseQuality& p : run.poses) {
      EXPECT_TRUE(p.reference_converged) << solver_name(solver) << " " << p.pose;
      EXPECT_GE(p.arap_energy_ratio, 0.99) << solver_name(solver) << " " << p.pose;
      EXPECT_GT(p.rms_to_arap, 0.0) << solver_name(solver) << " " << p.pose;
      EXPECT_LT(p.handle_residual, 0.01) << solver_name(solver) << " " << p.pose;
    }
  }
  // Times alone: no references needed, no key-pose figures.
  options.quality = false;
  options.reference_dir.clear();
  const ScriptedRun times = run_scripted(cache, mesh, SolverKind::arap, handles, options);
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
