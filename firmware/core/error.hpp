#pragma once
// The one error type of mimic. Every bad input becomes an Error whose message names the file,
// the line or field, and what was expected; callers at the top (tools, daemon) print it and exit.
#include <stdexcept>
#include <string>
#include <utility>

namespace mimic {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// Builds an Error message "where: what" (where is a file path, a file:line, or a field name).
inline Error error_at(const std::string& where, const std::string& what) {
  return Error(where + ": " + what);
}

}  // namespace mimic
