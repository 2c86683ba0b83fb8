#pragma once
// The kiosk's behaviour apart from its devices: which character and preset a button moves to,
// the state the kiosk is in and what its LED and status line say about it, and the gentle idle
// motion of attract mode.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "firmware/config/config.hpp"

namespace mimic::app {

// attract: nobody in front (the character idles, the hint shows); tracking: a visitor is
// followed; switching: a button changed the character or preset and its first frame is not on
// screen yet.
enum class KioskMode { attract, tracking, switching };
const char* mode_name(KioskMode mode);

// The current character and preset, as indices into the appliance's lists.
struct Selection {
  int character = 0;
  int preset = 0;
  bool operator==(const Selection&) const = default;
};

// Where `action` moves the selection, wrapping around; presets[c] is character c's preset count.
// A new character starts at its first preset. Actions that select nothing (reset,
// installer_view, none) leave it as it is.
Selection select(Selection current, config::ButtonAction action, std::span<const int> presets);

// The status LED's pattern: a slow blink waiting for a visitor, lit while following one, a fast
// blink while switching, two short flashes every two seconds while there is no Kinect.
enum class LedPattern { attract, tracking, switching, no_kinect };
LedPattern led_pattern(KioskMode mode, bool kinect_present);
// Whether the LED is lit at `time_ns` (any monotonic origin).
bool led_lit(LedPattern pattern, std::int64_t time_ns);

// The STATUS= line systemd shows: "armadillo / mirror: a visitor, 29.8 fps" ("nobody in front",
// "no Kinect", "switching", "no display"; "starting" in place of the rate before it is known).
struct StatusInputs {
  std::string character, preset;
  KioskMode mode = KioskMode::attract;
  bool kinect_present = true;
  bool display_present = true;
  // Frames presented a second; < 0 until a second of frames was measured (then "starting").
  double fps = -1;
};
std::string status_line(const StatusInputs& s);

// Attract mode's idle motion: the whole character sways slowly about its up axis and breathes
// (a slight rise and fall), as a rigid motion applied on top of the solver's transforms (each
// 3x4 [A | t] becomes [R A | R t + c - R c + b]), so every character idles without a preset of
// its own.
//   transforms  T by 12 (deform/blend.hpp layout), changed in place
//   time        seconds (monotonic)
//   weight      0..1: how much of the motion (eased in and out as visitors leave and come)
//   pivot       the point it turns about (model units: its rest feet, the bbox's bottom centre)
//   up          unit up axis in model space
//   height      the character's rest height along up (model units)
void idle_sway(std::span<float> transforms, double time, double weight,
               const Eigen::Vector3f& pivot, const Eigen::Vector3f& up, float height);

// Moves `weight` towards `target` (0 or 1) at 1 / `seconds` a second; dt in seconds.
double ease_towards(double weight, double target, double dt, double seconds);

}  // namespace mimic::app
