#pragma once
// Pictures of simulated frames, to look at what the simulator made (`mimic simulate --preview`):
//   depth_preview   the raw depth in grey (near bright, holes dark purple), each person's pixels
//                   tinted with their colour when labels are given (0 green, 1 orange, 2 blue,
//                   ...), and every person's truth skeleton: bones in their colour, joints white
//                   where visible and red where not
//   label_preview   each body pixel coloured by the body part its vertex belongs to (the bone of
//                   the vertex's largest rig weight), nobody black: the labels a detector trains on
//   contact_sheet   frames side by side at half size, four to a row
// RGB images, 8 bits, top row first, row-major (render::Image's layout).
#include <cstdint>
#include <span>
#include <vector>

#include "firmware/capture/sensor_model.hpp"
#include "firmware/simulate/kinect_simulator.hpp"

namespace mimic::simulate {

struct PreviewImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

PreviewImage depth_preview(const capture::Intrinsics& K, const SimulatedFrame& frame,
                           const FrameLabels* labels);
// rig(p) of the simulator for each person id.
PreviewImage label_preview(const KinectSimulator& sim, const FrameLabels& labels);
PreviewImage contact_sheet(std::span<const PreviewImage> frames);

}  // namespace mimic::simulate
