#include "firmware/tracking/body_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace mimic::tracking {
namespace {

using Index = std::size_t;
using J = Joint;
using Positions = Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor>;

Eigen::Vector3d row(const Positions& X, Index j) {
  return X.row(static_cast<Eigen::Index>(j)).transpose();
}
void set_row(Positions& X, Index j, const Eigen::Vector3d& p) {
  X.row(static_cast<Eigen::Index>(j)) = p.transpose();
}

// A standing pose (floor frame offsets from the hip centre, over the stature): where a new
// user's unseen joints start.
Positions standing_offsets() {
  Positions P = Positions::Zero();
  const auto put = [&](J j, double x, double y) { P.row(index(j)) << x, y, 0; };
  put(J::HipCenter, 0, 0);
  put(J::Spine, 0, 0.058);
  put(J::ShoulderCenter, 0, 0.288);
  put(J::Head, 0, 0.405);
  put(J::ShoulderLeft, -0.105, 0.288);
  put(J::ElbowLeft, -0.14, 0.11);
  put(J::WristLeft, -0.16, -0.03);
  put(J::HandLeft, -0.165, -0.08);
  put(J::ShoulderRight, 0.105, 0.288);
  put(J::ElbowRight, 0.14, 0.11);
  put(J::WristRight, 0.16, -0.03);
  put(J::HandRight, 0.165, -0.08);
  put(J::HipLeft, -0.06, -0.02);
  put(J::KneeLeft, -0.065, -0.245);
  put(J::AnkleLeft, -0.065, -0.485);
  put(J::FootLeft, -0.065, -0.5);
  put(J::HipRight, 0.06, -0.02);
  put(J::KneeRight, 0.065, -0.245);
  put(J::AnkleRight, 0.065, -0.485);
  put(J::FootRight, 0.065, -0.5);
  return P;
}

}  // namespace

void reset_body_fit(BodyFit& fit) {
  reset_body_model(fit.model);
  fit.last = Skeleton{};
  fit.has_last = false;
  fit.unsupported.fill(0);
}

void choose_proposals(const JointCandidates& c, const BodyFit& fit, JointProposals& out) {
  const std::array<double, kJointCount>& L = fit.model.length;
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    out[j] = JointProposal{};
    const Index p = kJointParent[j];
    double best = 0;
    for (int k = 0; k < c.count[j]; ++k) {
      const JointProposal& m = c.modes[j][static_cast<Index>(k)];
      double agree = 1;
      if (j > 0 && out[p].confidence > 0) {
        // The bone's length within a quarter (and 30 mm): beyond it, agreement falls fast.
        const double sigma = 0.25 * L[j] + 30;
        const double e = ((m.position - out[p].position).norm() - L[j]) / sigma;
        agree *= std::exp(-0.5 * e * e);
      }
      if (fit.has_last) {
        const double e = (m.position - row(fit.last.position, j)).norm() / 250.0;
        agree *= 0.3 + 0.7 * std::exp(-0.5 * e * e);
      }
      const double score = m.confidence * agree;
      if (score > best) {
        best = score;
        out[j] = {m.position, static_cast<float>(score)};
      }
    }
  }
}

bool on_silhouette(const UserPoints& user, const capture::Intrinsics& K, const Eigen::Vector3d& p) {
  if (!(p.z() > 0)) return false;
  const Eigen::Vector2d px = capture::project(K, p);
  const int cu = static_cast<int>(std::floor(px.x() / kGridStep));
  const int cv = static_cast<int>(std::floor(px.y() / kGridStep));
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const int u = cu + du, v = cv + dv;
      if (u < 0 || u >= kGridWidth || v < 0 || v >= kGridHeight) continue;
      const std::int32_t i = user.index_of_cell[static_cast<Index>(v * kGridWidth + u)];
      if (i < 0) continue;
      // Joints lie inside the body: behind the surface seen, by at most a body's depth.
      const double surface = user.point[static_cast<Index>(i)].z();
      if (p.z() > surface - 60 && p.z() < surface + 400) return true;
    }
  return false;
}

