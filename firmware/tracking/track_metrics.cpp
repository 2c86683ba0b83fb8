#include "firmware/tracking/track_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>

#include "firmware/tracking/tracker.hpp"

namespace mimic::tracking {
namespace {

using Index = std::size_t;
constexpr double kPckMm = 100;
constexpr double kConfidentWrongMm = 200;
constexpr int kSilhouetteRadius = 2;

Eigen::Vector3d joint(const Skeleton& s, Index j) {
  return s.position.row(static_cast<Eigen::Index>(j)).transpose();
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<Index>(std::floor(pos));
  const Index hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

FrameRecord record_frame(int frame, double ms, const TrackResult& r, const capture::Intrinsics& K) {
  FrameRecord rec;
  rec.frame = frame;
  rec.ms = ms;
  rec.people = r.people;
  rec.user_id = r.skeleton.tracked ? r.user_id : 0;
  rec.skeleton = r.skeleton;
  rec.limited_joints = r.limited_joints;
  if (!r.skeleton.tracked) return rec;
  const bool labels = r.labels.size() == static_cast<Index>(capture::kDepthPixels);
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    if (r.skeleton.state[j] != JointState::Tracked) continue;
    ++rec.tracked_joints;
    const Eigen::Vector3d p = joint(r.skeleton, j);
    if (!labels || !(p.z() > 0)) continue;
    const Eigen::Vector2d px = capture::project(K, p);
    const int u0 = static_cast<int>(std::lround(px.x())),
              v0 = static_cast<int>(std::lround(px.y()));
    bool on = false;
    for (int dv = -kSilhouetteRadius; dv <= kSilhouetteRadius && !on; ++dv)
      for (int du = -kSilhouetteRadius; du <= kSilhouetteRadius && !on; ++du) {
        const int u = u0 + du, v = v0 + dv;
        if (u < 0 || v < 0 || u >= capture::kDepthWidth || v >= capture::kDepthHeight) continue;
        on = r.labels[static_cast<Index>(v * capture::kDepthWidth + u)] == 1;
      }
    rec.on_silhouette += on;
  }
  return rec;
}

TrackReport evaluate_tracking(std::span<const FrameRecord> records,
                              std::span<const TruthFrame> truth, bool has_truth) {
  TrackReport rep;
  rep.frames = static_cast<int>(records.size());
  std::vector<double> ms;
  ms.reserve(records.size());
  for (const FrameRecord& r : records) ms.push_back(r.ms);
  rep.frame_ms_median = percentile(ms, 0.5);
  rep.frame_ms_p99 = percentile(ms, 0.99);

  std::map<int, const TruthFrame*> by_frame;
  for (const TruthFrame& t : truth) by_frame[t.frame] = &t;
  const auto visitor = [&](int frame) -> const TruthPerson* {
    const auto it = by_frame.find(frame);
    if (it == by_frame.end()) return nullptr;
    for (const TruthPerson& p : it->second->people)
      if (p.person == 0) return &p;
    return nullptr;
  };

  // Coverage and acquisition.
  int should = 0, did = 0;
  int first_due = -1, first_tracked_after = -1;
  for (const FrameRecord& r : records) {
    bool due;
    if (has_truth) {
      const TruthPerson* v = visitor(r.frame);
      due = v && v->in_view;
    } else {
      due = true;
    }
    const bool tracked = r.user_id != 0;
    if (due) {
      ++should;
      did += tracked;
    }
    const bool starts = has_truth ? due : r.people > 0;
    if (first_due < 0 && starts) first_due = r.frame;
    if (first_due >= 0 && first_tracked_after < 0 && tracked) first_tracked_after = r.frame;
  }
  if (should > 0) rep.tracked_fraction = static_cast<double>(did) / should;
  if (first_due >= 0 && first_tracked_after >= 0)
    rep.acquire_frames = first_tracked_after - first_due;

  // Accuracy.
  if (has_truth) {
    std::array<double, kJointCount> sum{};
    std::array<int, kJointCount> within{};
    int frames = 0, tracked_joints = 0, wrong_joints = 0, wrong_person = 0;
    for (const FrameRecord& r : records) {
      if (r.user_id == 0) continue;
      const TruthPerson* v = visitor(r.frame);
      const Eigen::Vector3d hip = joint(r.skeleton, 0);
      bool wrong = v == nullptr;
      if (v) {
        const double own = (hip - v->position.row(0).transpose()).norm();
        for (const TruthPerson& p : by_frame.at(r.frame)->people)
          if (p.person != 0 && (hip - p.position.row(0).transpose()).norm() < own) wrong = true;
      }
      wrong_person += wrong;
      if (!v || !v->in_view) continue;
      ++frames;
      for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
        const double e =
            (joint(r.skeleton, j) - v->position.row(static_cast<Eigen::Index>(j)).transpose())
                .norm();
        sum[j] += e;
        within[j] += e <= kPckMm;
        if (r.skeleton.state[j] == JointState::Tracked) {
          ++tracked_joints;
          wrong_joints += e > kConfidentWrongMm;
        }
      }
    }
    rep.wrong_person_frames = wrong_person;
    rep.accuracy_frames = frames;
    if (frames > 0) {
      std::array<JointAccuracy, kJointCount> per{};
      double all = 0, all_within = 0;
      for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
        per[j].mpjpe_mm = sum[j] / frames;
        per[j].pck_10cm = static_cast<double>(within[j]) / frames;
        all += sum[j];
        all_within += within[j];
      }
      rep.per_joint = per;
      rep.mpjpe_mm = all / (frames * kJointCount);
      rep.pck_10cm = all_within / (frames * kJointCount);
      if (tracked_joints > 0)
        rep.confident_wrong = static_cast<double>(wrong_joints) / tracked_joints;
    }
  }

