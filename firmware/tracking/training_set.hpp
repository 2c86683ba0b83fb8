#pragma once
// What the body-part forest learns from (host side, `mimic train`): simulated recordings
// (firmware/simulate/split.hpp's training side: scenes of rigged bodies driven by motion capture
// or sampled poses, seen through the Kinect sensor model) run through the tracker's own scene
// steps, so the pixels it
// learns from are the ones the tracker will segment at run time (with their cut feet, shadows
// and holes). Per kept frame: the user's feature image and truth joints; per sampled pixel: its
// point and its body part: where the simulator's per-pixel labels show the visitor (person 0),
// the region of the nearest joint along the nearest bone (bones as capsules of anthropometric
// radii; farther than 120 mm from every capsule: not body); elsewhere (another person, the floor,
// a wall the segmentation kept) not body. Frames where the tracker follows someone else are
// skipped.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "firmware/simulate/split.hpp"
#include "firmware/tracking/depth_features.hpp"
#include "firmware/tracking/forest.hpp"

namespace mimic::tracking {

struct TrainingSample {
  std::uint32_t frame = 0;                          // index into TrainingSet::images
  std::uint16_t x = 0, y = 0;                       // feature pixel
  std::uint16_t depth = 0;                          // mm
  std::uint8_t part = 0;                            // kBodyParts
  float inv_m = 0;                                  // 1000 / depth (the features' scale)
  Eigen::Vector3f point = Eigen::Vector3f::Zero();  // camera mm
};

struct TrainingSet {
  std::vector<FeatureCrop> images;
  std::vector<Eigen::Matrix<float, kJointCount, 3, Eigen::RowMajor>> joints;  // camera mm
  std::vector<TrainingSample> samples;
};

struct TrainingSetOptions {
  int pixels_per_frame = 500;
  int stride = 2;  // every stride-th frame of a recording is kept
  std::uint64_t seed = 1;
  int threads = 2;
};

// Simulates each recording, segments it with the tracker's scene steps and samples its user's
// pixels. Deterministic for the same recordings, body mesh, options and build.
TrainingSet make_training_set(const std::vector<simulate::RecordingSpec>& recordings,
                              simulate::SplitAssets& assets, const TrainingSetOptions& options);

// The body part of a point (camera mm) of a body whose joints (camera mm) and stature and girth
// are known.
int body_part(const Eigen::Vector3f& p,
              const Eigen::Matrix<float, kJointCount, 3, Eigen::RowMajor>& joints,
              double stature_mm, double girth);

}  // namespace mimic::tracking
