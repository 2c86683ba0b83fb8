#include "firmware/capture/fakenect_dump.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"

namespace mimic::capture {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kDepthDataBytes = kDepthPixels * 2;
constexpr std::size_t kRgbDataBytes = kDepthPixels * 3;

const char* extension_of(char type) {
  switch (type) {
    case 'd':
      return "pgm";
    case 'r':
      return "ppm";
    default:
      return "dump";
  }
}

// Parses "TYPE-WALLCLOCK-TIMESTAMP.EXT"; the message says what is wrong with the name.
DumpEntry parse_name(const std::string& name, const std::string& where) {
  DumpEntry e;
  e.file = name;
  if (name.size() < 7 || name[1] != '-' || (name[0] != 'd' && name[0] != 'r' && name[0] != 'a'))
    throw error_at(where, "'" + name + "' is not TYPE-WALLCLOCK-TIMESTAMP.EXT with TYPE d, r or a");
  if (name.find('/') != std::string::npos || name.find('\\') != std::string::npos)
    throw error_at(where, "'" + name + "' names a file outside the dump folder");
  e.type = name[0];
  const std::size_t dash = name.find('-', 2);
  const std::size_t dot = name.rfind('.');
  if (dash == std::string::npos || dot == std::string::npos || dot < dash)
    throw error_at(where, "'" + name + "' lacks the -TIMESTAMP.EXT part");
  const std::string wall = name.substr(2, dash - 2);
  const std::string stamp = name.substr(dash + 1, dot - dash - 1);
  const std::string ext = name.substr(dot + 1);
  std::size_t used = 0;
  try {
    e.wallclock = std::stod(wall, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != wall.size() || wall.empty())
    throw error_at(where, "'" + name + "': wall-clock '" + wall + "' is not a number");
  if (stamp.empty() || stamp.size() > 10 ||
      stamp.find_first_not_of("0123456789") != std::string::npos ||
      std::stoull(stamp) > 0xffffffffULL)
    throw error_at(where,
                   "'" + name + "': timestamp '" + stamp + "' is not a 32-bit unsigned number");
  e.timestamp = static_cast<std::uint32_t>(std::stoull(stamp));
  if (ext != extension_of(e.type))
    throw error_at(where, fmt::format("'{}': a '{}' file must end in .{}", name, e.type,
                                      extension_of(e.type)));
  return e;
}

std::string read_whole(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw error_at(path.string(), "missing or not a regular file");
  return read_regular_file(path, input_limit::dump_frame);
}

// Checks a binary PNM header "MAGIC W H MAXVAL" + one whitespace; returns the header's length.
std::size_t check_pnm_header(const std::string& bytes, const std::string& magic, int maxval,
                             const fs::path& path) {
  std::istringstream in(bytes.substr(0, 64));
  std::string m;
  long w = 0, h = 0, mv = 0;
  in >> m >> w >> h >> mv;
  if (!in || m != magic)
    throw error_at(path.string(), fmt::format("malformed header: expected \"{} {} {} {}\"", magic,
                                              kDepthWidth, kDepthHeight, maxval));
  if (w != kDepthWidth || h != kDepthHeight || mv != maxval)
    throw error_at(path.string(),
                   fmt::format("header says {}x{} maxval {}, expected {}x{} maxval {}", w, h, mv,
                               kDepthWidth, kDepthHeight, maxval));
  const auto pos = static_cast<std::size_t>(in.tellg());
  if (pos >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[pos])))
    throw error_at(path.string(), "malformed header: no whitespace after the maximum value");
  return pos + 1;
}

void check_size(const std::string& bytes, std::size_t header, std::size_t data,
                const fs::path& path) {
  const std::size_t want = header + data;
  if (bytes.size() < want)
    throw error_at(path.string(),
                   fmt::format("truncated: {} bytes, expected {} ({} header + {} data)",
                               bytes.size(), want, header, data));
  if (bytes.size() > want)
    throw error_at(path.string(),
                   fmt::format("oversized: {} bytes, expected {} ({} header + {} data)",
                               bytes.size(), want, header, data));
}

}  // namespace

int DumpIndex::depth_count() const {
  int n = 0;
  for (const DumpEntry& e : entries) n += e.type == 'd';
  return n;
}

std::string dump_file_name(char type, double wallclock, std::uint32_t timestamp) {
  return fmt::format("{}-{:.6f}-{}.{}", type, wallclock, timestamp, extension_of(type));
}