  // Plausibility: per user, bone length variation and jumps; silhouette.
  std::map<std::uint32_t, std::array<std::array<double, 3>, kJointCount>> bones;  // n, sum, sum2
  std::map<std::uint32_t, int> user_frames;
  double max_jump = -1;
  int tracked_total = 0, on_total = 0, limited = 0, followed = 0;
  const FrameRecord* previous = nullptr;
  for (const FrameRecord& r : records) {
    if (r.user_id != 0) {
      ++user_frames[r.user_id];
      auto& b = bones[r.user_id];
      for (Index j = 1; j < static_cast<Index>(kJointCount); ++j) {
        const Index p = kJointParent[j];
        if (r.skeleton.state[j] != JointState::Tracked ||
            r.skeleton.state[p] != JointState::Tracked)
          continue;
        const double l = (joint(r.skeleton, j) - joint(r.skeleton, p)).norm();
        b[j][0] += 1;
        b[j][1] += l;
        b[j][2] += l * l;
      }
      tracked_total += r.tracked_joints;
      limited += r.limited_joints;
      ++followed;
      on_total += r.on_silhouette;
      if (previous && previous->user_id == r.user_id && previous->frame + 1 == r.frame)
        for (Index j = 0; j < static_cast<Index>(kJointCount); ++j)
          if (r.skeleton.state[j] == JointState::Tracked &&
              previous->skeleton.state[j] == JointState::Tracked)
            max_jump =
                std::max(max_jump, (joint(r.skeleton, j) - joint(previous->skeleton, j)).norm());
    }
    previous = &r;
  }
  double cv_sum = 0, cv_weight = 0;
  for (const auto& [user, b] : bones) {
    double user_cv = 0;
    int counted = 0;
    for (Index j = 1; j < static_cast<Index>(kJointCount); ++j) {
      if (b[j][0] < 2) continue;
      const double mean = b[j][1] / b[j][0];
      const double var = std::max(0.0, b[j][2] / b[j][0] - mean * mean);
      if (mean > 0) user_cv += std::sqrt(var) / mean, ++counted;
    }
    if (counted == 0) continue;
    const double w = user_frames[user];
    cv_sum += w * user_cv / counted;
    cv_weight += w;
  }
  if (cv_weight > 0) rep.bone_length_cv = cv_sum / cv_weight;
  if (max_jump >= 0) rep.max_jump_mm = max_jump;
  if (tracked_total > 0) rep.inside_silhouette = static_cast<double>(on_total) / tracked_total;
  if (followed > 0) rep.speed_limited = static_cast<double>(limited) / (followed * kJointCount);
  return rep;
}

}  // namespace mimic::tracking
