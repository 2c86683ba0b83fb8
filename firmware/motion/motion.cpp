#include "firmware/motion/motion.hpp"

#include <algorithm>

namespace mimic::motion {

Motion make_motion(const config::Character& character, const config::Preset& preset,
                   const Targets& rest_centroids, const Eigen::RowVector3d& rest_min,
                   const Eigen::RowVector3d& rest_max) {
  Motion m;
  m.filter = make_skeleton_filter(preset.filter);
  m.setup = retarget_precompute(character, preset, rest_centroids, rest_min, rest_max);
  m.state = make_retarget_state(m.setup);
  return m;
}

void reset(Motion& m) {
  reset(m.filter);
  reset(m.setup, m.state);
  m.joints.setZero();
  m.last_time = -1;
}

const Targets& motion_step(Motion& m, const Skeleton& skeleton, double time) {
  const double dt = m.last_time < 0 ? 0.0 : std::max(0.0, time - m.last_time);
  m.last_time = time;
  if (skeleton.tracked && !m.state.user) reset(m.filter);  // a new user: no stale trend
  filter_skeleton(m.filter, skeleton, time, m.joints);
  retarget_step(m.setup, m.state, m.joints, m.filter, skeleton.tracked, dt);
  return m.state.targets;
}

}  // namespace mimic::motion
