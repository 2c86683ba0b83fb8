#pragma once
// The motion pipeline of one frame (paper §3.2-3.3): skeleton -> joint filter (Eq. 4) ->
// retargeting (Eq. 5-7) -> handle targets for the deformation solver (§3.4).
#include "firmware/config/config.hpp"
#include "firmware/motion/joint_filter.hpp"
#include "firmware/motion/retarget.hpp"

namespace mimic::motion {

struct Motion {
  SkeletonFilter filter;
  RetargetSetup setup;
  RetargetState state;
  JointPositions joints = JointPositions::Zero();  // the last filtered joints (mm, camera)
  double last_time = -1;                           // seconds
};

// rest_centroids, rest_min, rest_max: as retarget_precompute takes them.
Motion make_motion(const config::Character& character, const config::Preset& preset,
                   const Targets& rest_centroids, const Eigen::RowVector3d& rest_min,
                   const Eigen::RowVector3d& rest_max);

// Back to rest at once: the filter restarts, the offsets are 0 (the targets at rest), no user.
// Allocates nothing.
void reset(Motion& motion);

// One frame at `time` seconds (monotonic). A new user (tracked after none) restarts the filter.
// Returns the m by 3 handle targets, in motion.setup.handles order. Allocates nothing.
const Targets& motion_step(Motion& motion, const Skeleton& skeleton, double time);

}  // namespace mimic::motion
