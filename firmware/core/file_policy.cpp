#include "firmware/core/file_policy.hpp"

#include <sys/stat.h>
#include <sys/statvfs.h>

#include <cerrno>
#include <cstring>
#include <string>

#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic {
namespace fs = std::filesystem;

namespace {

std::string errno_text(int e) {
  return std::strerror(e);
}

bool same_file(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

// The folder a new path would be created in ("." for a bare name).
fs::path folder_of(const fs::path& p) {
  const fs::path parent = p.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

// Refuses `out` (existing, stat `st`) when it is one of the inputs.
void check_not_input(const fs::path& out, const struct stat& st, std::span<const fs::path> inputs) {
  for (const fs::path& in : inputs) {
    struct stat si {};
    if (::stat(in.c_str(), &si) == 0 && same_file(st, si))
      throw error_at(out.string(),
                     fmt::format("is the input {}; an output never replaces an input (write "
                                 "it to another path)",
                                 in.string()),
                     ErrorKind::cannot_create);
  }
}

void check_new_path(const fs::path& out) {
  struct stat sd {};
  const fs::path dir = folder_of(out);
  if (::stat(dir.c_str(), &sd) != 0)
    throw error_at(out.string(),
                   fmt::format("cannot create: its folder {} {}", dir.string(),
                               errno == ENOENT ? "does not exist" : errno_text(errno)),
                   ErrorKind::cannot_create);
  if (!S_ISDIR(sd.st_mode))
    throw error_at(out.string(),
                   fmt::format("cannot create: {} is {}, not a folder", dir.string(),
                               file_type_name(sd.st_mode)),
                   ErrorKind::cannot_create);
}

}  // namespace

const char* file_type_name(unsigned mode) {
  switch (mode & S_IFMT) {
    case S_IFREG:
      return "a regular file";
    case S_IFDIR:
      return "a directory";
    case S_IFIFO:
      return "a FIFO";
    case S_IFCHR:
      return "a character device";
    case S_IFBLK:
      return "a block device";
    case S_IFSOCK:
      return "a socket";
    case S_IFLNK:
      return "a symbolic link";
    default:
      return "a special file";
  }
}

std::string what_is(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return errno == ENOENT || errno == ENOTDIR ? "does not exist"
                                               : "cannot be read (" + errno_text(errno) + ")";
  return std::string("is ") + file_type_name(st.st_mode);
}

std::uintmax_t check_input_file(const fs::path& path, std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw error_at(
        path.string(),
        errno == ENOENT ? std::string("no such file") : "cannot read: " + errno_text(errno),
        ErrorKind::no_input);
  return check_input_stat(path, st.st_mode, st.st_size, max_bytes);
}

std::uintmax_t check_input_stat(const fs::path& path, unsigned mode, std::intmax_t st_size,
                                std::uintmax_t max_bytes) {
  if (!S_ISREG(mode))
    throw error_at(path.string(), fmt::format("is {}, not a regular file", file_type_name(mode)),
                   ErrorKind::no_input);
  const auto size = static_cast<std::uintmax_t>(st_size);
  if (size > max_bytes)
    throw error_at(path.string(),
                   fmt::format("{} bytes, more than the {} this input may have", size, max_bytes));
  return size;
}

void check_output_file(const fs::path& out, std::span<const fs::path> inputs) {
  struct stat st {};
  if (::stat(out.c_str(), &st) != 0) {
    if (errno != ENOENT && errno != ENOTDIR)
      throw error_at(out.string(), "cannot write: " + errno_text(errno), ErrorKind::cannot_create);
    check_new_path(out);
    return;
  }
  if (!S_ISREG(st.st_mode))
    throw error_at(out.string(),
                   fmt::format("is {}; an output goes only to a regular file or a new path",
                               file_type_name(st.st_mode)),
                   ErrorKind::cannot_create);
  check_not_input(out, st, inputs);
}

void check_output_dir(const fs::path& out, std::span<const fs::path> inputs) {
  struct stat st {};
  if (::stat(out.c_str(), &st) != 0) {
    if (errno != ENOENT)
      throw error_at(out.string(), "cannot write: " + errno_text(errno), ErrorKind::cannot_create);
    return;  // created with its parents by the writer
  }
  if (!S_ISDIR(st.st_mode))
    throw error_at(out.string(),
                   fmt::format("is {}; an output folder goes only to a folder or a new path",
                               file_type_name(st.st_mode)),
                   ErrorKind::cannot_create);
  check_not_input(out, st, inputs);
}

void check_free_space(const fs::path& target, std::uintmax_t bytes) {
  // The nearest existing folder on the way up holds the filesystem the output will land on.
  fs::path dir = target;
  struct stat st {};
  while (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    if (!dir.has_parent_path() || dir.parent_path() == dir) {
      dir = ".";
      break;
    }
    dir = dir.parent_path();
  }
  struct statvfs vfs {};
  if (::statvfs(dir.c_str(), &vfs) != 0) return;  // unknown: the write itself reports ENOSPC
  const auto free_bytes =
      static_cast<std::uintmax_t>(vfs.f_bavail) * static_cast<std::uintmax_t>(vfs.f_frsize);
  // A margin so that the write does not leave the filesystem full for everyone else.
  const std::uintmax_t margin = std::uintmax_t{64} << 20;
  if (free_bytes < bytes + margin)
    throw error_at(
        target.string(),
        fmt::format("needs about {:.1f} MB but its filesystem has {:.1f} MB free "
                    "(expected {:.1f} MB more to spare); free space or write less",
                    static_cast<double>(bytes) / 1e6, static_cast<double>(free_bytes) / 1e6,
                    static_cast<double>(margin) / 1e6),
        ErrorKind::io);
}

}  // namespace mimic
