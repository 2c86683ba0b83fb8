#include "firmware/simulate/truth_csv.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"

namespace mimic::simulate {
namespace {

constexpr double kMaxCoordinateMm = 1e5;
constexpr int kMaxFrame = 100'000'000;  // about five weeks at 30 Hz
constexpr std::size_t kColumns = static_cast<std::size_t>(kTruthColumns);
constexpr std::size_t kVisibleColumn = kColumns - 1;

// The name of column c (0-based) as the header spells it.
std::string column_name(std::size_t c) {
  static const char* const fixed[] = {"frame", "timestamp", "person", "in_view"};
  if (c < 4) return fixed[c];
  if (c == kVisibleColumn) return "visible";
  const std::size_t j = (c - 4) / 3;
  return fmt::format("{}_{}", kJointNames[j], "xyz"[(c - 4) % 3]);
}

template <typename T>
bool parse_number(std::string_view text, T& value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

// "NAME:LINE: column C (HEADER): " for a message about one field.
std::string where(const std::string& name, int line, std::size_t c) {
  return fmt::format("{}:{}: column {} ({})", name, line, c + 1, column_name(c));
}

// The order and ranges every row must keep; `what` locates a message.
void check_order(const TruthRow& previous, const TruthRow& row, const std::string& what) {
  if (row.frame < previous.frame)
    throw Error(
        fmt::format("{}: column 1 (frame): frame {} after frame {}: the rows of a frame "
                    "come together, frames ascending",
                    what, row.frame, previous.frame));
  if (row.frame == previous.frame && row.person <= previous.person)
    throw Error(
        fmt::format("{}: column 3 (person): person {} after person {} in frame {}: "
                    "persons ascend within a frame, each once",
                    what, row.person, previous.person, row.frame));
  if (row.frame == previous.frame && row.timestamp != previous.timestamp)
    throw Error(
        fmt::format("{}: column 2 (timestamp): {} in frame {}, whose earlier row says {}: "
                    "one timestamp a frame",
                    what, row.timestamp, row.frame, previous.timestamp));
}

void check_ranges(const TruthRow& row, const std::string& what) {
  if (row.frame < 0 || row.frame > kMaxFrame)
    throw Error(fmt::format("{}: frame {} outside 0 .. {}", what, row.frame, kMaxFrame));
  if (row.person < 0 || row.person > kMaxTruthPerson)
    throw Error(fmt::format("{}: person {} outside 0 .. {}", what, row.person, kMaxTruthPerson));
  for (int j = 0; j < kJointCount; ++j)
    for (int c = 0; c < 3; ++c)
      if (!(std::abs(row.joints(j, c)) <= kMaxCoordinateMm))
        throw Error(fmt::format("{}: {}_{} = {} is not a coordinate within {} mm", what,
                                kJointNames[static_cast<std::size_t>(j)], "xyz"[c],
                                row.joints(j, c), kMaxCoordinateMm));
}

// A line's fields, split at commas (no quoting: no field of the format holds a comma).
void split(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

TruthRow parse_row(const std::vector<std::string_view>& fields, const std::string& name, int line) {
  TruthRow row;
  const auto bad = [&](std::size_t c, const char* expected) {
    return Error(fmt::format("{}: expected {}, found '{}'", where(name, line, c), expected,
                             fields[c].substr(0, 40)));
  };
  if (!parse_number(fields[0], row.frame) || row.frame < 0 || row.frame > kMaxFrame)
    throw bad(0, "a frame index 0 .. 100000000");
  if (!parse_number(fields[1], row.timestamp)) throw bad(1, "a device timestamp 0 .. 4294967295");
  if (!parse_number(fields[2], row.person) || row.person < 0 || row.person > kMaxTruthPerson)
    throw bad(2, "a person 0 .. 254 (0 the visitor)");
  if (fields[3] != "0" && fields[3] != "1") throw bad(3, "0 or 1");
  row.in_view = fields[3] == "1";
  for (int j = 0; j < kJointCount; ++j)
    for (int c = 0; c < 3; ++c) {
      const std::size_t column = static_cast<std::size_t>(4 + 3 * j + c);
      double value = 0;
      if (!parse_number(fields[column], value) || !(std::abs(value) <= kMaxCoordinateMm))
        throw bad(column, "a coordinate in mm, |value| <= 100000");
      row.joints(j, c) = value;
    }
  const std::string_view visible = fields[kVisibleColumn];
  if (visible.size() != static_cast<std::size_t>(kJointCount) ||
      visible.find_first_not_of("01") != std::string_view::npos)
    throw bad(kVisibleColumn, "20 characters 0 or 1, one a joint");
  for (std::size_t j = 0; j < visible.size(); ++j) row.visible[j] = visible[j] == '1';
  return row;
}

}  // namespace

std::string truth_csv_header() {
  std::string header = "frame,timestamp,person,in_view";
  for (const auto& joint : kJointNames) header += fmt::format(",{0}_x,{0}_y,{0}_z", joint);
  header += ",visible";
  return header;
}

void append_truth_row(const TruthRow& row, std::string& out) {
  fmt::format_to(std::back_inserter(out), "{},{},{},{}", row.frame, row.timestamp, row.person,
                 row.in_view ? 1 : 0);
  for (int j = 0; j < kJointCount; ++j)
    fmt::format_to(std::back_inserter(out), ",{:.1f},{:.1f},{:.1f}", row.joints(j, 0),
                   row.joints(j, 1), row.joints(j, 2));
  out += ',';
  for (const bool v : row.visible) out += v ? '1' : '0';
  out += '\n';
}

std::string truth_csv_text(std::span<const TruthRow> rows) {
  std::string text = truth_csv_header() + '\n';
  text.reserve(text.size() + rows.size() * 520);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::string what = fmt::format("truth.csv row {}", k + 1);
    check_ranges(rows[k], what);
    if (k > 0) check_order(rows[k - 1], rows[k], what);
    append_truth_row(rows[k], text);
  }
  return text;
}

void write_truth_csv(const std::filesystem::path& path, std::span<const TruthRow> rows) {
  write_file_atomic(path, truth_csv_text(rows));
}

std::vector<TruthRow> parse_truth_csv(std::string_view text, const std::string& name) {
  const std::string header = truth_csv_header();
  std::vector<TruthRow> rows;
  std::vector<std::string_view> fields;
  int line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_number == 1) {
      if (line == header) continue;
      if (line.starts_with("frame,timestamp,HipCenter_x"))
        throw Error(
            fmt::format("{}:1: truth.csv version 1 (no person, in_view and visible "
                        "columns): simulate the recording again with this `mimic "
                        "simulate`",
                        name));
      throw Error(
          fmt::format("{}:1: expected truth.csv's header 'frame,timestamp,person,in_view,"
                      "HipCenter_x,...,FootRight_z,visible' ({} columns), found '{}'",
                      name, kTruthColumns, line.substr(0, 60)));
    }
    if (line.empty()) {
      if (start >= text.size()) break;  // the file's last newline
      throw Error(fmt::format("{}:{}: an empty line; every line after the header is a row", name,
                              line_number));
    }
    split(line, fields);
    if (fields.size() != kColumns)
      throw Error(
          fmt::format("{}:{}: expected {} comma-separated columns (frame, timestamp, "
                      "person, in_view, 20 joints x y z, visible), found {}",
                      name, line_number, kTruthColumns, fields.size()));
    TruthRow row = parse_row(fields, name, line_number);
    if (!rows.empty()) check_order(rows.back(), row, fmt::format("{}:{}", name, line_number));
    rows.push_back(row);
  }
  if (line_number == 0) throw Error(name + ": an empty file; expected truth.csv's header");
  return rows;
}

