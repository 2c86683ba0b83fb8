#pragma once
// The kinematic body the fit holds joints to: the Kinect SDK v1 bone tree (core/skeleton.hpp's
// kJointParent) with per-user bone lengths, estimated while the user is new and then held.
//
// Lengths start from the stature (the body's top over the floor, when head and feet are both in
// view; else an adult's 1.70 m) times anthropometric ratios (Drillis & Contini, the ratios the
// simulator's rig uses), and are then refined from the detector's confident bones over the user's
// first estimate_frames (the median of each bone, within 30 % of the stature's ratio), then held:
// a bone's length never changes while the user is followed.
#include <array>
#include <cstdint>

#include "firmware/core/skeleton.hpp"
#include "firmware/tracking/joint_proposals.hpp"

namespace mimic::tracking {

inline constexpr int kLengthSamples = 32;

struct BodyModel {
  double stature_mm = 1700;
  std::array<double, kJointCount> length{};  // length[j]: the bone from kJointParent[j] to j, mm
  // Estimation (until held).
  std::array<std::array<float, kLengthSamples>, kJointCount> samples{};
  std::array<int, kJointCount> sample_count{};
  std::array<float, kLengthSamples> stature_samples{};
  int stature_count = 0;
  int frames = 0;  // frames the user was fitted
  bool held = false;
};

// The bone lengths of a body of this stature (mm); length[0] (the root) is 0.
std::array<double, kJointCount> default_bone_lengths(double stature_mm);

// A fresh model for a new user.
void reset_body_model(BodyModel& model);

// One observation of the stature (top over the floor with head and feet in view).
void observe_stature(BodyModel& model, double stature_mm);
// One frame's joint proposals: the bones with a confident proposal at both ends (the detector's
// own lengths, before the model holds them).
void observe_bones(BodyModel& model, const JointProposals& proposals, float min_confidence);
// Advances the estimate by one frame; after `estimate_frames` the lengths are held.
void update_body_model(BodyModel& model, int estimate_frames);

}  // namespace mimic::tracking
