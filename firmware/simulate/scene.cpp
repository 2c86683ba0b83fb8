#include "firmware/simulate/scene.hpp"

#include <cmath>

#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic::simulate {
namespace {

void check_range(const std::string& field, double value, double lo, double hi,
                 const char* unit = "") {
  if (!(value >= lo && value <= hi))
    throw error_at(field, fmt::format("{}{} is outside {} .. {}{}", value, unit, lo, hi, unit));
}

}  // namespace

void validate_scene(const SceneSpec& s) {
  check_range("--camera-height", s.camera.height_m, 0.1, 3, " m");
  check_range("--tilt", s.camera.tilt_deg, -30, 30, " degrees");
  check_range("--roll", s.camera.roll_deg, -20, 20, " degrees");
  check_range("--room-yaw", s.room.yaw_deg, -180, 180, " degrees");
  check_range("room distance", s.room.distance_m, 0.5, 8, " m");
  if (s.frames < 1 || s.frames > 1'000'000)
    throw error_at("--frames", fmt::format("{} is outside 1 .. 1000000", s.frames));
  if (s.people.size() > static_cast<std::size_t>(kMaxPeople))
    throw error_at("--person", fmt::format("{} people: at most {}", s.people.size(), kMaxPeople));
  for (std::size_t p = 0; p < s.people.size(); ++p) {
    const PersonSpec& person = s.people[p];
    const std::string who = fmt::format("person {}", p);
    if (!person.body) throw error_at(who, "no body mesh");
    check_range(who + ": height", person.body_options.height_mm / 1000, 1.2, 2.0, " m");
    check_range(who + ": girth", person.body_options.girth, 0.8, 1.2);
    if (!(person.enter_s >= 0) || !(person.leave_s > person.enter_s))
      throw error_at(who, fmt::format("enters at {} s and leaves at {} s: expected 0 <= enter < "
                                      "leave",
                                      person.enter_s, person.leave_s));
    if (person.path.empty()) throw error_at(who + ": path", "no waypoint");
    for (std::size_t k = 0; k < person.path.size(); ++k) {
      const Waypoint& w = person.path[k];
      const std::string where = fmt::format("{}: path: waypoint {}", who, k + 1);
      check_range(where + ": x", w.x_m, -20, 20, " m");
      check_range(where + ": z", w.z_m, -5, 20, " m");
      check_range(where + ": yaw", w.yaw_deg, -1080, 1080, " degrees");
      if (!std::isfinite(w.t_s) || (k > 0 && !(w.t_s > person.path[k - 1].t_s)))
        throw error_at(where, fmt::format("time {} s: times must increase from one waypoint to "
                                          "the next",
                                          w.t_s));
    }
  }
}

PathPoint path_at(const std::vector<Waypoint>& path, double seconds) {
  PathPoint p;
  const auto point = [](const Waypoint& w) -> Eigen::Vector2d {
    return Eigen::Vector2d(w.x_m, w.z_m) * 1000;
  };
  p.floor_mm = point(path.front());
  p.yaw_rad = path.front().yaw_deg * M_PI / 180;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Waypoint &a = path[k - 1], &b = path[k];
    if (seconds <= a.t_s) break;
    const double s = std::min(1.0, (seconds - a.t_s) / (b.t_s - a.t_s));
    p.walked_mm += s * (point(b) - point(a)).norm();
    p.floor_mm = (1 - s) * point(a) + s * point(b);
    p.yaw_rad = ((1 - s) * a.yaw_deg + s * b.yaw_deg) * M_PI / 180;
  }
  return p;
}

double path_speed(const std::vector<Waypoint>& path, double seconds, double window_s) {
  return (path_at(path, seconds + 0.5 * window_s).walked_mm -
          path_at(path, seconds - 0.5 * window_s).walked_mm) /
         window_s;
}

}  // namespace mimic::simulate
