#include "firmware/tracking/extremities.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>

namespace mimic::tracking {
namespace {

using Index = std::size_t;
using J = Joint;
constexpr float kFar = 1e30f;
// The shoulders' placement on the body's axis, in statures: their height over the floor and their
// distance from the axis (the body model's proportions); the hand in front measures from them too.
constexpr double kShoulderHeight = 0.818, kShoulderAcross = 0.105;

// Dijkstra over the user's depth-continuous 8-neighbourhood from the points already at a finite
// distance in `dist` (their values are kept), lowering `dist` and recording `previous`.
void relax_from(const UserPoints& user, std::vector<float>& dist,
                std::vector<std::int32_t>* previous,
                std::vector<std::pair<float, std::int32_t>>& heap, std::int32_t source) {
  heap.clear();
  heap.emplace_back(0.0f, source);
  dist[static_cast<Index>(source)] = 0;
  const auto greater = std::greater<std::pair<float, std::int32_t>>();
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), greater);
    const auto [d, i] = heap.back();
    heap.pop_back();
    if (d > dist[static_cast<Index>(i)]) continue;
    const std::int32_t c = user.cell[static_cast<Index>(i)];
    const int cu = c % kGridWidth, cv = c / kGridWidth;
    const Eigen::Vector3f& p = user.point[static_cast<Index>(i)];
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) {
        if (du == 0 && dv == 0) continue;
        const int nu = cu + du, nv = cv + dv;
        if (nu < 0 || nu >= kGridWidth || nv < 0 || nv >= kGridHeight) continue;
        const std::int32_t j = user.index_of_cell[static_cast<Index>(nv * kGridWidth + nu)];
        if (j < 0) continue;
        const Eigen::Vector3f& q = user.point[static_cast<Index>(j)];
        if (std::abs(p.z() - q.z()) > std::max(60.0f, 0.03f * p.z())) continue;
        const float dj = d + (p - q).norm();
        if (dj < dist[static_cast<Index>(j)]) {
          dist[static_cast<Index>(j)] = dj;
          if (previous) (*previous)[static_cast<Index>(j)] = i;
          heap.emplace_back(dj, j);
          std::push_heap(heap.begin(), heap.end(), greater);
        }
      }
  }
}

struct Extremity {
  std::int32_t point = -1;
  Eigen::Vector3d floor = Eigen::Vector3d::Zero();
};

// The point `length` back along the shortest path from `tip` towards the torso.
std::int32_t walk_back(const ExtremityScratch& s, std::int32_t tip, double length) {
  std::int32_t i = tip;
  const float start = s.distance[static_cast<Index>(tip)];
  while (s.previous[static_cast<Index>(i)] >= 0 &&
         start - s.distance[static_cast<Index>(i)] < length)
    i = s.previous[static_cast<Index>(i)];
  return i;
}

// Where the joints lie from where this detector puts them (Shotton et al. 2011 push each part's
// mode back by a learned per-part offset, Sec. 4 there): per joint the mean of (truth - fit), in
// the floor frame (across for a right-side joint, the left side mirrored; up; forward, away from
// the sensor), measured by tests/tracking/error_decomposition_test.cpp on the split's training
// recordings 0..23, frames facing the sensor, symmetrized left/right, one pass (a second
// over-corrects: the bone constraints hand part of each offset to the neighbours). Table
// version 1; the test checks the residual stays small, so re-measure it when the detector
// changes. Feet and ankles sit lower than the lowest cells kept above the floor; the torso's
// joints deeper than its axis. Withheld: the elbows' across and up (66 and 33 mm) and the
// shoulder centre's up (-39 mm), which moved the real openiss-standing recording's tracked
// joints off the user's silhouette (inside_silhouette 0.941 with them, 0.952 without).
constexpr std::array<std::array<double, 3>, kJointCount> kJointOffsetMm = {{
    {0, -6, 34},     // HipCenter
    {0, -10, 29},    // Spine
    {0, 0, -24},     // ShoulderCenter
    {0, -3, 17},     // Head
    {0, -13, -20},   // ShoulderLeft
    {0, 0, 10},      // ElbowLeft
    {0, 4, -42},     // WristLeft
    {-10, -3, -51},  // HandLeft
    {0, -13, -20},   // ShoulderRight
    {0, 0, 10},      // ElbowRight
    {0, 4, -42},     // WristRight
    {-10, -3, -51},  // HandRight
    {20, 7, 36},     // HipLeft
    {7, 16, -16},    // KneeLeft
    {-10, -76, 33},  // AnkleLeft
    {-4, -64, 0},    // FootLeft
    {20, 7, 36},     // HipRight
    {7, 16, -16},    // KneeRight
    {-10, -76, 33},  // AnkleRight
    {-4, -64, 0},    // FootRight
}};

constexpr double kLowestMm = 55;

bool left_side(Index j) {
  return kJointMirror[j] > j;
}

}  // namespace

void make_extremity_scratch(ExtremityScratch& s) {
  s.distance.reserve(kGridCells);
  s.nearest.reserve(kGridCells);
  s.previous.reserve(kGridCells);
  s.heap.reserve(8 * static_cast<Index>(kGridCells));
}

