#pragma once
// truth.csv, version 2: the ground truth the simulator writes beside a fakenect dump, read by
// `mimic render --truth` and `mimic track --truth` (the one reader and the one writer).
//
// Line 1, the header, exactly:
//   frame,timestamp,person,in_view,HipCenter_x,HipCenter_y,HipCenter_z,...,FootRight_z,visible
// (the joints in core/skeleton.hpp order, kJointNames: 4 + 60 + 1 = 65 columns; the agreed text
// said 64, a miscount of this very header). Then one row per person present in the scene per
// simulated frame, the rows of one frame together and in ascending `person`; a frame with nobody
// in the scene has no row (the dump's INDEX.txt says how many frames there are).
//   frame      0-based frame index (= the index of the d-*.pgm in INDEX.txt order)
//   timestamp  that frame's device timestamp (the d-*.pgm's TIMESTAMP)
//   person     0 is the visitor the tracker must follow in this scenario; 1, 2, ... are other
//              people (passers-by); 0 .. 254
//   in_view    1 when all 20 of that person's joints project inside the 640x480 image and lie
//              within the sensor's range (0.5 .. 4.5 m), else 0
//   joints     camera space, mm, one decimal (core/skeleton.hpp axes)
//   visible    20 characters '0'/'1' in joint order: 1 when the joint projects inside the image,
//              is in range and the pixel it projects to shows this person's body (not another
//              person or object in front of it), judged on the scene before the sensor's holes
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "firmware/core/skeleton.hpp"

namespace mimic::simulate {

inline constexpr int kTruthColumns = 4 + 3 * kJointCount + 1;
inline constexpr int kMaxTruthPerson = 254;  // 255 is "no person" in per-pixel labels

struct TruthRow {
  int frame = 0;
  std::uint32_t timestamp = 0;
  int person = 0;
  bool in_view = false;
  Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor> joints =
      Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor>::Zero();  // camera space, mm
  std::array<bool, kJointCount> visible{};
};

// The header line (no newline).
std::string truth_csv_header();

// Appends one row as a line (with its newline). Coordinates are rounded to 0.1 mm.
void append_truth_row(const TruthRow& row, std::string& out);

// The header and the rows as the file's text; throws mimic::Error when the rows break the format's
// order (frames ascending, persons ascending within a frame, one timestamp a frame) or a value is
// out of its range, so nothing unreadable is ever written.
std::string truth_csv_text(std::span<const TruthRow> rows);
// truth_csv_text written atomically (core/atomic_file.hpp).
void write_truth_csv(const std::filesystem::path& path, std::span<const TruthRow> rows);

struct TruthReadOptions {
  std::uintmax_t max_bytes = std::uintmax_t{256} << 20;  // about 500 bytes a row
};

// Reads truth.csv, checking all of it: a regular file (not a FIFO, device or directory) no larger
// than max_bytes, the exact header, then every row's 65 columns, ranges and order. Throws
// mimic::Error "PATH:LINE: column N (NAME): expected ..., found '...'" at the first bad line; a
// version-1 file (no person column) is refused saying so.
std::vector<TruthRow> read_truth_csv(const std::filesystem::path& path,
                                     const TruthReadOptions& options = {});
// The same checks on text already in memory; `name` stands for the file in messages.
std::vector<TruthRow> parse_truth_csv(std::string_view text, const std::string& name);

// The number of frames the rows cover (the last row's frame + 1; 0 without rows).
int truth_frame_count(std::span<const TruthRow> rows);

// One person's skeleton in frames 0 .. frames - 1, as the Kinect SDK would report a perfect fit:
// tracked in the frames where the person has a row, each joint Tracked (confidence 1) when visible
// and Inferred (confidence 0.5) when not; timestamp_us = frame / fps (device timestamps wrap every
// 71.6 s, frame indices do not).
std::vector<Skeleton> truth_skeletons(std::span<const TruthRow> rows, int person, int frames,
                                      double fps);

}  // namespace mimic::simulate
