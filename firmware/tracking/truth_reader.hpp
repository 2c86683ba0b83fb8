#pragma once
// truth.csv for the fit's measures (`mimic track --truth`, tests/tracking), in the agreed
// version 2:
//   frame,timestamp,person,in_view,HipCenter_x,HipCenter_y,HipCenter_z,...,FootRight_z,visible
// one row per person present per frame (rows of a frame together, ascending person), and the
// version `mimic simulate` writes today (frame,timestamp,HipCenter_x,...,FootRight_z: one visitor,
// person 0, in view when every joint projects into the image within the sensor's range).
// Kept on its own until the simulator's truth.csv module replaces it. Every bad line is an Error
// naming file:line and the column; files over 256 MB and special files are refused.
#include <filesystem>
#include <vector>

#include "firmware/capture/sensor_model.hpp"
#include "firmware/tracking/track_metrics.hpp"

namespace mimic::tracking {

std::vector<TruthFrame> read_truth_csv(const std::filesystem::path& path,
                                       const capture::Intrinsics& K = {});

// Whether all 20 joints project inside the 640x480 image within the sensor's range (in_view).
bool joints_in_view(const Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor>& joints,
                    const capture::Intrinsics& K);

}  // namespace mimic::tracking
