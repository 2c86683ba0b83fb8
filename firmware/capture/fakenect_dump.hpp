#pragma once
// fakenect dumps, read and written without libfreenect: a folder with INDEX.txt naming, in play
// order, files `TYPE-WALLCLOCK-TIMESTAMP.EXT`:
//   d-*.pgm   "P5 640 480 65535\n" + 640*480 uint16 raw disparity, little-endian (not PGM's order)
//   r-*.ppm   "P6 640 480 255\n" + 640*480*3 bytes RGB
//   a-*.dump  the 12-byte freenect_raw_tilt_state (AccelSample)
// WALLCLOCK (seconds, float) paces fakenect's playback; TIMESTAMP is what the callback receives.
// An empty a-*.dump is a gap: fakenect cannot read it whole, so its freenect_process_events fails
// there (-1, as libfreenect does when the device is unplugged) and plays on from the next line at
// the next call; the Kinect adapter then sees a device lost and found again (an unplug and its
// return: fakenect 0.5.3 cannot start a dump again, its init and shutdown do nothing).
//
// fakenect itself crashes on a truncated file and stops at a blank line; this reader validates
// every file (header, size, values <= 2047) and throws mimic::Error naming the file (and the
// INDEX.txt line) instead.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "firmware/capture/depth_frame.hpp"

namespace mimic::capture {

struct DumpEntry {
  char type = 'd';       // 'd' depth, 'r' rgb, 'a' accelerometer
  double wallclock = 0;  // seconds
  std::uint32_t timestamp = 0;
  std::string file;  // name inside the dump folder
  int line = 0;      // line in INDEX.txt (1-based)
  bool gap = false;  // an empty a-*.dump: the device gone here (see above); nothing to read
};

struct DumpIndex {
  std::filesystem::path dir;
  std::vector<DumpEntry> entries;
  int depth_count() const;
};

// Parses DIR/INDEX.txt; checks names, types, extensions, that each listed file exists and that
// wall-clock times do not go backwards. Files' contents are checked when loaded.
DumpIndex read_dump_index(const std::filesystem::path& dir);

// Loaders: each checks its file completely and throws mimic::Error "PATH: what" when it is bad.
std::vector<std::uint16_t> read_depth_file(const std::filesystem::path& path);
std::vector<std::uint8_t> read_rgb_file(const std::filesystem::path& path);
AccelSample read_accel_file(const std::filesystem::path& path);

// Byte images of the three file kinds (what the writer puts on disk).
std::string depth_file_bytes(const std::vector<std::uint16_t>& raw);
std::string rgb_file_bytes(const std::vector<std::uint8_t>& rgb);
std::string accel_file_bytes(const AccelSample& a);

// Validates every file a dump lists; returns its index. Throws on the first bad file. A file
// listed under several names (hard links, symlinks) is read once.
DumpIndex validate_dump(const std::filesystem::path& dir);

// Writes a dump as fakenect-record does. Every data file is written atomically (whole or not at
// all) and synced to disk before its line enters INDEX.txt; INDEX.txt itself is rewritten
// atomically by flush() (and finish()), so a dump interrupted at any point is a valid, shorter
// dump.
class DumpWriter {
 public:
  // Creates `dir` if needed. Refuses a folder that already holds an INDEX.txt unless `overwrite`,
  // in which case the files the old index lists are removed first.
  explicit DumpWriter(std::filesystem::path dir, bool overwrite = false);

  void add_depth(double wallclock, std::uint32_t timestamp, const std::vector<std::uint16_t>& raw);
  void add_rgb(double wallclock, std::uint32_t timestamp, const std::vector<std::uint8_t>& rgb);
  void add_accel(double wallclock, std::uint32_t timestamp, const AccelSample& a);
  // An empty a-*.dump: under fakenect the device is lost here and found again at the next entry.
  void add_gap(double wallclock, std::uint32_t timestamp);
  void flush();
  void finish() { flush(); }
  int depth_count() const { return depth_count_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  void add(char type, double wallclock, std::uint32_t timestamp, const std::string& bytes);
  std::filesystem::path dir_;
  std::string index_;
  int depth_count_ = 0;
  bool unsynced_ = false;  // data files written since the last sync
};

// "d-1483969352.713901-1561987260.pgm" from its parts (fakenect-record's "%c-%f-%u.%s").
std::string dump_file_name(char type, double wallclock, std::uint32_t timestamp);

}  // namespace mimic::capture
