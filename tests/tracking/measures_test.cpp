// The fit's measures (tracking/track_metrics.hpp) on hand-made records, truth.csv reading
// (tracking/truth_reader.hpp) with its errors, and the overlay (tracking/overlay.hpp).
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "firmware/core/error.hpp"
#include "firmware/tracking/overlay.hpp"
#include "firmware/tracking/track_metrics.hpp"
#include "firmware/tracking/truth_reader.hpp"
#include "tests/tracking/synthetic_scene.hpp"

namespace mimic::tracking {
namespace {

using Positions = Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor>;

Positions standing_camera(double x, double z) {
  test::Camera cam;
  Positions P;
  const test::WorldJoints J = test::standing_joints(x, z, 1750);
  for (int j = 0; j < kJointCount; ++j) P.row(j) = cam.to_camera(J.row(j).transpose()).transpose();
  return P;
}

FrameRecord record(int frame, const Positions& P, std::uint32_t user = 1) {
  FrameRecord r;
  r.frame = frame;
  r.ms = 1.0 + frame;
  r.people = 1;
  r.user_id = user;
  r.skeleton.tracked = user != 0;
  r.skeleton.position = P;
  r.skeleton.state.fill(JointState::Tracked);
  r.tracked_joints = kJointCount;
  r.on_silhouette = kJointCount - 1;
  return r;
}

TruthFrame truth(int frame, const Positions& P, bool in_view = true) {
  TruthPerson p;
  p.person = 0;
  p.in_view = in_view;
  p.position = P;
  p.visible.fill(true);
  return TruthFrame{frame, {p}};
}

TEST(Measures, AccuracyCoverageAndAcquisition) {
  const Positions T = standing_camera(0, 2500);
  std::vector<FrameRecord> records;
  std::vector<TruthFrame> truths;
  for (int k = 0; k < 10; ++k) {
    Positions est = T;
    est.col(0).array() += k < 5 ? 50.0 : 150.0;  // 50 mm off, then 150 mm off
    records.push_back(k < 2 ? record(k, est, 0) : record(k, est));
    truths.push_back(truth(k, T, k >= 1));  // in view from frame 1
  }
  const TrackReport r = evaluate_tracking(records, truths, true);
  EXPECT_EQ(r.frames, 10);
  EXPECT_NEAR(r.frame_ms_median, 5.5, 1e-9);
  ASSERT_TRUE(r.tracked_fraction && r.acquire_frames && r.mpjpe_mm && r.pck_10cm);
  EXPECT_NEAR(*r.tracked_fraction, 8.0 / 9.0, 1e-9);  // frames 1..9 due, 2..9 followed
  EXPECT_EQ(*r.acquire_frames, 1);                    // in view at 1, followed from 2
  EXPECT_EQ(r.accuracy_frames, 8);
  EXPECT_NEAR(*r.mpjpe_mm, (3 * 50.0 + 5 * 150.0) / 8, 1e-6);
  EXPECT_NEAR(*r.pck_10cm, 3.0 / 8, 1e-9);
  ASSERT_TRUE(r.per_joint);
  EXPECT_NEAR((*r.per_joint)[3].pck_10cm, 3.0 / 8, 1e-9);
  EXPECT_NEAR(*r.confident_wrong, 0.0, 1e-12);  // 150 mm is wrong, not confidently wrong
  EXPECT_EQ(*r.wrong_person_frames, 0);
  EXPECT_NEAR(*r.inside_silhouette, 19.0 / 20, 1e-9);
  EXPECT_NEAR(*r.max_jump_mm, 100, 1e-6);   // the step from 50 to 150 mm off
  EXPECT_NEAR(*r.bone_length_cv, 0, 1e-6);  // a rigid shift keeps every bone
}

TEST(Measures, WithoutTruthOrUserNothingIsNaN) {
  std::vector<FrameRecord> records = {record(0, Positions::Zero(), 0)};
  const TrackReport r = evaluate_tracking(records, {}, false);
  EXPECT_EQ(r.frames, 1);
  ASSERT_TRUE(r.tracked_fraction);
  EXPECT_EQ(*r.tracked_fraction, 0);
  EXPECT_FALSE(r.acquire_frames);
  EXPECT_FALSE(r.mpjpe_mm);
  EXPECT_FALSE(r.bone_length_cv);
  EXPECT_FALSE(r.max_jump_mm);
  EXPECT_FALSE(r.inside_silhouette);
}

TEST(Measures, FollowingAPasserByIsTheWrongPerson) {
  const Positions visitor = standing_camera(0, 2800), passer = standing_camera(300, 1800);
  TruthFrame t = truth(0, visitor);
  TruthPerson p;
  p.person = 1;
  p.in_view = true;
  p.position = passer;
  t.people.push_back(p);
  const std::vector<FrameRecord> records = {record(0, passer)};
  const TrackReport r = evaluate_tracking(records, std::vector<TruthFrame>{t}, true);
  EXPECT_EQ(*r.wrong_person_frames, 1);
  EXPECT_GT(*r.confident_wrong, 0.9);
}

TEST(Measures, BoneLengthVariation) {
  Positions a = standing_camera(0, 2500), b = a;
  b.row(index(Joint::HandLeft)) +=
      (b.row(index(Joint::HandLeft)) - b.row(index(Joint::WristLeft))) * 0.5;  // that bone 1.5x
  const std::vector<FrameRecord> records = {record(0, a), record(1, b)};
  const TrackReport r = evaluate_tracking(records, {}, false);
  // One bone of 19 with lengths L and 1.5 L: cv = 0.25 / 1.25 = 0.2.
  EXPECT_NEAR(*r.bone_length_cv, 0.2 / 19, 1e-6);
}

class TruthFile : public ::testing::Test {
 protected:
  std::filesystem::path path = std::filesystem::path(testing::TempDir()) / "mimic_truth.csv";
  void write(const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
  void TearDown() override { std::filesystem::remove(path); }
  static std::string header_v2() {
    std::string h = "frame,timestamp,person,in_view";
    for (const auto& n : kJointNames) h += fmt::format(",{0}_x,{0}_y,{0}_z", n);
    return h + ",visible\n";
  }
  static std::string row_v2(int frame, int person, int in_view, double x,
                            const std::string& visible = std::string(20, '1')) {
    std::string r = fmt::format("{},{},{},{}", frame, 1000 + frame, person, in_view);
    for (int j = 0; j < kJointCount; ++j)
      r += fmt::format(",{:.1f},{:.1f},{:.1f}", x, 10.0 * j, 2500.0);
    return r + "," + visible + "\n";
  }
  std::string error_of(const std::string& text) {
    write(text);
    try {
      read_truth_csv(path);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(TruthFile, ReadsVersionTwo) {
  write(header_v2() + row_v2(0, 0, 1, 5) + row_v2(0, 1, 0, -300, "01111111111111111111") +
        row_v2(2, 0, 1, 7));
  const std::vector<TruthFrame> t = read_truth_csv(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].frame, 0);
  ASSERT_EQ(t[0].people.size(), 2u);
  EXPECT_EQ(t[0].people[1].person, 1);
  EXPECT_FALSE(t[0].people[1].in_view);
  EXPECT_FALSE(t[0].people[1].visible[0]);
  EXPECT_TRUE(t[0].people[1].visible[1]);
  EXPECT_EQ(t[1].frame, 2);
  EXPECT_DOUBLE_EQ(t[1].people[0].position(19, 1), 190.0);
}

TEST_F(TruthFile, RefusesVersionOneAndBadLinesNamingFileAndLine) {
  // The simulator's reader (firmware/simulate/truth_csv.hpp) checks every column; here, that its
  // errors come through whole.
  std::string h = "frame,timestamp";
  for (const auto& n : kJointNames) h += fmt::format(",{0}_x,{0}_y,{0}_z", n);
  const std::string f = path.string();
  EXPECT_NE(error_of(h + "\n").find(f + ":1:"), std::string::npos) << error_of(h + "\n");
  std::string bad = row_v2(0, 0, 1, 5);
  bad.replace(bad.find(",1,5.0,"), 7, ",2,5.0,");
  EXPECT_NE(error_of(header_v2() + bad).find(f + ":2:"), std::string::npos);
  EXPECT_NE(error_of(header_v2() + bad).find("in_view"), std::string::npos)
      << error_of(header_v2() + bad);
  EXPECT_NE(error_of(header_v2() + row_v2(3, 0, 1, 5) + row_v2(1, 0, 1, 5)).find(f + ":3:"),
            std::string::npos);
  EXPECT_THROW(read_truth_csv(std::filesystem::path(testing::TempDir())), Error);  // a folder
}

TEST(Overlay, DrawsDepthLabelsAndSkeletonsInTheirColours) {
  test::Camera cam;
  test::Room room;
  room.add_floor();
  room.add_wall(4000);
  const capture::DepthFrame f = test::frame_of(cam, room, 0);
  TrackResult r;
  std::vector<std::uint8_t> labels(capture::kDepthPixels, 0);
  for (int v = 200; v < 300; ++v)
    for (int u = 300; u < 340; ++u) labels[static_cast<std::size_t>(v * 640 + u)] = 1;
  r.labels = labels;
  r.skeleton.tracked = true;
  r.skeleton.position = standing_camera(0, 2500);
  r.skeleton.state.fill(JointState::Tracked);
  r.skeleton.state[index(Joint::HandLeft)] = JointState::Inferred;
  r.skeleton.state[index(Joint::FootRight)] = JointState::NotTracked;
  OverlayImage img;
  draw_overlay(f, r, nullptr, img);
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  const auto at = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d px = capture::project(cam.K, p);
    const std::size_t i =
        3 * static_cast<std::size_t>(std::lround(px.y()) * img.width + std::lround(px.x()));
    return std::array<int, 3>{img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
  };
  const auto joint = [&](Joint j) {
    return Eigen::Vector3d(r.skeleton.position.row(index(j)).transpose());
  };
  EXPECT_EQ(at(joint(Joint::Head)), (std::array<int, 3>{40, 255, 60}));      // tracked: green
  EXPECT_EQ(at(joint(Joint::HandLeft)), (std::array<int, 3>{255, 225, 0}));  // inferred: yellow
  const std::array<int, 3> foot = at(joint(Joint::FootRight));               // not drawn
  EXPECT_EQ(foot[0], foot[1]);
  EXPECT_EQ(foot[1], foot[2]);
  // The user's pixels are tinted blue; the rest is grey.
  const std::size_t user = 3 * static_cast<std::size_t>(210 * 640 + 305);
  EXPECT_GT(img.rgb[user + 2], img.rgb[user]);
  const std::size_t grey = 3 * static_cast<std::size_t>(20 * 640 + 20);
  EXPECT_EQ(img.rgb[grey], img.rgb[grey + 2]);
  // Half size, and no reallocation once sized.
  OverlayImage half;
  draw_overlay(f, r, &r.skeleton, half, 0.5);
  EXPECT_EQ(half.width, 320);
  EXPECT_EQ(half.height, 240);
  const std::uint8_t* data = half.rgb.data();
  draw_overlay(f, r, &r.skeleton, half, 0.5);
  EXPECT_EQ(half.rgb.data(), data);
  // A contact sheet of three, two columns.
  OverlayImage sheet;
  const std::vector<OverlayImage> tiles = {half, half, half};
  contact_sheet(tiles, 2, 4, sheet);
  EXPECT_EQ(sheet.width, 2 * 320 + 3 * 4);
  EXPECT_EQ(sheet.height, 2 * 240 + 3 * 4);
}

}  // namespace
}  // namespace mimic::tracking
