#pragma once
// Counts a mesh file declares, checked against what the file can hold before assimp sees it: a
// few hundred bytes of PLY ("element vertex 4000000000") or GLB (an accessor "count" of billions)
// make assimp reserve tens of gigabytes before it notices the data is missing.
#include <cstdint>
#include <filesystem>
#include <string_view>

namespace mimic::geometry {

// Checks the header of a PLY, STL (binary), GLB or glTF file (by extension; other formats pass):
// every declared element count times the least bytes one element takes must fit in the file
// (for glTF: in the file and the buffers it names). `head` is the file's first bytes (the
// header; a GLB's JSON chunk), `size` its size. Throws mimic::Error naming `where`, the count and
// what the file can hold.
void check_declared_counts(std::string_view extension, std::string_view head, std::uintmax_t size,
                           const std::filesystem::path& where);

// Reads the head of `path` (a regular file of at most input_limit::mesh) and checks it.
void check_declared_counts(const std::filesystem::path& path);

}  // namespace mimic::geometry