void extremity_proposals(const UserPoints& user, const BodyModel& model, ExtremityScratch& s,
                         JointProposals& out) {
  for (JointProposal& p : out) p = JointProposal{};
  const Index n = user.size();
  if (n < 20) return;
  const FloorFrame& F = user.frame;
  const double S = model.stature_mm;
  // The torso: the points of the body's middle band (hips to chest), or all of them.
  Eigen::Vector3d torso = Eigen::Vector3d::Zero();
  int count = 0;
  for (Index i = 0; i < n; ++i) {
    const double h = user.floor[i].y();
    if (h > 0.45 * S && h < 0.7 * S) torso += user.floor[i].cast<double>(), ++count;
  }
  torso = count > 10 ? Eigen::Vector3d(torso / count) : user.centroid;
  std::int32_t source = 0;
  double best = 1e300;
  for (Index i = 0; i < n; ++i) {
    const double d = (user.floor[i].cast<double>() - torso).squaredNorm();
    if (d < best) best = d, source = static_cast<std::int32_t>(i);
  }
  s.distance.assign(n, kFar);
  s.previous.assign(n, -1);
  relax_from(user, s.distance, &s.previous, s.heap, source);
  s.nearest = s.distance;
  // Up to five extremities, each at least 0.2 S of surface away from the torso and the others.
  std::array<Extremity, 5> ext;
  int found = 0;
  for (; found < 5; ++found) {
    std::int32_t far = -1;
    float far_d = 0;
    for (Index i = 0; i < n; ++i)
      if (s.nearest[i] < kFar && s.nearest[i] > far_d)
        far_d = s.nearest[i], far = static_cast<std::int32_t>(i);
    if (far < 0 || far_d < 0.2 * S) break;
    ext[static_cast<Index>(found)] = {far, user.floor[static_cast<Index>(far)].cast<double>()};
    relax_from(user, s.nearest, nullptr, s.heap, far);
  }
  // Classify: head above the torso near its axis, feet low, hands the rest; sides by x across
  // (a person facing the sensor has their left towards the sensor's right: -x).
  const Eigen::Vector3d torso_point = user.floor[static_cast<Index>(source)].cast<double>();
  int head = -1, feet[2] = {-1, -1}, hands[2] = {-1, -1};
  for (int k = 0; k < found; ++k) {
    const Eigen::Vector3d& q = ext[static_cast<Index>(k)].floor;
    const double rise = q.y() - torso_point.y();
    if (rise > 0.25 * S && std::abs(q.x() - torso_point.x()) < 0.15 * S &&
        (head < 0 || q.y() > ext[static_cast<Index>(head)].floor.y()))
      head = k;
  }
  for (int k = 0; k < found; ++k) {
    if (k == head) continue;
    const Eigen::Vector3d& q = ext[static_cast<Index>(k)].floor;
    const int side = q.x() < torso_point.x() ? 0 : 1;  // 0 left, 1 right
    int* slot = q.y() < 0.3 * S ? feet : hands;
    if (slot[side] < 0) {
      slot[side] = k;
    } else if (slot[1 - side] < 0) {
      // Both on one side (crossed arms or legs): the more lateral one keeps the side.
      const int other = slot[side];
      const double a = std::abs(ext[static_cast<Index>(other)].floor.x() - torso_point.x());
      if (std::abs(q.x() - torso_point.x()) > a) {
        slot[side] = k;
        slot[1 - side] = other;
      } else {
        slot[1 - side] = k;
      }
    }
  }
  const std::array<double, kJointCount>& L = model.length;
  // A surface point moved into the body: along the viewing ray by a limb's radius.
  const auto inside = [&](std::int32_t i, double radius) {
    const Eigen::Vector3d p = user.point[static_cast<Index>(i)].cast<double>();
    return Eigen::Vector3d(p + radius * p.normalized());
  };
  const auto set = [&](J j, const Eigen::Vector3d& p, float confidence) {
    out[static_cast<Index>(index(j))] = {p, confidence};
  };
  // Arms: hand, wrist, elbow back from the fingertip.
  for (int side = 0; side < 2; ++side) {
    if (hands[side] < 0) continue;
    const std::int32_t tip = ext[static_cast<Index>(hands[side])].point;
    const bool left = side == 0;
    const double hand = L[static_cast<Index>(index(J::HandLeft))];
    const double forearm = L[static_cast<Index>(index(J::WristLeft))];
    set(left ? J::HandLeft : J::HandRight, inside(walk_back(s, tip, 0.05 * S), 30), 0.7f);
    set(left ? J::WristLeft : J::WristRight, inside(walk_back(s, tip, 0.05 * S + hand), 30), 0.6f);
    set(left ? J::ElbowLeft : J::ElbowRight,
        inside(walk_back(s, tip, 0.05 * S + hand + forearm), 40), 0.5f);
  }
  // A hand in front of the torso is no extremity: its forearm's cells are nearer than the torso
  // by more than the graph's depth step, so no path reaches them. A hand without an extremity
  // takes, among those unreached cells in front of the torso, the one farthest from its shoulder
  // (the fixed placement below): the forearm's end, arms crossed or not. Two hands need cells
  // 0.1 S apart; else the cells are one hand's, given to the side nearer them.
  if (hands[0] < 0 || hands[1] < 0) {
    const double front = user.point[static_cast<Index>(source)].z() - 60;
    const Eigen::Vector3d shoulder[2] = {
        F.to_camera(Eigen::Vector3d(torso_point.x() - kShoulderAcross * S, kShoulderHeight * S,
                                    user.centroid.z())),
        F.to_camera(Eigen::Vector3d(torso_point.x() + kShoulderAcross * S, kShoulderHeight * S,
                                    user.centroid.z()))};
    std::int32_t pick[2] = {-1, -1};
    double far[2] = {0.25 * S, 0.25 * S};
    int unreached = 0;
    for (Index i = 0; i < n; ++i) {
      if (s.distance[i] < kFar || user.point[i].z() > front) continue;
      ++unreached;
      const Eigen::Vector3d p = user.point[i].cast<double>();
      for (int side = 0; side < 2; ++side) {
        if (hands[side] >= 0) continue;
        const double d = (p - shoulder[side]).norm();
        if (d > far[side]) far[side] = d, pick[side] = static_cast<std::int32_t>(i);
      }
    }
    if (unreached >= 4) {
      if (pick[0] >= 0 && pick[1] >= 0 &&
          (user.point[static_cast<Index>(pick[0])] - user.point[static_cast<Index>(pick[1])])
                  .norm() < 0.1 * S) {
        const Eigen::Vector3d p = user.point[static_cast<Index>(pick[0])].cast<double>();
        pick[(p - shoulder[0]).norm() < (p - shoulder[1]).norm() ? 1 : 0] = -1;
      }
      for (int side = 0; side < 2; ++side)
        if (pick[side] >= 0)
          set(side == 0 ? J::HandLeft : J::HandRight, inside(pick[side], 30), 0.5f);
    }
  }
  // Legs: foot, ankle, knee up from the toes.
  for (int side = 0; side < 2; ++side) {
    if (feet[side] < 0) continue;
    const std::int32_t tip = ext[static_cast<Index>(feet[side])].point;
    const bool left = side == 0;
    const double foot = L[static_cast<Index>(index(J::FootLeft))];
    const double shin = L[static_cast<Index>(index(J::AnkleLeft))];
    set(left ? J::FootLeft : J::FootRight, inside(walk_back(s, tip, 0.01 * S), 30), 0.7f);
    set(left ? J::AnkleLeft : J::AnkleRight, inside(walk_back(s, tip, foot), 40), 0.6f);
    set(left ? J::KneeLeft : J::KneeRight, inside(walk_back(s, tip, foot + shin), 50), 0.5f);
  }
  // Head: the middle of the head below the top.
  if (head >= 0) {
    const std::int32_t top = ext[static_cast<Index>(head)].point;
    set(J::Head, inside(walk_back(s, top, 0.065 * S), 70), 0.7f);
  }
  // Torso: on the body's axis at the model's heights (floor frame), pushed in to the torso's
  // middle.
  const double depth = user.centroid.z() + 90;
  const auto on_axis = [&](double height, double across) {
    return F.to_camera(Eigen::Vector3d(torso_point.x() + across, height, depth));
  };
  const double hc = 0.53 * S, sc = kShoulderHeight * S;
  set(J::HipCenter, on_axis(hc, 0), 0.5f);
  set(J::Spine, on_axis(hc + 0.2 * (sc - hc), 0), 0.5f);
  set(J::ShoulderCenter, on_axis(sc, 0), 0.5f);
  set(J::ShoulderLeft, on_axis(sc, -kShoulderAcross * S), 0.4f);
  set(J::ShoulderRight, on_axis(sc, kShoulderAcross * S), 0.4f);
  set(J::HipLeft, on_axis(0.51 * S, -0.06 * S), 0.4f);
  set(J::HipRight, on_axis(0.51 * S, 0.06 * S), 0.4f);
  // The learned offsets, from the floor frame to the camera's.
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    if (!(out[j].confidence > 0)) continue;
    const std::array<double, 3>& o = kJointOffsetMm[j];
    const Eigen::Vector3d floor_offset(left_side(j) ? -o[0] : o[0], o[1], o[2]);
    Eigen::Vector3d q = F.to_floor(out[j].position) + floor_offset;
    // Not below the lowest cells the segmentation keeps over the floor (its floor margin, 40 mm):
    // a foot pushed under them would no longer lie on the user's silhouette, and its state
    // would say inferred while it is seen.
    if (kJointParent[j] != 0 && kJointParent[kJointParent[j]] != 0 && q.y() < kLowestMm &&
        q.y() < F.to_floor(out[j].position).y())
      q.y() = std::min(kLowestMm, F.to_floor(out[j].position).y());
    out[j].position = F.to_camera(q);
  }
}

}  // namespace mimic::tracking
