#pragma once
// The installer's configuration: characters, mapping presets and the appliance, as plain structs,
// and the one reader that fills them from TOML (config.cpp is the only translation unit that sees
// toml++: it is slow to compile).
//
// Files (configs/ holds the samples; docs in configs/README.md):
//   appliance  mimic.toml: [display] [kinect] [tracking] [logging] [buttons] and [[character]] in
//   button
//              order, each naming a character file and its presets in button order.
//   character  characters/NAME.toml: mesh, cache, [display] transform and framing, colour,
//              [[handle]] regions, the preset files.
//   preset     presets/NAME.toml: per handle the joint(s), axis mask, scale; mirror; [filter].
//
// Paths inside a file are relative to that file. "${VAR}" expands from LoadOptions::variables:
// MIMIC_SAMPLES (the sample data: env MIMIC_SAMPLES, else the build tree's samples/ for a host
// build, else the installed data dir) and MIMIC_CACHE (env MIMIC_CACHE, else
// ${MIMIC_SAMPLES}/caches).
//
// Units: model coordinates are the mesh file's; camera space is millimetres (core/skeleton.hpp).
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "firmware/core/skeleton.hpp"
#include "firmware/deform/solver_kind.hpp"

namespace mimic::config {

// Where a value was written: for error messages "file:line:column: what was expected".
struct Where {
  std::string file;
  int line = 0;
  int column = 0;
  std::string str() const;  // "file:line:column" (or "file" when the line is unknown)
};

// Every problem found while reading or validating, in the order found. `mimic check` prints all
// of them; the throwing loaders join them into one mimic::Error.
struct Diagnostic {
  Where where;
  std::string message;  // what is wrong and what was expected
};
struct Diagnostics {
  std::vector<Diagnostic> items;
  void error(const Where& where, std::string message);
  bool ok() const { return items.empty(); }
  std::string str() const;  // one "file:line:column: message" per line
};

// ---- character ------------------------------------------------------------------------------

// How a handle region is given (paper §3.3: "users can intuitively manipulate handles on a mesh").
enum class RegionKind : std::uint8_t {
  sphere,     // the vertices within `radius` of `center` (model coordinates)
  vertices,   // the vertex indices listed in `vertex_file` (whitespace separated, 0-based)
  automatic,  // a geodesic extremity of the mesh (the one nearest `center`, or the
              // `rank`-th farthest from the mesh's middle), plus the vertices within `radius` of it
};

struct HandleRegion {
  std::string name;  // unique within the character; presets refer to it
  RegionKind kind = RegionKind::sphere;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // sphere; automatic: the hint (if has_hint)
  bool has_hint = false;                             // automatic: center was given
  int rank = 0;                                      // automatic without a hint
  double radius = 0;                                 // sphere, automatic (model units)
  std::filesystem::path vertex_file;                 // vertices (resolved, absolute)
  bool anchor = false;  // a fixed anchor: holds still whatever the preset says (e.g. feet)
  Where where;          // the [[handle]] table
};

// Model -> view (the display's space: x right on screen, y up, z towards the viewer).
// From the config: `up` and `facing` name the model axes ("+x", "-y", ...) that point up on the
// screen and out of it; `yaw` then turns the model about the screen's up axis (degrees).
struct DisplayTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // model -> view, orthonormal, det +1
  std::string up = "+y";
  std::string facing = "+z";
  double yaw_degrees = 0;
  double margin = 0.1;  // framing: the fraction of the frame left around the character's bbox
  double zoom = 1.0;    // framing: > 1 fills more of the frame
};

struct Character {
  std::string name;
  std::filesystem::path file;   // this character file (absolute)
  std::filesystem::path mesh;   // resolved mesh path (OFF)
  std::filesystem::path cache;  // resolved cache path (written by `mimic bake`)
  DisplayTransform display;
  Eigen::Vector3f color{0.8f, 0.8f, 0.8f};  // linear RGB 0..1
  std::vector<HandleRegion> handles;
  std::vector<std::filesystem::path> presets;  // preset files (resolved, absolute), in order
  Where where;                                 // the file
  Where mesh_where, cache_where;               // the 'mesh' and 'cache' values
  std::vector<Where> preset_wheres;            // each entry of 'presets'

