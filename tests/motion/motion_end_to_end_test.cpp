// End to end: a synthetic truth sequence (a standing visitor who raises the left hand and pushes
// the right one down, with tracker jitter) drives a character through the scene set-up that
// mimicd runs (firmware/scene: the joint filter, the preset's mapping and the reduced solver on a
// cache baked here), with either solver kind, and each handle of the deformed mesh follows its
// joint's motion; when the visitor leaves, the character is back at rest about a second later.
#include <unistd.h>

#include <gtest/gtest.h>

#include <random>

#include "firmware/config/config.hpp"
#include "firmware/deform/bake.hpp"
#include "firmware/deform/blend.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "firmware/motion/motion.hpp"
#include "firmware/scene/scene.hpp"
#include "tests/geometry/test_meshes.hpp"
#include "tests/scene/shipped_character.hpp"
#include "tests/support/solver_kind_print.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::motion {
namespace {

namespace fs = std::filesystem;

// A standing visitor 2.5 m from the sensor, bone lengths giving a height of 1750 mm.
Skeleton standing() {
  Skeleton s;
  s.tracked = true;
  const double xy[kJointCount][2] = {
      {0, 1000},  {0, 1200},    {0, 1500},    {0, 1700},    {200, 1450}, {250, 1200}, {280, 1000},
      {290, 920}, {-200, 1450}, {-250, 1200}, {-280, 1000}, {-290, 920}, {100, 1000}, {100, 550},
      {100, 100}, {100, 50},    {-100, 1000}, {-100, 550},  {-100, 100}, {-100, 50}};
  for (int k = 0; k < kJointCount; ++k) {
    s.position.row(k) << xy[k][0], xy[k][1], 2500;
    s.state[static_cast<std::size_t>(k)] = JointState::Tracked;
  }
  return s;
}

double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// The truth: hands move over the first second, hold still for the next. Camera mm.
const Eigen::RowVector3d kLeftMove(-120, 150, 0), kRightMove(60, -100, -80);
Eigen::RowVector3d left_at(double t) {
  return smooth(t) * kLeftMove;
}
Eigen::RowVector3d right_at(double t) {
  return smooth(t) * kRightMove;
}

// A limb-like ellipsoid (tips at x = +-3) written as a character's mesh and baked beside it.
class EndToEnd : public ::testing::TestWithParam<deform::SolverKind> {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs each test of the suite in a process of its own.
    const fs::path dir = fs::path(MIMIC_BINARY_DIR) / "tests" / "motion" /
                         ("ellipsoid-e2e-" + std::to_string(getpid()));
    fs::create_directories(dir);
    geometry::TriMesh mesh = test::icosphere(3);
    mesh.V.col(0) *= 3;
    geometry::write_off(dir / "ellipsoid.off", mesh);
    deform::bake(geometry::read_off(dir / "ellipsoid.off"), deform::ReducedSpaceOptions{},
                 deform::source_hash(dir / "ellipsoid.off", deform::bake_params({})),
                 dir / "ellipsoid.mimic");
    dir_ = new fs::path(dir);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* EndToEnd::dir_ = nullptr;

config::HandleRegion sphere(const std::string& name, Eigen::Vector3d c, double r, bool anchor) {
  config::HandleRegion h;
  h.name = name;
  h.center = c;
  h.radius = r;
  h.anchor = anchor;
  return h;
}

config::Mapping map(const std::string& handle, Joint j) {
  config::Mapping m;
  m.handle = handle;
  m.joints = {j};
  return m;
}

Eigen::RowVector3d centroid(const Eigen::MatrixXd& X, const std::vector<int>& region) {
  Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
  for (int v : region) c += X.row(v);
  return c / static_cast<double>(region.size());
}

TEST_P(EndToEnd, HandlesFollowTheirJointsThenTheCharacterRests) {
  config::Character character;
  character.name = "ellipsoid";
  character.mesh = *dir_ / "ellipsoid.off";
  character.cache = *dir_ / "ellipsoid.mimic";
  character.handles = {sphere("plus", {3, 0, 0}, 0.7, false),
                       sphere("minus", {-3, 0, 0}, 0.7, false),
                       sphere("belly", {0, -1, 0}, 0.45, true)};
  config::Preset preset;
  preset.name = "test";
  preset.mirror = false;
  preset.mappings = {map("plus", Joint::HandLeft), map("minus", Joint::HandRight)};
  scene::SceneOptions options;
  options.solver = GetParam();
  std::vector<scene::CharacterScene> characters;
  characters.push_back(scene::prepare_character(character, {preset}, options));
  scene::Scene scene = scene::make_scene(std::move(characters));
  const scene::CharacterScene& c = scene::current_character(scene);
  const geometry::TriMesh mesh = deform::cache_mesh(c.cache);
  const std::vector<config::Region>& regions = c.regions;
  const Targets& rest = c.rest;
  const Eigen::RowVector3d lo = c.rest_min, hi = c.rest_max;
  const Motion& motion = c.presets[0].motion;
  ASSERT_EQ(motion.setup.handles, (std::vector<int>{0, 1, 2}));
  std::vector<float> X(static_cast<std::size_t>(c.cache.vertex_count()) * 3);
  auto pose = [&]() -> Eigen::MatrixXd {
    deform::blend_vertices(c.cache.skin(), c.transforms, X);
    return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(
               X.data(), c.cache.vertex_count(), 3)
        .cast<double>();
  };

  // What the mapping should make of a truth move d (camera mm), worked out from retarget.hpp:
  // facing view P = diag(-1, 1, -1), form scaling w / u with w the view extent of the rest bbox
  // (z: the mean of x and y) and u = 1750 mm the visitor's height, identity display rotation.
  const Eigen::Vector3d w(hi.x() - lo.x(), hi.y() - lo.y(),
                          0.5 * (hi.x() - lo.x() + hi.y() - lo.y()));
  auto expected = [&](const Eigen::RowVector3d& d) -> Eigen::RowVector3d {
    return Eigen::RowVector3d(-d.x() * w.x(), d.y() * w.y(), -d.z() * w.z()) / 1750.0;
  };

  std::mt19937 rng(7);
  std::normal_distribution<double> jitter(0.0, 3.0);  // mm, the tracker's noise
  const double dt = 1.0 / 30;
  double t = 0;
  Eigen::MatrixXd Xp;
  for (int frame = 0; frame < 60; ++frame, t += dt) {
    Skeleton s = standing();
    s.position.row(index(Joint::HandLeft)) += left_at(t);
    s.position.row(index(Joint::HandRight)) += right_at(t);
    for (int k = 0; k < kJointCount; ++k)
      for (int a = 0; a < 3; ++a) s.position(k, a) += jitter(rng);
    s.timestamp_us = static_cast<std::uint64_t>(t * 1e6);
    scene::step(scene, s, t);
    const Targets& targets = motion.state.targets;
    if (frame >= 10) {  // while moving: the targets track the truth within a few frames' lag
      const Eigen::RowVector3d want = rest.row(0) + expected(left_at(t));
      EXPECT_LT((targets.row(0) - want).norm(), 0.12) << "frame " << frame;
    }
  }
  // Held still for a second: targets on the truth (within the jitter), the mesh's handles on
  // their targets, the anchor at rest.
  const Targets& held = motion.state.targets;
  const Eigen::RowVector3d plus_move = expected(kLeftMove), minus_move = expected(kRightMove);
  ASSERT_GT(plus_move.norm(), 0.4);
  EXPECT_LT((held.row(0) - (rest.row(0) + plus_move)).norm(), 0.05 * plus_move.norm()) << held;
  EXPECT_LT((held.row(1) - (rest.row(1) + minus_move)).norm(), 0.05 * minus_move.norm()) << held;
  Xp = pose();
  for (int h = 0; h < 2; ++h) {
    const Eigen::RowVector3d moved =
        centroid(Xp, regions[static_cast<std::size_t>(h)]) - rest.row(h);
    const Eigen::RowVector3d want = held.row(h) - rest.row(h);
    EXPECT_LT((moved - want).norm(), 0.15 * want.norm())
        << "handle " << h << ": " << moved << " for " << want;
    EXPECT_GT(moved.dot(want), 0.9 * want.squaredNorm()) << "handle " << h;
  }
  EXPECT_LT((centroid(Xp, regions[2]) - rest.row(2)).norm(), 0.05) << "the anchor holds";

  // The visitor leaves: about a second later the character is back at rest.
  Skeleton nobody;
  for (int frame = 0; frame < 33; ++frame, t += dt) scene::step(scene, nobody, t);
  EXPECT_TRUE(motion.state.targets.isApprox(motion.setup.rest));
  Xp = pose();
  // The solver comes back from its warm start by iterating: every vertex within 0.5 % of the
  // bbox diagonal of its rest position, the handles within 0.1 %.
  const double diagonal = (hi - lo).norm();
  EXPECT_LT((Xp - mesh.V).rowwise().norm().maxCoeff(), 5e-3 * diagonal) << "the rest pose again";
  for (int h = 0; h < 3; ++h)
    EXPECT_LT((centroid(Xp, regions[static_cast<std::size_t>(h)]) - rest.row(h)).norm(),
              1e-3 * diagonal);
}

// The shipped cow with the paper's Pegasus preset (configs/): head <- left hand, tail <- right
// hand (masked to x and y), feet <- feet, on a cache baked here from the build tree's samples;
// with the default solver (arap) and the paper's.
TEST(EndToEndShipped, CowPegasusFollowsTheHands) {
  if (const std::string missing = test::shipped_samples_missing("cow"); !missing.empty())
    MIMIC_WITHOUT_TEST_DATA() << missing;
  const test::ShippedCharacter shipped = test::bake_shipped("cow", {"pegasus"}, "motion/cow-e2e");
  for (const deform::SolverKind kind : {deform::SolverKind::arap, deform::SolverKind::paper}) {
    SCOPED_TRACE(std::string(deform::solver_name(kind)));
    scene::SceneOptions options;
    options.solver = kind;
    std::vector<scene::CharacterScene> characters;
    characters.push_back(scene::prepare_character(shipped.character, shipped.presets, options));
    scene::Scene scene = scene::make_scene(std::move(characters));
    const scene::CharacterScene& c = scene::current_character(scene);
    const config::Character& character = c.character;
    const std::vector<config::Region>& regions = c.regions;
    const Targets& rest = c.rest;
    const Eigen::RowVector3d lo = c.rest_min, hi = c.rest_max;
    ASSERT_EQ(c.presets[0].motion.setup.handles.size(), 6u);  // all six mapped
    std::vector<float> X(static_cast<std::size_t>(c.cache.vertex_count()) * 3);

    // The expected model move of a camera move d: R^T diag(w) P (mask .* d) / u (retarget.hpp),
    // not mirrored: P = diag(-1, 1, -1); w the view extent of the rest bbox; u = 1750 mm.
    const Eigen::Matrix3d R = character.display.rotation;
    Eigen::Vector3d vmin = Eigen::Vector3d::Constant(1e300), vmax = -vmin;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                                   (k & 4) ? hi.z() : lo.z());
      vmin = vmin.cwiseMin(R * corner);
      vmax = vmax.cwiseMax(R * corner);
    }
    Eigen::Vector3d w = vmax - vmin;
    w.z() = 0.5 * (w.x() + w.y());
    auto expected = [&](Eigen::Vector3d d) -> Eigen::RowVector3d {
      d.z() = 0;  // the preset masks head and tail to "xy"
      return (R.transpose() * w.asDiagonal() * Eigen::Vector3d(-d.x(), d.y(), -d.z()) / 1750.0)
          .transpose();
    };
    const int head = character.handle_index("head"), tail = character.handle_index("tail");

