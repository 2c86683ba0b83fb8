#include "firmware/tracking/truth_reader.hpp"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"

namespace mimic::tracking {
namespace {

using Index = std::size_t;
constexpr std::uintmax_t kMaxTruthBytes = 256u << 20;

std::string joint_columns() {
  std::string s;
  for (const auto& name : kJointNames) s += fmt::format(",{0}_x,{0}_y,{0}_z", name);
  return s;
}

template <typename T>
bool parse(std::string_view text, T& value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size() && !text.empty();
}

}  // namespace

bool joints_in_view(const Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor>& J,
                    const capture::Intrinsics& K) {
  for (Eigen::Index j = 0; j < kJointCount; ++j) {
    const Eigen::Vector3d p = J.row(j).transpose();
    if (!(p.z() >= capture::kMinRangeMm && p.z() <= capture::kMaxRangeMm)) return false;
    const Eigen::Vector2d px = capture::project(K, p);
    if (!(px.x() >= 0 && px.x() < capture::kDepthWidth && px.y() >= 0 &&
          px.y() < capture::kDepthHeight))
      return false;
  }
  return true;
}

std::vector<TruthFrame> read_truth_csv(const std::filesystem::path& path,
                                       const capture::Intrinsics& K) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw error_at(path.string(), "not a regular file (expected truth.csv)");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxTruthBytes)
    throw error_at(path.string(),
                   fmt::format("larger than {} MB: not a truth.csv", kMaxTruthBytes >> 20));
  const std::string text = read_file(path);
  const std::string v1 = "frame,timestamp" + joint_columns();
  const std::string v2 = "frame,timestamp,person,in_view" + joint_columns() + ",visible";
  std::vector<TruthFrame> frames;
  int version = 0, line_number = 0;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    start = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string where = fmt::format("{}:{}", path.string(), line_number);
    if (line_number == 1) {
      version = line == v2 ? 2 : line == v1 ? 1 : 0;
      if (version == 0)
        throw error_at(where, fmt::format("expected truth.csv's header (version 2: 'frame,"
                                          "timestamp,person,in_view,HipCenter_x,...,FootRight_z,"
                                          "visible'), found '{}'",
                                          line.substr(0, 80)));
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string_view> f;
    for (std::size_t s = 0;;) {
      const std::size_t comma = line.find(',', s);
      f.push_back(line.substr(s, comma == std::string_view::npos ? comma : comma - s));
      if (comma == std::string_view::npos) break;
      s = comma + 1;
    }
    const Index columns = version == 2 ? 5 + 3 * kJointCount : 2 + 3 * kJointCount;
    if (f.size() != columns)
      throw error_at(
          where, fmt::format("expected {} comma-separated columns, found {}", columns, f.size()));
    const auto column = [&](Index k) { return fmt::format("{}: column {}", where, k + 1); };
    TruthPerson person;
    int frame = 0;
    std::uint64_t timestamp = 0;
    if (!parse(f[0], frame) || frame < 0)
      throw error_at(column(0) + " (frame)", fmt::format("expected a frame index >= 0, found "
                                                         "'{}'",
                                                         f[0]));
    if (!parse(f[1], timestamp))
      throw error_at(column(1) + " (timestamp)",
                     fmt::format("expected an unsigned device timestamp, found '{}'", f[1]));
    Index first_joint = 2;
    if (version == 2) {
      int in_view = 0;
      if (!parse(f[2], person.person) || person.person < 0 || person.person > 255)
        throw error_at(column(2) + " (person)",
                       fmt::format("expected a person number 0 .. 255, found '{}'", f[2]));
      if (!parse(f[3], in_view) || (in_view != 0 && in_view != 1))
        throw error_at(column(3) + " (in_view)", fmt::format("expected 0 or 1, found '{}'", f[3]));
      person.in_view = in_view == 1;
      first_joint = 4;
      const std::string_view visible = f[columns - 1];
      if (visible.size() != static_cast<Index>(kJointCount) ||
          visible.find_first_not_of("01") != std::string_view::npos)
        throw error_at(column(columns - 1) + " (visible)",
                       fmt::format("expected 20 characters '0' or '1', found '{}'", visible));
      for (Index j = 0; j < static_cast<Index>(kJointCount); ++j)
        person.visible[j] = visible[j] == '1';
    }
    for (Index j = 0; j < static_cast<Index>(kJointCount); ++j)
      for (Index c = 0; c < 3; ++c) {
        const Index k = first_joint + 3 * j + c;
        double value = 0;
        if (!parse(f[k], value) || !std::isfinite(value) || std::abs(value) > 1e5)
          throw error_at(column(k) + fmt::format(" ({}_{})", kJointNames[j], "xyz"[c]),
                         fmt::format("expected a coordinate in mm (|value| <= 100000), found "
                                     "'{}'",
                                     f[k]));
        person.position(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(c)) = value;
      }
    if (version == 1) {
      person.in_view = joints_in_view(person.position, K);
      person.visible.fill(true);
    }
    if (!frames.empty() && frames.back().frame == frame) {
      if (person.person <= frames.back().people.back().person)
        throw error_at(column(2) + " (person)",
                       fmt::format("person {} after person {} in frame {}: expected ascending "
                                   "persons",
                                   person.person, frames.back().people.back().person, frame));
      frames.back().people.push_back(person);
      continue;
    }
    if (!frames.empty() && frame < frames.back().frame)
      throw error_at(column(0) + " (frame)", fmt::format("frame {} after frame {}: expected "
                                                         "ascending frames",
                                                         frame, frames.back().frame));
    frames.push_back(TruthFrame{frame, {person}});
  }
  if (line_number == 0) throw error_at(path.string(), "empty: expected truth.csv's header");
  return frames;
}

}  // namespace mimic::tracking