  // Index of the handle named `name`, or -1.
  int handle_index(const std::string& name) const;
};

// ---- preset ---------------------------------------------------------------------------------

// Eq. 4 and the Kinect SDK's two clamps (NUI_TRANSFORM_SMOOTH_PARAMETERS: fJitterRadius,
// fMaxDeviationRadius), and how an untracked joint is carried (motion/joint_filter.hpp).
struct FilterParams {
  double beta = 0.5;               // smoothing factor of the level, (0, 1]: 1 = no smoothing
  double gamma = 0.5;              // trend smoothing factor, [0, 1]
  double prediction = 0.0;         // frames of trend added to the output (0 = Eq. 4 exactly)
  double jitter_radius = 30.0;     // mm: moves smaller than this are damped (0 = off)
  double max_deviation = 60.0;     // mm: the output stays this close to the raw input (0 = off)
  double reacquire_seconds = 0.3;  // a joint tracked again eases from its held position
};

// Which coordinates of a joint's movement count (Eq. 6: the panel's x/y/z checkboxes).
struct AxisMask {
  bool x = true, y = true, z = true;
  std::string str() const;  // "xyz", "xy", "-" ...
};

// One row of the mapping matrix M (Eq. 7): handle <- joint(s).
struct Mapping {
  std::string handle;         // a handle of the character
  std::vector<Joint> joints;  // one or more; several joints: the mean of their movements
  AxisMask axes;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // per camera axis, after the mask
  Where where;
};

struct Preset {
  std::string name;
  std::filesystem::path file;  // absolute
  std::string description;
  // true: the visitor's left hand drives what the preset names as right (as in a mirror), and
  // sideways motion keeps its screen direction; false: the character moves as the visitor would
  // if turned to face them (motion/retarget.hpp has the arithmetic).
  bool mirror = true;
  // Movements are taken relative to this joint so that walking about does not drag the
  // character; nullopt ("none") = raw camera movement, as in the paper.
  std::optional<Joint> reference = Joint::HipCenter;
  double gain = 1.0;          // overall scale on top of the form scaling (Eq. 5)
  double box_margin = 0.25;   // safety box: the rest bbox grown by this fraction of its diagonal
  double rest_seconds = 1.0;  // user lost: ease back to rest over this long
  FilterParams filter;
  std::vector<Mapping> mappings;
  std::vector<std::string> anchors;  // handles this preset holds still (beside the character's)
  Where where;

  bool anchors_handle(const std::string& handle) const;
};

// ---- appliance ------------------------------------------------------------------------------

enum class ButtonAction : std::uint8_t {
  next_character,
  previous_character,
  next_preset,
  previous_preset,
  reset,           // back to rest: forget the visitor, ease the character to its rest pose
  installer_view,  // show or hide the installer view (depth image and fitted skeleton)
  none
};
// "next_character", ... as the config spells them.
std::string_view action_name(ButtonAction action);

struct Button {
  int line = 0;  // line offset on the chip
  ButtonAction action = ButtonAction::none;
  ButtonAction long_action = ButtonAction::none;  // on a long press (none: same as a short one)
  Where where;
};

// Several buttons held down together: their own short and long actions are dropped and the
// chord's action fires once, when the last of them goes down.
struct Chord {
  std::vector<int> lines;  // 2 or more lines, each a [[buttons.button]]'s
  ButtonAction action = ButtonAction::none;
  Where where;
};

// How the chip's pull resistors are set for the button lines (libgpiod's request flags).
enum class LineBias : std::uint8_t { as_is, disable, pull_up, pull_down };

struct Buttons {
  bool configured = false;  // a [buttons] table is there (none: the kiosk runs without buttons)
  std::string chip = "gpiochip0";  // a name under /dev ("gpiochip0"), a path, a label or a number
  bool active_low = true;          // pressed = the line reads low (a button to ground)
  LineBias bias = LineBias::pull_up;
  int debounce_ms = 30;     // an edge counts once the line has held its level this long
  int long_press_ms = 800;  // held this long: the long action (at that moment, not on release)
  int led_line = -1;        // an output line for a status LED; -1: none
  bool led_active_low = false;
  std::vector<Button> buttons;
  std::vector<Chord> chords;
  Where where;  // the [buttons] table
};

