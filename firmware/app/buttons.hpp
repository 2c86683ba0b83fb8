#pragma once
// The kiosk's buttons as pure logic on timestamped edges (platform/gpio only delivers the edges):
// software debounce, short and long presses, chords, each mapped to an action by the appliance
// config's [buttons] table (config::Buttons).
//
// Debounce: a line's level counts once it has held for `debounce_ms` with no further edge (contact
// bounce and short spikes never reach the logic); the press or release is dated at its last edge.
// Short press: released before `long_press_ms`: the button's action, on release. Long press: held
// `long_press_ms`: its long action at that moment (the visitor sees it happen while holding).
// Chord: every line of a [[buttons.chord]] down at once: the chord's action when the last one goes
// down; the chord's buttons then fire nothing more until each is released. A button already down
// when the decoder starts (stuck, or held through a restart) fires nothing until released.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firmware/config/config.hpp"

namespace mimic::app {

// One level change of a button line, as the adapter saw it.
struct ButtonEdge {
  int line = 0;
  bool pressed = false;      // the level after the edge (active_low already applied)
  std::int64_t time_ns = 0;  // monotonic clock (the kernel's event timestamp)
};

// What a press (or chord) asks for.
struct ButtonFire {
  config::ButtonAction action = config::ButtonAction::none;
  std::int64_t time_ns =
      0;          // when it fired: the release, the long-press moment, the chord's last press
  int line = -1;  // the button's line; -1 for a chord
  bool long_press = false;
  bool chord = false;
  std::string describe() const;  // "line 17 short: next_character", "chord 17+27: installer_view"
};

class ButtonDecoder {
 public:
  // Only config.buttons, config.chords, debounce_ms and long_press_ms are used.
  explicit ButtonDecoder(const config::Buttons& config);

  // The levels when the lines were requested (before any edge), as (line, pressed). A line down
  // here fires nothing until it has been released once.
  void start(std::int64_t time_ns, int line, bool pressed);

  // One edge, in time order across all lines. Everything due before it is decided first.
  // `fired` gets the actions this decided (appended; it does not allocate once it has room).
  void edge(const ButtonEdge& e, std::vector<ButtonFire>& fired);

  // Decides what is due at `now_ns` (debounced levels, long presses) without a new edge.
  void advance(std::int64_t now_ns, std::vector<ButtonFire>& fired);

  // The next moment advance() would decide something (a level settling, a long press), if any:
  // how long the adapter may wait for the next edge.
  std::optional<std::int64_t> next_deadline() const;

  // Debounced state of a line (false for a line it does not know).
  bool pressed(int line) const;

 private:
  struct Line {
    int line = 0;
    config::ButtonAction action = config::ButtonAction::none;
    config::ButtonAction long_action = config::ButtonAction::none;
    bool raw = false;             // the level of the last edge
    std::int64_t raw_time = 0;    // when it came
    bool stable = false;          // the debounced level
    std::int64_t press_time = 0;  // when the debounced press happened
    bool consumed = false;        // a chord or long press used this press, or it was down at start
  };
  struct Chord {
    std::vector<std::size_t> members;  // indices into lines_
    config::ButtonAction action = config::ButtonAction::none;
  };

  Line* find(int line);
  const Line* find(int line) const;
  void settle(Line& l, std::vector<ButtonFire>& fired);
  void on_press(std::size_t index, std::vector<ButtonFire>& fired);

  std::int64_t debounce_ns_ = 0;
  std::int64_t long_ns_ = 0;
  std::vector<Line> lines_;
  std::vector<Chord> chords_;
};

}  // namespace mimic::app