std::vector<TruthRow> read_truth_csv(const std::filesystem::path& path,
                                     const TruthReadOptions& options) {
  return parse_truth_csv(read_regular_file(path, options.max_bytes), path.string());
}

int truth_frame_count(std::span<const TruthRow> rows) {
  return rows.empty() ? 0 : rows.back().frame + 1;
}

std::vector<Skeleton> truth_skeletons(std::span<const TruthRow> rows, int person, int frames,
                                      double fps) {
  std::vector<Skeleton> out(static_cast<std::size_t>(std::max(frames, 0)));
  for (std::size_t f = 0; f < out.size(); ++f)
    out[f].timestamp_us =
        static_cast<std::uint64_t>(std::llround(static_cast<double>(f) * 1e6 / fps));
  for (const TruthRow& row : rows) {
    if (row.person != person || row.frame >= frames) continue;
    Skeleton& s = out[static_cast<std::size_t>(row.frame)];
    s.tracked = true;
    s.position = row.joints;
    for (std::size_t j = 0; j < static_cast<std::size_t>(kJointCount); ++j) {
      s.state[j] = row.visible[j] ? JointState::Tracked : JointState::Inferred;
      s.confidence[j] = row.visible[j] ? 1.0f : 0.5f;
    }
  }
  return out;
}

}  // namespace mimic::simulate
