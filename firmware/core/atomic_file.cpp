#include "firmware/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>

#include <fmt/format.h>

#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"

namespace mimic {
namespace {

std::string errno_text() {
  return std::strerror(errno);
}

void write_all(int fd, const std::byte* data, std::size_t size, const std::string& where) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw error_at(where, "write failed: " + errno_text(), ErrorKind::io);
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void fsync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // Best effort: some filesystems do not allow opening directories.
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, const std::function<void(int fd)>& fill) {
  // rename() over a device node or a FIFO would replace it: outputs go to regular files or new
  // paths only (core/file_policy.hpp).
  check_output_file(path);
  const std::filesystem::path dir = path.parent_path();
  std::string tmpl = (dir.empty() ? std::filesystem::path(".") : dir).string() + "/." +
                     path.filename().string() + ".tmp-XXXXXX";
  int fd = ::mkstemp(tmpl.data());
  if (fd < 0)
    throw error_at(path.string(), "cannot create a temporary file: " + errno_text(),
                   ErrorKind::cannot_create);
  try {
    fill(fd);
    if (::fsync(fd) != 0)
      throw error_at(path.string(), "fsync failed: " + errno_text(), ErrorKind::io);
    ::fchmod(fd, 0644);
    // close() releases the descriptor even when it fails (Linux): never close it a second time,
    // another thread may own that number by then.
    const int closed = ::close(fd);
    fd = -1;
    if (closed != 0) throw error_at(path.string(), "close failed: " + errno_text(), ErrorKind::io);
  } catch (...) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmpl.c_str());
    throw;
  }
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmpl.c_str());
    throw error_at(path.string(), "rename failed: " + why, ErrorKind::cannot_create);
  }
  fsync_directory(dir);
}

void write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes) {
  write_file_atomic(path,
                    [&](int fd) { write_all(fd, bytes.data(), bytes.size(), path.string()); });
}

void write_file_atomic(const std::filesystem::path& path, std::string_view text) {
  write_file_atomic(path, std::as_bytes(std::span(text.data(), text.size())));
}

std::string read_file(const std::filesystem::path& path) {
  // Bounded too: a FIFO, a device or /dev/zero named as any input is refused, not read forever.
  return read_regular_file(path, input_limit::any);
}

namespace {

// The one bounded reader: the whole file (head == max_bytes) or its first `head` bytes.
std::string read_bounded(const std::filesystem::path& path, std::uintmax_t max_bytes,
                         std::uintmax_t head) {
  // O_NONBLOCK: a FIFO put in the file's place would block open() until a writer came.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0)
    throw error_at(
        path.string(),
        errno == ENOENT ? std::string("no such file") : "cannot open for reading: " + errno_text(),
        ErrorKind::no_input);
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw error_at(path.string(), "cannot stat: " + errno_text(), ErrorKind::io);
  const std::uintmax_t size = check_input_stat(path, st.st_mode, st.st_size, max_bytes);
  const std::uintmax_t cap = max_bytes < UINTMAX_MAX ? max_bytes + 1 : max_bytes;
  const std::uintmax_t want = std::min(cap, head);  // a byte past the limit at most
  // Read in chunks and appended, not into a zero-filled string: filling it first costs a pass
  // over every byte that is then overwritten, and under ThreadSanitizer that pass is instrumented
  // byte by byte (a replay's check read 74 MB so for over 10 s); append is a memcpy.
  std::string text;
  text.reserve(static_cast<std::size_t>(std::min(size, head)));
  char chunk[64 * 1024];
  while (text.size() < want) {
    // Past the size fstat gave, the file grew: read on, to `want` at most.
    const std::size_t ask =
        static_cast<std::size_t>(std::min<std::uintmax_t>(sizeof chunk, want - text.size()));
    const ssize_t n = ::read(fd, chunk, ask);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw error_at(path.string(), "read failed: " + errno_text(), ErrorKind::io);
    }
    if (n == 0) break;
    text.append(chunk, static_cast<std::size_t>(n));
    if (text.size() > max_bytes)
      throw error_at(path.string(),
                     fmt::format("more than the {} bytes this input may have", max_bytes));
  }
  return text;
}

}  // namespace

std::string read_regular_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  return read_bounded(path, max_bytes, max_bytes < UINTMAX_MAX ? max_bytes + 1 : max_bytes);
}

std::string read_regular_file_head(const std::filesystem::path& path, std::uintmax_t max_bytes,
                                   std::size_t head_bytes) {
  return read_bounded(path, max_bytes, std::min<std::uintmax_t>(head_bytes, max_bytes));
}

}  // namespace mimic
