#include "firmware/simulate/scenarios.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "firmware/core/error.hpp"
#include "firmware/simulate/random.hpp"

namespace mimic::simulate {
namespace {

constexpr double kDegrees = 180.0 / M_PI;

// The heading (degrees) of someone facing along (dx, dz) on the floor: 0 faces the sensor (-z).
double heading_towards(double dx, double dz) {
  return std::atan2(-dx, -dz) * kDegrees;
}

// What every preset starts from.
struct Setup {
  const ScenarioOptions& o;
  SceneSpec scene;
  double side = 1;  // +1: people come in from the sensor's left (+x), -1 from its right
  Random random;
  Setup(const ScenarioOptions& options, double distance_m, int frames, PoseKinds kinds,
        double height_m = 1.75)
      : o(options), random(substream(options.seed, 77)) {
    if (!o.body) throw Error("scenario: no body mesh");
    side = random.chance(0.5) ? 1.0 : -1.0;
    scene.camera = o.camera.value_or(CameraPlacement{});
    scene.room.clutter = o.clutter.value_or(true);
    scene.room.seed = o.seed;
    scene.room.distance_m = o.distance_m.value_or(distance_m);
    scene.noise = o.noise;
    scene.noise_seed = o.seed;
    scene.frames = o.frames.value_or(frames);
    PersonSpec v;
    v.body = o.body;
    v.body_name = o.body_name;
    v.body_options.height_mm = 1000 * o.height_m.value_or(height_m);
    v.body_options.girth = o.girth.value_or(1.0);
    v.clip = o.clip;
    v.clip_options = o.clip_options;
    v.sampler.seed = substream(o.seed, 1);
    v.sampler.kinds = o.poses.value_or(kinds);
    scene.people.push_back(v);
  }
  double distance() const { return scene.room.distance_m; }
  double yaw() const { return o.yaw_deg.value_or(0.0); }
  PersonSpec& visitor() { return scene.people.front(); }
  // The visitor standing at (x, distance) all along.
  void visitor_stands(double x_m = 0) { visitor().path = {Waypoint{0, x_m, distance(), yaw()}}; }
  // Another person of an adult's random build, walking (sampled standing poses between walks).
  PersonSpec& passer() {
    PersonSpec p;
    p.body = o.passer_body ? o.passer_body : o.body;
    p.body_name = o.passer_body ? o.passer_body_name : o.body_name;
    p.body_options.height_mm = 1000 * random.uniform(1.6, 1.9);
    p.body_options.girth = random.uniform(0.9, 1.15);
    p.sampler.seed = substream(o.seed, 10 + scene.people.size());
    p.sampler.kinds = pose_kinds({PoseKind::stand, PoseKind::hands_front});
    scene.people.push_back(p);
    return scene.people.back();
  }
  // Keeps the clutter behind everyone who walks behind the visitor (nobody walks through a box).
  void room_behind(double z_m) {
    scene.room.distance_m = std::max(scene.room.distance_m, z_m + 0.1);
  }
  // A person crossing the room at depth z from one side (beyond the image) to the other.
  void crossing(PersonSpec& p, double start_s, double z_m, double speed) {
    const double x = side * (0.6 * z_m + 1.0);  // beyond the image's half width (0.54 z) and a body
    PathBuilder path(start_s, x, z_m, heading_towards(-x, 0));
    path.walk_to(-x, z_m, speed);
    p.enter_s = start_s;
    p.leave_s = path.time();
    p.path = path.path();
  }
  SceneSpec done() {
    validate_scene(scene);
    return scene;
  }
};

// The visitor walks in from beyond the image's side to the middle, faces the sensor, stays.
PathBuilder walk_in(Setup& s, double start_s, double stay_s) {
  const double x = s.side * (0.6 * s.distance() + 1.0);
  PathBuilder path(start_s, x, s.distance(), heading_towards(-x, 0));
  path.walk_to(0, s.distance(), 1.0).turn_to(s.yaw()).wait(stay_s);
  return path;
}

SceneSpec build(std::string_view name, const ScenarioOptions& o) {
  const PoseKinds everyday =
      pose_kinds({PoseKind::stand, PoseKind::hands_front, PoseKind::hands_on_hips,
                  PoseKind::arms_crossed, PoseKind::reach});
  if (name == "stand") {
    Setup s(o, 2.8, 300, kAllPoseKinds);
    s.visitor_stands();
    return s.done();
  }
  if (name == "walk-in") {
    Setup s(o, 2.8, 375, everyday);
    PathBuilder path = walk_in(s, 0.5, 5.0);
    path.walk_to(-s.side * (0.6 * s.distance() + 1.0), s.distance(), 1.0);
    s.visitor().enter_s = 0.5;
    s.visitor().leave_s = path.time();
    s.visitor().path = path.path();
    return s.done();
  }
  if (name == "return") {
    Setup s(o, 2.8, 600, everyday);
    const double away = s.side * (0.6 * s.distance() + 1.0);
    PathBuilder path = walk_in(s, 0.5, 3.0);
    path.walk_to(away, s.distance(), 1.0).wait(2.5).walk_to(0, s.distance(), 1.0);
    path.turn_to(s.yaw()).wait(3.0);
    s.visitor().enter_s = 0.5;
    s.visitor().path = path.path();
    return s.done();
  }
  if (name == "pass-front" || name == "pass-behind") {
    const bool front = name == "pass-front";
    Setup s(o, front ? 2.9 : 2.7, 240, everyday);
    s.visitor_stands();
    const double z = front ? 1.4 : s.distance() + 0.9;
    if (!front) s.room_behind(z);
    s.crossing(s.passer(), 2.0, z, 1.2);
    return s.done();
  }
  if (name == "someone-closer") {
    Setup s(o, 2.9, 360, everyday);
    s.visitor_stands();
    PersonSpec& p = s.passer();
    const double z = 1.8, x = s.side * 2.4;
    PathBuilder path(2.0, x, z, heading_towards(-x, 0));
    path.walk_to(s.side * 0.55, z, 1.1).turn_to(0).wait(4.0).walk_to(x, z, 1.1);
    p.enter_s = 2.0;
    p.leave_s = path.time();
    p.path = path.path();
    return s.done();
  }
  if (name == "turn") {
    Setup s(o, 2.8, 390, everyday);
    PathBuilder path(0, 0, s.distance(), s.yaw());
    path.wait(1.5).turn_to(s.yaw() + 90, 1.2).wait(2.0).turn_to(s.yaw(), 1.2).wait(1.5);
    path.turn_to(s.yaw() - 90, 1.2).wait(2.0).turn_to(s.yaw(), 1.2).wait(1.0);
    s.visitor().path = path.path();
    return s.done();
  }
  if (name == "child") {
    Setup s(o, 2.6, 300, kAllPoseKinds, 1.2);
    if (!o.girth) s.visitor().body_options.girth = 0.85;
    s.visitor_stands();
    return s.done();
  }
  if (name == "too-close") {
    Setup s(o, 2.6, 330, everyday);
    PathBuilder path(0, 0, s.distance(), 0);
    // Steps up and back facing the sensor.
    path.wait(2.0).step_to(0, 0.8, 0.6).wait(3.0).step_to(0, s.distance(), 0.6);
    s.visitor().path = path.path();
    return s.done();
  }
  if (name == "far") {
    Setup s(o, 4.0, 300, everyday);
    s.visitor_stands();
    return s.done();
  }
  if (name == "arms") {
    Setup s(o, 2.8, 300, pose_kinds({PoseKind::arms_crossed, PoseKind::hands_front}));
    s.visitor_stands();
    return s.done();
  }
  if (name == "out-of-image") {
    Setup s(o, 2.1, 300, pose_kinds({PoseKind::reach, PoseKind::arms_up}));
    s.visitor_stands(s.side * 0.85);
    return s.done();
  }
  if (name == "high-camera" || name == "low-camera") {
    const bool high = name == "high-camera";
    ScenarioOptions with = o;
    if (!with.camera)
      with.camera = high ? CameraPlacement{1.8, -20, 0} : CameraPlacement{0.6, 10, 0};
    Setup s(with, high ? 2.5 : 3.0, 300, everyday);
    s.visitor_stands();
    return s.done();
  }
  std::string names;
  for (const Scenario& sc : scenarios())
    names += fmt::format("{}{}", names.empty() ? "" : ", ", sc.name);
  throw error_at("--scenario", fmt::format("unknown '{}'; one of {}", name, names));
}

}  // namespace

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> list = {
      {"stand", "the visitor stands in front of the sensor"},
      {"walk-in", "walks in from the side, faces the sensor, stays 5 s, leaves by the other side"},
      {"return", "walks in, stays, leaves, is away 2.5 s, comes back and stays"},
      {"pass-front", "a second person walks across between the visitor and the sensor"},
      {"pass-behind", "a second person walks across behind the visitor"},
      {"someone-closer", "a second person stands nearer the sensor, off to one side, for 4 s"},
      {"turn", "the visitor turns sideways, back, to the other side and back"},
      {"child", "a child of 1.2 m"},
      {"too-close", "the visitor steps up to 0.8 m (legs out of view), stays 3 s, steps back"},
      {"far", "the visitor at 4 m"},
      {"arms", "arms crossed and hands in front of the torso"},
      {"out-of-image", "near the image's side, reaching up and out: a hand and the feet leave it"},
      {"high-camera", "stand, the sensor 1.8 m high tilted down 20 degrees"},
      {"low-camera", "stand, the sensor 0.6 m high tilted up 10 degrees"},
  };
  return list;
}

