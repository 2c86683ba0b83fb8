#pragma once
// What a kiosk sees (issue 11), as named scenes built on the general scene (scene.hpp): the
// visitor (person 0) and whoever else, their paths and times, the camera and the room. Each preset
// takes the general options below: the bodies, the visitor's clip (none: sampled poses of the kinds
// the preset names), the visitor's height, girth and distance, the camera placement (0.6 .. 1.8 m
// high and tilted, the accelerometer dump says so), clutter, the seed (noise, clutter, poses and
// from which side people come) and the length.
//
//   stand          the visitor stands in front of the sensor for the whole scene
//   walk-in        walks in from the side, faces the sensor, stays, leaves by the other side
//   return         walks in, stays, leaves, is away a while, comes back and stays
//   pass-front     a second person walks across between the standing visitor and the sensor
//   pass-behind    a second person walks across behind the standing visitor
//   someone-closer a second person comes nearer the sensor than the visitor, off to one side,
//                  stays a while and leaves
//   turn           the visitor turns sideways, back, to the other side and back
//   child          a child of 1.2 m
//   too-close      the visitor steps up to 0.8 m (legs out of view), stays, steps back
//   far            the visitor at 4 m
//   arms           arms crossed and hands in front of the torso
//   out-of-image   near the image's side and close enough that the feet are cut: reaching up and
//                  out, a hand and the feet leave the image
//   high-camera    stand, the sensor 1.8 m high tilted down 20 degrees
//   low-camera     stand, the sensor 0.6 m high tilted up 12 degrees
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/simulate/scene.hpp"

namespace mimic::simulate {

struct ScenarioOptions {
  std::shared_ptr<const geometry::TriMesh> body;  // the visitor's (and, without passer_body, all)
  std::string body_name = "body";
  std::shared_ptr<const geometry::TriMesh> passer_body;  // other people's
  std::string passer_body_name = "body";
  std::shared_ptr<const BvhClip> clip;  // the visitor's; null: sampled poses
  ClipOptions clip_options;
  std::optional<PoseKinds> poses;         // the visitor's sampled kinds (default: the preset's)
  std::optional<double> height_m;         // the visitor's (default: the preset's, adults 1.75)
  std::optional<double> girth;            // the visitor's (default 1.0)
  std::optional<double> distance_m;       // where the visitor stands (default: the preset's)
  std::optional<double> yaw_deg;          // the visitor's heading while standing (default 0)
  std::optional<CameraPlacement> camera;  // default: the preset's (1.0 m, level)
  std::optional<bool> clutter;            // default: on
  std::uint64_t seed = 1;
  bool noise = true;
  std::optional<int> frames;  // default: the preset's
};

struct Scenario {
  std::string_view name;
  std::string_view description;
};
const std::vector<Scenario>& scenarios();

// The scene of a preset. Throws mimic::Error "--scenario: unknown 'NAME'; one of ..." for a name
// not in scenarios(), or what validate_scene refuses.
SceneSpec make_scenario(std::string_view name, const ScenarioOptions& options);

// One more person from `mimic simulate --person SPEC`: comma-separated key=value pairs
//   body=MESH height=M girth=G clip=BVH mirror speed=S warp=W start=S poses=KINDS walk=0|1
//   enter=S leave=S path=T:X:Z[:YAW]/T:X:Z[:YAW]/...
// (a waypoint without a yaw faces where the person walks next, or keeps the last heading);
// defaults: `body` the default body, height 1.75, girth 1, sampled poses of every kind, in the
// scene all along, standing at (0, 2.5). Loaders read meshes and clips by name. Throws
// mimic::Error naming `field` and the key for anything malformed.
struct PersonLoaders {
  std::function<std::shared_ptr<const geometry::TriMesh>(const std::string&)> body;
  std::function<std::shared_ptr<const BvhClip>(const std::string&)> clip;
};
PersonSpec parse_person(std::string_view text, const std::string& field,
                        const std::shared_ptr<const geometry::TriMesh>& default_body,
                        const std::string& default_body_name, const PersonLoaders& loaders,
                        std::uint64_t seed);

// Path building (for presets and tests): a person at a point, walking to others at a speed (turning
// to face where they go first), stepping (forwards, backwards or sideways, not turning), turning on
// the spot (the shorter way round), waiting.
class PathBuilder {
 public:
  PathBuilder(double t_s, double x_m, double z_m, double yaw_deg);
  PathBuilder& walk_to(double x_m, double z_m, double speed_m_s = 1.1);
  PathBuilder& step_to(double x_m, double z_m, double speed_m_s = 0.6);  // without turning
  PathBuilder& turn_to(double yaw_deg, double seconds = 0.6);
  PathBuilder& wait(double seconds);
  double time() const { return path_.back().t_s; }
  const std::vector<Waypoint>& path() const { return path_; }

 private:
  std::vector<Waypoint> path_;
};

}  // namespace mimic::simulate
