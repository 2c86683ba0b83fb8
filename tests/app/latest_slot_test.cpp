// The latest-value hand-off between mimicd's threads: the newest value wins, nothing is taken
// twice, what was replaced unread is counted, and buffers are never reallocated.
#include "firmware/app/latest_slot.hpp"

#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace mimic::app {
namespace {
using namespace std::chrono_literals;

struct Frame {
  std::uint64_t sequence = 0;
  std::vector<float> data;
};

TEST(LatestSlot, TheNewestWinsAndNothingIsTakenTwice) {
  LatestSlot<Frame> slot(Frame{0, std::vector<float>(64)});
  EXPECT_FALSE(slot.take(1ms));
  for (std::uint64_t i = 1; i <= 3; ++i) {
    slot.back().sequence = i;
    slot.publish();
  }
  ASSERT_TRUE(slot.take(1ms));
  EXPECT_EQ(slot.front().sequence, 3u);
  EXPECT_FALSE(slot.take(1ms));  // not again
  EXPECT_EQ(slot.dropped(), 2u);
  EXPECT_EQ(slot.published(), 3u);
}

TEST(LatestSlot, AcrossThreadsSequencesOnlyGrowAndBuffersStay) {
  LatestSlot<Frame> slot(Frame{0, std::vector<float>(1024)});
  const float* buffers[3] = {};
  std::atomic<bool> done{false};
  constexpr std::uint64_t kCount = 20000;
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kCount; ++i) {
      Frame& f = slot.back();
      f.sequence = i;
      f.data[0] = static_cast<float>(i);
      slot.publish();
    }
    done = true;
  });
  std::uint64_t last = 0, taken = 0;
  while (!done || last < kCount) {
    if (!slot.take(10ms)) continue;
    const Frame& f = slot.front();
    ASSERT_GT(f.sequence, last);
    ASSERT_EQ(f.data[0], static_cast<float>(f.sequence));  // the buffer is whole
    last = f.sequence;
    ++taken;
    const float* p = f.data.data();
    bool known = false;
    for (auto& b : buffers) {
      if (b == p) known = true;
      if (!b && !known) {
        b = p;
        known = true;
      }
    }
    ASSERT_TRUE(known) << "a fourth buffer appeared";
  }
  producer.join();
  EXPECT_EQ(last, kCount);
  EXPECT_EQ(taken + slot.dropped(), kCount);
}

TEST(LatestSlot, StopWakesAWaitingConsumer) {
  LatestSlot<int> slot(0);
  std::thread stopper([&] {
    std::this_thread::sleep_for(50ms);
    slot.stop();
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(slot.take(10s));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  stopper.join();
}

}  // namespace
}  // namespace mimic::app
