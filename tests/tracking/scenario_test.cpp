// The kiosk's scenarios for whom the tracker follows, on exact depth of people made of capsules
// walking through a room (the simulator's scenarios test the fit itself): a visitor walks in from
// the side and is acquired within 5 frames of being fully in view, leaves and is let go, comes
// back under a new id; a passer-by in front of or behind the visitor neither takes their place
// nor ends their track; someone stepping nearer the middle does not take over.
#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/tracking/tracker.hpp"
#include "tests/tracking/synthetic_scene.hpp"

namespace mimic::tracking {
namespace {

struct Walker {
  double stature = 1750;
  std::function<Eigen::Vector2d(int)> at;  // floor position (x, z) at frame k; NaN: not there
  double arms = 20;                        // degrees out from the body
};

struct FrameLog {
  bool tracked = false;
  std::uint32_t user = 0;
  Eigen::Vector3d hips = Eigen::Vector3d::Zero();  // the followed skeleton's, camera mm
  int people = 0;
};

class Scenario {
 public:
  Scenario() {
    cam_.height_mm = 1100;
    cam_.tilt_deg = -6;
    TrackerOptions o;
    o.detector = JointDetector::extremities;  // whom it follows does not depend on the detector
    tracker_ = std::make_unique<Tracker>(o);
  }
  // Runs frames 0 .. n-1; returns what was followed in each.
  std::vector<FrameLog> run(const std::vector<Walker>& walkers, int n) {
    std::vector<FrameLog> log;
    for (int k = 0; k < n; ++k) {
      test::Room room;
      room.add_floor();
      room.add_wall(5200);
      room.boxes.push_back({{1300, 0, 3800}, {1800, 700, 4300}});
      for (const Walker& w : walkers) {
        const Eigen::Vector2d p = w.at(k);
        if (std::isnan(p.x())) continue;
        // Arms swing a little while walking: the body is never quite still.
        test::add_person(
            room, test::standing_joints(p.x(), p.y(), w.stature, w.arms + 8 * std::sin(k * 0.3)),
            w.stature);
      }
      const TrackResult& r =
          tracker_->track(test::frame_of(cam_, room, static_cast<std::uint64_t>(k)));
      FrameLog f;
      f.tracked = r.skeleton.tracked;
      f.user = r.user_id;
      f.hips = r.skeleton.position.row(index(Joint::HipCenter)).transpose();
      f.people = r.people;
      log.push_back(f);
    }
    return log;
  }
  // The camera-space hip centre of someone standing at floor (x, z).
  Eigen::Vector3d hips_at(const Eigen::Vector2d& p, double stature) const {
    return cam_.to_camera(Eigen::Vector3d(p.x(), 0.53 * stature, p.y()));
  }
  // Whether every joint of someone at (x, z) projects inside the image.
  bool fully_in_view(const Eigen::Vector2d& p, double stature) const {
    const test::WorldJoints J = test::standing_joints(p.x(), p.y(), stature);
    for (int j = 0; j < kJointCount; ++j) {
      const Eigen::Vector2d px = capture::project(cam_.K, cam_.to_camera(J.row(j).transpose()));
      if (px.x() < 0 || px.x() >= 640 || px.y() < 0 || px.y() >= 480) return false;
    }
    return true;
  }

