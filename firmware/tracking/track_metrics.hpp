#pragma once
// The fit's measures over a recording (`mimic track --json`, the tests): speed, acquisition and
// coverage, accuracy against truth, and plausibility without it.
//
//   frame_ms_median, frame_ms_p99   time of Tracker::track per frame
//   tracked_fraction                frames with a followed user over the frames that should have
//                                   one: with truth, those where the visitor (person 0) is fully
//                                   in view; without, every frame
//   acquire_frames                  frames from the first frame the visitor is fully in view
//                                   (without truth: the first with a person segmented) to the
//                                   first frame with a followed user
//   mpjpe_mm, pck_10cm, per_joint   with truth, over the frames where the visitor is in view and a
//                                   user is followed: mean joint error and the fraction of
//                                   joint-frames within 100 mm, all 20 joints whatever their state
//   confident_wrong                 with truth: the fraction of tracked joint-frames more than
//                                   200 mm from the truth (a confident wrong position)
//   wrong_person_frames             with truth: frames whose followed skeleton is nearer another
//                                   person than the visitor (hip centres), or where the visitor is
//                                   not in the scene at all
//   bone_length_cv                  per user, each bone's coefficient of variation of its length
//                                   over the frames both its joints are tracked; mean over bones,
//                                   users weighted by their frames
//   max_jump_mm                     largest move of a joint tracked in two consecutive frames of
//                                   one user (the fit holds back, as inferred, a joint that would
//                                   move more than its speed limit, so this stays under it)
//   speed_limited                   the fraction of followed joint-frames the speed limit held
//                                   back: how often the limit, not the fit, kept jumps small
//   inside_silhouette               the fraction of tracked joints whose projection lies within
//                                   2 pixels of a pixel labelled as the user (labels have holes
//                                   where the sensor saw nothing)
// A figure that cannot be computed (no truth, nobody followed) is absent (std::nullopt), never NaN.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "firmware/capture/sensor_model.hpp"
#include "firmware/core/skeleton.hpp"

namespace mimic::tracking {

struct TrackResult;

// What the measures keep of one tracked frame.
struct FrameRecord {
  int frame = 0;  // index of the depth frame in the recording
  double ms = 0;  // Tracker::track time
  int people = 0;
  std::uint32_t user_id = 0;
  Skeleton skeleton;
  int tracked_joints = 0;  // joints in state Tracked
  int on_silhouette = 0;   // of those, projecting onto the user's pixels
  int limited_joints = 0;  // joints held back by the fit's speed limit
};

// One frame's record from a result (labels are read for inside_silhouette).
FrameRecord record_frame(int frame, double ms, const TrackResult& result,
                         const capture::Intrinsics& K);

// The truth of one person in one frame (truth.csv version 2, converted by the caller).
struct TruthPerson {
  int person = 0;  // 0: the visitor to follow
  bool in_view = false;
  Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor> position;  // camera mm
  std::array<bool, kJointCount> visible{};
};
struct TruthFrame {
  int frame = 0;
  std::vector<TruthPerson> people;  // ascending person; none: nobody in the scene
};

struct JointAccuracy {
  double mpjpe_mm = 0;
  double pck_10cm = 0;
};

struct TrackReport {
  int frames = 0;
  double frame_ms_median = 0, frame_ms_p99 = 0;
  std::optional<double> tracked_fraction;
  std::optional<int> acquire_frames;
  std::optional<double> mpjpe_mm, pck_10cm, confident_wrong;
  std::optional<int> wrong_person_frames;
  std::optional<std::array<JointAccuracy, kJointCount>> per_joint;
  std::optional<double> bone_length_cv, max_jump_mm, inside_silhouette, speed_limited;
  int accuracy_frames = 0;  // frames the accuracy figures are over
};

// truth: one entry per recording frame index that has people (any order); empty span: no truth.
TrackReport evaluate_tracking(std::span<const FrameRecord> records,
                              std::span<const TruthFrame> truth, bool has_truth);

}  // namespace mimic::tracking
