// The skeleton fit's frame on one core (issue 11 budget, Release: frame_ms_median <= 5,
// frame_ms_p99 <= 10, an empty room <= 1 ms): Tracker::track on a simulated visitor (Boxing_Toes,
// held out from training, in a cluttered room) with the default detector, and on an empty room;
// each reports the median and 99th percentile of its frames as counters (milliseconds).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include "firmware/capture/sensor_model.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "firmware/simulate/kinect_simulator.hpp"
#include "firmware/tracking/tracker.hpp"
#include "tests/tracking/synthetic_scene.hpp"

namespace {
namespace fs = std::filesystem;
using namespace mimic;

// 150 frames of a visitor boxing 2.6 m from a sensor 1.2 m high, made once.
const std::vector<capture::DepthFrame>& visitor_frames() {
  static const std::vector<capture::DepthFrame> frames = [] {
    const geometry::TriMesh body =
        geometry::read_off(fs::path(MIMIC_SAMPLES_DIR) / "meshes/man.off");
    const auto clip = simulate::read_bvh("/usr/share/assimp/models/BVH/Boxing_Toes.bvh");
    simulate::SceneOptions o;
    o.clutter = true;
    o.distance_m = 2.6;
    o.camera_height_m = 1.2;
    o.tilt_deg = -6;
    o.seed = 11;
    simulate::KinectSimulator sim(clip, body, o);
    std::vector<capture::DepthFrame> out;
    simulate::SimulatedFrame f;
    for (int k = 0; k < 150; ++k) {
      sim.render(60 + 2 * k, f);
      capture::DepthFrame d;
      d.raw = f.raw;
      d.mm.resize(d.raw.size());
      capture::disparity_to_mm(d.raw, d.mm);
      d.gravity = capture::gravity_from_accel(sim.accel());
      d.sequence = static_cast<std::uint64_t>(k);
      d.timestamp_us = d.sequence * 33333;
      out.push_back(std::move(d));
    }
    return out;
  }();
  return frames;
}

void report(benchmark::State& state, std::vector<double>& ms) {
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double q) {
    return ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1))];
  };
  state.counters["frame_ms_median"] = at(0.5);
  state.counters["frame_ms_p99"] = at(0.99);
  state.counters["frame_ms_max"] = ms.back();
}

void BM_TrackVisitor(benchmark::State& state) {
  const auto& frames = visitor_frames();
  tracking::Tracker tracker;
  for (const auto& f : frames) tracker.track(f);  // warm: the user followed, lengths held
  std::vector<double> ms;
  std::size_t k = 0;
  int tracked = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto& r = tracker.track(frames[k++ % frames.size()]);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    tracked += r.skeleton.tracked;
    benchmark::DoNotOptimize(r.skeleton.position.data());
  }
  report(state, ms);
  state.counters["tracked_fraction"] =
      static_cast<double>(tracked) / static_cast<double>(ms.size());
  state.SetLabel("Boxing_Toes, 2.6 m, clutter");
}
BENCHMARK(BM_TrackVisitor)->Unit(benchmark::kMillisecond)->Iterations(600);

void BM_TrackEmptyRoom(benchmark::State& state) {
  tracking::test::Camera cam;
  tracking::test::Room room;
  room.add_floor();
  room.add_wall(4200);
  room.boxes.push_back({{700, 0, 2800}, {1200, 500, 3300}});
  room.boxes.push_back({{-1300, 400, 3000}, {-800, 450, 3450}});
  const capture::DepthFrame f = tracking::test::frame_of(cam, room, 0);
  tracking::Tracker tracker;
  for (int k = 0; k < 30; ++k) tracker.track(f);
  std::vector<double> ms;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto& r = tracker.track(f);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(r.people);
  }
  report(state, ms);
  state.SetLabel("floor, wall, two boxes");
}
BENCHMARK(BM_TrackEmptyRoom)->Unit(benchmark::kMillisecond)->Iterations(600);

}  // namespace
