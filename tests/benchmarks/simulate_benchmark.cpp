// The Kinect v1 simulator, one frame (pose, skin man.off, two z-buffers, sensor model), one core
// (issue 3 target: >= 30 frames a second, i.e. <= 33 ms a frame, Release). Also the whole
// `mimic simulate` path per frame: rendering plus writing the fakenect dump files; scenes of one
// to three people (each drawn in both views); the per-pixel labels for training (asked for or
// not); and the whole held-out set of the split (what CI makes at test time).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>

#include <fmt/format.h>

#include "firmware/geometry/mesh_io.hpp"
#include "firmware/simulate/kinect_simulator.hpp"
#include "firmware/simulate/split.hpp"

namespace {
namespace fs = std::filesystem;

const mimic::geometry::TriMesh& man() {
  static const mimic::geometry::TriMesh mesh =
      mimic::geometry::read_off(fs::path(MIMIC_SAMPLES_DIR) / "meshes/man.off");
  return mesh;
}

void BM_SimulateFrame(benchmark::State& state) {
  const auto clip = mimic::simulate::read_bvh("/usr/share/assimp/models/BVH/01_01.bvh");
  mimic::simulate::SceneOptions o;
  o.clutter = state.range(0) != 0;
  mimic::simulate::KinectSimulator sim(clip, man(), o);
  mimic::simulate::SimulatedFrame f;
  int k = 0;
  for (auto _ : state) {
    sim.render(k++ % sim.frame_count(), f);
    benchmark::DoNotOptimize(f.raw.data());
  }
  state.SetLabel(o.clutter ? "clutter" : "empty room");
}
BENCHMARK(BM_SimulateFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_SimulateAndWriteDump(benchmark::State& state) {
  const auto clip = mimic::simulate::read_bvh("/usr/share/assimp/models/BVH/Boxing_Toes.bvh");
  mimic::simulate::SceneOptions o;
  o.clutter = true;
  mimic::simulate::KinectSimulator sim(clip, man(), o);
  const fs::path dir =
      fs::temp_directory_path() / ("mimic-bench-simulate-" + std::to_string(::getpid()));
  constexpr int kFrames = 30;
  for (auto _ : state) mimic::simulate::write_simulation(sim, dir, kFrames, true);
  fs::remove_all(dir);
  state.SetItemsProcessed(state.iterations() * kFrames);  // items/s = frames a second
}
BENCHMARK(BM_SimulateAndWriteDump)->Unit(benchmark::kMillisecond);

// People standing across the room, 0.7 m apart, each doing sampled poses: frame time by count.
mimic::simulate::SceneSpec people_scene(int people) {
  mimic::simulate::SceneSpec s;
  s.room.clutter = true;
  s.frames = 300;
  const auto body = std::make_shared<const mimic::geometry::TriMesh>(man());
  for (int p = 0; p < people; ++p) {
    mimic::simulate::PersonSpec person;
    person.body = body;
    person.body_options.height_mm = 1650 + 80 * p;
    person.sampler.seed = static_cast<std::uint64_t>(p + 1);
    person.path = {mimic::simulate::Waypoint{0, -0.7 * p + 0.7, 2.6 + 0.4 * p, 0}};
    s.people.push_back(person);
  }
  return s;
}

void BM_SimulateScene(benchmark::State& state) {
  mimic::simulate::KinectSimulator sim(people_scene(static_cast<int>(state.range(0))));
  mimic::simulate::SimulatedFrame f;
  mimic::simulate::FrameLabels labels;
  const bool with_labels = state.range(1) != 0;
  int k = 0;
  for (auto _ : state) {
    sim.render(k++ % sim.frame_count(), f, with_labels ? &labels : nullptr);
    benchmark::DoNotOptimize(f.raw.data());
  }
  state.SetLabel(
      fmt::format("{} people, clutter{}", state.range(0), with_labels ? ", with labels" : ""));
}
BENCHMARK(BM_SimulateScene)
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({2, 0})
    ->Args({3, 0})
    ->Args({3, 1})
    ->Unit(benchmark::kMillisecond);

// The split's held-out set, every frame rendered (not written): set-up (rigs) and frames.
void BM_HeldOutSet(benchmark::State& state) {
  const auto recordings = mimic::simulate::held_out_recordings();
  int frames = 0;
  for (auto _ : state) {
    mimic::simulate::SplitAssets assets;
    frames = 0;
    mimic::simulate::SimulatedFrame f;
    for (const auto& r : recordings) {
      mimic::simulate::KinectSimulator sim(mimic::simulate::recording_scene(r, assets));
      for (int k = 0; k < sim.frame_count(); ++k, ++frames) sim.render(k, f);
    }
    benchmark::DoNotOptimize(f.raw.data());
  }
  state.SetItemsProcessed(state.iterations() * frames);
  state.SetLabel(fmt::format("{} recordings, {} frames", recordings.size(), frames));
}
BENCHMARK(BM_HeldOutSet)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
