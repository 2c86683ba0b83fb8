// End to end from a simulated recording: the Kinect simulator (firmware/simulate) plays a CMU
// motion-capture clip on a rigged body in front of the sensor model; its truth joints (camera
// space, mm: what the skeleton fit aims for) drive the shipped armadillo with its mirror preset
// through the joint filter, the mapping and the reduced solver (a cache baked here), and the
// hands and head of the deformed mesh follow the visitor's joints frame by frame.
#include <gtest/gtest.h>

#include "firmware/config/config.hpp"
#include "firmware/config/handle_regions.hpp"
#include "firmware/config/validate.hpp"
#include "firmware/deform/bake.hpp"
#include "firmware/deform/blend.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/deform/solver_quality.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "firmware/motion/motion.hpp"
#include "firmware/simulate/kinect_simulator.hpp"
#include "tests/motion/shipped_scene.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::motion {
namespace {

namespace fs = std::filesystem;

TEST(EndToEndSimulated, ArmadilloMirrorFollowsACmuClip) {
  const fs::path clip_file = "/usr/share/assimp/models/BVH/01_03.bvh";
  if (!fs::exists(clip_file))
    MIMIC_WITHOUT_TEST_DATA() << "assimp-testmodels not installed (" << clip_file << ")";
  if (const std::string missing = e2e::shipped_samples_missing("armadillo"); !missing.empty())
    MIMIC_WITHOUT_TEST_DATA() << missing;
  const auto shipped = e2e::load_shipped_scene("armadillo", "mirror", "simulated-e2e");
  auto& [character, preset, cache, mesh, regions, rest, lo, hi, motion, solver] = *shipped;
  std::vector<float> T = deform::identity_transforms(cache.transform_count());
  std::vector<float> X(static_cast<std::size_t>(cache.vertex_count()) * 3);

  const simulate::BvhClip clip = simulate::read_bvh(clip_file);
  const geometry::TriMesh body = geometry::read_off(simulate::find_body_mesh(""));
  simulate::SceneOptions scene;
  scene.noise = false;
  simulate::KinectSimulator sim(clip, body, scene);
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
  std::vector<double> error2(followed.size(), 0), motion2(followed.size(), 0);
  for (int k = 0; k < frames; ++k) {
    sim.render(k, frame);
    Skeleton s;
    s.tracked = true;
    s.position = frame.truth;
    s.state.fill(JointState::Tracked);
    const double t = k / simulate::kSimulatedFps;
    solver->solve(motion_step(motion, s, t), T);
    if (k == 0) first = frame.truth;
    if (k < 10) continue;  // the filter and the height estimate settle
    deform::blend_vertices(cache.skin(), T, X);
    for (std::size_t f = 0; f < followed.size(); ++f) {
      const auto& fo = followed[f];
      // The joint's truth move relative to the hips since the first frame, mapped as
      // retarget.hpp says (the setup's A_i, the mask and scale, 1/u with u the visitor's height
      // as estimated): where the handle should be.
      const Eigen::Vector3d d =
          ((frame.truth.row(fo.joint) - frame.truth.row(0)) - (first.row(fo.joint) - first.row(0)))
              .transpose();
      const Eigen::Vector3d want =
          motion.setup.to_model[static_cast<std::size_t>(fo.row)] *
          motion.setup.mask_scale[static_cast<std::size_t>(fo.row)].cwiseProduct(d) /
          motion.state.visitor_height;
      Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
      for (int v : regions[static_cast<std::size_t>(fo.region)])
        c += Eigen::RowVector3d(X[3 * v], X[3 * v + 1], X[3 * v + 2]).cast<double>();
      c /= static_cast<double>(regions[static_cast<std::size_t>(fo.region)].size());
      const Eigen::Vector3d moved = (c - rest.row(fo.region)).transpose();
      error2[f] += (moved - want).squaredNorm();
      motion2[f] += want.squaredNorm();
    }
  }
  for (std::size_t f = 0; f < followed.size(); ++f) {
    const auto& name = character.handles[static_cast<std::size_t>(followed[f].region)].name;
    const double relative = std::sqrt(error2[f] / motion2[f]);
    ::testing::Test::RecordProperty(name + "_rms_relative_error", std::to_string(relative));
    ::testing::Test::RecordProperty(
        name + "_rms_move_of_diagonal",
        std::to_string(std::sqrt(motion2[f] / (frames - 10)) / (hi - lo).norm()));
    EXPECT_GT(std::sqrt(motion2[f] / (frames - 10)), 0.005 * (hi - lo).norm()) << name << " moved";
    EXPECT_LT(relative, 0.1) << name;  // measured 1.4-3 % (filter lag, solver residual)
  }
  fs::remove_all(character.cache.parent_path());
}

}  // namespace
}  // namespace mimic::motion
