// mimic-bake: bakes one character's cache on the board, for mimicd, in a process of its own.
// mimicd links the runtime alone (tests/board checks its symbols); when a shipped cache is
// missing, stale or refused, it runs this program (app/bake_process.hpp) so the bake's code and its
// peak memory live in a process that exits when the cache is written.
//
// Usage: mimic-bake MESH OUT
//   Bakes MESH (the character's rest mesh, as config/validate.hpp reads it) with the default
//   reduced-space options into OUT, written atomically (nothing half-written is left). Prints
//   "phase NAME" on stdout as each phase starts; on failure the reason on stderr, exit status 1;
//   exit status 2 for bad usage.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>
#include <string>

#include "firmware/config/validate.hpp"
#include "firmware/core/error.hpp"
#include "firmware/deform/bake.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fputs("usage: mimic-bake MESH OUT\n", stderr);
    return 2;
  }
  const std::filesystem::path mesh_file = argv[1];
  const std::filesystem::path out = argv[2];
  try {
    const mimic::deform::ReducedSpaceOptions options;
    const mimic::geometry::TriMesh mesh = mimic::config::read_rest_mesh(mesh_file);
    mimic::deform::bake(mesh, options,
                        mimic::deform::source_hash(mesh_file, mimic::deform::bake_params(options)),
                        out, [](const std::string& phase) {
                          std::printf("phase %s\n", phase.c_str());
                          std::fflush(stdout);
                        });
    return 0;
  } catch (const mimic::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: out of memory while baking\n", mesh_file.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", mesh_file.c_str(), e.what());
  }
  return 1;
}
