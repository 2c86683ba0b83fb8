// The real libfreenect adapter against fakenect (ctest puts fakenect's libfreenect.so first on
// LD_LIBRARY_PATH; each test runs in its own process). Every wait is bounded.
#include "platform/kinect/kinect_source.hpp"

#include <dlfcn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <libfreenect.h>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/capture/record.hpp"
#include "firmware/capture/sensor_model.hpp"
#include "firmware/core/atomic_file.hpp"
#include "firmware/core/index.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "firmware/simulate/kinect_simulator.hpp"
#include "tests/support/test_data.hpp"

// fakenect (libfreenect's replay library, Debian's 0.5.3) keeps the buffer of a file it cannot
// read whole (freenect_process_events: 1 byte for the empty a-*.dump that stands for an unplug,
// AnUnplugAndReturnIsLostThenFound). Its leak, not ours: LeakSanitizer passes over leaks whose
// stack goes through libfreenect, and only those (no effect without a sanitizer).
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libfreenect.so\n";
}

namespace mimic::kinect {
namespace {
namespace fs = std::filesystem;
using capture::SourceEvent;
using namespace std::chrono_literals;

// Under a sanitizer our half of every frame (the adapter's mask and millimetre table, the dump's
// check before fakenect plays it, the test's comparison) runs several times slower, on a machine
// CI shares: how long a whole replay may take grows by this much (seen: openiss-standing's 120
// frames 30-43 s under TSan at load 11, 8 s in Release). What is counted is not loosened.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr int kSlowdown = 4;
#else
constexpr int kSlowdown = 1;
#endif

fs::path openiss() {
  return fs::path(MIMIC_SHARED_DATA_DIR) / "kinect/openiss-standing";
}

// A simulated recording (man.off driven by CMU 01_01, clutter, sensor tilted down 8 degrees).
void simulate_dump(const fs::path& dir, int frames) {
  const simulate::BvhClip clip = simulate::read_bvh("/usr/share/assimp/models/BVH/01_01.bvh");
  const geometry::TriMesh body = geometry::read_off(fs::path(MIMIC_SAMPLES_DIR) / "meshes/man.off");
  simulate::SceneOptions o;
  o.clutter = true;
  o.tilt_deg = -8;
  o.camera_height_m = 1.2;
  simulate::KinectSimulator sim(clip, body, o);
  ASSERT_EQ(simulate::write_simulation(sim, dir, frames, false), frames);
}

std::vector<std::string> depth_files(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : capture::read_dump_index(dir).entries)
    if (e.type == 'd') out.push_back(read_file(dir / e.file));
  return out;
}

// Fails (not skips) when the test runs against the real libfreenect: ctest sets the library path.
void expect_fakenect() {
  Dl_info info{};
  ASSERT_TRUE(dladdr(reinterpret_cast<void*>(&freenect_init), &info));
  ASSERT_THAT(info.dli_fname, ::testing::HasSubstr("fakenect"))
      << "run through ctest, or with LD_LIBRARY_PATH=" << MIMIC_FAKENECT_LIBRARY_DIR;
}

class FakenectTest : public ::testing::Test {
 protected:
  void SetUp() override {
    tmp_ = fs::temp_directory_path() /
           ("mimic-kinect-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(tmp_);
    fs::create_directories(tmp_);
  }
  void TearDown() override { fs::remove_all(tmp_); }
  void play(const fs::path& dump) { ::setenv("FAKENECT_PATH", dump.c_str(), 1); }

  // Events until the first `lost` (included) or `limit`.
  std::vector<SourceEvent> drain(capture::DepthSource& source, std::chrono::seconds limit) {
    std::vector<SourceEvent> events;
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      SourceEvent ev = source.next(200ms);
      if (ev.kind == SourceEvent::Kind::timeout) continue;
      events.push_back(std::move(ev));
      if (events.back().kind == SourceEvent::Kind::lost) break;
    }
    return events;
  }

