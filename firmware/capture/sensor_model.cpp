#include "firmware/capture/sensor_model.hpp"

#include <cmath>

namespace mimic::capture {

double disparity_to_mm(std::uint16_t raw) {
  if (raw >= kNoReading) return 0;
  const double inv = raw * kDisparityScale + kDisparityOffset;
  if (inv <= 0) return 0;  // past the far end of the formula (raw >= 1085)
  return 1000.0 / inv;
}

double mm_to_disparity_real(double z_mm) {
  return (1000.0 / z_mm - kDisparityOffset) / kDisparityScale;
}

std::uint16_t mm_to_disparity(double z_mm) {
  if (!(z_mm > 0)) return kNoReading;
  const double d = std::round(mm_to_disparity_real(z_mm));
  if (d < 0 || d >= kNoReading) return kNoReading;
  return static_cast<std::uint16_t>(d);
}

namespace {
DisparityTable make_table() {
  DisparityTable t{};
  for (std::size_t r = 0; r < t.size(); ++r) {
    const double mm = disparity_to_mm(static_cast<std::uint16_t>(r));
    t[r] = mm > 65535.0 ? 0 : static_cast<std::uint16_t>(std::lround(mm));
  }
  return t;
}
}  // namespace

const DisparityTable& disparity_table() {
  static const DisparityTable table = make_table();  // immutable after first use
  return table;
}

void disparity_to_mm(std::span<const std::uint16_t> raw, std::span<std::uint16_t> mm) {
  const DisparityTable& t = disparity_table();
  for (std::size_t i = 0; i < raw.size() && i < mm.size(); ++i) mm[i] = t[raw[i] & 2047];
}

double in_range_fraction(std::span<const std::uint16_t> mm) {
  if (mm.empty()) return 0;
  std::size_t seen = 0;
  for (const std::uint16_t z : mm) seen += z >= kMinRangeMm && z <= kMaxRangeMm;
  return static_cast<double>(seen) / static_cast<double>(mm.size());
}

double axial_noise_sigma_mm(double z_mm) {
  return 1.425e-6 * z_mm * z_mm;
}

Eigen::Vector3d back_project(const Intrinsics& K, double u, double v, double z_mm) {
  return {(K.cx - u) * z_mm / K.fx, (K.cy - v) * z_mm / K.fy, z_mm};
}

Eigen::Vector2d project(const Intrinsics& K, const Eigen::Vector3d& p) {
  return {K.cx - K.fx * p.x() / p.z(), K.cy - K.fy * p.y() / p.z()};
}

AccelSample accel_for_tilt(double tilt_degrees) {
  const double t = tilt_degrees * M_PI / 180.0;
  AccelSample a;
  a.ax = 0;
  a.ay = static_cast<std::int16_t>(std::lround(kAccelCountsPerG * std::cos(t)));
  a.az = static_cast<std::int16_t>(std::lround(kAccelCountsPerG * std::sin(t)));
  a.tilt_half_degrees = static_cast<std::int8_t>(std::lround(2.0 * tilt_degrees));
  a.tilt_status = 0;
  return a;
}

Eigen::Vector3d gravity_from_accel(const AccelSample& a) {
  return -Eigen::Vector3d(a.ax, a.ay, a.az) * (kStandardGravity / kAccelCountsPerG);
}

}  // namespace mimic::capture
