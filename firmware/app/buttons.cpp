#include "firmware/app/buttons.hpp"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

namespace mimic::app {

std::string ButtonFire::describe() const {
  const std::string_view name = config::action_name(action);
  if (chord) return fmt::format("chord: {}", name);
  return fmt::format("line {} {}: {}", line, long_press ? "long" : "short", name);
}

ButtonDecoder::ButtonDecoder(const config::Buttons& config)
    : debounce_ns_(std::int64_t{config.debounce_ms} * 1'000'000),
      long_ns_(std::int64_t{config.long_press_ms} * 1'000'000) {
  for (const auto& b : config.buttons) {
    Line l;
    l.line = b.line;
    l.action = b.action;
    l.long_action = b.long_action;
    lines_.push_back(l);
  }
  for (const auto& c : config.chords) {
    Chord chord;
    chord.action = c.action;
    for (const int line : c.lines)
      for (std::size_t i = 0; i < lines_.size(); ++i)
        if (lines_[i].line == line) chord.members.push_back(i);
    if (chord.members.size() >= 2) chords_.push_back(std::move(chord));
  }
}

ButtonDecoder::Line* ButtonDecoder::find(int line) {
  for (auto& l : lines_)
    if (l.line == line) return &l;
  return nullptr;
}

const ButtonDecoder::Line* ButtonDecoder::find(int line) const {
  for (const auto& l : lines_)
    if (l.line == line) return &l;
  return nullptr;
}

bool ButtonDecoder::pressed(int line) const {
  const Line* l = find(line);
  return l && l->stable;
}

void ButtonDecoder::start(std::int64_t time_ns, int line, bool is_pressed) {
  Line* l = find(line);
  if (!l) return;
  l->raw = l->stable = is_pressed;
  l->raw_time = l->press_time = time_ns;
  l->consumed = is_pressed;
}

void ButtonDecoder::on_press(std::size_t index, std::vector<ButtonFire>& fired) {
  for (const Chord& c : chords_) {
    if (std::find(c.members.begin(), c.members.end(), index) == c.members.end()) continue;
    bool all = true;
    for (const std::size_t m : c.members) all = all && lines_[m].stable && !lines_[m].consumed;
    if (!all) continue;
    for (const std::size_t m : c.members) lines_[m].consumed = true;
    ButtonFire f;
    f.action = c.action;
    f.time_ns = lines_[index].press_time;
    f.chord = true;
    if (f.action != config::ButtonAction::none) fired.push_back(f);
    return;
  }
}

// The line's level has held for the debounce time: it becomes the debounced level.
void ButtonDecoder::settle(Line& l, std::vector<ButtonFire>& fired) {
  l.stable = l.raw;
  if (l.stable) {
    l.press_time = l.raw_time;
    on_press(static_cast<std::size_t>(&l - lines_.data()), fired);
    return;
  }
  if (!l.consumed && l.action != config::ButtonAction::none) {
    ButtonFire f;
    f.action = l.action;
    f.time_ns = l.raw_time;
    f.line = l.line;
    fired.push_back(f);
  }
  l.consumed = false;
}

void ButtonDecoder::advance(std::int64_t now_ns, std::vector<ButtonFire>& fired) {
  // Decide due events one at a time, earliest first, so that presses on different lines are
  // seen in the order they happened (a chord, a long press before a release).
  while (true) {
    Line* next = nullptr;
    bool next_is_long = false;
    std::int64_t due = std::numeric_limits<std::int64_t>::max();
    for (Line& l : lines_) {
      if (l.raw != l.stable && l.raw_time + debounce_ns_ <= now_ns &&
          l.raw_time + debounce_ns_ < due) {
        due = l.raw_time + debounce_ns_;
        next = &l;
        next_is_long = false;
      }
      if (l.stable && !l.consumed && l.press_time + long_ns_ <= now_ns &&
          l.press_time + long_ns_ < due) {
        due = l.press_time + long_ns_;
        next = &l;
        next_is_long = true;
      }
    }
    if (!next) return;
    if (!next_is_long) {
      settle(*next, fired);
      continue;
    }
    next->consumed = true;
    ButtonFire f;
    f.action = next->long_action;
    f.time_ns = due;
    f.line = next->line;
    f.long_press = true;
    if (f.action != config::ButtonAction::none) fired.push_back(f);
  }
}

void ButtonDecoder::edge(const ButtonEdge& e, std::vector<ButtonFire>& fired) {
  Line* l = find(e.line);
  if (!l) return;
  // What held until just before this edge is decided first: a level that had settled, a long
  // press that was due.
  advance(e.time_ns - 1, fired);
  l->raw = e.pressed;
  l->raw_time = e.time_ns;
  advance(e.time_ns, fired);  // with no debounce the level counts at once
}

std::optional<std::int64_t> ButtonDecoder::next_deadline() const {
  std::optional<std::int64_t> next;
  auto consider = [&](std::int64_t t) {
    if (!next || t < *next) next = t;
  };
  for (const Line& l : lines_) {
    if (l.raw != l.stable) consider(l.raw_time + debounce_ns_);
    if (l.stable && !l.consumed) consider(l.press_time + long_ns_);
  }
  return next;
}

}  // namespace mimic::app
