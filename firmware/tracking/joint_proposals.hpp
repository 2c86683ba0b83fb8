#pragma once
// What a per-frame detector says about the joints, before the body model holds them together:
// per joint a position (camera mm) and a confidence (0: no proposal), or several candidates.
#include <array>

#include <Eigen/Core>

#include "firmware/core/skeleton.hpp"

namespace mimic::tracking {

struct JointProposal {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  float confidence = 0;
};
using JointProposals = std::array<JointProposal, kJointCount>;

// Several proposals per joint (a detector's modes), best first.
inline constexpr int kModesPerJoint = 2;
struct JointCandidates {
  std::array<std::array<JointProposal, kModesPerJoint>, kJointCount> modes{};
  std::array<int, kJointCount> count{};     // modes found
  std::array<float, kJointCount> weight{};  // the detector's total evidence for the joint
};

}  // namespace mimic::tracking
