// The renderer (issue 5 targets), on the EGL surfaceless platform at 1280x720, for the 26k and
// 104k armadillos baked here:
//   BM_OffscreenFrame   wall time a frame under Mesa llvmpipe (the "GPU" is this CPU), GPU blend
//                       and CPU fallback; items_per_second is the offscreen frame rate.
//   BM_RendererCpuTime  the CPU time the renderer itself costs a frame with the GPU blend: the
//                       GL calls and the transform upload, with the drawing taken off the CPU as a
//                       real GPU takes it. It needs GALLIUM_NOOP=1 (Mesa's no-op driver wrapper:
//                       every GL call is validated as usual, nothing is rasterized); target
//                       <= 0.2 ms whatever the mesh size.
// Run: bench_render (llvmpipe figures), GALLIUM_NOOP=1 bench_render (CPU time figures).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "firmware/deform/bake.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/reduced_space.hpp"
#include "firmware/render/framing.hpp"
#include "firmware/render/renderer.hpp"
#include "platform/display/offscreen_surface.hpp"
#include "tests/benchmarks/bench_samples.hpp"

namespace {

constexpr int kWidth = 1280, kHeight = 720;

bool noop_driver() {
  const char* noop = std::getenv("GALLIUM_NOOP");
  return noop != nullptr && std::string(noop) != "0" && std::string(noop) != "false";
}

// Baked once per process and mesh (bake: about 1 s at 26k, a few at 104k).
const mimic::deform::CharacterCache& cache_of(const std::string& name) {
  static std::map<std::string, std::unique_ptr<mimic::deform::CharacterCache>> caches;
  auto& slot = caches[name];
  if (!slot) {
    const auto path =
        std::filesystem::temp_directory_path() / ("mimic-bench-render-" + name + ".mimic");
    mimic::deform::bake(mimic::bench::sample_mesh(name), {}, 0, path);
    slot =
        std::make_unique<mimic::deform::CharacterCache>(mimic::deform::CharacterCache::open(path));
  }
  return *slot;
}

// A pose: transforms near identity, a different one every frame as the solver gives them.
std::vector<std::vector<float>> poses(int transform_count) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> d(-0.03f, 0.03f);
  std::vector<std::vector<float>> out(8, mimic::deform::identity_transforms(transform_count));
  for (auto& pose : out)
    for (float& x : pose) x += d(rng);
  return out;
}

void run_frames(benchmark::State& state, mimic::render::BlendPath path) {
  const std::string name = state.range(0) ? "armadillo-fine" : "armadillo";
  const mimic::deform::CharacterCache& cache = cache_of(name);
  mimic::display::OffscreenSurface surface(kWidth, kHeight);
  mimic::render::Renderer renderer(surface, mimic::render::RendererOptions{path, 4});
  mimic::render::Look look;
  look.orientation = mimic::render::orientation_from({0, 1, 0}, {0, 0, -1});
  renderer.set_character(mimic::render::Character{cache.skin(), cache.faces()}, look);
  const auto frames = poses(cache.transform_count());
  renderer.render(frames[0]);  // the first frame uploads the character and builds the shaders
  std::size_t k = 0;
  for (auto _ : state) renderer.render(frames[k++ % frames.size()]);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["vertices"] = cache.vertex_count();
  state.counters["upload_bytes"] = static_cast<double>(renderer.last_upload_bytes());
  state.SetLabel(name + (path == mimic::render::BlendPath::gpu ? " gpu blend" : " cpu blend"));
}

void BM_OffscreenFrame(benchmark::State& state) {
  if (noop_driver()) {
    state.SkipWithError("GALLIUM_NOOP is set: frames would not be drawn");
    return;
  }
  run_frames(state, state.range(1) ? mimic::render::BlendPath::cpu : mimic::render::BlendPath::gpu);
}
BENCHMARK(BM_OffscreenFrame)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"fine", "cpu"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

void BM_RendererCpuTime(benchmark::State& state) {
  if (!noop_driver()) {
    state.SkipWithError("run with GALLIUM_NOOP=1 to take the drawing off the CPU");
    return;
  }
  run_frames(state, mimic::render::BlendPath::gpu);
}
BENCHMARK(BM_RendererCpuTime)->Arg(0)->Arg(1)->ArgName("fine")->Unit(benchmark::kMicrosecond);

}  // namespace
