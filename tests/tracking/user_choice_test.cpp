// Whom to follow (tracking/user_choice.hpp): frame by frame over segmented people placed on the
// floor, the rules of the kiosk: the person nearest the middle of the play area, kept while they
// stay even when someone comes closer, held through an occlusion, not stolen by a passer-by, let
// go when they leave, a new id for each new user.
#include <vector>

#include <gtest/gtest.h>

#include "firmware/tracking/user_choice.hpp"

namespace mimic::tracking {
namespace {

// People standing at floor positions (mm; standing_position adds the body's half depth).
Segmentation people_at(const std::vector<Eigen::Vector2d>& xz) {
  Segmentation s;
  s.person_count = static_cast<int>(xz.size());
  for (std::size_t k = 0; k < xz.size(); ++k) {
    s.people[k].floor_position = Eigen::Vector3d(xz[k].x(), 900, xz[k].y() - 100);
    s.people[k].area_m2 = 0.6;
  }
  return s;
}

Eigen::Vector3d followed_at(const UserChoice& c, const Segmentation& s) {
  return standing_position(s.people[static_cast<std::size_t>(c.person)]);
}

UserChoiceOptions options() {
  UserChoiceOptions o;
  o.hold_frames = 20;
  o.confirm_frames = 2;
  return o;
}

TEST(UserChoice, FollowsThePersonNearestTheMiddleAfterConfirmFrames) {
  UserChoice c;
  const Segmentation s = people_at({{-700, 3000}, {100, 2200}, {600, 1200}});  // middle: 0, 2150
  choose_user(c, s, options());
  EXPECT_EQ(c.user_id, 0u);  // seen once: not yet
  choose_user(c, s, options());
  ASSERT_EQ(c.user_id, 1u);
  EXPECT_TRUE(c.new_user);
  EXPECT_NEAR(followed_at(c, s).x(), 100, 1);
  choose_user(c, s, options());
  EXPECT_FALSE(c.new_user);
  EXPECT_EQ(c.user_id, 1u);
}

TEST(UserChoice, NobodyOutsideThePlayArea) {
  UserChoice c;
  const Segmentation s = people_at({{-2000, 2000}, {0, 4800}, {0, 300}});
  for (int k = 0; k < 10; ++k) choose_user(c, s, options());
  EXPECT_EQ(c.user_id, 0u);
}

TEST(UserChoice, KeepsTheUserWhenSomeoneElseComesCloserToTheMiddle) {
  UserChoice c;
  for (int k = 0; k < 3; ++k) choose_user(c, people_at({{500, 2800}}), options());
  ASSERT_EQ(c.user_id, 1u);
  // Someone steps into the very middle; the user stays the user.
  for (int k = 0; k < 30; ++k) {
    const Segmentation s = people_at({{0, 2150}, {500 + 5.0 * k, 2800}});
    choose_user(c, s, options());
    ASSERT_EQ(c.user_id, 1u);
    EXPECT_NEAR(followed_at(c, s).x(), 500 + 5.0 * k, 1) << k;
  }
}

TEST(UserChoice, APasserByInFrontNeitherStealsNorBreaksTheTrack) {
  UserChoice c;
  for (int k = 0; k < 3; ++k) choose_user(c, people_at({{0, 2800}}), options());
  ASSERT_EQ(c.user_id, 1u);
  // A passer-by walks across 1 m in front (1.2 m/s: 40 mm a frame); while they cover the user
  // (|x| < 300) the user is not segmented at all.
  for (int k = 0; k < 60; ++k) {
    const double x = -1200 + 40.0 * k;
    const bool covered = std::abs(x) < 300;
    const Segmentation s = covered ? people_at({{x, 1800}}) : people_at({{x, 1800}, {0, 2800}});
    choose_user(c, s, options());
    ASSERT_EQ(c.user_id, 1u) << "frame " << k;
    if (covered) {
      EXPECT_EQ(c.person, -1) << "the passer-by is not the user, frame " << k;
    } else {
      ASSERT_GE(c.person, 0) << k;
      EXPECT_NEAR(followed_at(c, s).z(), 2800, 1) << k;
    }
  }
}

TEST(UserChoice, APasserByBehindNeitherStealsNorBreaksTheTrack) {
  UserChoice c;
  for (int k = 0; k < 3; ++k) choose_user(c, people_at({{0, 1800}}), options());
  ASSERT_EQ(c.user_id, 1u);
  for (int k = 0; k < 60; ++k) {
    const Segmentation s = people_at({{-1200 + 40.0 * k, 3000}, {0, 1800}});
    choose_user(c, s, options());
    ASSERT_EQ(c.user_id, 1u);
    EXPECT_NEAR(followed_at(c, s).z(), 1800, 1);
  }
}

TEST(UserChoice, HeldThroughAShortGapThenLetGo) {
  UserChoice c;
  const UserChoiceOptions o = options();
  for (int k = 0; k < 3; ++k) choose_user(c, people_at({{0, 2500}}), o);
  ASSERT_EQ(c.user_id, 1u);
  for (int k = 0; k < o.hold_frames; ++k) {
    choose_user(c, people_at({}), o);
    ASSERT_EQ(c.user_id, 1u) << "held, frame " << k;
    EXPECT_EQ(c.person, -1);
  }
  // Back where they were within the hold: the same user.
  choose_user(c, people_at({{80, 2450}}), o);
  EXPECT_EQ(c.user_id, 1u);
  EXPECT_GE(c.person, 0);
  // Gone for longer than the hold: let go; back later: a new user.
  for (int k = 0; k <= o.hold_frames; ++k) choose_user(c, people_at({}), o);
  EXPECT_EQ(c.user_id, 0u);
  for (int k = 0; k < 3; ++k) choose_user(c, people_at({{0, 2500}}), o);
  EXPECT_EQ(c.user_id, 2u);
}

TEST(UserChoice, LetGoWhenTheyWalkOutOfThePlayArea) {
  UserChoice c;
  const UserChoiceOptions o = options();
  for (int k = 0; k < 3; ++k) choose_user(c, people_at({{0, 2500}}), o);
  ASSERT_EQ(c.user_id, 1u);
  int k = 0;
  for (; k < 100 && c.user_id != 0; ++k) choose_user(c, people_at({{-40.0 * k, 2500}}), o);
  EXPECT_EQ(c.user_id, 0u);
  // Let go once past the area's edge (x_min -1 m) and the leave margin.
  EXPECT_NEAR(-40.0 * (k - 1), o.area.x_min * 1000 - o.leave_margin_mm, 45);
}

TEST(UserChoice, AFlickerIsNotAUser) {
  UserChoice c;
  UserChoiceOptions o = options();
  o.confirm_frames = 3;
  for (int k = 0; k < 10; ++k) {
    choose_user(c, k % 2 ? people_at({{0, 2500}}) : people_at({}), o);
    EXPECT_EQ(c.user_id, 0u);
  }
}

}  // namespace
}  // namespace mimic::tracking
