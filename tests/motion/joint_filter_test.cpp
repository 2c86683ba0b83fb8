// The joint filter (firmware/motion/joint_filter.hpp) against sequences computed by hand: Eq. 4
// with given beta and gamma, the SDK's jitter-radius and maximum-deviation clamps, and a joint the
// tracker loses (it holds, then eases back when seen again).
#include <gtest/gtest.h>

#include "firmware/motion/joint_filter.hpp"

namespace mimic::motion {
namespace {

config::FilterParams plain(double beta, double gamma) {
  config::FilterParams p;
  p.beta = beta;
  p.gamma = gamma;
  p.prediction = 0;
  p.jitter_radius = 0;
  p.max_deviation = 0;
  return p;
}

// Runs x-only samples through one joint's smoother; returns the x of each output.
std::vector<double> run(const std::vector<double>& xs, const config::FilterParams& p) {
  DoubleExponential s;
  std::vector<double> out;
  for (double x : xs) {
    const Eigen::Vector3d o = double_exponential_step(s, Eigen::Vector3d(x, 0, 0), p);
    EXPECT_EQ(o.y(), 0.0);
    EXPECT_EQ(o.z(), 0.0);
    out.push_back(o.x());
  }
  return out;
}

void expect_near_all(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-9) << "t = " << i;
}

TEST(JointFilter, Eq4WithBetaAndGammaOneHalf) {
  // t0: out = p0 = 0;   t1: s = 10, b = 10
  // t2: s = .5*20 + .5*(10 + 10) = 20;      b = .5*(20 - 10) + .5*10 = 10
  // t3: s = .5*40 + .5*(20 + 10) = 35;      b = .5*(35 - 20) + .5*10 = 12.5
  // t4: s = .5*40 + .5*(35 + 12.5) = 43.75; b = .5*(43.75 - 35) + .5*12.5 = 10.625
  // t5: s = .5*40 + .5*(43.75 + 10.625) = 47.1875
  expect_near_all(run({0, 10, 20, 40, 40, 40}, plain(0.5, 0.5)), {0, 10, 20, 35, 43.75, 47.1875});
}

TEST(JointFilter, Eq4WithOtherBetaGammaAndPrediction) {
  // beta 0.3, gamma 0.7: t1: s = 100, b = 100
  // t2: s = .3*100 + .7*(100 + 100) = 170;     b = .7*(170 - 100) + .3*100 = 79
  // t3: s = .3*100 + .7*(170 + 79) = 204.3;    b = .7*(204.3 - 170) + .3*79 = 47.71
  auto p = plain(0.3, 0.7);
  expect_near_all(run({0, 100, 100, 100}, p), {0, 100, 170, 204.3});
  p.prediction = 1;  // out = s + b
  expect_near_all(run({0, 100, 100, 100}, p), {0, 200, 249, 252.01});
}

TEST(JointFilter, BetaOneGammaZeroPassesTheInputThrough) {
  expect_near_all(run({5, -3, 8, 8, 100}, plain(1, 0)), {5, -3, 8, 8, 100});
}

TEST(JointFilter, JitterRadiusDampsSmallMovesOnly) {
  auto p = plain(1, 0);  // no smoothing: what comes out is the clamped input
  p.jitter_radius = 30;
  // t2: |10 - 0| < 30: pulled to 0 + 10 * (10 / 30) = 3.333...
  // t3: |100 - 3.33| > 30: passes unchanged
  // t4: |110 - 100| = 10: 100 + 10 * 10/30
  expect_near_all(run({0, 0, 10, 100, 110}, p), {0, 0, 10.0 / 3, 100, 100 + 10.0 / 3});
}

TEST(JointFilter, MaxDeviationKeepsTheOutputNearTheInput) {
  auto p = plain(0.1, 0);
  p.max_deviation = 20;
  // t2: s = .1*100 + .9*0 = 10, 90 from the raw 100: clamped to 100 - 20 = 80
  // t3: s = .1*100 + .9*10 = 19 (the level keeps its own memory), clamped to 80 again
  expect_near_all(run({0, 0, 100, 100}, p), {0, 0, 80, 80});
  p.max_deviation = 0;  // off
  expect_near_all(run({0, 0, 100, 100}, p), {0, 0, 10, 19});
}

TEST(JointFilter, ShippedDefaultsSmoothANoisyStillJoint) {
  // A still joint with +-5 mm jitter: the output moves far less than the input.
  const config::FilterParams p;  // the defaults presets start from
  DoubleExponential s;
  double in_range = 0, out_range = 0, first = 0;
  for (int t = 0; t < 60; ++t) {
    const double x = (t % 2 ? 5.0 : -5.0);
    const double o = double_exponential_step(s, Eigen::Vector3d(x, 0, 0), p).x();
    if (t == 10) first = o;
    if (t >= 10) {
      in_range = std::max(in_range, std::abs(x));
      out_range = std::max(out_range, std::abs(o - first));
    }
  }
  EXPECT_LT(out_range, 0.3 * 2 * in_range);
}

// ---- whole skeletons: lost joints hold, then ease back --------------------------------

Skeleton skeleton_at(double hand_x) {
  Skeleton s;
  s.tracked = true;
  for (int k = 0; k < kJointCount; ++k) {
    s.position.row(k) = Eigen::RowVector3d(10.0 * k, 100.0 * k, 2000);
    s.state[static_cast<std::size_t>(k)] = JointState::Tracked;
  }
  s.position(index(Joint::HandLeft), 0) = hand_x;
  return s;
}

TEST(SkeletonFilter, UntrackedJointHoldsThenEasesBack) {
  auto p = plain(1, 0);  // the filtered position is the raw one: what we see is the hold/ease
  p.reacquire_seconds = 0.3;
  SkeletonFilter f = make_skeleton_filter(p);
  JointPositions out;
  const int hand = index(Joint::HandLeft);
  const double dt = 0.05;
  double t = 0;
  for (double x : {0.0, 10.0, 20.0}) {
    filter_skeleton(f, skeleton_at(x), t, out);
    t += dt;
  }
  EXPECT_DOUBLE_EQ(out(hand, 0), 20);
  // Lost for a while, the tracker's guesses wander off: the output holds at 20.
  for (double x : {500.0, -300.0, 900.0}) {
    Skeleton s = skeleton_at(x);
    s.state[static_cast<std::size_t>(hand)] = JointState::NotTracked;
    filter_skeleton(f, s, t, out);
    t += dt;
    EXPECT_DOUBLE_EQ(out(hand, 0), 20);
    EXPECT_TRUE(f.joints[static_cast<std::size_t>(hand)].lost);
    EXPECT_DOUBLE_EQ(out(index(Joint::Head), 1), 300);  // the others go on
  }
  // Seen again at 220: it starts where it was held and reaches 220 after 0.3 s (smoothstep).
  const std::vector<double> expected_a = {
      0, 0.07407407407407407, 0.25925925925925924, 0.5, 0.7407407407407407, 0.9259259259259259, 1,
      1};
  for (double a : expected_a) {
    filter_skeleton(f, skeleton_at(220), t, out);
    t += dt;
    EXPECT_NEAR(out(hand, 0), 20 + a * 200, 1e-9);
  }
  EXPECT_FALSE(f.joints[static_cast<std::size_t>(hand)].lost);
}

TEST(SkeletonFilter, InferredCountsAsTrackedAndNoUserLeavesTheFilterAlone) {
  SkeletonFilter f = make_skeleton_filter(plain(1, 0));
  JointPositions out;
  const int hand = index(Joint::HandLeft);
  filter_skeleton(f, skeleton_at(0), 0, out);
  Skeleton s = skeleton_at(50);
  s.state[static_cast<std::size_t>(hand)] = JointState::Inferred;
  filter_skeleton(f, s, 0.033, out);
  EXPECT_DOUBLE_EQ(out(hand, 0), 50);
  Skeleton nobody = skeleton_at(999);
  nobody.tracked = false;
  filter_skeleton(f, nobody, 0.066, out);
  EXPECT_DOUBLE_EQ(out(hand, 0), 50);
  EXPECT_EQ(f.joints[static_cast<std::size_t>(hand)].smoother.count, 2);
}

TEST(SkeletonFilter, JointsNeverSeenAreInvalidAndZero) {
  SkeletonFilter f = make_skeleton_filter(config::FilterParams{});
  Skeleton s = skeleton_at(0);
  s.state[static_cast<std::size_t>(index(Joint::FootRight))] = JointState::NotTracked;
  JointPositions out;
  filter_skeleton(f, s, 0, out);
  EXPECT_FALSE(f.joints[static_cast<std::size_t>(index(Joint::FootRight))].valid);
  EXPECT_TRUE(out.row(index(Joint::FootRight)).isZero());
  EXPECT_TRUE(f.joints[static_cast<std::size_t>(index(Joint::FootLeft))].valid);
  reset(f);
  EXPECT_FALSE(f.joints[static_cast<std::size_t>(index(Joint::FootLeft))].valid);
}

}  // namespace
}  // namespace mimic::motion
