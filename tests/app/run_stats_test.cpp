// mimicd's figures about itself: sample medians and percentiles over a fixed ring, CPU time by
// thread kind, resident memory.
#include "firmware/app/run_stats.hpp"

#include <pthread.h>

#include <time.h>

#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace mimic::app {
namespace {

TEST(RunStats, MedianAndPercentiles) {
  Samples s;
  EXPECT_EQ(s.median(), 0.0);
  for (int i = 1; i <= 101; ++i) s.add(i);
  EXPECT_EQ(s.count(), 101u);
  EXPECT_EQ(s.median(), 51.0);
  EXPECT_EQ(s.percentile(0.95), 96.0);
  EXPECT_EQ(s.percentile(0.0), 1.0);
  EXPECT_EQ(s.percentile(1.0), 101.0);
}

TEST(RunStats, TheRingKeepsTheLatest) {
  Samples s;
  for (int i = 0; i < 10000; ++i) s.add(i < 5000 ? 1000.0 : 1.0);
  EXPECT_EQ(s.count(), 10000u);
  EXPECT_EQ(s.median(), 1.0);  // the last 4096 are all 1
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// Burns `ms` of this thread's own CPU time (however busy the machine is).
void burn(int ms) {
  const double end = thread_cpu_seconds() + ms / 1000.0;
  volatile double x = 0;
  while (thread_cpu_seconds() < end) x = x + 1.0;
}

TEST(RunStats, CpuTimesCountThreadsByName) {
  const CpuTimes before = process_cpu_times();
  std::thread worker([] {
    pthread_setname_np(pthread_self(), "llvmpipe-7");
    burn(300);
    // Still alive when measured: a thread's own count goes with it.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  });
  burn(200);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  const CpuTimes during = process_cpu_times();
  worker.join();
  EXPECT_GE(during.llvmpipe - before.llvmpipe, 0.2);  // 0.3 s burnt, counted in 10 ms ticks
  EXPECT_GT(during.total - before.total, during.llvmpipe - before.llvmpipe);
}

TEST(RunStats, ResidentMemory) {
  const Memory before = process_memory();
  EXPECT_GT(before.rss, 1u << 20);
  std::vector<char> big(64u << 20, 1);  // touched: resident
  const Memory after = process_memory();
  EXPECT_GT(after.rss, before.rss + (48u << 20));
  EXPECT_GE(after.peak, after.rss);
}

}  // namespace
}  // namespace mimic::app
