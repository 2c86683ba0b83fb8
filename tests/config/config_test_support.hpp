#pragma once
// Shared by the config tests: a scratch folder per test, files written into it, small meshes as
// OFF files, and running the `mimic` tool as an installer would.
#include <filesystem>
#include <string>

#include "firmware/geometry/mesh.hpp"

namespace mimic::test {

// A fresh folder under the build tree for the running test (removed first if it exists).
std::filesystem::path scratch_dir();

// Writes `text` to `path` (creating folders); returns path.
std::filesystem::path write_text(const std::filesystem::path& path, const std::string& text);

// An icosphere (`levels` subdivisions) scaled by (sx, sy, sz): sx = 3 gives a limb-like shape with
// two geodesic extremities at x = +-3.
geometry::TriMesh ellipsoid(int levels, double sx, double sy, double sz);

struct RunResult {
  int status = -1;     // exit status of the process
  std::string output;  // stdout and stderr together
};
// Runs `<build>/firmware/tools/mimic ARGS` with the environment assignments `env` ("A=b C=d").
RunResult run_mimic(const std::string& args, const std::string& env = "");

// Single-quoted for the shell.
std::string quoted(const std::filesystem::path& p);

}  // namespace mimic::test