SceneSpec make_scenario(std::string_view name, const ScenarioOptions& options) {
  return build(name, options);
}

namespace {

std::vector<std::string_view> split(std::string_view text, char by) {
  std::vector<std::string_view> out;
  for (std::size_t start = 0;;) {
    const std::size_t end = text.find(by, start);
    out.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}

double number(std::string_view text, const std::string& where) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    throw error_at(where, fmt::format("expected a number, found '{}'", text));
  return v;
}

std::vector<Waypoint> parse_path(std::string_view text, const std::string& where) {
  std::vector<Waypoint> path;
  std::vector<bool> has_yaw;
  for (const std::string_view item : split(text, '/')) {
    const std::string at = fmt::format("{}: waypoint {} '{}'", where, path.size() + 1, item);
    const std::vector<std::string_view> v = split(item, ':');
    if (v.size() != 3 && v.size() != 4)
      throw error_at(at, "expected T:X:Z or T:X:Z:YAW (seconds, metres, metres, degrees)");
    Waypoint w{number(v[0], at + ": T"), number(v[1], at + ": X"), number(v[2], at + ": Z"), 0};
    if (v.size() == 4) w.yaw_deg = number(v[3], at + ": YAW");
    path.push_back(w);
    has_yaw.push_back(v.size() == 4);
  }
  // Without a yaw: face the next waypoint if it is elsewhere, else keep the heading.
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (has_yaw[k]) continue;
    if (k + 1 < path.size() &&
        std::hypot(path[k + 1].x_m - path[k].x_m, path[k + 1].z_m - path[k].z_m) > 1e-6)
      path[k].yaw_deg =
          heading_towards(path[k + 1].x_m - path[k].x_m, path[k + 1].z_m - path[k].z_m);
    else if (k > 0)
      path[k].yaw_deg = path[k - 1].yaw_deg;
  }
  return path;
}

}  // namespace

