// `mimic bake MESH -o CACHE`: import a character mesh and bake its reduced deformation space into
// a cache file the kiosk maps at start-up (paper §3.1; t1 of Table 1).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "firmware/core/error.hpp"
#include "firmware/core/json.hpp"
#include "firmware/core/log.hpp"
#include "firmware/deform/bake.hpp"
#include "firmware/geometry/import.hpp"
#include "firmware/tools/cli_policy.hpp"

namespace mimic::tools {
namespace {

struct BakeArgs {
  std::string mesh;
  std::string output;
  int fields = 8;
  int isolines = 10;
  std::string controls = "loop";
  bool json = false;
};

// One line per phase on stderr while a terminal watches (a bake of a large mesh takes seconds).
class Progress {
 public:
  explicit Progress(std::string mesh) : mesh_(std::move(mesh)), tty_(isatty(STDERR_FILENO) != 0) {}
  void phase(const std::string& name) {
    if (!tty_) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\rbake %s: %-12s (%.1f s)\x1b[K", mesh_.c_str(), name.c_str(), s);
    std::fflush(stderr);
  }
  void done() {
    if (tty_) std::fprintf(stderr, "\r\x1b[K");
  }

 private:
  std::string mesh_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::string report_json(const deform::BakeReport& r, double import_s, double total_s) {
  JsonObject phases;
  phases.number("import", import_s, 4);
  for (const auto& p : r.phases) phases.number(p.name, p.seconds, 4);
  return JsonObject()
      .number("bake_s", total_s, 4)
      .raw("phases", phases.str())
      .integer("vertices", r.vertices)
      .integer("triangles", r.faces)
      .integer("controls", r.transforms)
      .integer("crossed_triangles", r.crossed_triangles)
      .integer("cache_bytes", static_cast<long long>(r.cache_bytes))
      .str();
}

void run_bake(const BakeArgs& a) {
  deform::ReducedSpaceOptions options;
  options.fields = a.fields;
  options.isolines = a.isolines;
  options.controls =
      a.controls == "loop" ? deform::ControlMode::per_loop : deform::ControlMode::per_isovalue;
  const auto start = std::chrono::steady_clock::now();
  Progress progress(a.mesh);
  progress.phase("import");
  const geometry::ImportResult imported = geometry::import_mesh(a.mesh);
  const std::uint64_t hash = deform::source_hash(a.mesh, deform::bake_params(options));
  const double import_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  deform::BakeReport report;
  try {
    report = deform::bake(imported.mesh, options, hash, a.output,
                          [&](const std::string& phase) { progress.phase(phase); });
  } catch (const Error& e) {
    progress.done();
    throw error_at(a.mesh, e.what(), e.kind());
  }
  progress.done();
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (a.json) {
    std::printf("%s\n", report_json(report, import_s, total_s).c_str());
  } else {
    log::info("{}: {} vertices, {} controls, {} crossed triangles -> {} ({:.1f} MB) in {:.2f} s",
              a.mesh, report.vertices, report.transforms, report.crossed_triangles, a.output,
              static_cast<double>(report.cache_bytes) / 1e6, total_s);
  }
}

}  // namespace

void register_bake(CLI::App& app) {
  auto args = std::make_shared<BakeArgs>();
  CLI::App* cmd = app.add_subcommand("bake", "Bake a character mesh into a deformation cache");
  cmd->add_option("mesh", args->mesh, "Mesh file (OBJ, PLY, OFF, STL, glTF/GLB, FBX)")->required();
  output_file(cmd->add_option("-o,--output", args->output, "Cache file to write"))->required();
  cmd->add_option("--fields", args->fields, "Eigenfields kept (the constant one dropped)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--isolines", args->isolines, "Isovalues per field")->check(CLI::Range(1, 200));
  cmd->add_option("--controls", args->controls,
                  "One control transform per isoline 'loop' or per 'isovalue' (the paper's)")
      ->check(CLI::IsMember({"loop", "isovalue"}));
  cmd->add_flag("--json", args->json, "Print one JSON object with bake_s and its phases");
  cmd->callback([args] { run_bake(*args); });
}

}  // namespace mimic::tools
