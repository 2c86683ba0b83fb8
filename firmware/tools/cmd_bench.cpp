// `mimic bench <area> ...`: performance and quality figures of one area on this machine.
//   mimic bench deform CACHE [--solver paper|arap] [--handles N] [--frames N] [--json]
// moves N automatic handles (mesh extremities) along the scripted path of the paper's poses
// (handles.hpp) and reports load, solve and reconstruction times and, at the key poses, the
// quality against a converged full ARAP solve (cached in --reference-dir, by default CACHE.ref/;
// --skip-quality reports the times alone).
// Another area adds its own `bench <area>` subcommand in register_bench below.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "firmware/core/error.hpp"
#include "firmware/core/json.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/handles.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/deform/solver_quality.hpp"
#include "firmware/tools/cli_policy.hpp"
#include "firmware/tools/support_solver.hpp"

namespace mimic::tools {
namespace {

struct DeformBenchArgs {
  std::string cache;
  deform::SolverKind solver = deform::kDefaultSolver;
  int handles = 6;
  int frames = 120;
  int iterations = deform::SolverOptions{}.iterations;
  double handle_weight = deform::SolverOptions{}.handle_weight;
  std::string reference_dir;
  bool json = false;
  bool skip_quality = false;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(k, v.size() - 1)];
}

void run_deform_bench(const DeformBenchArgs& a) {
  if (a.frames < 8) throw error_at("--frames", "expected >= 8 (every key pose on a frame)");
  const auto start = std::chrono::steady_clock::now();
  const deform::CharacterCache cache = deform::CharacterCache::open(a.cache);
  deform::SolverOptions solver_options;
  solver_options.iterations =
      a.iterations > 0 ? a.iterations : deform::default_iterations(a.solver);
  solver_options.handle_weight = a.handle_weight;
  (void)deform::solver_sections(cache, a.solver, solver_options);  // what a kiosk does at load
  const double load_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  const geometry::TriMesh mesh = deform::cache_mesh(cache);
  const std::vector<deform::Handle> handles = deform::extremity_handles(mesh, a.handles);
  deform::ScriptedRunOptions options;
  options.frames = a.frames;
  options.solver = solver_options;
  options.reference_dir = a.reference_dir.empty() ? a.cache + ".ref" : a.reference_dir;
  options.quality = !a.skip_quality;
  const deform::ScriptedRun run = deform::run_scripted(cache, mesh, a.solver, handles, options);
  const deform::PoseQuality worst = deform::worst_pose(run.poses);

  if (a.json) {
    JsonArray poses;
    for (const auto& p : run.poses)
      poses.raw(JsonObject()
                    .string("pose", p.pose)
                    .number("arap_energy_ratio", p.arap_energy_ratio, 4)
                    .number("handle_residual", p.handle_residual, 6)
                    .number("rms_to_arap", p.rms_to_arap, 6)
                    .number("folded_fraction", p.folded_fraction, 6)
                    .integer("reference_iterations", p.reference_iterations)
                    .boolean("reference_converged", p.reference_converged)
                    .str());
    // Without quality (--skip-quality) the quality keys are null.
    auto figure = [&](double x) { return a.skip_quality ? std::nullopt : std::optional(x); };
    const std::string json =
        JsonObject()
            .string("solver", deform::solver_name(a.solver))
            .integer("vertices", cache.vertex_count())
            .integer("triangles", cache.face_count())
            .integer("transforms", cache.transform_count())
            .integer("crossed_triangles", cache.crossed_count())
            .integer("handles", a.handles)
            .integer("frames", a.frames)
            .integer("iterations", solver_options.iterations)
            .number("load_ms", load_ms, 3)
            .number("precompute_handles_ms", run.precompute_handles_ms, 3)
            .number("solve_ms_median", percentile(run.solve_ms, 0.5), 4)
            .number("solve_ms_p99", percentile(run.solve_ms, 0.99), 4)
            .number("reconstruct_ms_median", percentile(run.reconstruct_ms, 0.5), 4)
            .number("arap_energy_ratio", figure(worst.arap_energy_ratio), 4)
            .number("handle_residual", figure(worst.handle_residual), 6)
            .number("rms_to_arap", figure(worst.rms_to_arap), 6)
            .number("folded_fraction", figure(worst.folded_fraction), 6)
            .raw("poses", poses.str())
            .str();
    std::printf("%s\n", json.c_str());
    return;
  }
  std::printf("%s: solver %s, %d vertices, %d triangles, %d transforms, %d crossed triangles\n",
              a.cache.c_str(), std::string(deform::solver_name(a.solver)).c_str(),
              cache.vertex_count(), cache.face_count(), cache.transform_count(),
              cache.crossed_count());
  std::printf("load %.2f ms, precompute_handles (%d handles) %.2f ms\n", load_ms, a.handles,
              run.precompute_handles_ms);
  std::printf("solve (%d iterations) median %.4f ms, p99 %.4f ms; X = W R median %.4f ms\n",
              solver_options.iterations, percentile(run.solve_ms, 0.5),
              percentile(run.solve_ms, 0.99), percentile(run.reconstruct_ms, 0.5));
  if (a.skip_quality) return;
  std::printf("%-10s %12s %12s %12s %12s\n", "pose", "E/E_arap", "residual", "rms_to_arap",
              "folded");
  for (const auto& p : run.poses) {
    std::printf("%-10s %12.4f %12.6f %12.6f %12.6f\n", p.pose.c_str(), p.arap_energy_ratio,
                p.handle_residual, p.rms_to_arap, p.folded_fraction);
  }
  std::printf("%-10s %12.4f %12.6f %12.6f %12.6f\n", "worst", worst.arap_energy_ratio,
              worst.handle_residual, worst.rms_to_arap, worst.folded_fraction);
}

void register_bench_deform(CLI::App& bench) {
  auto args = std::make_shared<DeformBenchArgs>();
  CLI::App* cmd = bench.add_subcommand("deform", "Reduced solvers on the scripted poses");
  cmd->add_option("cache", args->cache, "Character cache from `mimic bake`")->required();
  cmd->add_option("--solver", args->solver, "paper or arap (default)")
      ->transform(CLI::CheckedTransformer(solver_kind_names()));
  cmd->add_option("--handles", args->handles, "Number of automatic handles")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--frames", args->frames, "Frames along the scripted path")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--iterations", args->iterations,
                  "Solver iterations a frame (default: the solver's, paper 8, arap 16)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--handle-weight", args->handle_weight, "Handle weight w (bbox-relative)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--reference-dir", args->reference_dir,
                  "Where converged ARAP references are cached (default CACHE.ref)");
  cmd->add_flag("--json", args->json, "One JSON object on stdout");
  cmd->add_flag("--skip-quality", args->skip_quality,
                "Times only: no converged ARAP references (minutes on a large mesh)");
  cmd->callback([args] { run_deform_bench(*args); });
}

}  // namespace

void register_bench(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Measure an area on this machine");
  bench->require_subcommand(1);
  register_bench_deform(*bench);
}

}  // namespace mimic::tools
