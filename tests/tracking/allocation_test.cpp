// Tracker::track allocates nothing in steady state: this binary replaces the global operator new
// and counts the allocations made by a few dozen frames of a person moving in front of the
// sensor (and of an empty room, and of someone leaving), after a warm-up.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "firmware/tracking/overlay.hpp"
#include "firmware/tracking/tracker.hpp"
#include "tests/tracking/synthetic_scene.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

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

  const long before = g_allocations.load();
  ASSERT_GT(before, 0) << "the counting operator new is not in use";
  int tracked = 0;
  for (int round = 0; round < 4; ++round)
    for (const auto& f : frames) {
      const TrackResult& r = tracker.track(f);
      tracked += r.skeleton.tracked;
      draw_overlay(f, r, &r.skeleton, overlay);
    }
  for (int k = 0; k < 10; ++k) tracker.track(nobody);
  const long during = g_allocations.load() - before;
  EXPECT_EQ(tracked, 48);
  EXPECT_EQ(during, 0) << "heap allocations in 58 frames of steady state";
}

}  // namespace
}  // namespace mimic::tracking