  // Replays `dump` through the adapter and checks every frame against the files.
  void expect_complete_replay(const fs::path& dump, std::chrono::seconds limit,
                              std::optional<int> tilt_half_degrees = std::nullopt) {
    const capture::DumpIndex index = capture::read_dump_index(dump);
    play(dump);
    KinectOptions options;
    options.queue_frames = 1000;
    KinectSource source(options);
    const auto events = drain(source, kSlowdown * limit);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.back().kind, SourceEvent::Kind::lost)
        << "the end of the dump is a lost device";
    std::vector<const capture::DumpEntry*> depth;
    for (const auto& e : index.entries)
      if (e.type == 'd') depth.push_back(&e);
    ASSERT_EQ(static_cast<int>(events.size()) - 1, static_cast<int>(depth.size()));
    for (std::size_t k = 0; k < depth.size(); ++k) {
      const capture::DepthFrame& f = events[k].frame;
      ASSERT_EQ(events[k].kind, SourceEvent::Kind::frame);
      EXPECT_EQ(f.sequence, k);
      EXPECT_EQ(f.device_timestamp, depth[k]->timestamp) << "frame " << k;
      ASSERT_EQ(f.raw, capture::read_depth_file(dump / depth[k]->file)) << "frame " << k;
      EXPECT_EQ(f.mm[320 * 240], capture::disparity_table()[f.raw[320 * 240]]);
      if (tilt_half_degrees) {
        EXPECT_EQ(f.accel.tilt_half_degrees, *tilt_half_degrees);
        EXPECT_NEAR(f.gravity.norm(), capture::kStandardGravity, 0.05);
        EXPECT_GT(f.gravity.z(), 0) << "tilted down, gravity leans towards +z";
      }
    }
    EXPECT_EQ(source.dropped_frames(), 0u);
  }

  fs::path tmp_;
};

TEST_F(FakenectTest, FindsTheFakenectLibrary) {
  expect_fakenect();
  EXPECT_EQ(fakenect_library_dir(), fs::path(MIMIC_FAKENECT_LIBRARY_DIR));
}

TEST_F(FakenectTest, OpenissRecordingArrivesComplete) {
  expect_fakenect();
  if (!fs::exists(openiss() / "INDEX.txt"))
    MIMIC_WITHOUT_TEST_DATA() << "shared data absent: " << openiss();
  expect_complete_replay(openiss(), 30s);
}

TEST_F(FakenectTest, WrittenDumpArrivesCompleteWithItsAccelerometer) {
  expect_fakenect();
  capture::DumpWriter w(tmp_ / "dump");
  for (int k = 0; k < 10; ++k) {
    std::vector<std::uint16_t> raw(capture::kDepthPixels);
    for (int i = 0; i < capture::kDepthPixels; ++i)
      raw[to_size(i)] = static_cast<std::uint16_t>((i + 13 * k) % 2048);
    const std::uint32_t timestamp = 2000000u * static_cast<std::uint32_t>(k);
    w.add_accel(1000 + k / 30.0, timestamp, capture::accel_for_tilt(-12));
    w.add_depth(1000 + k / 30.0, timestamp, raw);
  }
  w.finish();
  expect_complete_replay(tmp_ / "dump", 20s, -24);
}

TEST_F(FakenectTest, SimulatedDumpArrivesComplete) {
  expect_fakenect();
  simulate_dump(tmp_ / "sim", 45);
  expect_complete_replay(tmp_ / "sim", 30s, -16);
}

