#pragma once
// The one JSON writer of the tools' --json output: a flat builder of objects and arrays whose
// numbers are written as null when not finite (JSON has no nan or inf, and a reader of
// `mimic bench --json` would choke on them) and whose strings are escaped.
#include <optional>
#include <string>
#include <string_view>

namespace mimic {

// `v` with `decimals` digits after the point; "null" when absent or not finite.
std::string json_number(std::optional<double> v, int decimals);
// `s` quoted, with '"', '\\' and control characters escaped.
std::string json_string(std::string_view s);

// {"key": value, ...} built in order.
class JsonObject {
 public:
  JsonObject& number(std::string_view key, std::optional<double> v, int decimals);
  JsonObject& integer(std::string_view key, long long v);
  JsonObject& boolean(std::string_view key, bool v);
  JsonObject& string(std::string_view key, std::string_view v);
  JsonObject& null(std::string_view key);
  // A value already written by this writer (a JsonObject's or JsonArray's str()).
  JsonObject& raw(std::string_view key, std::string_view json);
  std::string str() const { return "{" + body_ + "}"; }

 private:
  JsonObject& add(std::string_view key, std::string_view json);
  std::string body_;
};

// [value, ...] of values written by this writer.
class JsonArray {
 public:
  JsonArray& raw(std::string_view json);
  JsonArray& integer(long long v) { return raw(std::to_string(v)); }
  std::string str() const { return "[" + body_ + "]"; }

 private:
  std::string body_;
};

}  // namespace mimic