void fit_skeleton(const JointProposals& proposals, const UserPoints& user,
                  const capture::Intrinsics& K, const BodyFitOptions& o, BodyFit& fit,
                  Skeleton& out, float& body_confidence, int& limited_joints) {
  BodyModel& model = fit.model;
  if (!model.held && !user.cut_top && !user.cut_bottom && user.bottom < 150)
    observe_stature(model, user.top);
  // 1. Targets and weights.
  Positions X;
  std::array<double, kJointCount> w{};
  const Index hc = static_cast<Index>(index(J::HipCenter));
  Eigen::Vector3d root = proposals[hc].confidence > 0 ? proposals[hc].position
                         : fit.has_last               ? row(fit.last.position, hc)
                                                      : user.frame.to_camera(user.centroid);
  const Positions standing = standing_offsets() * model.stature_mm;
  const Eigen::Vector3d root_floor = user.frame.to_floor(root);
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    const JointProposal& p = proposals[j];
    if (p.confidence > 0) {
      set_row(X, j, p.position);
      w[j] = p.confidence;
    } else if (fit.has_last) {
      set_row(X, j, row(fit.last.position, j));
      w[j] = 0.05;
    } else {
      set_row(X, j, user.frame.to_camera(root_floor + row(standing, j)));
      w[j] = 0.02;
    }
  }
  // 2. Bone lengths: weighted sweeps, then exact from the root out.
  const std::array<double, kJointCount>& L = model.length;
  for (int sweep = 0; sweep < o.sweeps; ++sweep)
    for (Index j = 1; j < static_cast<Index>(kJointCount); ++j) {
      const Index p = kJointParent[j];
      const Eigen::Vector3d d = row(X, j) - row(X, p);
      const double l = d.norm();
      if (l < 1e-6) continue;
      const double ij = 1 / w[j], ip = 1 / w[p];
      const Eigen::Vector3d c = (l - L[j]) / l * d;
      set_row(X, j, row(X, j) - ij / (ij + ip) * c);
      set_row(X, p, row(X, p) + ip / (ij + ip) * c);
    }
  const auto exact_lengths = [&] {
    for (Index j = 1; j < static_cast<Index>(kJointCount); ++j) {
      const Index p = kJointParent[j];
      Eigen::Vector3d d = row(X, j) - row(X, p);
      if (d.norm() < 1e-6) d = Eigen::Vector3d::UnitY();
      set_row(X, j, row(X, p) + L[j] * d.normalized());
    }
  };
  exact_lengths();
  // Smoothing that follows speed (a one-euro filter's idea): a joint that barely moves keeps
  // most of where it was (the detector's jitter), one that moves fast follows at once.
  if (fit.has_last && o.smoothing > 0) {
    for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
      const Eigen::Vector3d before = row(fit.last.position, j);
      const Eigen::Vector3d step = row(X, j) - before;
      const double a = std::clamp(1 - o.smoothing + step.norm() / o.smoothing_speed_mm, 0.0, 1.0);
      set_row(X, j, before + a * step);
    }
    exact_lengths();
  }
  // 3. Bounded steps: a joint that would move further is held back and not trusted this frame.
  std::array<bool, kJointCount> limited{};
  limited_joints = 0;
  if (fit.has_last) {
    for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
      const Eigen::Vector3d before = row(fit.last.position, j);
      const Eigen::Vector3d step = row(X, j) - before;
      if (step.norm() <= o.max_step_mm) continue;
      set_row(X, j, before + o.max_step_mm * step.normalized());
      limited[j] = true;
      ++limited_joints;
    }
  }
  // 4. States.
  out.tracked = true;
  out.position = X;
  double sum = 0;
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    const Eigen::Vector3d p = row(X, j);
    const Eigen::Vector2d px = capture::project(K, p);
    const bool in_image = p.z() > 0 && px.x() >= 0 && px.x() < capture::kDepthWidth &&
                          px.y() >= 0 && px.y() < capture::kDepthHeight;
    const bool supported = in_image && !limited[j] &&
                           proposals[j].confidence >= o.tracked_confidence &&
                           on_silhouette(user, K, p);
    fit.unsupported[j] = supported ? 0 : fit.unsupported[j] + 1;
    if (supported) {
      out.state[j] = JointState::Tracked;
      out.confidence[j] = proposals[j].confidence;
    } else if (fit.unsupported[j] <= o.lost_frames) {
      out.state[j] = JointState::Inferred;
      out.confidence[j] = static_cast<float>(std::min(0.4, 0.5 * w[j]));
    } else {
      out.state[j] = JointState::NotTracked;
      out.confidence[j] = 0;
    }
    sum += out.confidence[j];
  }
  body_confidence = static_cast<float>(sum / kJointCount);
  observe_bones(model, proposals, o.tracked_confidence);
  update_body_model(model, o.estimate_frames);
  fit.last = out;
  fit.has_last = true;
}

void hold_skeleton(const BodyFitOptions& o, BodyFit& fit, Skeleton& out, float& body_confidence) {
  out = fit.last;
  out.tracked = fit.has_last;
  double sum = 0;
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    fit.unsupported[j] += 1;
    const bool held = fit.unsupported[j] <= o.lost_frames;
    out.state[j] = held ? JointState::Inferred : JointState::NotTracked;
    out.confidence[j] = held ? 0.5f * fit.last.confidence[j] : 0.0f;
    sum += out.confidence[j];
  }
  body_confidence = static_cast<float>(sum / kJointCount);
  fit.last = out;
}

}  // namespace mimic::tracking
