#include "firmware/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "firmware/core/error.hpp"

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
      throw error_at(where, "write failed: " + errno_text());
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
  const std::filesystem::path dir = path.parent_path();
  std::string tmpl = (dir.empty() ? std::filesystem::path(".") : dir).string() + "/." +
                     path.filename().string() + ".tmp-XXXXXX";
  int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw error_at(path.string(), "cannot create a temporary file: " + errno_text());
  try {
    fill(fd);
    if (::fsync(fd) != 0) throw error_at(path.string(), "fsync failed: " + errno_text());
    ::fchmod(fd, 0644);
    // close() releases the descriptor even when it fails (Linux): never close it a second time,
    // another thread may own that number by then.
    const int closed = ::close(fd);
    fd = -1;
    if (closed != 0) throw error_at(path.string(), "close failed: " + errno_text());
  } catch (...) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmpl.c_str());
    throw;
  }
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmpl.c_str());
    throw error_at(path.string(), "rename failed: " + why);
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw error_at(path.string(), "cannot open for reading");
  // One allocation of the size the file has now, then reads until the end (a file that grows
  // meanwhile is read whole; one that shrinks ends early): no stream buffer grown by copies.
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  std::string text;
  if (!ec) text.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw error_at(path.string(), "read failed");
  return text;
}

std::string read_regular_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  // O_NONBLOCK: a FIFO put in the file's place would block open() until a writer came.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw error_at(path.string(), "cannot open for reading: " + errno_text());
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw error_at(path.string(), "cannot stat: " + errno_text());
  if (!S_ISREG(st.st_mode))
    throw error_at(path.string(), "not a regular file (a directory, FIFO, socket or device)");
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes)
    throw error_at(path.string(),
                   fmt::format("{} bytes, more than the {} this input may have", size, max_bytes));
  const std::uintmax_t cap = max_bytes < UINTMAX_MAX ? max_bytes + 1 : max_bytes;
  std::string text;
  text.resize(static_cast<std::size_t>(size));
  std::size_t used = 0;
  while (true) {
    // Past the size fstat gave, the file grew: read on, a byte past the limit at most.
    if (used == text.size())
      text.resize(static_cast<std::size_t>(
          std::min<std::uintmax_t>(cap, std::max<std::uintmax_t>(2 * text.size(), 4096))));
    const ssize_t n = ::read(fd, text.data() + used, text.size() - used);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw error_at(path.string(), "read failed: " + errno_text());
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
    if (used > max_bytes)
      throw error_at(path.string(),
                     fmt::format("more than the {} bytes this input may have", max_bytes));
  }
  text.resize(used);
  return text;
}

}  // namespace mimic
