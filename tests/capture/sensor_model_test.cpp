#include "firmware/capture/sensor_model.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace mimic::capture {
namespace {

TEST(SensorModel, DisparityRoundTripsThroughDepth) {
  for (int raw = 0; raw < 1080; raw += 7) {
    const double mm = disparity_to_mm(static_cast<std::uint16_t>(raw));
    ASSERT_GT(mm, 0);
    EXPECT_EQ(mm_to_disparity(mm), raw) << "raw " << raw;
  }
  EXPECT_EQ(disparity_to_mm(kNoReading), 0);
  EXPECT_EQ(mm_to_disparity(0), kNoReading);
  EXPECT_EQ(mm_to_disparity(-5), kNoReading);
}

// Garbage and a covered sensor have (next to) nothing in range; a scene does.
TEST(SensorModel, InRangeFractionOfGarbageAndOfAScene) {
  std::vector<std::uint16_t> raw(kDepthPixels, 0), mm(kDepthPixels);
  disparity_to_mm(raw, mm);
  EXPECT_EQ(in_range_fraction(mm), 0) << "all 0 is " << mm[0] << " mm, nearer than the range";
  raw.assign(kDepthPixels, kNoReading);
  disparity_to_mm(raw, mm);
  EXPECT_EQ(in_range_fraction(mm), 0);
  raw.assign(kDepthPixels, mm_to_disparity(2000));
  for (int i = 0; i < kDepthPixels / 4; ++i) raw[static_cast<std::size_t>(i)] = kNoReading;
  disparity_to_mm(raw, mm);
  EXPECT_DOUBLE_EQ(in_range_fraction(mm), 0.75);
  EXPECT_EQ(in_range_fraction({}), 0);
}

TEST(SensorModel, QuantizationStepFollowsTheDisparityFormula) {
  // dz/draw = -kDisparityScale z^2 (z in m): about 3 mm at 1 m, 12 mm at 2 m, 28 mm at 3 m.
  for (double z : {1000.0, 2000.0, 3000.0, 4000.0}) {
    const std::uint16_t r = mm_to_disparity(z);
    const double step = disparity_to_mm(r + 1) - disparity_to_mm(r);
    const double formula = -kDisparityScale * (z / 1000.0) * (z / 1000.0) * 1000.0;
    EXPECT_NEAR(step, formula, 0.03 * formula) << "z " << z;
  }
  EXPECT_NEAR(disparity_to_mm(mm_to_disparity(1000) + 1) - disparity_to_mm(mm_to_disparity(1000)),
              3.1, 0.2);
  EXPECT_NEAR(disparity_to_mm(mm_to_disparity(3000) + 1) - disparity_to_mm(mm_to_disparity(3000)),
              28, 1.5);
}

TEST(SensorModel, TableMatchesTheFormula) {
  const auto& t = disparity_table();
  EXPECT_EQ(t[kNoReading], 0);
  EXPECT_EQ(t[600], std::lround(disparity_to_mm(600)));
  std::vector<std::uint16_t> raw = {600, 2047, 900}, mm(3);
  disparity_to_mm(raw, mm);
  EXPECT_EQ(mm[1], 0);
  EXPECT_EQ(mm[2], t[900]);
}

TEST(SensorModel, ProjectionFollowsTheSkeletonConvention) {
  const Intrinsics K;
  // Left of the image centre (small u) is +x (the sensor's left), top (small v) is +y.
  const Eigen::Vector3d p = back_project(K, 100, 50, 2000);
  EXPECT_GT(p.x(), 0);
  EXPECT_GT(p.y(), 0);
  EXPECT_NEAR(p.x(), (339.5 - 100) * 2000 / 594.21, 1e-9);
  const Eigen::Vector2d uv = project(K, p);
  EXPECT_NEAR(uv.x(), 100, 1e-9);
  EXPECT_NEAR(uv.y(), 50, 1e-9);
}

TEST(SensorModel, AccelerometerMatchesTilt) {
  for (double tilt : {-20.0, 0.0, 15.0}) {
    const AccelSample a = accel_for_tilt(tilt);
    EXPECT_EQ(a.tilt_half_degrees, std::lround(2 * tilt));
    const Eigen::Vector3d g = gravity_from_accel(a);
    EXPECT_NEAR(g.norm(), kStandardGravity, 0.02);
    // Gravity points down in the world; tilted up by t the camera sees it at t below -y.
    EXPECT_NEAR(std::atan2(-g.z(), -g.y()) * 180 / M_PI, tilt, 0.1);
  }
}

TEST(SensorModel, NoiseGrowsWithTheSquareOfDepth) {
  EXPECT_NEAR(axial_noise_sigma_mm(1000), 1.425, 1e-9);
  EXPECT_NEAR(axial_noise_sigma_mm(3000) / axial_noise_sigma_mm(1000), 9.0, 1e-9);
}

}  // namespace
}  // namespace mimic::capture