PersonSpec parse_person(std::string_view text, const std::string& field,
                        const std::shared_ptr<const geometry::TriMesh>& default_body,
                        const std::string& default_body_name, const PersonLoaders& loaders,
                        std::uint64_t seed) {
  PersonSpec p;
  p.body = default_body;
  p.body_name = default_body_name;
  p.sampler.seed = seed;
  p.path = {Waypoint{0, 0, 2.5, 0}};
  for (const std::string_view pair : split(text, ',')) {
    const std::size_t eq = pair.find('=');
    const std::string key(pair.substr(0, eq));
    const std::string_view value = eq == std::string_view::npos ? "" : pair.substr(eq + 1);
    const std::string where = fmt::format("{}: {}", field, key);
    if (key == "mirror" && eq == std::string_view::npos) {
      p.clip_options.mirror = true;
      continue;
    }
    if (eq == std::string_view::npos)
      throw error_at(field, fmt::format("'{}': expected key=value (or mirror)", pair));
    if (key == "body") {
      p.body = loaders.body(std::string(value));
      p.body_name = std::filesystem::path(value).filename().string();
    } else if (key == "height") {
      p.body_options.height_mm = 1000 * number(value, where);
    } else if (key == "girth") {
      p.body_options.girth = number(value, where);
    } else if (key == "clip") {
      p.clip = loaders.clip(std::string(value));
    } else if (key == "mirror") {
      p.clip_options.mirror = number(value, where) != 0;
    } else if (key == "speed") {
      p.clip_options.speed = number(value, where);
    } else if (key == "warp") {
      p.clip_options.warp = number(value, where);
    } else if (key == "start") {
      p.clip_options.start_s = number(value, where);
    } else if (key == "poses") {
      p.sampler.kinds = parse_pose_kinds(value, where);
    } else if (key == "walk") {
      p.walk = number(value, where) != 0;
    } else if (key == "enter") {
      p.enter_s = number(value, where);
    } else if (key == "leave") {
      p.leave_s = number(value, where);
    } else if (key == "path") {
      p.path = parse_path(value, where);
    } else {
      throw error_at(field, fmt::format("unknown key '{}': expected body, height, girth, clip, "
                                        "mirror, speed, warp, start, poses, walk, enter, leave "
                                        "or path",
                                        key));
    }
  }
  if (!p.body) throw error_at(field, "no body mesh");
  return p;
}

