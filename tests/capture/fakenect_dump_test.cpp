#include "firmware/capture/fakenect_dump.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/capture/dump_source.hpp"
#include "firmware/capture/sensor_model.hpp"
#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::capture {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

// The device timestamp write_dump gives frame k.
std::uint32_t timestamp_of(int k) {
  return 1000u + 2000000u * static_cast<std::uint32_t>(k);
}

class DumpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mimic-dump-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::uint16_t> ramp(int seed) const {
    std::vector<std::uint16_t> raw(kDepthPixels);
    for (int i = 0; i < kDepthPixels; ++i)
      raw[to_size(i)] = static_cast<std::uint16_t>((i * 7 + seed) % 2048);
    return raw;
  }
  // A 3-frame dump with accelerometer files; returns the depth frames written.
  std::vector<std::vector<std::uint16_t>> write_dump() {
    DumpWriter w(dir_);
    std::vector<std::vector<std::uint16_t>> frames;
    for (int k = 0; k < 3; ++k) {
      frames.push_back(ramp(k));
      w.add_accel(100.0 + k / 30.0, timestamp_of(k), accel_for_tilt(10));
      w.add_depth(100.0 + k / 30.0, timestamp_of(k), frames.back());
    }
    w.finish();
    return frames;
  }
  fs::path first(char type) const {
    for (const auto& e : read_dump_index(dir_).entries)
      if (e.type == type) return dir_ / e.file;
    return {};
  }
  std::string error_of(const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(DumpTest, WritesWhatFakenectRecordWritesAndReadsItBack) {
  const auto frames = write_dump();
  const DumpIndex index = validate_dump(dir_);
  ASSERT_EQ(index.entries.size(), 6u);
  EXPECT_EQ(index.depth_count(), 3);
  EXPECT_EQ(index.entries[1].file, "d-100.000000-1000.pgm");
  EXPECT_EQ(index.entries[3].timestamp, 2001000u);
  EXPECT_EQ(fs::file_size(dir_ / index.entries[1].file), 17u + 614400u);
  EXPECT_EQ(fs::file_size(dir_ / index.entries[0].file), 12u);
  EXPECT_EQ(read_depth_file(dir_ / index.entries[3].file), frames[1]);

  DumpSource source(dir_);
  for (int k = 0; k < 3; ++k) {
    SourceEvent ev = source.next(std::chrono::milliseconds(10));
    ASSERT_EQ(ev.kind, SourceEvent::Kind::frame);
    const std::vector<std::uint16_t>& written = frames[to_size(k)];
    EXPECT_EQ(ev.frame.raw, written);
    EXPECT_EQ(ev.frame.sequence, static_cast<std::uint64_t>(k));
    EXPECT_EQ(ev.frame.device_timestamp, timestamp_of(k));
    EXPECT_EQ(ev.frame.accel.tilt_half_degrees, 20);
    EXPECT_NEAR(ev.frame.tilt_degrees, 10, 1e-9);
    EXPECT_EQ(ev.frame.mm[5], disparity_table()[written[5]]);
  }
  EXPECT_EQ(source.next(std::chrono::milliseconds(10)).kind, SourceEvent::Kind::finished);
}

// A reader of a long recording reports a damaged file and goes on: the file throws once, the
// frames after it come with their own sequence numbers (the damaged one keeps its place).
TEST_F(DumpTest, DumpSourceGoesOnAfterADamagedFile) {
  const auto frames = write_dump();
  const DumpIndex index = read_dump_index(dir_);
  fs::resize_file(dir_ / index.entries[3].file, 1000);  // the second depth frame
  fs::resize_file(dir_ / index.entries[4].file, 3);     // the third accelerometer file
  DumpSource source(dir_);
  SourceEvent ev = source.next(std::chrono::milliseconds(10));
  ASSERT_EQ(ev.kind, SourceEvent::Kind::frame);
  EXPECT_EQ(ev.frame.sequence, 0u);
  EXPECT_THAT(error_of([&] { source.next(std::chrono::milliseconds(10)); }),
              HasSubstr(index.entries[3].file));
  EXPECT_THAT(error_of([&] { source.next(std::chrono::milliseconds(10)); }),
              HasSubstr(index.entries[4].file));
  ev = source.next(std::chrono::milliseconds(10));
  ASSERT_EQ(ev.kind, SourceEvent::Kind::frame);
  EXPECT_EQ(ev.frame.sequence, 2u);
  EXPECT_EQ(ev.frame.raw, frames[2]);
  EXPECT_EQ(ev.frame.accel.tilt_half_degrees, 20);  // the last good reading holds
  EXPECT_EQ(source.next(std::chrono::milliseconds(10)).kind, SourceEvent::Kind::finished);
}

// An empty accelerometer file is a gap (the device unplugged there under fakenect): it validates,
// and the dump reader goes on past it with the last reading.
TEST_F(DumpTest, AnEmptyAccelerometerFileIsAGap) {
  DumpWriter w(dir_);
  w.add_accel(100.0, timestamp_of(0), accel_for_tilt(10));
  w.add_depth(100.0, timestamp_of(0), ramp(0));
  w.add_gap(100.1, timestamp_of(1));
  w.add_depth(103.0, timestamp_of(2), ramp(2));
  w.finish();
  const DumpIndex index = validate_dump(dir_);
  ASSERT_EQ(index.entries.size(), 4u);
  EXPECT_FALSE(index.entries[0].gap);
  EXPECT_TRUE(index.entries[2].gap);
  EXPECT_EQ(fs::file_size(dir_ / index.entries[2].file), 0u);
  DumpSource source(dir_);
  EXPECT_EQ(source.next(std::chrono::milliseconds(10)).frame.sequence, 0u);
  const SourceEvent ev = source.next(std::chrono::milliseconds(10));
  ASSERT_EQ(ev.kind, SourceEvent::Kind::frame);
  EXPECT_EQ(ev.frame.raw, ramp(2));
  EXPECT_EQ(ev.frame.accel.tilt_half_degrees, 20);
  // Only an accelerometer file may be empty: an empty depth file is still refused.
  fs::resize_file(dir_ / index.entries[1].file, 0);
  const std::string msg = error_of([&] { validate_dump(dir_); });
  EXPECT_THAT(msg, HasSubstr(index.entries[1].file));
  EXPECT_THAT(msg, HasSubstr("malformed header"));
}

// A long replay made of a short recording's files listed again and again under new names (hard
// links and symlinks, as the soak test makes 100,000 frames of 300): every entry is checked to
// exist, each distinct file is read once, and a bad file is refused under whichever name.
TEST_F(DumpTest, ValidatesALongDumpOfLinkedFiles) {
  write_dump();
  const DumpIndex short_index = read_dump_index(dir_);
  std::string index;
  constexpr int kEntries = 20000;
  for (int k = 0; k < kEntries; ++k) {
    const DumpEntry& e = short_index.entries[to_size(k % 6)];
    const std::string name =
        dump_file_name(e.type, 200.0 + k * 0.001, static_cast<std::uint32_t>(k));
    if (k % 2)
      fs::create_hard_link(dir_ / e.file, dir_ / name);
    else
      fs::create_symlink(e.file, dir_ / name);
    index += name + "\n";
  }
  write_file_atomic(dir_ / "INDEX.txt", index);
  const DumpIndex long_index = validate_dump(dir_);
  EXPECT_EQ(long_index.entries.size(), to_size(kEntries));
  EXPECT_EQ(long_index.depth_count(), kEntries / 2);

  // The last depth file's bytes, cut short: refused through the first name that lists it.
  const fs::path damaged = dir_ / short_index.entries[5].file;
  fs::resize_file(damaged, 1000);
  const std::string msg = error_of([&] { validate_dump(dir_); });
  EXPECT_THAT(msg, HasSubstr("truncated"));
  EXPECT_THAT(msg, HasSubstr(long_index.entries[5].file));

  // A name whose link leads nowhere is missing, however many good ones come before.
  fs::resize_file(damaged, 17 + 614400);
  fs::remove(dir_ / long_index.entries[kEntries - 2].file);
  fs::create_symlink("nowhere.pgm", dir_ / long_index.entries[kEntries - 2].file);
  EXPECT_THAT(error_of([&] { validate_dump(dir_); }), HasSubstr("which is missing"));
}

TEST_F(DumpTest, RefusesATruncatedDepthFile) {
  write_dump();
  const fs::path d = first('d');
  fs::resize_file(d, 17 + 614400 - 100);
  const std::string msg = error_of([&] { validate_dump(dir_); });
  EXPECT_THAT(msg, HasSubstr(d.string()));
  EXPECT_THAT(msg, HasSubstr("truncated"));
}

TEST_F(DumpTest, RefusesAnOversizedDepthFile) {
  write_dump();
  const fs::path d = first('d');
  std::ofstream(d, std::ios::app) << "extra";
  const std::string msg = error_of([&] { read_depth_file(d); });
  EXPECT_THAT(msg, HasSubstr(d.string()));
  EXPECT_THAT(msg, HasSubstr("oversized"));
}

TEST_F(DumpTest, RefusesMalformedHeadersAndValues) {
  write_dump();
  const fs::path d = first('d');
  std::string bytes = read_file(d);
  std::string bad = bytes;
  bad.replace(0, 2, "P6");
  write_file_atomic(d, bad);
  EXPECT_THAT(error_of([&] { read_depth_file(d); }), HasSubstr("malformed header"));
  bad = bytes;
  bad.replace(0, 17, "P5 320 240 65535\n");
  write_file_atomic(d, bad);
  EXPECT_THAT(error_of([&] { read_depth_file(d); }), HasSubstr("320x240"));
  bad = bytes;
  bad[17 + 2 * 1000 + 1] = '\x10';  // pixel 1000 -> >= 4096
  write_file_atomic(d, bad);
  const std::string msg = error_of([&] { read_depth_file(d); });
  EXPECT_THAT(msg, HasSubstr("(u 360, v 1)"));
  EXPECT_THAT(msg, HasSubstr("2047"));
}

TEST_F(DumpTest, RefusesBadAccelerometerFiles) {
  write_dump();
  const fs::path a = first('a');
  fs::resize_file(a, 10);
  EXPECT_THAT(error_of([&] { validate_dump(dir_); }), HasSubstr(a.string() + ": truncated"));
}

TEST_F(DumpTest, RefusesBadIndexLines) {
  write_dump();
  const fs::path index = dir_ / "INDEX.txt";
  const std::string good = read_file(index);
  write_file_atomic(index, good + "x-1.0-2.pgm\n");
  EXPECT_THAT(error_of([&] { read_dump_index(dir_); }), HasSubstr("INDEX.txt:7"));
  write_file_atomic(index, good + "d-1.0-2.pgm\n");
  EXPECT_THAT(error_of([&] { read_dump_index(dir_); }), HasSubstr("missing"));
  write_file_atomic(index, "\n" + good);
  EXPECT_THAT(error_of([&] { read_dump_index(dir_); }), HasSubstr("INDEX.txt:1: blank line"));
  write_file_atomic(index, good + "d-abc-2.pgm\n");
  EXPECT_THAT(error_of([&] { read_dump_index(dir_); }), HasSubstr("not a number"));
  write_file_atomic(index, good + "a-200.0-2.pgm\n");
  EXPECT_THAT(error_of([&] { read_dump_index(dir_); }), HasSubstr(".dump"));
  write_file_atomic(index, "");
  EXPECT_THAT(error_of([&] { read_dump_index(dir_); }), HasSubstr("no depth"));
  fs::remove(index);
  EXPECT_THAT(error_of([&] { read_dump_index(dir_); }), HasSubstr("INDEX.txt: missing"));
}

TEST_F(DumpTest, WriterRefusesToOverwriteUnlessAsked) {
  write_dump();
  EXPECT_THAT(error_of([&] { DumpWriter w(dir_); }), HasSubstr("exists already"));
  DumpWriter w(dir_, true);
  w.add_depth(5.0, 7, ramp(9));
  w.finish();
  EXPECT_EQ(read_dump_index(dir_).entries.size(), 1u);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 2);
}

TEST(OpenissStanding, EveryFileOfTheRealRecordingValidates) {
  const fs::path dir = fs::path(MIMIC_SHARED_DATA_DIR) / "kinect/openiss-standing";
  if (!fs::exists(dir / "INDEX.txt")) MIMIC_WITHOUT_TEST_DATA() << "shared data absent: " << dir;
  const DumpIndex index = validate_dump(dir);
  EXPECT_EQ(index.depth_count(), 120);
}

}  // namespace
}  // namespace mimic::capture
