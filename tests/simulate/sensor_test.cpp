// The Kinect v1 sensor model as the simulator applies it (depth_sensor.hpp) to scenes drawn here:
// quantization steps follow the disparity formula, the projector's shadow leaves a band of holes of
// the predicted width on the predicted side of a near edge, the noise sigma at 1, 2 and 3 m is the
// model's within 30 %, grazing and out-of-range surfaces give no reading.
#include "firmware/simulate/depth_sensor.hpp"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "firmware/capture/sensor_model.hpp"
#include "firmware/core/index.hpp"

namespace mimic::simulate {
namespace {
using capture::kDepthHeight;
using capture::kDepthPixels;
using capture::kDepthWidth;
using capture::kNoReading;
using FloatVertices = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

// A plane n . p = d seen from the camera and from the projector (eye at kProjectorOffsetMm on x).
struct Scene {
  capture::Intrinsics K;
  DepthImage camera, projector;
  Scene() {
    camera.clear();
    projector.clear();
  }
  void plane(const Eigen::Vector3d& n, double d) {
    draw_plane(K, n, d, camera, true);
    // In the projector's frame p' = p - e: n . p' = d - n . e.
    draw_plane(K, n, d - n.x() * kProjectorOffsetMm, projector, false);
  }
  // An axis-aligned rectangle facing the camera at depth z.
  void card(float x0, float x1, float y0, float y1, float z) {
    FloatVertices V(4, 3);
    V << x0, y0, z, x1, y0, z, x1, y1, z, x0, y1, z;
    geometry::Faces F(2, 3);
    F << 0, 1, 2, 0, 2, 3;
    draw_triangles(K, V, F, camera, true);
    V.col(0).array() -= static_cast<float>(kProjectorOffsetMm);
    draw_triangles(K, V, F, projector, false);
  }
  std::vector<std::uint16_t> sense(bool noise, std::uint64_t seed) {
    std::vector<std::uint16_t> raw;
    sense_depth(K, camera, projector, noise, seed, scratch, raw);
    return raw;
  }
  SensorScratch scratch;
};

TEST(DepthSensor, QuantizationStepFollowsTheDisparityFormula) {
  // A floor 1 m below the camera, tilted into view: depth grows smoothly down the image's rows.
  for (double z : {1000.0, 2000.0, 3000.0}) {
    Scene s;
    // A plane slanting away: depth z at the image centre, rising 40 % across the image's columns.
    const Eigen::Vector3d n = Eigen::Vector3d(0.25, 0, 1).normalized();
    s.plane(n, n.z() * z);
    const auto raw = s.sense(false, 1);
    std::set<std::uint16_t> values;
    const int v = kDepthHeight / 2;
    for (int u = 0; u < kDepthWidth; ++u) {
      const std::uint16_t r = raw[to_size(v * kDepthWidth + u)];
      if (std::abs(capture::disparity_to_mm(r) - z) < 0.05 * z) values.insert(r);
    }
    ASSERT_GT(values.size(), 5u) << z;
    // Every raw value in the band appears (one step at a time), and a step is 0.00307 z^2 m.
    EXPECT_EQ(*values.rbegin() - *values.begin() + 1, static_cast<int>(values.size())) << z;
    const double step =
        (capture::disparity_to_mm(*values.begin()) - capture::disparity_to_mm(*values.rbegin())) /
        static_cast<double>(values.size() - 1);
    const double formula = -capture::kDisparityScale * (z / 1000) * (z / 1000) * 1000;
    EXPECT_NEAR(std::abs(step), formula, 0.06 * formula) << z;
  }
}

TEST(DepthSensor, ProjectorShadowIsABandOfHolesLeftOfANearEdge) {
  // A card at 1.5 m in front of a wall at 3 m: the projector 75 mm to the camera's right (-x)
  // cannot light the wall just left (small u) of the card's left edge: fx b (1/1.5 - 1/3) = 14.9
  // columns. The card's right edge casts no shadow.
  Scene s;
  s.plane(Eigen::Vector3d::UnitZ(), 3000);
  s.card(-300, 300, -300, 300, 1500);
  const double expected = s.K.fx * capture::kProjectorBaselineMm * (1 / 1500.0 - 1 / 3000.0);
  double left = 0, right = 0;
  int rows = 0;
  const auto raw = s.sense(true, 7);
  for (int v = 200; v < 280; ++v) {
    const std::uint16_t* r = raw.data() + v * kDepthWidth;
    auto near = [&](int u) { return r[u] != kNoReading && capture::disparity_to_mm(r[u]) < 2000; };
    auto far = [&](int u) { return r[u] != kNoReading && capture::disparity_to_mm(r[u]) > 2500; };
    int u0 = 0, u1 = kDepthWidth - 1;
    while (u0 < kDepthWidth && !near(u0)) ++u0;
    while (u1 >= 0 && !near(u1)) --u1;
    ASSERT_LT(u0, u1);
    int a = u0 - 1, b = u1 + 1;
    while (a >= 0 && !far(a)) --a;
    while (b < kDepthWidth && !far(b)) ++b;
    left += u0 - 1 - a;
    right += b - u1 - 1;
    ++rows;
  }
  left /= rows;
  right /= rows;
  EXPECT_NEAR(left, expected, 2.0) << "holes left of the card";
  EXPECT_LT(right, 1.5) << "holes right of the card: only edge erosion";
}

TEST(DepthSensor, NoiseSigmaAtOneTwoAndThreeMetresIsTheModels) {
  for (double z : {1000.0, 2000.0, 3000.0}) {
    Scene s;
    s.plane(Eigen::Vector3d::UnitZ(), z);
    // Per-pixel standard deviation over frames (the quantized depth), in a central patch.
    constexpr int kFrames = 24;
    std::vector<double> sum(kDepthPixels, 0), sum2(kDepthPixels, 0);
    for (std::uint64_t f = 0; f < kFrames; ++f) {
      const auto raw = s.sense(true, 100 + f);
      for (std::size_t i = 0; i < kDepthPixels; ++i) {
        const double mm = capture::disparity_to_mm(raw[i]);
        sum[i] += mm;
        sum2[i] += mm * mm;
      }
    }
    double var = 0;
    int n = 0;
    for (int v = 190; v < 290; ++v)
      for (int u = 270; u < 370; ++u) {
        const std::size_t i = to_size(v * kDepthWidth + u);
        const double mean = sum[i] / kFrames;
        var += (sum2[i] / kFrames - mean * mean) * kFrames / (kFrames - 1);
        ++n;
      }
    const double sigma = std::sqrt(var / n);
    const double model = capture::axial_noise_sigma_mm(z);
    EXPECT_NEAR(sigma, model, 0.3 * model) << "at " << z << " mm";
  }
}

TEST(DepthSensor, GrazingAndOutOfRangeSurfacesGiveNoReading) {
  auto readings = [](const std::vector<std::uint16_t>& raw) {
    int n = 0;
    for (std::uint16_t r : raw) n += r != kNoReading;
    return n;
  };
  {
    Scene s;
    s.plane(Eigen::Vector3d::UnitZ(), 5000);  // beyond 4.5 m
    EXPECT_EQ(readings(s.sense(true, 1)), 0);
  }
  {
    Scene s;
    s.plane(Eigen::Vector3d::UnitZ(), 400);  // nearer than 0.5 m
    EXPECT_EQ(readings(s.sense(true, 1)), 0);
  }
  {
    // A plane seen at 85 degrees near the image centre (cos 0.087 < cos 83): no reading there.
    Scene s;
    const double a = 85 * M_PI / 180;
    const Eigen::Vector3d n(std::sin(a), 0, std::cos(a));
    s.plane(n, n.z() * 2000);
    const auto raw = s.sense(true, 1);
    int centre = 0;
    for (int v = 200; v < 280; ++v) centre += raw[to_size(v * kDepthWidth + 340)] != kNoReading;
    EXPECT_EQ(centre, 0);
    // The same plane at 40 degrees: read everywhere in that column's centre.
    Scene t;
    const double b = 40 * M_PI / 180;
    const Eigen::Vector3d m(std::sin(b), 0, std::cos(b));
    t.plane(m, m.z() * 2000);
    const auto raw2 = t.sense(true, 1);
    int read = 0;
    for (int v = 200; v < 280; ++v) read += raw2[to_size(v * kDepthWidth + 340)] != kNoReading;
    EXPECT_EQ(read, 80);
  }
}

TEST(DepthSensor, IsDeterministicForASeed) {
  Scene s;
  s.plane(Eigen::Vector3d::UnitZ(), 2000);
  s.card(-100, 100, -100, 100, 1200);
  EXPECT_EQ(s.sense(true, 5), s.sense(true, 5));
  EXPECT_NE(s.sense(true, 5), s.sense(true, 6));
}

}  // namespace
}  // namespace mimic::simulate
