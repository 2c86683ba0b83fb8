#include "firmware/tracking/user_choice.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace mimic::tracking {
namespace {

double floor_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

bool in_area(const Eigen::Vector3d& p, const PlayArea& a, double margin_mm) {
  return p.x() >= a.x_min * 1000 - margin_mm && p.x() <= a.x_max * 1000 + margin_mm &&
         p.z() >= a.z_min * 1000 - margin_mm && p.z() <= a.z_max * 1000 + margin_mm;
}

}  // namespace

Eigen::Vector3d standing_position(const PersonBlob& person) {
  Eigen::Vector3d p = person.floor_position;
  p.z() += 100;  // the visible surface is the body's front
  p.y() = 0;
  return p;
}

void drop_user(UserChoice& c) {
  c.user_id = 0;
  c.person = -1;
  c.missing = 0;
  c.candidate_frames = 0;
}

void choose_user(UserChoice& c, const Segmentation& s, const UserChoiceOptions& o) {
  c.new_user = false;
  c.person = -1;
  if (c.user_id != 0) {
    const double reach = std::min(o.max_reach_mm, o.match_mm + o.reach_growth_mm * c.missing);
    int best = -1;
    double best_distance = reach;
    for (int k = 0; k < s.person_count; ++k) {
      const double d =
          floor_distance(standing_position(s.people[static_cast<std::size_t>(k)]), c.position);
      if (d < best_distance) best_distance = d, best = k;
    }
    if (best >= 0) {
      c.person = best;
      c.position = standing_position(s.people[static_cast<std::size_t>(best)]);
      c.missing = 0;
      if (!in_area(c.position, o.area, o.leave_margin_mm)) drop_user(c);
    } else if (++c.missing > o.hold_frames) {
      drop_user(c);
    }
    if (c.user_id != 0) return;
  }
  // Nobody followed: the person nearest the middle of the play area, inside it.
  const Eigen::Vector3d middle(500.0 * (o.area.x_min + o.area.x_max), 0,
                               500.0 * (o.area.z_min + o.area.z_max));
  int best = -1;
  double best_distance = 1e300;
  for (int k = 0; k < s.person_count; ++k) {
    const Eigen::Vector3d p = standing_position(s.people[static_cast<std::size_t>(k)]);
    if (!in_area(p, o.area, o.enter_margin_mm)) continue;
    const double d = floor_distance(p, middle);
    if (d < best_distance) best_distance = d, best = k;
  }
  if (best < 0) {
    c.candidate_frames = 0;
    return;
  }
  const Eigen::Vector3d p = standing_position(s.people[static_cast<std::size_t>(best)]);
  if (c.candidate_frames > 0 && floor_distance(p, c.candidate) < o.match_mm)
    ++c.candidate_frames;
  else
    c.candidate_frames = 1;
  c.candidate = p;
  if (c.candidate_frames >= o.confirm_frames) {
    c.user_id = ++c.last_id;
    c.person = best;
    c.position = p;
    c.missing = 0;
    c.new_user = true;
    c.candidate_frames = 0;
  }
}

}  // namespace mimic::tracking
