#pragma once
// What the Kinect v1 makes of a scene (the sensor half of the simulator): from the IR camera's
// and the projector's z-buffers (depth_render.hpp) to raw 11-bit disparity, following the sensor
// model of capture/sensor_model.hpp and docs of the real device:
//   - out of range (outside 0.5 .. 4.5 m): no reading;
//   - projector shadow: a point the projector (kProjectorOffsetMm beside the camera, same row) sees
//     behind a nearer surface gets no speckle, so no reading: a band of holes beside near objects'
//     edges, fx b (1/z_near - 1/z_far) columns wide, on their left in the image;
//   - grazing incidence: readings thin out past 75 degrees and vanish past 83;
//   - eroded edges: a pixel on a near surface's boundary drops out with probability 1/2, the next
//     one in with 1/4;
//   - axial noise 1.425e-6 z^2 mm (1 sigma; Khoshelham & Elberink 2012), more at grazing angles,
//     spatially correlated like the block matching it comes from (80 % of the variance shared over
//     3x3 pixels), then quantized to the disparity step (0.00307 z^2 m).
// noise = false keeps only range and quantization (exact depth).
#include <cstdint>
#include <vector>

#include "firmware/capture/sensor_model.hpp"
#include "firmware/simulate/depth_render.hpp"

namespace mimic::simulate {

// The projector's position on the camera's x axis (mm): on the sensor's right (-x), so shadows
// fall on the left (small u) of near objects, as a real Kinect v1 shows (openiss-standing).
inline constexpr double kProjectorOffsetMm = -capture::kProjectorBaselineMm;

// Buffers reused from frame to frame.
struct SensorScratch {
  std::vector<float> white, smooth, blur;
};

// camera, projector: the scene's z-buffers from the camera and from the projector (same
// intrinsics, eye shifted by kProjectorOffsetMm along x); raw: 480*640 disparities out.
// Deterministic for a seed.
void sense_depth(const capture::Intrinsics& K, const DepthImage& camera,
                 const DepthImage& projector, bool noise, std::uint64_t seed,
                 SensorScratch& scratch, std::vector<std::uint16_t>& raw);

}  // namespace mimic::simulate