DumpIndex read_dump_index(const fs::path& dir) {
  const fs::path index_path = dir / "INDEX.txt";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw error_at(dir.string(), "not a folder");
  if (!fs::is_regular_file(index_path, ec))
    throw error_at(index_path.string(), "missing: a fakenect dump lists its files in INDEX.txt");
  const std::string text = read_regular_file(index_path, input_limit::dump_index);
  DumpIndex index;
  index.dir = dir;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = fmt::format("{}:{}", index_path.string(), number);
    if (line.empty()) {
      // fakenect stops playing at the first blank line; only trailing ones are harmless.
      if (in.peek() == EOF) break;
      throw error_at(where, "blank line inside the index (fakenect would stop here)");
    }
    DumpEntry e = parse_name(line, where);
    e.line = number;
    if (!fs::is_regular_file(dir / e.file, ec))
      throw error_at(where, "lists '" + e.file + "', which is missing");
    e.gap = e.type == 'a' && fs::file_size(dir / e.file, ec) == 0 && !ec;
    if (!index.entries.empty() && e.wallclock < index.entries.back().wallclock)
      throw error_at(where, "wall-clock time goes backwards");
    index.entries.push_back(std::move(e));
  }
  if (index.depth_count() == 0)
    throw error_at(index_path.string(), "lists no depth (d-*.pgm) file");
  return index;
}

namespace {

// A depth file's bytes checked whole (header, size, every pixel 11-bit); the data's offset.
std::size_t check_depth_bytes(const std::string& bytes, const fs::path& path) {
  const std::size_t header = check_pnm_header(bytes, "P5", 65535, path);
  check_size(bytes, header, kDepthDataBytes, path);
  for (std::size_t i = 0; i < kDepthPixels; ++i) {
    std::uint16_t v = 0;
    std::memcpy(&v, bytes.data() + header + 2 * i, 2);  // host order, as fakenect
    if (v > kMaxDisparity)
      throw error_at(path.string(),
                     fmt::format("pixel (u {}, v {}) holds {}, above the 11-bit maximum 2047",
                                 i % kDepthWidth, i / kDepthWidth, v));
  }
  return header;
}

std::size_t check_rgb_bytes(const std::string& bytes, const fs::path& path) {
  const std::size_t header = check_pnm_header(bytes, "P6", 255, path);
  check_size(bytes, header, kRgbDataBytes, path);
  return header;
}

}  // namespace

std::vector<std::uint16_t> read_depth_file(const fs::path& path) {
  const std::string bytes = read_whole(path);
  const std::size_t header = check_depth_bytes(bytes, path);
  std::vector<std::uint16_t> raw(kDepthPixels);
  std::memcpy(raw.data(), bytes.data() + header, kDepthDataBytes);
  return raw;
}

std::vector<std::uint8_t> read_rgb_file(const fs::path& path) {
  const std::string bytes = read_whole(path);
  const std::size_t header = check_rgb_bytes(bytes, path);
  return {bytes.begin() + static_cast<std::ptrdiff_t>(header), bytes.end()};
}

AccelSample read_accel_file(const fs::path& path) {
  const std::string bytes = read_whole(path);
  check_size(bytes, 0, kAccelDumpBytes, path);
  AccelSample a;
  std::memcpy(&a.ax, bytes.data() + 0, 2);
  std::memcpy(&a.ay, bytes.data() + 2, 2);
  std::memcpy(&a.az, bytes.data() + 4, 2);
  std::memcpy(&a.tilt_half_degrees, bytes.data() + 6, 1);
  std::memcpy(&a.tilt_status, bytes.data() + 8, 4);
  return a;
}

std::string depth_file_bytes(const std::vector<std::uint16_t>& raw) {
  std::string out = fmt::format("P5 {} {} 65535\n", kDepthWidth, kDepthHeight);
  const std::size_t header = out.size();
  out.resize(header + kDepthDataBytes);
  std::memcpy(out.data() + header, raw.data(), std::min(raw.size() * 2, kDepthDataBytes));
  return out;
}

std::string rgb_file_bytes(const std::vector<std::uint8_t>& rgb) {
  std::string out = fmt::format("P6 {} {} 255\n", kDepthWidth, kDepthHeight);
  const std::size_t header = out.size();
  out.resize(header + kRgbDataBytes);
  std::memcpy(out.data() + header, rgb.data(), std::min(rgb.size(), kRgbDataBytes));
  return out;
}

std::string accel_file_bytes(const AccelSample& a) {
  std::string out(kAccelDumpBytes, '\0');
  std::memcpy(out.data() + 0, &a.ax, 2);
  std::memcpy(out.data() + 2, &a.ay, 2);
  std::memcpy(out.data() + 4, &a.az, 2);
  std::memcpy(out.data() + 6, &a.tilt_half_degrees, 1);
  std::memcpy(out.data() + 8, &a.tilt_status, 4);
  return out;
}

