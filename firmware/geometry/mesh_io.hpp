#pragma once
// Plain-text OFF, the format of the sample characters: written by `mimic mesh` (e.g. the
// subdivided armadillo) and read on the board, where there is no assimp.
#include <filesystem>
#include <string>

#include "firmware/geometry/mesh.hpp"

namespace mimic::geometry {

// The largest vertex coordinate a reader accepts, in the mesh's own unit: far beyond any model,
// small enough that squared lengths and areas stay finite.
inline constexpr double kMaxCoordinate = 1e9;

// Writes V and F as OFF with write_file_atomic; positions with 17 significant digits (exact).
void write_off(const std::filesystem::path& path, const TriMesh& mesh);

// Reads an OFF file of triangles (polygons are fan-triangulated); throws mimic::Error naming the
// file and line for anything malformed: a bad header, a count out of range, a short file, an
// index out of range, a coordinate not finite or beyond kMaxCoordinate.
TriMesh read_off(const std::filesystem::path& path);

}  // namespace mimic::geometry
