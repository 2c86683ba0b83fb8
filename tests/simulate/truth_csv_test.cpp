// truth.csv version 2 (firmware/simulate/truth_csv.hpp): what the writer puts down the reader gives
// back; every malformed line is refused naming the file, the line and the column; the reader's
// size limit and its refusal of special files.
#include "firmware/simulate/truth_csv.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"

namespace mimic::simulate {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

TruthRow make_row(int frame, int person) {
  TruthRow r;
  r.frame = frame;
  r.timestamp = 1000000u + 2000000u * static_cast<std::uint32_t>(frame);
  r.person = person;
  r.in_view = person == 0;
  for (int j = 0; j < kJointCount; ++j)
    r.joints.row(j) << 10.0 * j - 95.25, -300.0 + j + 0.04 * person, 2500.0 + frame;
  for (std::size_t j = 0; j < r.visible.size(); ++j)
    r.visible[j] = (j + static_cast<std::size_t>(person)) % 3 != 0;
  return r;
}

std::vector<TruthRow> sample_rows() {
  return {make_row(0, 0), make_row(0, 1), make_row(1, 0), make_row(3, 0), make_row(3, 2)};
}

// The error parse_truth_csv gives for `text`, or "no error".
std::string parse_error(const std::string& text) {
  try {
    parse_truth_csv(text, "t.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// A valid file whose row `line` (2 = the first row) has column `column` (1-based) replaced.
std::string with_field(int line, int column, const std::string& value) {
  const std::string text = truth_csv_text(sample_rows());
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  std::string& l = lines[static_cast<std::size_t>(line - 1)];
  std::size_t begin = 0;
  for (int c = 1; c < column; ++c) begin = l.find(',', begin) + 1;
  const std::size_t end = l.find(',', begin);
  l.replace(begin, end == std::string::npos ? std::string::npos : end - begin, value);
  std::string out;
  for (const auto& s : lines) out += s + '\n';
  return out;
}

TEST(TruthCsv, HeaderHas65ColumnsInJointOrder) {
  const std::string h = truth_csv_header();
  EXPECT_EQ(std::count(h.begin(), h.end(), ','), 64);
  EXPECT_THAT(h, ::testing::StartsWith(
                     "frame,timestamp,person,in_view,HipCenter_x,HipCenter_y,HipCenter_z,Spine_x"));
  EXPECT_THAT(h, ::testing::EndsWith("FootRight_x,FootRight_y,FootRight_z,visible"));
}

TEST(TruthCsv, WhatIsWrittenIsReadBackToATenthOfAMillimetre) {
  const std::vector<TruthRow> rows = sample_rows();
  const std::string text = truth_csv_text(rows);
  EXPECT_THAT(text, HasSubstr("\n0,1000000,0,1,-95.2,-300.0,2500.0,"));
  const std::vector<TruthRow> back = parse_truth_csv(text, "t.csv");
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(back[k].frame, rows[k].frame);
    EXPECT_EQ(back[k].timestamp, rows[k].timestamp);
    EXPECT_EQ(back[k].person, rows[k].person);
    EXPECT_EQ(back[k].in_view, rows[k].in_view);
    EXPECT_EQ(back[k].visible, rows[k].visible);
    EXPECT_LE((back[k].joints - rows[k].joints).cwiseAbs().maxCoeff(), 0.05 + 1e-9);
  }
  EXPECT_EQ(truth_frame_count(back), 4);
  // CRLF line ends read the same.
  std::string crlf;
  for (const char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(parse_truth_csv(crlf, "t.csv").size(), rows.size());
}

TEST(TruthCsv, TheWriterRefusesRowsOutOfOrder) {
  std::vector<TruthRow> rows = sample_rows();
  std::swap(rows[0], rows[1]);
  EXPECT_THAT([&] { truth_csv_text(rows); },
              ::testing::ThrowsMessage<Error>(HasSubstr("person 0 after person 1 in frame 0")));
  rows = sample_rows();
  rows[1].timestamp += 1;
  EXPECT_THAT([&] { truth_csv_text(rows); },
              ::testing::ThrowsMessage<Error>(HasSubstr("one timestamp a frame")));
  rows = sample_rows();
  rows[2].joints(5, 1) = std::nan("");
  EXPECT_THAT([&] { truth_csv_text(rows); },
              ::testing::ThrowsMessage<Error>(HasSubstr("ElbowLeft_y")));
  rows = sample_rows();
  rows[2].person = 255;
  EXPECT_THAT([&] { truth_csv_text(rows); },
              ::testing::ThrowsMessage<Error>(HasSubstr("person 255 outside 0 .. 254")));
}

TEST(TruthCsv, EveryBadFieldIsNamedByFileLineAndColumn) {
  EXPECT_EQ(parse_error(with_field(3, 1, "x")),
            "t.csv:3: column 1 (frame): expected a frame index 0 .. 100000000, found 'x'");
  EXPECT_EQ(parse_error(with_field(2, 2, "-5")),
            "t.csv:2: column 2 (timestamp): expected a device timestamp 0 .. 4294967295, found "
            "'-5'");
  EXPECT_EQ(parse_error(with_field(2, 3, "255")),
            "t.csv:2: column 3 (person): expected a person 0 .. 254 (0 the visitor), found '255'");
  EXPECT_EQ(parse_error(with_field(4, 4, "2")),
            "t.csv:4: column 4 (in_view): expected 0 or 1, found '2'");
  EXPECT_EQ(parse_error(with_field(5, 5, "nan")),
            "t.csv:5: column 5 (HipCenter_x): expected a coordinate in mm, |value| <= 100000, "
            "found 'nan'");
  EXPECT_EQ(parse_error(with_field(2, 64, "1e9")),
            "t.csv:2: column 64 (FootRight_z): expected a coordinate in mm, |value| <= 100000, "
            "found '1e9'");
  EXPECT_EQ(parse_error(with_field(2, 21, "")),
            "t.csv:2: column 21 (ElbowLeft_y): expected a coordinate in mm, |value| <= 100000, "
            "found ''");
  EXPECT_THAT(parse_error(with_field(6, 65, "0101")),
              ::testing::StartsWith("t.csv:6: column 65 (visible): expected 20 characters 0 or 1"));
  EXPECT_THAT(parse_error(with_field(6, 65, "0101010101010101010x")),
              ::testing::StartsWith("t.csv:6: column 65 (visible)"));
  EXPECT_EQ(parse_error(with_field(2, 65, "1,1")),
            "t.csv:2: expected 65 comma-separated columns (frame, timestamp, person, in_view, 20 "
            "joints x y z, visible), found 66");
}

TEST(TruthCsv, OrderIsChecked) {
  // Frame 1 then frame 0; person 1 twice in frame 0; a frame's rows with two timestamps.
  EXPECT_THAT(parse_error(with_field(4, 1, "0")),
              HasSubstr("t.csv:4: column 3 (person): person 0 after person 1 in frame 0"));
  EXPECT_THAT(parse_error(with_field(5, 1, "0")),
              HasSubstr("t.csv:5: column 1 (frame): frame 0 after frame 1"));
  EXPECT_THAT(parse_error(with_field(3, 3, "0")),
              HasSubstr("t.csv:3: column 3 (person): person 0 after person 0 in frame 0"));
  EXPECT_THAT(parse_error(with_field(3, 2, "7")),
              HasSubstr("t.csv:3: column 2 (timestamp): 7 in frame 0, whose earlier row says "
                        "1000000"));
}

TEST(TruthCsv, HeaderEmptyLinesAndVersionOne) {
  EXPECT_EQ(parse_error(""), "t.csv: an empty file; expected truth.csv's header");
  EXPECT_THAT(parse_error("frame,timestamp,HipCenter_x,HipCenter_y\n"),
              HasSubstr("t.csv:1: truth.csv version 1"));
  EXPECT_THAT(parse_error("frame;timestamp\n"), HasSubstr("t.csv:1: expected truth.csv's header"));
  // A header alone is a valid recording in which nobody ever appears.
  EXPECT_TRUE(parse_truth_csv(truth_csv_header() + "\n", "t.csv").empty());
  std::string gap = truth_csv_text(sample_rows());
  gap.insert(gap.find('\n', gap.find('\n') + 1) + 1, "\n");
  EXPECT_EQ(parse_error(gap), "t.csv:3: an empty line; every line after the header is a row");
}

TEST(TruthCsv, ReaderHasASizeLimitAndRefusesSpecialFiles) {
  const fs::path dir = fs::temp_directory_path() / ("mimic-truth-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "truth.csv";
  write_truth_csv(file, sample_rows());
  EXPECT_EQ(read_truth_csv(file).size(), 5u);
  TruthReadOptions small;
  small.max_bytes = 1000;
  EXPECT_THAT([&] { read_truth_csv(file, small); },
              ::testing::ThrowsMessage<Error>(HasSubstr("more than the 1000")));
  EXPECT_THAT([&] { read_truth_csv(dir); },
              ::testing::ThrowsMessage<Error>(HasSubstr("not a regular file")));
  const fs::path fifo = dir / "fifo.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT([&] { read_truth_csv(fifo); },
              ::testing::ThrowsMessage<Error>(HasSubstr("not a regular file")));
  EXPECT_THAT([&] { read_truth_csv("/dev/zero"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("not a regular file")));
  // Errors in a file name it.
  write_file_atomic(file, truth_csv_header() + "\n1,2\n");
  EXPECT_THAT([&] { read_truth_csv(file); },
              ::testing::ThrowsMessage<Error>(HasSubstr(file.string() + ":2: expected 65")));
  fs::remove_all(dir);
}

TEST(TruthCsv, SkeletonsOfOnePersonFrameByFrame) {
  const std::vector<TruthRow> rows = sample_rows();
  const std::vector<Skeleton> visitor = truth_skeletons(rows, 0, 5, 30.0);
  ASSERT_EQ(visitor.size(), 5u);
  EXPECT_TRUE(visitor[0].tracked);
  EXPECT_TRUE(visitor[1].tracked);
  EXPECT_FALSE(visitor[2].tracked);  // no row for anybody in frame 2
  EXPECT_TRUE(visitor[3].tracked);
  EXPECT_FALSE(visitor[4].tracked);  // past the last row
  EXPECT_EQ(visitor[3].timestamp_us, 100000u);
  EXPECT_EQ(visitor[3].position, rows[3].joints);
  EXPECT_EQ(visitor[0].state[0], JointState::Inferred);  // visible[0] is 0 for person 0
  EXPECT_EQ(visitor[0].state[1], JointState::Tracked);
  EXPECT_FLOAT_EQ(visitor[0].confidence[1], 1.0f);
  const std::vector<Skeleton> passer = truth_skeletons(rows, 1, 5, 30.0);
  EXPECT_TRUE(passer[0].tracked);
  EXPECT_FALSE(passer[1].tracked);
}

}  // namespace
}  // namespace mimic::simulate
