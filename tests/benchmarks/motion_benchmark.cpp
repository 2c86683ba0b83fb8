// The motion pipeline of one frame (issue 4 target: filter + retarget <= 0.02 ms a frame; the
// paper's Table 1 gives 0.25 ms): motion_step = the Eq. 4 filter of 20 joints and the Eq. 5-7
// mapping of every handle. `handles` handles (the shipped characters have 6), each mapped to
// one or two joints, the last two fixed anchors; a recorded-like sequence of skeletons with
// jitter and the occasional lost joint, played in a loop.
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "firmware/motion/motion.hpp"

namespace {

using namespace mimic;

std::vector<Skeleton> sequence(int frames) {
  std::mt19937 rng(3);
  std::normal_distribution<double> jitter(0, 4);
  std::vector<Skeleton> out;
  for (int f = 0; f < frames; ++f) {
    Skeleton s;
    s.tracked = true;
    s.timestamp_us = static_cast<std::uint64_t>(f) * 33333;
    const double t = f / 30.0;
    for (int k = 0; k < kJointCount; ++k) {
      s.position.row(k) << 30.0 * (k % 5) - 60, 90.0 * k, 2500;
      s.position.row(k) += Eigen::RowVector3d(80 * std::sin(t + k), 60 * std::cos(1.3 * t), 0);
      for (int c = 0; c < 3; ++c) s.position(k, c) += jitter(rng);
      s.state[static_cast<std::size_t>(k)] = JointState::Tracked;
    }
    if (f % 40 < 5)
      s.state[static_cast<std::size_t>(index(Joint::HandRight))] = JointState::NotTracked;
    out.push_back(s);
  }
  return out;
}

void BM_MotionStep(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  config::Character c;
  c.name = "bench";
  config::Preset p;
  p.mirror = true;
  for (int h = 0; h < m; ++h) {
    config::HandleRegion r;
    r.name = "h" + std::to_string(h);
    r.anchor = h >= m - 2;
    c.handles.push_back(r);
    if (r.anchor) continue;
    config::Mapping map;
    map.handle = r.name;
    map.joints = {static_cast<Joint>(3 + h % 17)};
    if (h % 3 == 2) map.joints.push_back(static_cast<Joint>(4 + (h + 5) % 16));
    map.axes = {true, h % 2 == 0, true};
    map.scale = Eigen::Vector3d(1.5, 1, 0.5);
    p.mappings.push_back(map);
  }
  motion::Targets rest = motion::Targets::Random(m, 3);
  motion::Motion motion =
      motion::make_motion(c, p, rest, Eigen::RowVector3d(-1, -1, -1), Eigen::RowVector3d(1, 1, 1));
  const std::vector<Skeleton> frames = sequence(300);
  std::size_t f = 0;
  for (auto _ : state) {
    const Skeleton& s = frames[f % frames.size()];
    const motion::Targets& targets = motion::motion_step(motion, s, static_cast<double>(f) / 30.0);
    benchmark::DoNotOptimize(targets.data());
    benchmark::ClobberMemory();
    ++f;
  }
  state.counters["handles"] = static_cast<double>(motion.setup.handles.size());
}
BENCHMARK(BM_MotionStep)->Arg(6)->Arg(16)->Unit(benchmark::kMicrosecond);

}  // namespace
