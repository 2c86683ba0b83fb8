// `mimic track` as an installer runs it (the real binary, MIMIC_TOOL) on a short simulated
// recording: every measure the issue names in the JSON, never NaN, the joints CSV, the overlay's
// frames and contact sheet, a damaged file reported and skipped, bad arguments refused.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/core/atomic_file.hpp"
#include "firmware/core/skeleton.hpp"

namespace mimic::tracking {
namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int status = -1;
  std::string out;  // stdout
  std::string all;  // stdout and stderr
};

// This process's own folder: ctest runs each test of this file as its own process, in parallel
// under -j, so nothing is shared between them.
fs::path own_dir() {
  return fs::path(MIMIC_BINARY_DIR) / "track-tool-test" / std::to_string(getpid());
}

ToolRun run(const std::string& arguments) {
  const fs::path err = own_dir() / "stderr.txt";
  const std::string command =
      fmt::format("{} {} {} 2>{}", MIMIC_TEST_EMULATOR, MIMIC_TOOL, arguments, err.string());
  ToolRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    r.out.append(buffer, n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.all = r.out + read_file(err);
  return r;
}

class TrackTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = own_dir();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const ToolRun sim = run(fmt::format(
        "simulate --bvh /usr/share/assimp/models/BVH/01_03.bvh --out {} --frames 40 --clutter "
        "--distance 3.2 --seed 5",
        (dir_ / "rec").string()));
    ASSERT_EQ(sim.status, 0) << sim.all;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path TrackTool::dir_;

TEST_F(TrackTool, ReportsEveryMeasureAsJsonWithoutNaN) {
  const fs::path rec = dir_ / "rec";
  const ToolRun r = run(fmt::format("track {} --truth {} --json --out {} --overlay {}/",
                                    rec.string(), (rec / "truth.csv").string(),
                                    (dir_ / "joints.csv").string(), (dir_ / "overlay").string()));
  ASSERT_EQ(r.status, 0) << r.all;
  for (const char* field :
       {"\"frames\": 40", "\"frame_ms_median\"", "\"frame_ms_p99\"", "\"tracked_fraction\"",
        "\"acquire_frames\"", "\"mpjpe_mm\"", "\"pck_10cm\"", "\"per_joint\"", "\"bone_length_cv\"",
        "\"max_jump_mm\"", "\"inside_silhouette\"", "\"HandLeft\""})
    EXPECT_NE(r.out.find(field), std::string::npos) << field << " missing in " << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\"acquire_frames\": null"), std::string::npos) << "never acquired";
  const std::string csv = read_file(dir_ / "joints.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 41);  // header and 40 frames
  EXPECT_EQ(csv.rfind("frame,timestamp,user_id,body_confidence,HipCenter_x,", 0), 0u);
  EXPECT_TRUE(fs::exists(dir_ / "overlay/frame_00000.png"));
  EXPECT_TRUE(fs::exists(dir_ / "overlay/frame_00039.png"));
  EXPECT_TRUE(fs::exists(dir_ / "overlay/sheet.png"));
}

TEST_F(TrackTool, ADamagedFileIsReportedNotFatal) {
  const fs::path rec = dir_ / "rec", bad = dir_ / "damaged";
  fs::remove_all(bad);
  fs::copy(rec, bad);
  const capture::DumpIndex index = capture::read_dump_index(bad);
  std::string damaged;
  int depth = 0;
  for (const auto& e : index.entries)
    if (e.type == 'd' && ++depth == 10) damaged = e.file;
  fs::resize_file(bad / damaged, 5000);
  const ToolRun r = run(fmt::format("track {} --json", bad.string()));
  ASSERT_EQ(r.status, 0) << r.all;
  EXPECT_NE(r.all.find(damaged), std::string::npos) << "the damaged file is named: " << r.all;
  EXPECT_NE(r.out.find("\"frames\": 39, \"damaged_frames\": 1"), std::string::npos) << r.out;
  // Without truth: no accuracy figures, plausibility still there.
  EXPECT_EQ(r.out.find("mpjpe_mm"), std::string::npos);
  EXPECT_NE(r.out.find("\"bone_length_cv\": 0."), std::string::npos) << r.out;
}

TEST_F(TrackTool, RefusesWhatItCannotRead) {
  ToolRun r = run(fmt::format("track {}", (dir_ / "nowhere").string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.all.find("nowhere"), std::string::npos) << r.all;
  const fs::path truth = dir_ / "bad-truth.csv";
  write_file_atomic(truth, std::string("frame,oops\n"));
  r = run(fmt::format("track {} --truth {}", (dir_ / "rec").string(), truth.string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.all.find(truth.string() + ":1:"), std::string::npos) << r.all;
}

}  // namespace
}  // namespace mimic::tracking