DumpIndex validate_dump(const fs::path& dir) {
  DumpIndex index = read_dump_index(dir);
  // A long replay may list a short recording's files many times over under other names (hard
  // links or symlinks: the soak test's 100,000 frames are 300 files); one file is the same bytes
  // under every name, so it is read and checked once, not 61 GB for 100,000 entries.
  std::set<std::pair<dev_t, ino_t>> checked;
  for (const DumpEntry& e : index.entries) {
    const fs::path p = dir / e.file;
    if (e.gap) continue;
    struct stat st {};
    if (::stat(p.c_str(), &st) == 0 && !checked.insert({st.st_dev, st.st_ino}).second) continue;
    // Checked where they lie, not copied out as the readers return them.
    if (e.type == 'd')
      check_depth_bytes(read_whole(p), p);
    else if (e.type == 'r')
      check_rgb_bytes(read_whole(p), p);
    else
      read_accel_file(p);
  }
  return index;
}

DumpWriter::DumpWriter(fs::path dir, bool overwrite) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (!fs::is_directory(dir_))
    throw error_at(dir_.string(), "cannot create the dump folder: " + ec.message());
  const fs::path index_path = dir_ / "INDEX.txt";
  if (fs::exists(index_path)) {
    if (!overwrite)
      throw error_at(index_path.string(), "exists already; choose another folder (or overwrite)");
    std::istringstream old(read_regular_file(index_path, input_limit::dump_index));
    // The index goes first: killed midway, the folder holds files no index lists (nothing
    // plays it), never an index naming files that are gone.
    fs::remove(index_path, ec);
    if (ec)
      throw error_at(index_path.string(),
                     "cannot remove the replaced dump's index: " + ec.message());
    for (std::string line; std::getline(old, line);)
      if (!line.empty() && line.find('/') == std::string::npos) fs::remove(dir_ / line, ec);
  }
}

namespace {

// A data file appears whole or not at all (temporary file, then rename) but is not synced on its
// own: flush() syncs the folder's filesystem once before INDEX.txt names the files, which keeps a
// 30 Hz dump cheap (four fsyncs a frame cost more than rendering one).
void write_file_unsynced(const fs::path& path, const std::string& bytes) {
  std::string tmpl = path.parent_path().string() + "/." + path.filename().string() + ".tmp-XXXXXX";
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0)
    throw error_at(path.string(),
                   std::string("cannot create a temporary file: ") + std::strerror(errno));
  const char* data = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmpl.c_str());
      throw error_at(path.string(), "write failed: " + why);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  ::fchmod(fd, 0644);
  if (::close(fd) != 0 || ::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmpl.c_str());
    throw error_at(path.string(), "close/rename failed: " + why);
  }
}

}  // namespace

void DumpWriter::add(char type, double wallclock, std::uint32_t timestamp,
                     const std::string& bytes) {
  const std::string name = dump_file_name(type, wallclock, timestamp);
  write_file_unsynced(dir_ / name, bytes);
  unsynced_ = true;
  index_ += name;
  index_ += '\n';
}

void DumpWriter::add_depth(double wallclock, std::uint32_t timestamp,
                           const std::vector<std::uint16_t>& raw) {
  if (raw.size() != static_cast<std::size_t>(kDepthPixels))
    throw Error(fmt::format("depth frame has {} pixels, expected {}", raw.size(), kDepthPixels));
  add('d', wallclock, timestamp, depth_file_bytes(raw));
  ++depth_count_;
}

void DumpWriter::add_rgb(double wallclock, std::uint32_t timestamp,
                         const std::vector<std::uint8_t>& rgb) {
  if (rgb.size() != static_cast<std::size_t>(kDepthPixels) * 3)
    throw Error(fmt::format("rgb frame has {} bytes, expected {}", rgb.size(), kDepthPixels * 3));
  add('r', wallclock, timestamp, rgb_file_bytes(rgb));
}

void DumpWriter::add_accel(double wallclock, std::uint32_t timestamp, const AccelSample& a) {
  add('a', wallclock, timestamp, accel_file_bytes(a));
}

void DumpWriter::add_gap(double wallclock, std::uint32_t timestamp) {
  add('a', wallclock, timestamp, std::string());
}

void DumpWriter::flush() {
  if (unsynced_) {
    const int fd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0 || ::syncfs(fd) != 0) {
      const std::string why = std::strerror(errno);
      if (fd >= 0) ::close(fd);
      throw error_at(dir_.string(), "cannot sync the dump's files: " + why);
    }
    ::close(fd);
    unsynced_ = false;
  }
  write_file_atomic(dir_ / "INDEX.txt", index_);
}

}  // namespace mimic::capture