PathBuilder::PathBuilder(double t_s, double x_m, double z_m, double yaw_deg)
    : path_{Waypoint{t_s, x_m, z_m, yaw_deg}} {}

PathBuilder& PathBuilder::turn_to(double yaw_deg, double seconds) {
  Waypoint w = path_.back();
  // The shorter way round.
  double d = std::remainder(yaw_deg - w.yaw_deg, 360.0);
  if (std::abs(d) < 1e-9) return *this;
  w.t_s += seconds;
  w.yaw_deg += d;
  path_.push_back(w);
  return *this;
}

PathBuilder& PathBuilder::walk_to(double x_m, double z_m, double speed_m_s) {
  const Waypoint from = path_.back();
  const double dx = x_m - from.x_m, dz = z_m - from.z_m, length = std::hypot(dx, dz);
  if (length < 1e-9) return *this;
  turn_to(heading_towards(dx, dz), 0.5);
  Waypoint w = path_.back();
  w.t_s += length / speed_m_s;
  w.x_m = x_m;
  w.z_m = z_m;
  path_.push_back(w);
  return *this;
}

PathBuilder& PathBuilder::step_to(double x_m, double z_m, double speed_m_s) {
  Waypoint w = path_.back();
  const double length = std::hypot(x_m - w.x_m, z_m - w.z_m);
  if (length < 1e-9) return *this;
  w.t_s += length / speed_m_s;
  w.x_m = x_m;
  w.z_m = z_m;
  path_.push_back(w);
  return *this;
}

PathBuilder& PathBuilder::wait(double seconds) {
  Waypoint w = path_.back();
  w.t_s += seconds;
  path_.push_back(w);
  return *this;
}

}  // namespace mimic::simulate
