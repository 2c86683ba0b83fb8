// `mimic render` as a user runs it (the real binary, MIMIC_TOOL): its argument and truth.csv
// errors name file:line and the field, and with a baked character and a hand-written truth.csv
// the rendered sequence shows the character move (the joints go through the filter, the preset's
// mapping and the solver).
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "firmware/core/skeleton.hpp"
#include "firmware/render/image_compare.hpp"
#include "firmware/render/png.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::render {
namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

ToolRun run(const std::string& arguments, const std::string& environment = "") {
  // Mesa keeps allocations for the life of the process: under ASan builds, LeakSanitizer would
  // fail the tool at exit for them.
  const std::string command =
      fmt::format("{} EGL_LOG_LEVEL=fatal ASAN_OPTIONS=detect_leaks=0 {} {} 2>&1", environment,
                  MIMIC_TOOL, arguments);
  ToolRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[512];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    r.output.append(buffer, n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class CmdRender : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(MIMIC_BINARY_DIR) / "cmd-render-test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return path;
  }
  fs::path dir_;
};

// truth.csv version 2 (simulate/truth_csv.hpp), as `mimic simulate` writes it.
std::string header() {
  std::string h = "frame,timestamp,person,in_view";
  for (const auto& name : kJointNames) h += fmt::format(",{0}_x,{0}_y,{0}_z", name);
  return h + ",visible\n";
}

// A visitor standing 2.5 m from the sensor, arms down; `raise` (0..1) lifts their right arm
// out sideways and up (camera mm: x to the sensor's left = the visitor's right, y up).
std::string skeleton_line(int frame, double raise) {
  double joints[kJointCount][3] = {
      {0, -100, 2500},    {0, 0, 2500},       {0, 350, 2500},     {0, 520, 2500},
      {-180, 300, 2500},  {-220, 50, 2500},   {-240, -180, 2500}, {-250, -260, 2500},
      {180, 300, 2500},   {220, 50, 2500},    {240, -180, 2500},  {250, -260, 2500},
      {-100, -150, 2500}, {-110, -550, 2500}, {-110, -950, 2500}, {-110, -1000, 2420},
      {100, -150, 2500},  {110, -550, 2500},  {110, -950, 2500},  {110, -1000, 2420}};
  // Right elbow, wrist, hand swing up about the right shoulder.
  for (int j : {9, 10, 11}) {
    const double length = std::hypot(joints[j][0] - 180, joints[j][1] - 300);
    const double angle = -1.45 + raise * 2.6;  // from hanging down to well above the shoulder
    joints[j][0] = 180 + length * std::cos(angle) * 0.9;
    joints[j][1] = 300 + length * std::sin(angle);
  }
  // The visitor (person 0), in view, every joint visible.
  std::string line = fmt::format("{},{},0,1", frame, 1000000 + 2000000 * frame);
  for (const auto& p : joints) line += fmt::format(",{:.1f},{:.1f},{:.1f}", p[0], p[1], p[2]);
  return line + "," + std::string(kJointCount, '1') + "\n";
}

const std::string kArmadillo = std::string(MIMIC_SOURCE_DIR) + "/configs/characters/armadillo.toml";

