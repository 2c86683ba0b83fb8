#pragma once
// The skeleton of the followed user from one frame's joint proposals: the proposals held together
// by the body model (body_model.hpp: the user's bone lengths), with states and confidences.
//
//   1. targets: each joint's proposal, weighted by its confidence; a joint without one keeps its
//      last position (or, for a new user, a standing pose around the torso) with a small weight;
//   2. the bones: position-based constraints |x_j - x_parent(j)| = length_j, solved by weighted
//      Gauss-Seidel sweeps (a confident joint moves less), then made exact from the root out;
//      then smoothed by speed (a still joint keeps part of where it was, a fast one follows);
//   3. a joint moves at most max_step_mm a frame (a hand at 8 m/s moves 270 mm in a frame: more is
//      a detection that jumped to something else); one held back is inferred in that frame;
//   4. states: tracked when its proposal was confident and it lies on the user's silhouette,
//      inferred otherwise (the model holds it), not tracked once it has been out of the image or
//      unsupported for a second.
#include <array>

#include "firmware/core/skeleton.hpp"
#include "firmware/tracking/body_model.hpp"
#include "firmware/tracking/joint_proposals.hpp"
#include "firmware/tracking/user_points.hpp"

namespace mimic::tracking {

struct BodyFitOptions {
  int estimate_frames = 30;  // the user's first second: bone lengths estimated, then held
  float tracked_confidence = 0.45f;
  int sweeps = 6;
  double max_step_mm = 280;
  double smoothing = 0.5;          // 0: none; a still joint keeps this share of where it was
  double smoothing_speed_mm = 60;  // a joint moving this far a frame is followed at once
  int lost_frames = 30;            // unsupported this long: not tracked
};

struct BodyFit {
  BodyModel model;
  Skeleton last;  // the last fitted skeleton (positions valid when has_last)
  bool has_last = false;
  std::array<int, kJointCount> unsupported{};  // frames in a row without support
};

void reset_body_fit(BodyFit& fit);

// One proposal per joint from a detector's candidates, root first down the bone tree: the
// candidate whose confidence, distance from its parent's choice (against the bone's length) and
// distance from where the joint was agree best; its confidence is scaled by that agreement.
void choose_proposals(const JointCandidates& candidates, const BodyFit& fit, JointProposals& out);

// Fits this frame's skeleton; out.tracked is true. body_confidence: the mean joint confidence;
// limited_joints: joints held back by max_step_mm.
void fit_skeleton(const JointProposals& proposals, const UserPoints& user,
                  const capture::Intrinsics& K, const BodyFitOptions& options, BodyFit& fit,
                  Skeleton& out, float& body_confidence, int& limited_joints);

// The user is followed but not seen in this frame: their last skeleton, every joint inferred,
// confidences fading.
void hold_skeleton(const BodyFitOptions& options, BodyFit& fit, Skeleton& out,
                   float& body_confidence);

// Whether a camera-space point projects onto one of the user's cells (or a neighbour of one) and
// is not in front of the surface seen there.
bool on_silhouette(const UserPoints& user, const capture::Intrinsics& K, const Eigen::Vector3d& p);

}  // namespace mimic::tracking
