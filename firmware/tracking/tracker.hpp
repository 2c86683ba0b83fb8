#pragma once
// The skeleton fit: depth frames (plus the accelerometer's gravity) in, the 20 Kinect SDK v1 joints
// of the visitor to follow out (core/skeleton.hpp), on one core, allocation-free once warm.
//
// Per frame (each step a file of this folder):
//   depth_grid    the depth at the scene's reduced resolution (one cell per 4x4 pixels)
//   floor         the floor plane from gravity and the depth (camera tilted, 0.6 .. 1.8 m high)
//   background    a per-cell background learned while nobody covers it, kept up to date
//   segmentation  what is neither floor nor background, in depth-connected blobs grouped into
//                 people
//   user_choice   whom to follow: the person nearest the middle of the play area, kept while they
//                 stay (a passer-by in front or behind neither steals nor breaks the track)
//   body_fit      the joints of the followed person: per-frame joint proposals held together by
//                 a kinematic skeleton with the user's bone lengths (estimated in their first
//                 second, then held), with states and confidences
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>

#include <Eigen/Core>

#include "firmware/capture/depth_frame.hpp"
#include "firmware/capture/sensor_model.hpp"
#include "firmware/core/skeleton.hpp"

namespace mimic::tracking {

// Where a visitor to follow stands: a box on the floor, metres, in the sensor's floor frame
// (origin below the sensor on the floor, x across as camera x, z away from the sensor along the
// floor). Comes from the appliance config's [tracking] table.
struct PlayArea {
  double x_min = -1.0, x_max = 1.0;
  double z_min = 0.8, z_max = 3.5;
};

// Where the fit's joint proposals come from.
// extremities is the default: the forest trained so far is less accurate on the held-out
// recordings and 8x slower (README, tracking), so it is there to be trained further, not shipped.
enum class JointDetector {
  extremities,  // geodesic extremities (extremities.hpp): no model, breaks on arms at the body
  forest,       // a trained body-part forest (forest.hpp, joint_votes.hpp): needs a model file
};

struct TrackerOptions {
  PlayArea area;
  capture::Intrinsics intrinsics;  // capture/sensor_model.hpp
  std::filesystem::path model;     // a trained model file, if the method has one ("" = the default)
  JointDetector detector = JointDetector::extremities;  // forest needs `model`
  // Frames a followed user may vanish (fully occluded, a segmentation gap) and still be the same
  // user when they reappear where they were; their joints are held as inferred meanwhile.
  int hold_frames = 45;
  // Frames a user must be seen in a row before they are followed (a blob that flickers in for a
  // frame is noise, not a visitor).
  int confirm_frames = 2;
};

struct TrackResult {
  Skeleton skeleton;          // core/skeleton.hpp; skeleton.tracked == false: nobody is followed
  std::uint32_t user_id = 0;  // 0: none; a new id whenever another person starts being followed
  float body_confidence = 0;  // 0..1, the whole-body confidence
  int people = 0;             // people segmented in this frame, followed or not
  // kDepthPixels (640*480) per-pixel labels, valid until the next track():
  // 0 nothing/background, 1 the followed user, 2.. other people.
  std::span<const std::uint8_t> labels;
  bool floor_found = false;
  Eigen::Vector4d floor = Eigen::Vector4d::Zero();  // n.x + d = 0 in camera mm, n unit, pointing up
  int limited_joints = 0;  // joints held back by the fit's speed limit in this frame (inferred)
};

class Tracker {
 public:
  explicit Tracker(const TrackerOptions& options = {});  // throws mimic::Error (e.g. a bad model)
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;
  // One depth frame (uses frame.mm, frame.gravity, frame.timestamp_us); single-threaded,
  // allocation-free in steady state. The result stays valid until the next call.
  const TrackResult& track(const capture::DepthFrame& frame);
  // Forget every user and the learned background (e.g. the Kinect was re-plugged or moved).
  void reset();

  struct State;  // tracker.cpp

 private:
  std::unique_ptr<State> state_;
};

}  // namespace mimic::tracking