TEST_F(CmdRender, BadTruthLineNamesFileAndLine) {
  const fs::path csv = write("truth.csv", header() + skeleton_line(0, 0) + "1,2000,3.0\n");
  const ToolRun r = run(fmt::format("render {} --truth {} -o {}/", kArmadillo, csv.string(),
                                    (dir_ / "frames").string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(csv.string() + ":3: expected 65 comma-separated columns"),
            std::string::npos)
      << r.output;
}

TEST_F(CmdRender, BadTruthValueNamesTheJointColumn) {
  std::string line = skeleton_line(1, 0);
  // Field 26 (0-based) is HandLeft_y: frame, timestamp, person, in_view, 7 joints x y z, then
  // HandLeft_x.
  std::size_t at = 0;
  for (int commas = 0; commas < 26; ++commas) at = line.find(',', at) + 1;
  line.replace(at, line.find(',', at) - at, "12.5mm");
  const fs::path csv = write("truth.csv", header() + skeleton_line(0, 0) + line);
  const ToolRun r = run(fmt::format("render {} --truth {} -o {}/", kArmadillo, csv.string(),
                                    (dir_ / "frames").string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(csv.string() + ":3: column 27 (HandLeft_y): expected a coordinate in mm"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("'12.5mm'"), std::string::npos) << r.output;
}

TEST_F(CmdRender, BadTruthHeaderAndOrder) {
  const fs::path bad_header = write("header.csv", "frame,time\n" + skeleton_line(0, 0));
  ToolRun r = run(
      fmt::format("render {} --truth {} -o {}/", kArmadillo, bad_header.string(), dir_.string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(bad_header.string() + ":1: expected truth.csv's header"),
            std::string::npos)
      << r.output;
  const fs::path order = write("order.csv", header() + skeleton_line(4, 0) + skeleton_line(2, 0));
  r = run(fmt::format("render {} --truth {} -o {}/", kArmadillo, order.string(), dir_.string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(order.string() + ":3: column 1 (frame): frame 2 after frame 4"),
            std::string::npos)
      << r.output;
  const fs::path empty = write("empty.csv", header());
  r = run(fmt::format("render {} --truth {} -o {}/", kArmadillo, empty.string(), dir_.string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("the header is there but no row follows"), std::string::npos) << r.output;
}

TEST_F(CmdRender, BadArguments) {
  const fs::path csv = write("truth.csv", header() + skeleton_line(0, 0));
  ToolRun r = run(fmt::format("render {} --truth {} -o {}", kArmadillo, csv.string(),
                              (dir_ / "one.png").string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--truth renders a sequence"), std::string::npos) << r.output;
  r = run(fmt::format("render {} --size 640by480 -o {}", kArmadillo, (dir_ / "a.png").string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--size: '640by480' is not WIDTHxHEIGHT"), std::string::npos) << r.output;
  r = run(fmt::format("render {} -o {}", kArmadillo, (dir_ / "a.jpg").string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("neither a .png file nor a directory"), std::string::npos) << r.output;
  // A character whose cache is not baked: says how to bake it.
  r = run(fmt::format("render {} -o {}", kArmadillo, (dir_ / "a.png").string()),
          "MIMIC_CACHE=" + (dir_ / "no-caches").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("run `mimic bake"), std::string::npos) << r.output;
}

TEST_F(CmdRender, TruthSequenceMovesTheCharacter) {
  const fs::path man = fs::path(MIMIC_SAMPLES_DIR) / "meshes" / "man.off";
  if (!fs::exists(man)) MIMIC_WITHOUT_TEST_DATA() << "sample mesh man.off not fetched";
  const std::string environment =
      fmt::format("MIMIC_SAMPLES={} MIMIC_CACHE={}", MIMIC_SAMPLES_DIR, dir_.string());
  ToolRun r = run(fmt::format("bake {} -o {}", man.string(), (dir_ / "man.cache").string()));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string character = std::string(MIMIC_SOURCE_DIR) + "/configs/characters/man.toml";

  std::string csv = header();
  constexpr int kFrames = 16;
  for (int f = 0; f < kFrames; ++f) csv += skeleton_line(f, std::min(1.0, f / 10.0));
  const fs::path truth = write("truth.csv", csv);
  const fs::path frames = dir_ / "frames";
  r = run(fmt::format("render {} --preset man-mirror --truth {} --size 200x150 -o {}/", character,
                      truth.string(), frames.string()),
          environment);
  ASSERT_EQ(r.status, 0) << r.output;
  for (int f = 0; f < kFrames; ++f)
    EXPECT_TRUE(fs::exists(frames / fmt::format("frame_{:05d}.png", f))) << f;

  // The first frame is the rest pose: the same picture as the rest render.
  r = run(fmt::format("render {} --size 200x150 -o {}", character, (dir_ / "rest.png").string()),
          environment);
  ASSERT_EQ(r.status, 0) << r.output;
  const Image rest = read_png(dir_ / "rest.png");
  const Image first = read_png(frames / "frame_00000.png");
  const Image last = read_png(frames / fmt::format("frame_{:05d}.png", kFrames - 1));
  EXPECT_TRUE(within(compare_images(rest, first), ImageTolerance{}))
      << compare_images(rest, first).str();
  // By the last frame the arm is up: a clearly different picture.
  const ImageDifference moved = compare_images(first, last);
  EXPECT_GT(moved.fraction_over, 0.01) << moved.str();
}

// --recording: the skeleton fit on a simulated recording's depth drives the character (no
// truth.csv is read): one PNG a frame, and the character does not stay in its rest pose.
TEST_F(CmdRender, RecordingDrivesTheCharacterFromTheFit) {
  const fs::path man = fs::path(MIMIC_SAMPLES_DIR) / "meshes" / "man.off";
  if (!fs::exists(man)) MIMIC_WITHOUT_TEST_DATA() << "sample mesh man.off not fetched";
  const std::string environment =
      fmt::format("MIMIC_SAMPLES={} MIMIC_CACHE={}", MIMIC_SAMPLES_DIR, dir_.string());
  ToolRun r = run(fmt::format("bake {} -o {}", man.string(), (dir_ / "man.cache").string()));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string character = std::string(MIMIC_SOURCE_DIR) + "/configs/characters/man.toml";
  const fs::path rec = dir_ / "rec";
  r =
      run(fmt::format("simulate --bvh /usr/share/assimp/models/BVH/01_01.bvh --out {} --frames "
                      "24 --distance 3.0 --seed 3",
                      rec.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  fs::remove(rec / "truth.csv");  // the fit alone drives it
  const fs::path frames = dir_ / "frames";
  r = run(fmt::format("render {} --preset man-mirror --recording {} --size 200x150 -o {}/",
                      character, rec.string(), frames.string()),
          environment);
  ASSERT_EQ(r.status, 0) << r.output;
  for (int f = 0; f < 24; ++f)
    EXPECT_TRUE(fs::exists(frames / fmt::format("frame_{:05d}.png", f))) << f;
  r = run(fmt::format("render {} --size 200x150 -o {}", character, (dir_ / "rest.png").string()),
          environment);
  ASSERT_EQ(r.status, 0) << r.output;
  const Image rest = read_png(dir_ / "rest.png");
  const Image last = read_png(frames / "frame_00023.png");
  EXPECT_GT(compare_images(rest, last).fraction_over, 0.01) << compare_images(rest, last).str();

  // --recording and --truth exclude each other; a folder that is no dump is named.
  r = run(fmt::format("render {} --recording {} -o {}/", character, dir_.string(), frames.string()),
          environment);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(dir_.string()), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mimic::render