    std::mt19937 rng(11);
    std::normal_distribution<double> jitter(0.0, 3.0);
    double t = 0;
    for (int frame = 0; frame < 60; ++frame, t += 1.0 / 30) {
      Skeleton s = standing();
      s.position.row(index(Joint::HandLeft)) += left_at(t);
      s.position.row(index(Joint::HandRight)) += right_at(t);
      for (int k = 0; k < kJointCount; ++k)
        for (int a = 0; a < 3; ++a) s.position(k, a) += jitter(rng);
      scene::step(scene, s, t);
    }
    deform::blend_vertices(c.cache.skin(), c.transforms, X);
    const Eigen::MatrixXd Xp =
        Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(
            X.data(), c.cache.vertex_count(), 3)
            .cast<double>();
    const double diagonal = (hi - lo).norm();
    for (const auto& [h, truth] : {std::pair{head, kLeftMove}, std::pair{tail, kRightMove}}) {
      const std::string& name = character.handles[static_cast<std::size_t>(h)].name;
      const Eigen::RowVector3d want = expected(truth.transpose());
      const Eigen::RowVector3d moved =
          centroid(Xp, regions[static_cast<std::size_t>(h)]) - rest.row(h);
      ASSERT_GT(want.norm(), 0.03 * diagonal);  // a move worth measuring
      ::testing::Test::RecordProperty(
          std::string(deform::solver_name(kind)) + "_" + name + "_error",
          std::to_string((moved - want).norm() / want.norm()));
      EXPECT_LT((moved - want).norm(), 0.2 * want.norm())
          << name << " moved " << moved << " for " << want;
    }
    for (const char* foot :
         {"front_left_foot", "front_right_foot", "hind_left_foot", "hind_right_foot"}) {
      const int h = character.handle_index(foot);
      EXPECT_LT((centroid(Xp, regions[static_cast<std::size_t>(h)]) - rest.row(h)).norm(),
                0.02 * diagonal)
          << foot << " follows a foot that stood still";
    }
  }
  fs::remove_all(shipped.character.cache.parent_path());
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, EndToEnd,
                         ::testing::Values(deform::SolverKind::arap, deform::SolverKind::paper),
                         [](const auto& param_info) {
                           return std::string(deform::solver_name(param_info.param));
                         });

}  // namespace
}  // namespace mimic::motion