 private:
  test::Camera cam_;
  std::unique_ptr<Tracker> tracker_;
};

Eigen::Vector2d nowhere() {
  return {std::nan(""), std::nan("")};
}

// From (x0, z) to (x1, z) over frames [k0, k1], standing at the ends.
std::function<Eigen::Vector2d(int)> walk(double x0, double x1, double z, int k0, int k1) {
  return [=](int k) {
    const double a = std::clamp((k - k0) / static_cast<double>(k1 - k0), 0.0, 1.0);
    return Eigen::Vector2d(x0 + a * (x1 - x0), z);
  };
}

TEST(Scenario, EnterLeaveAndReturn) {
  Scenario s;
  Walker v;
  // Walks in from the left edge to the middle (frames 0..40), stays, walks out to the right
  // (90..130), is away, comes back from the right (170..200) and stays.
  v.at = [](int k) -> Eigen::Vector2d {
    if (k <= 40) return walk(-2600, 0, 2600, 0, 40)(k);
    if (k <= 140) return walk(0, 2800, 2600, 90, 130)(k);
    if (k < 160) return nowhere();
    return walk(2800, 200, 2600, 160, 190)(k);
  };
  const std::vector<FrameLog> log = s.run({v}, 230);
  int in_view = -1, acquired = -1;
  for (int k = 0; k <= 40; ++k) {
    if (in_view < 0 && s.fully_in_view(v.at(k), v.stature)) in_view = k;
    if (acquired < 0 && log[static_cast<std::size_t>(k)].tracked) acquired = k;
  }
  ASSERT_GE(in_view, 0);
  ASSERT_GE(acquired, 0) << "never acquired while walking in";
  EXPECT_LE(acquired - in_view, 5) << "acquired " << acquired << ", fully in view at " << in_view;
  const std::uint32_t first = log[60].user;
  EXPECT_NE(first, 0u);
  for (int k = std::max(acquired, in_view); k < 90; ++k) {
    const FrameLog& f = log[static_cast<std::size_t>(k)];
    ASSERT_TRUE(f.tracked) << "lost at frame " << k;
    EXPECT_EQ(f.user, first) << "frame " << k;
    EXPECT_LT((f.hips - s.hips_at(v.at(k), v.stature)).norm(), 250) << "frame " << k;
  }
  // Gone: let go (the hold ends before the return).
  EXPECT_FALSE(log[159].tracked);
  // Back: a new id, acquired within 5 frames of being fully in view.
  int back_in_view = -1, back = -1;
  for (int k = 160; k < 230; ++k) {
    if (back_in_view < 0 && s.fully_in_view(v.at(k), v.stature)) back_in_view = k;
    if (back < 0 && log[static_cast<std::size_t>(k)].tracked) back = k;
  }
  ASSERT_GE(back, 0) << "not acquired after coming back";
  EXPECT_LE(back - back_in_view, 5);
  EXPECT_NE(log[229].user, first);
  EXPECT_NE(log[229].user, 0u);
}

TEST(Scenario, APasserByInFrontNeitherStealsNorBreaksTheTrack) {
  Scenario s;
  Walker visitor, passer;
  visitor.at = [](int) { return Eigen::Vector2d(0, 3000); };
  visitor.arms = 35;
  passer.stature = 1700;
  passer.at = [](int k) -> Eigen::Vector2d {
    if (k < 20) return nowhere();
    return walk(-2400, 2400, 1700, 20, 110)(k);  // 1.3 m in front, 1.6 m/s
  };
  const std::vector<FrameLog> log = s.run({visitor, passer}, 130);
  const std::uint32_t user = log[15].user;
  ASSERT_NE(user, 0u);
  for (int k = 15; k < 130; ++k) {
    const FrameLog& f = log[static_cast<std::size_t>(k)];
    ASSERT_EQ(f.user, user) << "frame " << k;  // neither stolen nor broken
    ASSERT_TRUE(f.tracked) << "frame " << k;
    // Held where the visitor is, never on the passer-by.
    EXPECT_LT((f.hips - s.hips_at(visitor.at(k), visitor.stature)).norm(), 300) << "frame " << k;
  }
}

TEST(Scenario, APasserByBehindNeitherStealsNorBreaksTheTrack) {
  Scenario s;
  Walker visitor, passer;
  visitor.at = [](int) { return Eigen::Vector2d(-100, 2200); };
  passer.at = [](int k) -> Eigen::Vector2d {
    if (k < 20) return nowhere();
    return walk(2400, -2400, 3600, 20, 110)(k);
  };
  const std::vector<FrameLog> log = s.run({visitor, passer}, 130);
  const std::uint32_t user = log[15].user;
  ASSERT_NE(user, 0u);
  for (int k = 15; k < 130; ++k) {
    const FrameLog& f = log[static_cast<std::size_t>(k)];
    ASSERT_EQ(f.user, user) << "frame " << k;
    EXPECT_LT((f.hips - s.hips_at(visitor.at(k), visitor.stature)).norm(), 250) << "frame " << k;
  }
}

TEST(Scenario, SomeoneSteppingIntoTheMiddleDoesNotTakeOver) {
  Scenario s;
  Walker visitor, other;
  visitor.at = [](int) { return Eigen::Vector2d(650, 2900); };
  other.at = [](int k) -> Eigen::Vector2d {
    if (k < 15) return nowhere();
    return walk(-2600, 0, 2150, 15, 55)(k);  // to the very middle of the play area
  };
  const std::vector<FrameLog> log = s.run({visitor, other}, 90);
  const std::uint32_t user = log[10].user;
  ASSERT_NE(user, 0u);
  for (int k = 10; k < 90; ++k) {
    EXPECT_EQ(log[static_cast<std::size_t>(k)].user, user) << "frame " << k;
    EXPECT_LT(
        (log[static_cast<std::size_t>(k)].hips - s.hips_at(visitor.at(k), visitor.stature)).norm(),
        250)
        << "frame " << k;
  }
  EXPECT_EQ(log[89].people, 2);
}

}  // namespace
}  // namespace mimic::tracking
