#pragma once
// What a per-frame detector says about the joints, before the body model holds them together:
// per joint a position (camera mm) and a confidence (0: no proposal).
#include <array>

#include <Eigen/Core>

#include "firmware/core/skeleton.hpp"

namespace mimic::tracking {

struct JointProposal {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  float confidence = 0;
};
using JointProposals = std::array<JointProposal, kJointCount>;

}  // namespace mimic::tracking
