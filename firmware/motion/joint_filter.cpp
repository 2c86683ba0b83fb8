#include "firmware/motion/joint_filter.hpp"

#include <algorithm>

namespace mimic::motion {

namespace {

// Jitter clamp: a small move is damped in proportion to how small it is (the SDK's rule).
Eigen::Vector3d damp_jitter(const Eigen::Vector3d& raw, const Eigen::Vector3d& level,
                            double radius) {
  if (radius <= 0) return raw;
  const double len = (raw - level).norm();
  if (len > radius) return raw;
  return level + (raw - level) * (len / radius);
}

// Maximum deviation clamp: the output stays within `radius` of the raw sample.
Eigen::Vector3d clamp_deviation(const Eigen::Vector3d& out, const Eigen::Vector3d& raw,
                                double radius) {
  if (radius <= 0) return out;
  const double len = (out - raw).norm();
  if (len <= radius) return out;
  return raw + (out - raw) * (radius / len);
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

}  // namespace

Eigen::Vector3d double_exponential_step(DoubleExponential& s, const Eigen::Vector3d& raw,
                                        const config::FilterParams& params) {
  if (s.count == 0) {  // t = 0: p_0 only remembered
    s.first = raw;
    s.level = raw;
    s.trend.setZero();
  } else if (s.count == 1) {  // t = 1 (Eq. 4, first branch)
    s.level = raw;
    s.trend = raw - s.first;
  } else {  // t > 1 (Eq. 4, second branch), with the jitter clamp on the input
    const Eigen::Vector3d p = damp_jitter(raw, s.level, params.jitter_radius);
    const Eigen::Vector3d level = params.beta * p + (1 - params.beta) * (s.level + s.trend);
    s.trend = params.gamma * (level - s.level) + (1 - params.gamma) * s.trend;
    s.level = level;
  }
  ++s.count;
  const Eigen::Vector3d out = s.level + params.prediction * s.trend;
  return clamp_deviation(out, raw, params.max_deviation);
}

SkeletonFilter make_skeleton_filter(const config::FilterParams& params) {
  SkeletonFilter f;
  f.params = params;
  return f;
}

void reset(SkeletonFilter& filter) {
  filter.joints = {};
  filter.last_time = -1;
}

namespace {

void track_joint(JointTrack& j, const Eigen::Vector3d& raw, bool tracked, double dt,
                 const config::FilterParams& params) {
  if (!tracked) {
    if (j.valid && !j.lost) {
      j.lost = true;
      j.held = j.output;
    }
    return;  // hold
  }
  if (j.lost) {  // back: restart the smoother and ease from where it was held
    j.lost = false;
    j.smoother = {};
    j.easing = 0;
  } else if (j.easing >= 0) {
    j.easing += dt;
  }
  const Eigen::Vector3d filtered = double_exponential_step(j.smoother, raw, params);
  if (j.easing >= 0 && j.easing < params.reacquire_seconds) {
    const double a = smoothstep(j.easing / params.reacquire_seconds);
    j.output = (1 - a) * j.held + a * filtered;
  } else {
    j.easing = -1;
    j.output = filtered;
  }
  j.valid = true;
}

}  // namespace

void filter_skeleton(SkeletonFilter& filter, const Skeleton& raw, double time,
                     JointPositions& out) {
  if (raw.tracked) {
    const double dt = filter.last_time < 0 ? 0.0 : std::max(0.0, time - filter.last_time);
    filter.last_time = time;
    for (int k = 0; k < kJointCount; ++k) {
      const bool tracked = raw.state[static_cast<std::size_t>(k)] != JointState::NotTracked;
      track_joint(filter.joints[static_cast<std::size_t>(k)], raw.position.row(k).transpose(),
                  tracked, dt, filter.params);
    }
  }
  for (int k = 0; k < kJointCount; ++k)
    out.row(k) = filter.joints[static_cast<std::size_t>(k)].output.transpose();
}

}  // namespace mimic::motion
