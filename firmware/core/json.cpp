#include "firmware/core/json.hpp"

#include <cmath>

#include <fmt/format.h>

namespace mimic {

std::string json_number(std::optional<double> v, int decimals) {
  if (!v || !std::isfinite(*v)) return "null";
  return fmt::format("{:.{}f}", *v, decimals);
}

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else
          out += c;
    }
  }
  return out + "\"";
}

JsonObject& JsonObject::add(std::string_view key, std::string_view json) {
  if (!body_.empty()) body_ += ", ";
  body_ += json_string(key);
  body_ += ": ";
  body_ += json;
  return *this;
}

JsonObject& JsonObject::number(std::string_view key, std::optional<double> v, int decimals) {
  return add(key, json_number(v, decimals));
}
JsonObject& JsonObject::integer(std::string_view key, long long v) {
  return add(key, std::to_string(v));
}
JsonObject& JsonObject::boolean(std::string_view key, bool v) {
  return add(key, v ? "true" : "false");
}
JsonObject& JsonObject::string(std::string_view key, std::string_view v) {
  return add(key, json_string(v));
}
JsonObject& JsonObject::null(std::string_view key) {
  return add(key, "null");
}
JsonObject& JsonObject::raw(std::string_view key, std::string_view json) {
  return add(key, json);
}

JsonArray& JsonArray::raw(std::string_view json) {
  if (!body_.empty()) body_ += ", ";
  body_ += json;
  return *this;
}

}  // namespace mimic