struct Display {
  std::string backend = "kms";  // "kms" (GBM/DRM) | "surfaceless" (offscreen, tests)
  std::string device = "/dev/dri/card0";
  int width = 1280, height = 720;
  int fps = 30;
  // Multisampling of the character's edges (0: none). Nearly free on a board's tiled GPU; on a
  // CPU rasterizer (llvmpipe) the largest share of a frame.
  int samples = 4;
  bool hint = true;             // attract mode shows a short "step in" hint on screen
  bool installer_view = false;  // the installer view is on from the start
  // surfaceless only: every `frames_every`-th frame is written to this folder as a PNG, so a run
  // can be looked at (empty: none).
  std::filesystem::path frames_dir;
  int frames_every = 1;
  Where frames_where;
};

// Where a visitor to follow stands (tracking::PlayArea): a box on the floor, metres, in the
// sensor's floor frame (origin below the sensor, x across, z away along the floor).
struct Tracking {
  double x_min = -1.0, x_max = 1.0;
  double z_min = 0.8, z_max = 3.5;
  std::filesystem::path model;  // the tracker's trained model; empty: its default
  Where where;
};

struct Kinect {
  std::string source = "device";  // "device" | "replay"
  std::filesystem::path replay;   // a fakenect dump folder (source = "replay"), resolved
  Where replay_where;             // the 'replay' value
  int device_index = 0;
  double tilt_degrees = 0;
  double lost_seconds = 0.5;  // no skeleton for this long = the user is lost
};

struct Logging {
  std::string level = "info";  // "debug" | "info" | "warn" | "error"
  bool journald = true;
};

struct ApplianceCharacter {
  Character character;
  std::vector<Preset> presets;  // in button order
  Where where;
};

struct Appliance {
  std::filesystem::path file;
  Display display;
  Kinect kinect;
  Logging logging;
  Buttons buttons;
  Tracking tracking;
  std::vector<ApplianceCharacter> characters;          // in button order
  deform::SolverKind solver = deform::kDefaultSolver;  // "solver": which sections it runs on
  int solver_iterations = 0;  // 0: the solver's default (deform::default_iterations)
};

// ---- reading --------------------------------------------------------------------------------

struct LoadOptions {
  std::map<std::string, std::string> variables;  // for "${VAR}" in paths
};
// MIMIC_SAMPLES and MIMIC_CACHE as described at the top.
LoadOptions default_load_options();

// The collecting readers: every problem goes to `diag` with its file:line:column; the result is
// filled as far as the file allowed (check diag.ok() before trusting it).
Character read_character(const std::filesystem::path& file, const LoadOptions& options,
                         Diagnostics& diag);
Preset read_preset(const std::filesystem::path& file, const Character& character,
                   const LoadOptions& options, Diagnostics& diag);
Appliance read_appliance(const std::filesystem::path& file, const LoadOptions& options,
                         Diagnostics& diag);

// The throwing loaders (the daemon, `mimic render`): mimic::Error holding every diagnostic.
Character load_character(const std::filesystem::path& file,
                         const LoadOptions& options = default_load_options());
Preset load_preset(const std::filesystem::path& file, const Character& character,
                   const LoadOptions& options = default_load_options());
Appliance load_appliance(const std::filesystem::path& file,
                         const LoadOptions& options = default_load_options());

// What a file holds, judged by its top-level keys ([[character]]: appliance; mesh: character;
// [[map]]: preset). unknown when it cannot be read or parsed, or holds none of them.
enum class ConfigKind : std::uint8_t { appliance, character, preset, unknown };
ConfigKind config_kind(const std::filesystem::path& file);

// A preset of `character` by name (its `name`, or its file's stem) or by path (ending ".toml").
Preset load_preset_named(const Character& character, const std::string& name_or_path,
                         const LoadOptions& options = default_load_options());

}  // namespace mimic::config