// The real `mimic record`, run under /usr/bin/fakenect as an installer would, on a simulated dump
// and on openiss-standing: the depth files it writes are the originals byte for byte.
TEST_F(FakenectTest, MimicRecordUnderFakenectWritesBackByteIdenticalDepthFiles) {
  expect_fakenect();
  const fs::path mimic = fs::path(MIMIC_BINARY_DIR) / "firmware/tools/mimic";
  ASSERT_TRUE(fs::exists(mimic)) << mimic;
  simulate_dump(tmp_ / "sim", 20);
  std::vector<fs::path> dumps = {tmp_ / "sim"};
  if (fs::exists(openiss() / "INDEX.txt")) dumps.push_back(openiss());
  for (const fs::path& dump : dumps) {
    const fs::path out = tmp_ / ("again-" + dump.filename().string());
    const std::string cmd = "timeout 60 /usr/bin/fakenect '" + dump.string() + "' '" +
                            mimic.string() + "' record '" + out.string() + "' > '" +
                            (tmp_ / "record.log").string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << cmd;
    ASSERT_EQ(WEXITSTATUS(status), 0) << cmd << "\n" << read_file(tmp_ / "record.log");
    EXPECT_THAT(read_file(tmp_ / "record.log"), ::testing::HasSubstr("(lost"));
    const auto a = depth_files(dump), b = depth_files(out);
    ASSERT_EQ(a.size(), b.size()) << dump;
    for (std::size_t k = 0; k < a.size(); ++k)
      ASSERT_EQ(a[k], b[k]) << dump << ": depth file " << k;
    capture::validate_dump(out);
  }
}

TEST_F(FakenectTest, EndOfDumpIsALostDeviceRetriedWithoutHangOrCrash) {
  expect_fakenect();
  capture::DumpWriter w(tmp_ / "dump");
  w.add_depth(1.0, 5, std::vector<std::uint16_t>(capture::kDepthPixels, 700));
  w.finish();
  play(tmp_ / "dump");
  const auto start = std::chrono::steady_clock::now();
  {
    KinectOptions options;
    options.reopen_interval = 300ms;
    KinectSource source(options);
    const auto events = drain(source, 10s);
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[0].kind, SourceEvent::Kind::frame);
    EXPECT_EQ(events[1].kind, SourceEvent::Kind::lost);
    EXPECT_THAT(events[1].detail, ::testing::HasSubstr("process_events"));
    // Re-opening goes on (fakenect has nothing more): no `found`, no frame, no second `lost`.
    const auto after = drain(source, 2s);
    EXPECT_TRUE(after.empty());
    source.set_led(capture::Led::blink_red_yellow);
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, 8s) << "the destructor must not hang";
}

// The Kinect unplugged and plugged back, as fakenect 0.5.3 can play it: a gap entry (an empty
// a-*.dump) makes its process_events fail as libfreenect's does for a device gone, and the next
// call plays on. The adapter reports `lost`, closes the device, re-opens it after the interval and
// reports `found` with the first frame after the gap, which comes at its wall-clock time.
TEST_F(FakenectTest, AnUnplugAndReturnIsLostThenFound) {
  expect_fakenect();
  capture::DumpWriter w(tmp_ / "dump");
  for (int k = 0; k < 3; ++k)
    w.add_depth(1.0 + k / 30.0, static_cast<std::uint32_t>(k),
                std::vector<std::uint16_t>(capture::kDepthPixels, 700));
  w.add_gap(1.1, 3);
  for (int k = 4; k < 7; ++k)
    w.add_depth(3.0 + k / 30.0, static_cast<std::uint32_t>(k),
                std::vector<std::uint16_t>(capture::kDepthPixels, 800));
  w.finish();
  play(tmp_ / "dump");
  KinectOptions options;
  options.reopen_interval = 300ms;
  KinectSource source(options);
  std::vector<SourceEvent> events = drain(source, 10s);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events.back().kind, SourceEvent::Kind::lost);
  EXPECT_THAT(events.back().detail, ::testing::HasSubstr("process_events"));
  const auto lost = std::chrono::steady_clock::now();
  std::vector<SourceEvent> after = drain(source, 10s);  // up to the dump's end, a second `lost`
  const auto found_at = std::chrono::steady_clock::now();
  ASSERT_EQ(after.size(), 5u);
  EXPECT_EQ(after[0].kind, SourceEvent::Kind::found);
  for (std::size_t k = 1; k < 4; ++k) {
    ASSERT_EQ(after[k].kind, SourceEvent::Kind::frame);
    EXPECT_EQ(after[k].frame.raw[0], 800);
  }
  EXPECT_EQ(after[4].kind, SourceEvent::Kind::lost);
  // The frames after the gap came at their wall-clock time (about 2 s after the last before it).
  EXPECT_GT(found_at - lost, 1500ms);
}

