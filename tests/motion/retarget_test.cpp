// Retargeting (firmware/motion/retarget.hpp) on small cases worked by hand: form scaling (Eq. 5),
// per-joint movement with axis masks and scales (Eq. 6), H = M S (Eq. 7) including a handle
// mapped to several joints, mirror mode, the reference joint, the safety box, anchors, and the
// ease back to rest when the user is lost.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "firmware/motion/motion.hpp"
#include "firmware/motion/retarget.hpp"

namespace mimic::motion {
namespace {

// A standing visitor whose bone lengths give visitor_height_mm = 700 (spine) + 900 (leg) + 150.
constexpr double kHeight = 1750;
JointPositions standing() {
  JointPositions p = JointPositions::Zero();
  auto set = [&](Joint j, double x, double y) { p.row(index(j)) << x, y, 2500; };
  set(Joint::HipCenter, 0, 1000);
  set(Joint::Spine, 0, 1200);
  set(Joint::ShoulderCenter, 0, 1500);
  set(Joint::Head, 0, 1700);
  set(Joint::ShoulderLeft, 200, 1450);
  set(Joint::ElbowLeft, 250, 1200);
  set(Joint::WristLeft, 280, 1000);
  set(Joint::HandLeft, 290, 920);
  set(Joint::ShoulderRight, -200, 1450);
  set(Joint::ElbowRight, -250, 1200);
  set(Joint::WristRight, -280, 1000);
  set(Joint::HandRight, -290, 920);
  set(Joint::HipLeft, 100, 1000);
  set(Joint::KneeLeft, 100, 550);
  set(Joint::AnkleLeft, 100, 100);
  set(Joint::FootLeft, 100, 50);
  set(Joint::HipRight, -100, 1000);
  set(Joint::KneeRight, -100, 550);
  set(Joint::AnkleRight, -100, 100);
  set(Joint::FootRight, -100, 50);
  return p;
}

// Every joint valid (as the filter would say after seeing them).
SkeletonFilter all_valid() {
  SkeletonFilter f;
  for (auto& j : f.joints) j.valid = true;
  return f;
}

// A character with handles a, b, c (c a fixed anchor), rest bbox [0,0,0]..[2,4,1] (so the view
// extent w of Eq. 5 is (2, 4, 3) under the identity display rotation).
config::Character character() {
  config::Character c;
  c.name = "box";
  for (const char* n : {"a", "b", "c", "free"}) {
    config::HandleRegion h;
    h.name = n;
    c.handles.push_back(h);
  }
  c.handles[2].anchor = true;
  return c;
}
Targets rest_centroids() {
  Targets t(4, 3);
  t << 0.5, 3, 0.5,  //
      1.5, 3, 0.5,   //
      1, 0, 0.5,     //
      1, 2, 0.5;
  return t;
}
const Eigen::RowVector3d kMin(0, 0, 0), kMax(2, 4, 1);

config::Mapping map(const std::string& handle, std::vector<Joint> joints, std::string axes = "xyz",
                    Eigen::Vector3d scale = Eigen::Vector3d::Ones()) {
  config::Mapping m;
  m.handle = handle;
  m.joints = std::move(joints);
  m.axes = {axes.find('x') != std::string::npos, axes.find('y') != std::string::npos,
            axes.find('z') != std::string::npos};
  m.scale = scale;
  return m;
}

config::Preset preset(std::vector<config::Mapping> maps, bool mirror = false) {
  config::Preset p;
  p.mirror = mirror;
  p.reference.reset();  // raw movement, as the paper
  p.box_margin = 10;    // out of the way unless a test wants it
  p.mappings = std::move(maps);
  return p;
}

// Steps once at `from` and once at `to` (all joints valid, a user present): returns the offset
// of every solver handle (targets - rest).
Targets move(const config::Character& c, const config::Preset& p, const JointPositions& from,
             const JointPositions& to, RetargetSetup* setup_out = nullptr) {
  const RetargetSetup setup = retarget_precompute(c, p, rest_centroids(), kMin, kMax);
  RetargetState st = make_retarget_state(setup);
  const SkeletonFilter f = all_valid();
  retarget_step(setup, st, from, f, true, 0);
  EXPECT_NEAR(st.visitor_height, kHeight, 1e-9);
  EXPECT_TRUE(st.targets.isApprox(setup.rest));  // the first frame only sets the reference
  retarget_step(setup, st, to, f, true, 1.0 / 30);
  if (setup_out) *setup_out = setup;
  return st.targets - setup.rest;
}

JointPositions moved(Joint j, Eigen::RowVector3d d, JointPositions p = standing()) {
  p.row(index(j)) += d;
  return p;
}

const Eigen::RowVector3d kD(10, 20, 30);  // a hand move, mm (camera axes)

TEST(Retarget, FormScalingAndTheFacingView) {
  // Not mirrored: P = diag(-1, 1, -1). H = R^T diag(w) P d / u with w = (2, 4, 3), u = 1750:
  //   P d = (-10, 20, -30);  w .* P d = (-20, 80, -90);  / 1750
  RetargetSetup setup;
  const Targets off = move(character(), preset({map("a", {Joint::HandLeft})}), standing(),
                           moved(Joint::HandLeft, kD), &setup);
  EXPECT_TRUE(setup.view_extent.isApprox(Eigen::Vector3d(2, 4, 3)));
  ASSERT_EQ(setup.handles, (std::vector<int>{0, 2}));  // a (mapped) and c (anchor); b, free: free
  EXPECT_TRUE(off.row(0).isApprox(Eigen::RowVector3d(-20, 80, -90) / kHeight)) << off;
  EXPECT_TRUE(off.row(1).isZero()) << "the anchor holds still";
}

TEST(Retarget, AxisMasksAndScales) {
  // Mask "y": only the y movement counts.
  Targets off = move(character(), preset({map("a", {Joint::HandLeft}, "y")}), standing(),
                     moved(Joint::HandLeft, kD));
  EXPECT_TRUE(off.row(0).isApprox(Eigen::RowVector3d(0, 80, 0) / kHeight)) << off;
  // Scale (2, 1, 0.5) on all axes: d .* s = (20, 20, 15); P -> (-20, 20, -15); w .* -> (-40, 80,
  // -45)
  off = move(character(), preset({map("a", {Joint::HandLeft}, "xyz", {2, 1, 0.5})}), standing(),
             moved(Joint::HandLeft, kD));
  EXPECT_TRUE(off.row(0).isApprox(Eigen::RowVector3d(-40, 80, -45) / kHeight)) << off;
  // Mask "xz" with a negative scale: (-10, 0, -30) -> P (10, 0, 30) -> w (20, 0, 90)
  off = move(character(), preset({map("a", {Joint::HandLeft}, "xz", {-1, -1, -1})}), standing(),
             moved(Joint::HandLeft, kD));
  EXPECT_TRUE(off.row(0).isApprox(Eigen::RowVector3d(20, 0, 90) / kHeight)) << off;
}

TEST(Retarget, GainAndVisitorSizeScaleTheMove) {
  config::Preset p = preset({map("a", {Joint::HandLeft})});
  p.gain = 2;
  Targets off = move(character(), p, standing(), moved(Joint::HandLeft, kD));
  EXPECT_TRUE(off.row(0).isApprox(2 * Eigen::RowVector3d(-20, 80, -90) / kHeight)) << off;
}

TEST(Retarget, MirrorSwapsSidesAndKeepsSidewaysScreenDirection) {
  // Mirrored: the preset's HandLeft is driven by the visitor's HandRight, P = diag(1, 1, -1):
  //   P d = (10, 20, -30) -> w .* = (20, 80, -90)
  const auto p = preset({map("a", {Joint::HandLeft})}, true);
  Targets off = move(character(), p, standing(), moved(Joint::HandRight, kD));
  EXPECT_TRUE(off.row(0).isApprox(Eigen::RowVector3d(20, 80, -90) / kHeight)) << off;
  off = move(character(), p, standing(), moved(Joint::HandLeft, kD));
  EXPECT_TRUE(off.row(0).isZero()) << "the visitor's own left hand drives the other side";
}

TEST(Retarget, AHandleMappedToSeveralJointsMovesByTheirMean) {
  // M's row holds 1/n for each of the n joints: the handle moves by the mean movement.
  const auto p = preset({map("a", {Joint::HandLeft, Joint::HandRight})});
  const Eigen::RowVector3d one = Eigen::RowVector3d(-20, 80, -90) / kHeight;  // HandLeft alone
  Targets off = move(character(), p, standing(), moved(Joint::HandLeft, kD));
  EXPECT_TRUE(off.row(0).isApprox(0.5 * one)) << off;
  off = move(character(), p, standing(), moved(Joint::HandRight, kD, moved(Joint::HandLeft, kD)));
  EXPECT_TRUE(off.row(0).isApprox(one)) << "both move alike: as one";
  off = move(character(), p, standing(), moved(Joint::HandRight, -kD, moved(Joint::HandLeft, kD)));
  EXPECT_LT(off.row(0).norm(), 1e-12) << "opposite moves cancel";
}

TEST(Retarget, AJointNotSeenContributesNothingButKeepsItsWeight) {
  const config::Character c = character();
  const auto p = preset({map("a", {Joint::HandLeft, Joint::HandRight})});
  const RetargetSetup setup = retarget_precompute(c, p, rest_centroids(), kMin, kMax);
  RetargetState st = make_retarget_state(setup);
  SkeletonFilter f = all_valid();
  f.joints[static_cast<std::size_t>(index(Joint::HandRight))].valid = false;
  retarget_step(setup, st, standing(), f, true, 0);
  retarget_step(setup, st, moved(Joint::HandRight, kD, moved(Joint::HandLeft, kD)), f, true, 0.03);
  EXPECT_TRUE(
      (st.targets - setup.rest).row(0).isApprox(0.5 * Eigen::RowVector3d(-20, 80, -90) / kHeight));
}

TEST(Retarget, ReferenceJointCancelsWalkingAbout) {
  config::Preset p = preset({map("a", {Joint::HandLeft})});
  p.reference = Joint::HipCenter;
  JointPositions walked = standing();
  walked.rowwise() += Eigen::RowVector3d(300, 0, -400);
  Targets off = move(character(), p, standing(), walked);
  EXPECT_LT(off.row(0).norm(), 1e-12) << off;
  off = move(character(), p, standing(), moved(Joint::HandLeft, kD, walked));
  EXPECT_TRUE(off.row(0).isApprox(Eigen::RowVector3d(-20, 80, -90) / kHeight)) << off;
  p.reference.reset();  // raw camera movement: walking moves the handle
  off = move(character(), p, standing(), walked);
  EXPECT_TRUE(off.row(0).isApprox(Eigen::RowVector3d(-600, 0, 1200) / kHeight)) << off;
}

TEST(Retarget, DisplayRotationCarriesViewMovesIntoTheModel) {
  // A model shown turned: its -x axis points at the viewer (view z = -model x), view x = model z.
  config::Character c = character();
  c.display.rotation << 0, 0, 1,  //
      0, 1, 0,                    //
      -1, 0, 0;
  RetargetSetup setup;
  const Targets off = move(c, preset({map("a", {Joint::HandLeft})}), standing(),
                           moved(Joint::HandLeft, kD), &setup);
  // View extent of the bbox [0,2]x[0,4]x[0,1]: view x spans model z (1), y spans 4; z = 2.5.
  EXPECT_TRUE(setup.view_extent.isApprox(Eigen::Vector3d(1, 4, 2.5)));
  // view move = w .* P d = (-10, 80, -75); model = R^T view = (75, 80, -10)
  EXPECT_TRUE(off.row(0).isApprox(Eigen::RowVector3d(75, 80, -10) / kHeight)) << off;
}

TEST(Retarget, SafetyBoxClampsTargetsAndLosesNothing) {
  config::Preset p = preset({map("a", {Joint::HandLeft})});
  p.box_margin = 0.1;  // box: [0,0,0]..[2,4,1] grown by 0.1 * |(2,4,1)| = 0.458
  const config::Character c = character();
  const RetargetSetup setup = retarget_precompute(c, p, rest_centroids(), kMin, kMax);
  const double margin = 0.1 * std::sqrt(21.0);
  EXPECT_TRUE(setup.box_max.isApprox((Eigen::RowVector3d(2, 4, 1).array() + margin).matrix()));
  RetargetState st = make_retarget_state(setup);
  const SkeletonFilter f = all_valid();
  JointPositions j = standing();
  retarget_step(setup, st, j, f, true, 0);
  // Raise the hand 100 mm a frame for 30 frames: y would reach 3 + 30 * 100 * 4 / 1750 = 9.9
  for (int i = 0; i < 30; ++i) {
    j(index(Joint::HandLeft), 1) += 100;
    retarget_step(setup, st, j, f, true, 1.0 / 30);
    EXPECT_LE(st.targets(0, 1), setup.box_max(1) + 1e-12);
  }
  EXPECT_DOUBLE_EQ(st.targets(0, 1), setup.box_max(1));
  EXPECT_NEAR(st.offset(0, 1), 30 * 100 * 4 / kHeight, 1e-9) << "the offset is not clamped";
  for (int i = 0; i < 30; ++i) {  // and back down: exactly where it started
    j(index(Joint::HandLeft), 1) -= 100;
    retarget_step(setup, st, j, f, true, 1.0 / 30);
  }
  EXPECT_TRUE(st.targets.isApprox(setup.rest)) << st.targets;
}

TEST(Retarget, LostUserEasesBackToRestInAboutASecond) {
  const config::Character c = character();
  config::Preset p = preset({map("a", {Joint::HandLeft}), map("b", {Joint::HandRight})});
  p.rest_seconds = 1.0;
  const RetargetSetup setup = retarget_precompute(c, p, rest_centroids(), kMin, kMax);
  RetargetState st = make_retarget_state(setup);
  const SkeletonFilter f = all_valid();
  retarget_step(setup, st, standing(), f, true, 0);
  retarget_step(setup, st, moved(Joint::HandRight, 10 * kD, moved(Joint::HandLeft, 10 * kD)), f,
                true, 1.0 / 30);
  const Targets away = st.targets - setup.rest;
  ASSERT_GT(away.row(0).norm(), 0.5);
  // Lost at 30 Hz: half-way after 0.5 s (smoothstep), at rest from 1 s on; smooth on the way.
  double previous = away.norm();
  for (int frame = 1; frame <= 36; ++frame) {
    retarget_step(setup, st, standing(), f, false, 1.0 / 30);
    const double left = (st.targets - setup.rest).norm();
    EXPECT_LE(left, previous + 1e-12);
    EXPECT_LT(previous - left, 0.06 * away.norm()) << "no jump at frame " << frame;
    previous = left;
    if (frame == 15) {
      EXPECT_NEAR(left, 0.5 * away.norm(), 1e-9);
    }
    if (frame >= 30) {
      EXPECT_LT(left, 1e-9);
    }
  }
  // A user again: movement counts from where they now are, not from before.
  retarget_step(setup, st, moved(Joint::HandLeft, kD), f, true, 1.0 / 30);
  EXPECT_TRUE(st.targets.isApprox(setup.rest));
}

TEST(Motion, PipelineFiltersMapsAndReturnsToRest) {
  // The whole frame path of motion.hpp with a real filter: a tracked hand raised, then nobody.
  const config::Character c = character();
  config::Preset p = preset({map("a", {Joint::HandLeft}, "y")});
  p.filter.jitter_radius = 0;
  Motion m = make_motion(c, p, rest_centroids(), kMin, kMax);
  Skeleton s;
  s.tracked = true;
  s.position = standing();
  s.state.fill(JointState::Tracked);
  double t = 0;
  for (int i = 0; i < 10; ++i, t += 1.0 / 30) motion_step(m, s, t);
  s.position(index(Joint::HandLeft), 1) += 175;  // 175 mm up: y moves 175 * 4 / 1750 = 0.4
  for (int i = 0; i < 60; ++i, t += 1.0 / 30) motion_step(m, s, t);
  EXPECT_NEAR(m.state.targets(0, 1) - 3, 0.4, 0.01) << "the filter settles on the raised hand";
  EXPECT_NEAR(m.state.targets(0, 0), 0.5, 1e-9) << "masked to y";
  Skeleton nobody;
  for (int i = 0; i < 31; ++i, t += 1.0 / 30) motion_step(m, nobody, t);
  EXPECT_TRUE(m.state.targets.isApprox(m.setup.rest)) << m.state.targets;
}

}  // namespace
}  // namespace mimic::motion
