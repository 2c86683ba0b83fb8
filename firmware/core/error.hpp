#pragma once
// The one error type of mimic. Every bad input becomes an Error whose message names the file,
// the line or field, and what was expected; callers at the top (tools, daemon) print it and exit
// with its status.
#include <stdexcept>
#include <string>
#include <utility>

namespace mimic {

// What went wrong, as the exit status of a program that stops on it (sysexits.h's values, so a
// script or systemd can tell a user's mistake from a fault of the program).
enum class ErrorKind : int {
  usage = 64,          // EX_USAGE: the command line is wrong
  data = 65,           // EX_DATAERR: an input's content is wrong (the default)
  no_input = 66,       // EX_NOINPUT: an input is missing, unreadable or not a regular file
  cannot_create = 73,  // EX_CANTCREAT: an output may not or cannot be created
  io = 74,             // EX_IOERR: reading or writing failed, or the disk is full
};

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what, ErrorKind kind = ErrorKind::data)
      : std::runtime_error(what), kind_(kind) {}
  ErrorKind kind() const { return kind_; }
  int exit_status() const { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
};

// Builds an Error message "where: what" (where is a file path, a file:line, or a field name).
inline Error error_at(const std::string& where, const std::string& what,
                      ErrorKind kind = ErrorKind::data) {
  return Error(where + ": " + what, kind);
}

}  // namespace mimic
