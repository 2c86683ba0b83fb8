// Tracker::track allocates nothing in steady state: this binary links the counting allocator
// (tests/support/counting_allocator.hpp) and counts the allocations made by a few dozen frames of
// a person moving in front of the sensor (and of an empty room, and of someone leaving), after a
// warm-up. Not built under the sanitizers, which own the allocator.
#include <gtest/gtest.h>

#include "firmware/tracking/overlay.hpp"
#include "firmware/tracking/tracker.hpp"
#include "tests/support/counting_allocator.hpp"
#include "tests/tracking/synthetic_scene.hpp"

namespace mimic::tracking {
namespace {

TEST(TrackerAllocation, NoneInSteadyState) {
  test::Camera cam;
  cam.height_mm = 1000;
  cam.tilt_deg = -5;
  std::vector<capture::DepthFrame> frames;
  for (int k = 0; k < 12; ++k) {  // a person swinging their arms, stepping sideways
    test::Room room;
    room.add_floor();
    room.add_wall(4500);
    room.boxes.push_back({{700, 0, 3000}, {1200, 500, 3500}});
    test::add_person(room, test::standing_joints(-100 + 15.0 * k, 2400, 1750, 10 + 8.0 * k), 1750);
    frames.push_back(test::frame_of(cam, room, static_cast<std::uint64_t>(k)));
  }
  test::Room empty;
  empty.add_floor();
  empty.add_wall(4500);
  empty.boxes.push_back({{700, 0, 3000}, {1200, 500, 3500}});
  const capture::DepthFrame nobody = test::frame_of(cam, empty, 99);

  Tracker tracker;
  OverlayImage overlay;
  // Warm-up: the first user, their first second, leaving, coming back.
  for (int round = 0; round < 3; ++round)
    for (const auto& f : frames) draw_overlay(f, tracker.track(f), nullptr, overlay);
  for (int k = 0; k < 60; ++k) tracker.track(nobody);
  for (int round = 0; round < 3; ++round)
    for (const auto& f : frames) tracker.track(f);

  {
    mimic::test::CountingAllocations counting;
    std::vector<int> v(3);
    ASSERT_GT(counting.allocations(), 0) << "the counting allocator is not in use";
  }
  mimic::test::CountingAllocations counting;
  int tracked = 0;
  for (int round = 0; round < 4; ++round)
    for (const auto& f : frames) {
      const TrackResult& r = tracker.track(f);
      tracked += r.skeleton.tracked;
      draw_overlay(f, r, &r.skeleton, overlay);
    }
  for (int k = 0; k < 10; ++k) tracker.track(nobody);
  const long during = counting.allocations();
  EXPECT_EQ(tracked, 48);
  EXPECT_EQ(during, 0) << "heap allocations in 58 frames of steady state";
}

}  // namespace
}  // namespace mimic::tracking
