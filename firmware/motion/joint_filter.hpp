#pragma once
// The joint filter of paper §3.2: Holt-Winters double exponential smoothing of each joint (Eq. 4)
// with the two clamps of the Kinect SDK's NUI_TRANSFORM_SMOOTH_PARAMETERS (jitter radius, maximum
// deviation radius), and the handling of joints the tracker loses.
//
// Eq. 4, per joint and coordinate, t counting the samples of one tracking run (p_0 the first):
//   t = 0:  out = p_0                       (nothing to smooth yet; Eq. 4 needs p_0 for b_1)
//   t = 1:  s_1 = p_1,  b_1 = p_1 - p_0
//   t > 1:  s_t = beta p_t + (1 - beta)(s_{t-1} + b_{t-1})
//           b_t = gamma (s_t - s_{t-1}) + (1 - gamma) b_{t-1}
// The paper prints the level update with p_{t-1}; Holt-Winters, which it cites ([19]), and the
// SDK smooth the previous *level* s_{t-1}; we follow them (the printed form is not a smoother:
// it has no memory beyond one frame).
// Clamps (as the SDK applies them): before the update, a raw sample within jitter_radius of
// s_{t-1} is pulled towards it by the fraction 1 - |p - s|/jitter_radius; the output
// s_t + prediction b_t is then kept within max_deviation of the raw sample.
//
// Lost joints: a joint reported NotTracked holds its last output. When it is tracked again its
// filter restarts at t = 0 and the output eases from the held position to the filter's over
// reacquire_seconds (smoothstep), so the character never jumps. Inferred joints count as tracked
// (the SDK's own filter does the same).
#include <array>

#include <Eigen/Core>

#include "firmware/config/config.hpp"
#include "firmware/core/skeleton.hpp"

namespace mimic::motion {

using JointPositions = Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor>;  // mm, camera

// One joint's Eq. 4 state.
struct DoubleExponential {
  Eigen::Vector3d level = Eigen::Vector3d::Zero();  // s_{t}
  Eigen::Vector3d trend = Eigen::Vector3d::Zero();  // b_{t}
  Eigen::Vector3d first = Eigen::Vector3d::Zero();  // p_0 (for b_1)
  int count = 0;                                    // samples seen in this run
};

// One step of Eq. 4 with both clamps; returns the filtered position.
Eigen::Vector3d double_exponential_step(DoubleExponential& state, const Eigen::Vector3d& raw,
                                        const config::FilterParams& params);

// One joint's full state: the smoother plus the hold / ease-back of a lost joint.
struct JointTrack {
  DoubleExponential smoother;
  Eigen::Vector3d output = Eigen::Vector3d::Zero();  // the last filtered position
  Eigen::Vector3d held = Eigen::Vector3d::Zero();    // where the joint was when lost
  bool valid = false;  // output holds a position (the joint was seen at least once)
  bool lost = false;   // currently not tracked (output = held)
  double easing = -1;  // seconds since reacquisition while easing from `held`, else < 0
};

struct SkeletonFilter {
  config::FilterParams params;
  std::array<JointTrack, kJointCount> joints;
  double last_time = -1;  // seconds, of the last skeleton filtered
};

// Starts a fresh filter (also what to do when a new user appears).
SkeletonFilter make_skeleton_filter(const config::FilterParams& params);
void reset(SkeletonFilter& filter);

// Filters one skeleton (positions in mm, camera space) taken at `time` seconds (monotonic; the
// difference to the last call drives the ease-back). A skeleton with tracked = false leaves the
// filter untouched. out: 20 by 3 filtered positions; joints never seen are 0 and invalid in
// filter.joints[j].valid.
void filter_skeleton(SkeletonFilter& filter, const Skeleton& raw, double time, JointPositions& out);

}  // namespace mimic::motion
