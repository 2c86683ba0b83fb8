#include "firmware/simulate/clip_motion.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic::simulate {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr double kDriftRate = 30.0;   // samples a clip second
constexpr double kDriftWindow = 1.0;  // seconds either side
// Seconds either side: a foot is on whatever carries the performer within it, except in the
// middle of a jump's flight (0.3 .. 0.5 s), which so stays.
constexpr double kGroundWindow = 0.25;

Vec3 point(const KinectJoints& J, Joint j) {
  return J.row(index(j)).transpose();
}

double lowest_foot(const KinectJoints& J) {
  return std::min({J(index(Joint::FootLeft), 1), J(index(Joint::FootRight), 1),
                   J(index(Joint::AnkleLeft), 1), J(index(Joint::AnkleRight), 1)});
}

}  // namespace

ClipMotion::ClipMotion(std::shared_ptr<const BvhClip> clip, const BodyMeasures& body,
                       const ClipOptions& o)
    : clip_(std::move(clip)), options_(o), mapping_(map_to_kinect(*clip_)) {
  if (!(o.speed >= 0.25 && o.speed <= 4))
    throw error_at("--speed", fmt::format("{} is outside 0.25 .. 4", o.speed));
  if (!(o.warp >= 0 && o.warp <= 0.9))
    throw error_at("--warp", fmt::format("{} is outside 0 .. 0.9", o.warp));
  if (!(o.start_s >= 0 && o.start_s <= clip_->duration() + 1e-9))
    throw error_at("--clip-start", fmt::format("{} s is outside the clip's 0 .. {:.2f} s",
                                               o.start_s, clip_->duration()));
  // Up: the rest pose's hips-to-head direction, snapped to an axis.
  const KinectJoints rest = kinect_joints(mapping_, bvh_rest_pose(*clip_));
  const Vec3 up_vec = point(rest, Joint::Head) - point(rest, Joint::HipCenter);
  int up_axis = 1;
  up_vec.cwiseAbs().maxCoeff(&up_axis);
  const double up_sign = up_vec[up_axis] >= 0 ? 1 : -1;
  Eigen::Matrix3d to_y_up = Eigen::Matrix3d::Identity();
  if (up_axis != 1 || up_sign < 0)
    to_y_up = Eigen::Quaterniond::FromTwoVectors(up_sign * Vec3::Unit(up_axis), Vec3::UnitY())
                  .toRotationMatrix();
  // Scale: the body's and the clip's head-to-ankle spans at rest.
  const auto span = [](const KinectJoints& J, const Eigen::Matrix3d& R) {
    const double ankles =
        0.5 * (R * point(J, Joint::AnkleLeft) + R * point(J, Joint::AnkleRight)).y();
    return (R * point(J, Joint::Head)).y() - ankles;
  };
  const double clip_span = span(rest, to_y_up);
  if (!(clip_span > 0))
    throw Error(clip_->path.string() + ": the rest pose's head is not above its ankles");
  scale_ = span(body.rest, Eigen::Matrix3d::Identity()) / clip_span;
  // Facing +z at the first frame (facing = left x up).
  const KinectJoints first = kinect_joints(mapping_, bvh_pose(*clip_, 0));
  Vec3 left = to_y_up * (point(first, Joint::HipLeft) - point(first, Joint::HipRight));
  left.y() = 0;
  if (left.norm() < 1e-9) left = Vec3::UnitX();
  const Vec3 facing = left.normalized().cross(Vec3::UnitY());
  const double angle = std::atan2(facing.cross(Vec3::UnitZ()).y(), facing.dot(Vec3::UnitZ()));
  rotation_ = Eigen::AngleAxisd(angle, Vec3::UnitY()).toRotationMatrix() * to_y_up;
  translation_ = Vec3::Zero();
  // The travel over the floor: the moving average of the hips; and the ground: the lowest foot
  // joint's moving minimum, on the body's rest height of it. So a performer who climbs onto
  // something stands on the floor here, while a jump (shorter than the window) still leaves it.
  const auto n = static_cast<std::size_t>(std::floor(clip_->duration() * kDriftRate)) + 1;
  std::vector<Vec3> hips(n);
  std::vector<double> low(n);
  for (std::size_t k = 0; k < n; ++k) {
    const KinectJoints J = placed(static_cast<double>(k) / kDriftRate);
    hips[k] = point(J, Joint::HipCenter);
    hips[k].y() = 0;
    low[k] = lowest_foot(J);
  }
  const auto half = static_cast<std::size_t>(kDriftWindow * kDriftRate);
  const auto ground_half = static_cast<std::size_t>(kGroundWindow * kDriftRate);
  const auto window = [n](std::size_t k, std::size_t h) {
    return std::pair<std::size_t, std::size_t>{k > h ? k - h : 0, std::min(n - 1, k + h)};
  };
  std::vector<double> ground(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto [lo, hi] = window(k, ground_half);
    ground[k] = *std::min_element(low.begin() + static_cast<std::ptrdiff_t>(lo),
                                  low.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
  }
  const double rest_low = lowest_foot(body.rest);
  drift_.assign(n, Vec3::Zero());
  for (std::size_t k = 0; k < n; ++k) {
    const auto [lo, hi] = window(k, half);
    Vec3 sum = Vec3::Zero();
    for (std::size_t j = lo; j <= hi; ++j) sum += hips[j];
    drift_[k] = sum / static_cast<double>(hi - lo + 1);
    // The ground, eased in and out over the same short window (no step of a platform's height
    // from one frame to the next).
    const auto [g_lo, g_hi] = window(k, ground_half);
    double g = 0;
    for (std::size_t j = g_lo; j <= g_hi; ++j) g += ground[j];
    drift_[k].y() = g / static_cast<double>(g_hi - g_lo + 1) - rest_low;
  }
}

KinectJoints ClipMotion::placed(double clip_seconds) const {
  const KinectJoints J = kinect_joints(mapping_, bvh_pose(*clip_, clip_seconds));
  KinectJoints out;
  for (int j = 0; j < kJointCount; ++j)
    out.row(j) = (scale_ * (rotation_ * Vec3(J.row(j).transpose())) + translation_).transpose();
  return out;
}

double ClipMotion::clip_time(double seconds) const {
  const double D = clip_->duration();
  const double w = 2 * M_PI / kWarpPeriod;
  const double linear =
      options_.start_s + options_.speed * (seconds + options_.warp * std::sin(w * seconds) / w);
  if (D <= 0) return 0;
  double m = std::fmod(linear, 2 * D);
  if (m < 0) m += 2 * D;
  return m <= D ? m : 2 * D - m;
}

KinectJoints ClipMotion::at(double seconds) const {
  const double tau = clip_time(seconds);
  KinectJoints J = placed(tau);
  // The travel, interpolated between the 30 Hz samples.
  const double f = std::clamp(tau * kDriftRate, 0.0, static_cast<double>(drift_.size() - 1));
  const auto i0 = static_cast<std::size_t>(std::floor(f));
  const std::size_t i1 = std::min(i0 + 1, drift_.size() - 1);
  const double a = f - static_cast<double>(i0);
  const Vec3 drift = (1 - a) * drift_[i0] + a * drift_[i1];
  J.rowwise() -= drift.transpose();
  if (options_.mirror) {
    KinectJoints M;
    for (int j = 0; j < kJointCount; ++j) {
      M.row(j) = J.row(kJointMirror[static_cast<std::size_t>(j)]);
      M(j, 0) = -M(j, 0);
    }
    J = M;
  }
  return J;
}

}  // namespace mimic::simulate
