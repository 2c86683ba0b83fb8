#pragma once
// What a depth source delivers, one frame at a time (Kinect v1, 640x480, 30 Hz).
//   raw  480*640 row-major 11-bit disparity as libfreenect's FREENECT_DEPTH_11BIT gives it;
//        kNoReading (2047) where the sensor saw nothing
//   mm   480*640 row-major depth in millimetres along the optical axis (0 = no reading), derived
//        from raw through the sensor model (capture/sensor_model.hpp)
//   rgb  480*640*3 bytes when the source was asked for colour, else empty
#include <array>
#include <chrono>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace mimic::capture {

inline constexpr int kDepthWidth = 640;
inline constexpr int kDepthHeight = 480;
inline constexpr int kDepthPixels = kDepthWidth * kDepthHeight;
inline constexpr std::uint16_t kNoReading = 2047;
inline constexpr std::uint16_t kMaxDisparity = 2047;
// The Kinect's device clock: 60 MHz, about 2,000,000 ticks a frame; 32 bits wrap every 71.6 s.
inline constexpr double kDeviceTicksPerSecond = 60.0e6;

// The accelerometer and tilt motor state, field for field as libfreenect's freenect_raw_tilt_state
// (and so as fakenect's 12-byte a-*.dump files): accelerometer counts (819 a g), the motor angle in
// half degrees, the motor status (0 stopped, 1 at limit, 4 moving).
struct AccelSample {
  std::int16_t ax = 0, ay = 0, az = 0;
  std::int8_t tilt_half_degrees = 0;
  std::int32_t tilt_status = 0;
};
inline constexpr int kAccelDumpBytes = 12;
inline constexpr double kAccelCountsPerG = 819.0;
inline constexpr double kStandardGravity = 9.80665;

struct DepthFrame {
  std::uint32_t device_timestamp = 0;  // the device clock as the callback got it (60 MHz ticks)
  std::uint64_t timestamp_us = 0;      // the device clock unwrapped, in microseconds
  std::uint64_t sequence = 0;          // 0, 1, 2, ... in arrival order since the source started
  // When the source received it (a device callback, a file read): where a frame's latency starts.
  std::chrono::steady_clock::time_point arrival{};
  std::vector<std::uint16_t> raw;  // kDepthPixels
  std::vector<std::uint16_t> mm;   // kDepthPixels
  std::vector<std::uint8_t> rgb;   // kDepthPixels * 3, or empty
  AccelSample accel;               // the last accelerometer reading before this frame
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  // m/s^2, camera axes; zero = no reading yet
  double tilt_degrees = 0;                            // motor angle, positive looking up
};

}  // namespace mimic::capture