// A stall: fakenect sleeps inside process_events through a 3 s gap in the wall-clock times, as a
// hung stream would hold libfreenect. The consumer is told `lost` once the stall timeout passes,
// without waiting for libfreenect, and `found` with the first frame after the gap.
TEST_F(FakenectTest, AStallIsLostWithinTheStallTimeoutThenFound) {
  expect_fakenect();
  capture::DumpWriter w(tmp_ / "dump");
  for (int k = 0; k < 3; ++k)
    w.add_depth(1.0 + k / 30.0, static_cast<std::uint32_t>(k),
                std::vector<std::uint16_t>(capture::kDepthPixels, 700));
  for (int k = 3; k < 6; ++k)
    w.add_depth(4.0 + k / 30.0, static_cast<std::uint32_t>(k),
                std::vector<std::uint16_t>(capture::kDepthPixels, 800));
  w.finish();
  play(tmp_ / "dump");
  KinectOptions options;
  options.stall_timeout = 1000ms;
  KinectSource source(options);
  std::vector<SourceEvent> events = drain(source, 10s);
  const auto lost = std::chrono::steady_clock::now();
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events.back().kind, SourceEvent::Kind::lost);
  EXPECT_THAT(events.back().detail, ::testing::HasSubstr("no frame for 1000 ms"));
  const auto last_frame = events[2].frame.arrival;
  EXPECT_GE(lost - last_frame, 1000ms);
  EXPECT_LT(lost - last_frame, 1800ms) << "the stall was said late";
  std::vector<SourceEvent> after = drain(source, 10s);
  ASSERT_EQ(after.size(), 5u);
  EXPECT_EQ(after[0].kind, SourceEvent::Kind::found);
  for (std::size_t k = 1; k < 4; ++k) {
    ASSERT_EQ(after[k].kind, SourceEvent::Kind::frame);
    EXPECT_EQ(after[k].frame.raw[0], 800);
  }
  EXPECT_EQ(after[4].kind, SourceEvent::Kind::lost);  // the dump's end, said once
  EXPECT_THAT(after[4].detail, ::testing::HasSubstr("process_events"));
}

TEST_F(FakenectTest, RecordWritesBackByteIdenticalDepthFiles) {
  expect_fakenect();
  if (!fs::exists(openiss() / "INDEX.txt"))
    MIMIC_WITHOUT_TEST_DATA() << "shared data absent: " << openiss();
  const capture::DumpIndex original = capture::read_dump_index(openiss());
  play(openiss());
  KinectOptions options;
  options.queue_frames = 1000;
  KinectSource source(options);
  capture::DumpWriter writer(tmp_ / "again");
  capture::RecordOptions record;
  record.first_frame_wait *= kSlowdown;
  record.frame_wait *= kSlowdown;
  const capture::RecordResult r = capture::record_dump(source, writer, record);
  EXPECT_THAT(r.ended, ::testing::StartsWith("lost"));
  const capture::DumpIndex copy = capture::validate_dump(tmp_ / "again");
  ASSERT_EQ(copy.depth_count(), original.depth_count());
  std::vector<std::string> a, b;
  for (const auto& e : original.entries)
    if (e.type == 'd') a.push_back(read_file(openiss() / e.file));
  for (const auto& e : copy.entries)
    if (e.type == 'd') b.push_back(read_file(tmp_ / "again" / e.file));
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << "depth file " << k;
  // The accelerometer state travels too (the recording's last a-*.dump before each frame).
  EXPECT_EQ(copy.entries.size(), 2 * to_size(copy.depth_count()));
}

}  // namespace
}  // namespace mimic::kinect
