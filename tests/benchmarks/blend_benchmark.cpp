// X = W R on the CPU, one core (issue 2 target: <= 1.5 ms at 104k vertices, Release).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "firmware/deform/bake.hpp"
#include "firmware/deform/blend.hpp"
#include "firmware/deform/cache.hpp"
#include "tests/benchmarks/bench_samples.hpp"

namespace {

void BM_BlendVertices(benchmark::State& state) {
  const std::string name = state.range(0) ? "armadillo-fine" : "armadillo";
  const auto path =
      std::filesystem::temp_directory_path() / ("mimic-bench-blend-" + name + ".mimic");
  mimic::deform::bake(mimic::bench::sample_mesh(name), {}, 0, path);
  const auto cache = mimic::deform::CharacterCache::open(path);
  const mimic::deform::BlendSkin skin = cache.skin();
  // Transforms near identity, as a pose gives them.
  std::vector<float> T = mimic::deform::identity_transforms(skin.transform_count);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> d(-0.1f, 0.1f);
  for (float& x : T) x += d(rng);
  std::vector<float> out(static_cast<std::size_t>(skin.vertex_count) * 3);
  for (auto _ : state) {
    mimic::deform::blend_vertices(skin, T, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["vertices"] = skin.vertex_count;
  state.counters["slots"] = skin.slots;
  state.SetLabel(name);
}
BENCHMARK(BM_BlendVertices)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
