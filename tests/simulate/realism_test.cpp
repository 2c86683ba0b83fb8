// The simulator against a real Kinect v1: three statistics of raw frames (capture/depth_statistics
// .hpp) for a simulated dump with clutter and for ../shared/data/kinect/openiss-standing (skipped
// when absent), printed side by side. The simulator's must put the holes on the same side of near
// objects and be within a factor of 2 of the real recording's:
//   - the share of edge holes on the right of near objects (the projector's shadow side);
//   - the RMS of raw disparity minus the mean of its 4 neighbours on smooth surfaces;
//   - the fraction of holes among pixels within 3 columns of a depth edge.
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "firmware/capture/depth_statistics.hpp"
#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/simulate/kinect_simulator.hpp"
#include "tests/simulate/simulate_fixtures.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::simulate {
namespace {

capture::DepthStatistics recording_statistics(const std::filesystem::path& dir) {
  const capture::DumpIndex index = capture::validate_dump(dir);
  capture::DepthStatistics s;
  for (const auto& e : index.entries)
    if (e.type == 'd')
      capture::accumulate_depth_statistics(capture::read_depth_file(dir / e.file), s);
  return s;
}

capture::DepthStatistics simulated_statistics(const char* clip_name, std::uint64_t seed,
                                              int frames) {
  const BvhClip clip = read_bvh(test::bvh_path(clip_name));
  SceneOptions o;
  o.clutter = true;
  o.seed = seed;
  KinectSimulator sim(clip, test::man(), o);
  capture::DepthStatistics s;
  SimulatedFrame f;
  for (int k = 0; k < frames; ++k) {
    sim.render(k * 3, f);
    capture::accumulate_depth_statistics(f.raw, s);
  }
  return s;
}

TEST(Realism, SimulatedHolesAndNoiseMatchARealKinect) {
  const auto dir = test::openiss_path();
  if (!std::filesystem::exists(dir / "INDEX.txt"))
    MIMIC_WITHOUT_TEST_DATA() << "shared data absent: " << dir;
  const capture::DepthStatistics real = recording_statistics(dir);
  capture::DepthStatistics sim = simulated_statistics("01_01.bvh", 3, 10);
  sim.add(simulated_statistics("Boxing_Toes.bvh", 4, 10));
  std::printf("%-44s %12s %12s\n", "statistic", "simulated", "openiss");
  std::printf("%-44s %12.0f %12.0f\n", "depth edges found", sim.edge_count, real.edge_count);
  std::printf("%-44s %12.3f %12.3f\n", "edge holes on the right of near objects", sim.right_share(),
              real.right_share());
  std::printf("%-44s %12.3f %12.3f\n", "raw disparity - 4-neighbour mean (RMS)",
              sim.disparity_noise(), real.disparity_noise());
  std::printf("%-44s %12.3f %12.3f\n", "holes within 3 columns of an edge",
              sim.edge_hole_fraction(), real.edge_hole_fraction());
  ASSERT_GT(real.edge_count, 1000);
  ASSERT_GT(sim.edge_count, 1000);
  // Same side: both recordings' shadows fall on the same side (the real one: the left).
  EXPECT_EQ(sim.right_share() > 0.5, real.right_share() > 0.5);
  // Lopsidedness (the minority side's share) within a factor of 2.
  auto minority = [](const capture::DepthStatistics& s) {
    return std::min(s.right_share(), 1 - s.right_share());
  };
  EXPECT_LE(minority(sim), 2 * minority(real));
  EXPECT_GE(minority(sim), minority(real) / 2);
  EXPECT_LE(sim.disparity_noise(), 2 * real.disparity_noise());
  EXPECT_GE(sim.disparity_noise(), real.disparity_noise() / 2);
  EXPECT_LE(sim.edge_hole_fraction(), 2 * real.edge_hole_fraction());
  EXPECT_GE(sim.edge_hole_fraction(), real.edge_hole_fraction() / 2);
}

// Without its sensor model the simulator would fail the comparison: exact depth has no holes at
// edges and only quantization noise (this keeps the statistics honest judges).
TEST(Realism, ExactDepthHasNoShadowHoles) {
  const BvhClip clip = read_bvh(test::bvh_path("01_01.bvh"));
  SceneOptions o;
  o.clutter = true;
  o.noise = false;
  KinectSimulator sim(clip, test::man(), o);
  capture::DepthStatistics s;
  SimulatedFrame f;
  sim.render(0, f);
  capture::accumulate_depth_statistics(f.raw, s);
  EXPECT_GT(s.edge_count, 100);
  EXPECT_LT(s.edge_hole_fraction(), 0.02);
  EXPECT_LT(s.holes_left + s.holes_right, 0.05 * s.edge_pixels);
}

}  // namespace
}  // namespace mimic::simulate
