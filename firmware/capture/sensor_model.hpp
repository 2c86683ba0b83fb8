#pragma once
// The Kinect v1 depth sensor model shared by the capture path (raw -> mm), the tracker
// (pixel -> camera space) and the simulator (camera space -> raw, noise, holes).
//
// Camera space is the skeleton's (core/skeleton.hpp): millimetres, z along the optical axis away
// from the sensor, y up, x to the sensor's left; pixel (u, v) with depth z sits at
//   x = (cx - u) z / fx,  y = (cy - v) z / fy.
// Disparity: z[m] = 1 / (raw * kDisparityScale + kDisparityOffset), raw 0..2046, 2047 = no reading;
// one raw step is about 0.00307 z^2 metres (3 mm at 1 m, 12 mm at 2 m, 28 mm at 3 m).
#include <array>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "firmware/capture/depth_frame.hpp"

namespace mimic::capture {

struct Intrinsics {
  double fx = 594.21, fy = 591.04, cx = 339.5, cy = 242.7;  // libfreenect's glpclview values
};

inline constexpr double kDisparityScale = -0.0030711016;
inline constexpr double kDisparityOffset = 3.3309495161;
// The projector sits this far beside the IR camera along camera x (towards the sensor's left when
// seen from the visitor: the shadow it casts falls on the +u side of near objects' right edges).
inline constexpr double kProjectorBaselineMm = 75.0;
// Depth range in which the Kinect v1 reports readings.
inline constexpr double kMinRangeMm = 500.0;
inline constexpr double kMaxRangeMm = 4500.0;

// Depth in mm of one raw disparity (0 for kNoReading or disparities beyond the formula's range).
double disparity_to_mm(std::uint16_t raw);
// The raw disparity whose depth is nearest to z_mm (kNoReading outside the formula's range).
std::uint16_t mm_to_disparity(double z_mm);
// The disparity as a real number (for noise models that perturb before quantizing).
double mm_to_disparity_real(double z_mm);

// A 2048-entry table raw -> mm (rounded), for converting whole frames.
using DisparityTable = std::array<std::uint16_t, 2048>;
const DisparityTable& disparity_table();
// raw (kDepthPixels) -> mm (kDepthPixels), 0 where there is no reading.
void disparity_to_mm(std::span<const std::uint16_t> raw, std::span<std::uint16_t> mm);

// The share of a frame's pixels with a depth in the sensor's range (kMinRangeMm .. kMaxRangeMm):
// near 0 for a covered or blinded sensor and for garbage (all 0 is 300 mm, all 2047 no reading),
// where nobody can be seen. mm: a frame's depths in millimetres (0: none).
double in_range_fraction(std::span<const std::uint16_t> mm);

// Axial noise (1 sigma, mm) at depth z_mm: 1.425e-6 z^2 (Khoshelham & Elberink 2012).
double axial_noise_sigma_mm(double z_mm);

// Pixel (u, v) at depth z_mm -> camera-space point (mm), and back.
Eigen::Vector3d back_project(const Intrinsics& K, double u, double v, double z_mm);
Eigen::Vector2d project(const Intrinsics& K, const Eigen::Vector3d& p_mm);

// The accelerometer reads the specific force (up, 1 g at rest) along the camera axes. mimic reads
// the Kinect's accelerometer axes as the camera axes above; a sensor tilted up by t degrees reads
// (0, cos t, sin t) g.
AccelSample accel_for_tilt(double tilt_degrees);
// Gravity (pointing down, m/s^2) in camera axes from an accelerometer reading.
Eigen::Vector3d gravity_from_accel(const AccelSample& a);

}  // namespace mimic::capture
