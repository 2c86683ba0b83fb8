// End to end from a simulated recording: the Kinect simulator (firmware/simulate) plays a CMU
// motion-capture clip on a rigged body in front of the sensor model; its truth joints (camera
// space, mm: what the skeleton fit aims for) drive the shipped armadillo with its mirror preset
// through the scene set-up mimicd runs (firmware/scene: the joint filter, the mapping and the
// reduced solver on a cache baked here), with the default solver (arap) and the paper's side by
// side, and the hands and head of the deformed mesh follow the visitor's joints frame by frame.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "firmware/config/config.hpp"
#include "firmware/deform/blend.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "firmware/motion/motion.hpp"
#include "firmware/scene/scene.hpp"
#include "firmware/simulate/kinect_simulator.hpp"
#include "tests/scene/shipped_character.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::motion {
namespace {

namespace fs = std::filesystem;

constexpr std::array<deform::SolverKind, 2> kKinds = {deform::SolverKind::arap,
                                                      deform::SolverKind::paper};

TEST(EndToEndSimulated, ArmadilloMirrorFollowsACmuClip) {
  const fs::path clip_file = "/usr/share/assimp/models/BVH/01_03.bvh";
  if (!fs::exists(clip_file))
    MIMIC_WITHOUT_TEST_DATA() << "assimp-testmodels not installed (" << clip_file << ")";
  if (const std::string missing = test::shipped_samples_missing("armadillo"); !missing.empty())
    MIMIC_WITHOUT_TEST_DATA() << missing;
  const test::ShippedCharacter shipped =
      test::bake_shipped("armadillo", {"mirror"}, "motion/simulated-e2e");
  std::array<scene::Scene, kKinds.size()> scenes;
  for (std::size_t i = 0; i < kKinds.size(); ++i) {
    scene::SceneOptions options;
    options.solver = kKinds[i];
    std::vector<scene::CharacterScene> characters;
    characters.push_back(scene::prepare_character(shipped.character, shipped.presets, options));
    scenes[i] = scene::make_scene(std::move(characters));
  }
  // The set-up is the same for both kinds; the solver alone differs.
  const scene::CharacterScene& c = scene::current_character(scenes[0]);
  const config::Character& character = c.character;
  const Motion& motion = c.presets[0].motion;
  std::vector<float> X(static_cast<std::size_t>(c.cache.vertex_count()) * 3);

  const simulate::BvhClip clip = simulate::read_bvh(clip_file);
  const geometry::TriMesh body = geometry::read_off(simulate::find_body_mesh(""));
  simulate::SceneOptions simulated;
  simulated.noise = false;
  simulate::KinectSimulator sim(clip, body, simulated);
  const int frames = std::min(sim.frame_count(), 90);
  ASSERT_GT(frames, 30);

  // For each mapped handle: its solver row and the visitor's joint that drives it (mirrored).
  struct Followed {
    int row;     // in motion.setup.handles
    int region;  // character handle index
    int joint;   // the visitor's joint (after the mirror)
  };
  std::vector<Followed> followed;
  for (std::size_t i = 0; i < motion.setup.handles.size(); ++i)
    if (motion.setup.rows[i].size() == 1)
      followed.push_back(
          {static_cast<int>(i), motion.setup.handles[i], motion.setup.rows[i][0].first});
  ASSERT_EQ(followed.size(), 3u);  // both hands and the head

  simulate::SimulatedFrame frame;
  Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor> first;
  std::array<std::vector<double>, kKinds.size()> error2, motion2;
  for (std::size_t i = 0; i < kKinds.size(); ++i) {
    error2[i].assign(followed.size(), 0);
    motion2[i].assign(followed.size(), 0);
  }
  for (int k = 0; k < frames; ++k) {
    sim.render(k, frame);
    Skeleton s;
    s.tracked = true;
    s.position = frame.truth;
    s.state.fill(JointState::Tracked);
    const double t = k / simulate::kSimulatedFps;
    if (k == 0) first = frame.truth;
    for (std::size_t i = 0; i < kKinds.size(); ++i) {
      const std::span<const float> T = scene::step(scenes[i], s, t);
      if (k < 10) continue;  // the filter and the height estimate settle
      const scene::CharacterScene& ci = scene::current_character(scenes[i]);
      const Motion& mi = ci.presets[0].motion;
      deform::blend_vertices(ci.cache.skin(), T, X);
      for (std::size_t f = 0; f < followed.size(); ++f) {
        const auto& fo = followed[f];
        // The joint's truth move relative to the hips since the first frame, mapped as
        // retarget.hpp says (the setup's A_i, the mask and scale, 1/u with u the visitor's
        // height as estimated): where the handle should be.
        const Eigen::Vector3d d = ((frame.truth.row(fo.joint) - frame.truth.row(0)) -
                                   (first.row(fo.joint) - first.row(0)))
                                      .transpose();
        const Eigen::Vector3d want =
            mi.setup.to_model[static_cast<std::size_t>(fo.row)] *
            mi.setup.mask_scale[static_cast<std::size_t>(fo.row)].cwiseProduct(d) /
            mi.state.visitor_height;
        Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
        const config::Region& region = ci.regions[static_cast<std::size_t>(fo.region)];
        for (const int v : region) {
          const auto p = static_cast<std::size_t>(v);
          centroid += Eigen::RowVector3d(X[3 * p], X[3 * p + 1], X[3 * p + 2]).cast<double>();
        }
        centroid /= static_cast<double>(region.size());
        const Eigen::Vector3d moved = (centroid - ci.rest.row(fo.region)).transpose();
        error2[i][f] += (moved - want).squaredNorm();
        motion2[i][f] += want.squaredNorm();
      }
    }
  }
  const double diagonal = (c.rest_max - c.rest_min).norm();
  for (std::size_t i = 0; i < kKinds.size(); ++i) {
    const std::string kind(deform::solver_name(kKinds[i]));
    for (std::size_t f = 0; f < followed.size(); ++f) {
      const auto& name = character.handles[static_cast<std::size_t>(followed[f].region)].name;
      const double relative = std::sqrt(error2[i][f] / motion2[i][f]);
      const double rms_move = std::sqrt(motion2[i][f] / (frames - 10));
      ::testing::Test::RecordProperty(kind + "_" + name + "_rms_relative_error",
                                      std::to_string(relative));
      ::testing::Test::RecordProperty(kind + "_" + name + "_rms_move_of_diagonal",
                                      std::to_string(rms_move / diagonal));
      EXPECT_GT(rms_move, 0.005 * diagonal) << kind << " " << name << " moved";
      EXPECT_LT(relative, 0.1) << kind << " " << name;  // filter lag, solver residual
    }
  }
  fs::remove_all(shipped.character.cache.parent_path());
}

}  // namespace
}  // namespace mimic::motion
