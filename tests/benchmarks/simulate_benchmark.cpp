// The Kinect v1 simulator, one frame (pose, skin man.off, two z-buffers, sensor model), one core
// (issue 3 target: >= 30 frames a second, i.e. <= 33 ms a frame, Release). Also the whole
// `mimic simulate` path per frame: rendering plus writing the fakenect dump files.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>

#include "firmware/geometry/mesh_io.hpp"
#include "firmware/simulate/kinect_simulator.hpp"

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

}  // namespace
