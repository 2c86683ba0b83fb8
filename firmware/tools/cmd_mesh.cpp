// `mimic mesh check|subdivide|convert`: inspect a mesh the way the bake will, make finer test
// meshes (the samples target builds armadillo-fine.off with `mimic mesh subdivide`), and convert
// what assimp reads to OFF (the samples target makes the simulator's human.off and
// human-blend.off from assimp-testmodels' models, so the simulator reads OFF alone).
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "firmware/core/error.hpp"
#include "firmware/core/log.hpp"
#include "firmware/geometry/import.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "firmware/geometry/subdivide.hpp"
#include "firmware/tools/cli_policy.hpp"

namespace mimic::tools {
namespace {

struct MeshArgs {
  std::string input;
  std::string output;
  int steps = 1;
  bool parts = false;
};

void run_check(const MeshArgs& a) {
  const geometry::ImportResult r = geometry::import_mesh(a.input);
  log::info(
      "{}: {} vertices, {} triangles, bbox diagonal {:.4g}; welded {}, dropped {} collapsed "
      "faces and {} unused vertices; ready to bake",
      a.input, r.mesh.vertex_count(), r.mesh.face_count(), geometry::bbox_diagonal(r.mesh.V),
      r.clean.welded, r.clean.degenerate_faces, r.clean.unreferenced);
}

void run_subdivide(const MeshArgs& a) {
  geometry::TriMesh mesh = geometry::import_mesh(a.input).mesh;
  for (int s = 0; s < a.steps; ++s) mesh = geometry::loop_subdivide(mesh);
  geometry::write_off(a.output, mesh);
  log::info("{}: {} Loop step(s) -> {} ({} vertices, {} triangles)", a.input, a.steps, a.output,
            mesh.vertex_count(), mesh.face_count());
}

void run_convert(const MeshArgs& a) {
  geometry::MeshCheckOptions options;
  options.allow_several_components = a.parts;
  const geometry::ImportResult r = geometry::import_mesh(a.input, options);
  geometry::write_off(a.output, r.mesh);
  log::info("{} -> {} ({} vertices, {} triangles)", a.input, a.output, r.mesh.vertex_count(),
            r.mesh.face_count());
}

}  // namespace

void register_mesh(CLI::App& app) {
  auto args = std::make_shared<MeshArgs>();
  CLI::App* cmd = app.add_subcommand("mesh", "Check, subdivide or convert a mesh");
  cmd->require_subcommand(1);
  CLI::App* check =
      cmd->add_subcommand("check", "Import a mesh and report what the bake would refuse");
  check->add_option("mesh", args->input, "Mesh file")->required();
  check->callback([args] { run_check(*args); });
  CLI::App* sub = cmd->add_subcommand("subdivide", "Loop-subdivide a mesh and write it as OFF");
  sub->add_option("mesh", args->input, "Mesh file")->required();
  output_file(sub->add_option("-o,--output", args->output, "OFF file to write"))->required();
  sub->add_option("--steps", args->steps, "Subdivision steps")->check(CLI::Range(1, 4));
  sub->callback([args] { run_subdivide(*args); });
  CLI::App* convert = cmd->add_subcommand("convert", "Import a mesh and write it as OFF");
  convert->add_option("mesh", args->input, "Mesh file (what assimp reads)")->required();
  output_file(convert->add_option("-o,--output", args->output, "OFF file to write"))->required();
  convert->add_flag("--parts", args->parts,
                    "Allow separate parts (eyes, teeth: a body for the simulator, not a bake)");
  convert->callback([args] { run_convert(*args); });
}

}  // namespace mimic::tools
