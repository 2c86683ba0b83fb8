#pragma once
// Writing character caches (the bake's side of cache.hpp, whose layout it writes): named typed
// arrays in, one file out, written atomically.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/deform/cache.hpp"
#include "firmware/deform/reduced_space.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

// Builds a cache file from named typed arrays (row-major rows by cols each).
class CacheWriter {
 public:
  void add(std::string name, std::span<const float> data, std::int64_t rows, std::int64_t cols);
  void add(std::string name, std::span<const double> data, std::int64_t rows, std::int64_t cols);
  void add(std::string name, std::span<const std::int32_t> data, std::int64_t rows,
           std::int64_t cols);
  void add(std::string name, std::span<const std::uint16_t> data, std::int64_t rows,
           std::int64_t cols);
  void add(std::string name, std::span<const std::uint8_t> data, std::int64_t rows,
           std::int64_t cols);
  bool has(std::string_view name) const;

  // The whole file in memory (what write() writes), for tests and fuzzing.
  std::vector<std::byte> serialize(const CacheInfo& info) const;
  // Writes with write_file_atomic: a reader never sees a torn file.
  void write(const std::filesystem::path& path, const CacheInfo& info) const;

 private:
  struct Pending {
    std::string name;
    ElementType type;
    std::int64_t rows;
    std::int64_t cols;
    std::vector<std::byte> bytes;
  };
  void add_bytes(std::string name, ElementType type, const void* data, std::size_t bytes,
                 std::int64_t rows, std::int64_t cols);
  std::vector<Pending> sections_;
};

// The standard sections (listed at the top of this file) of a baked reduced space.
CacheWriter standard_sections(const geometry::TriMesh& mesh, const ReducedSpace& space);

}  // namespace mimic::deform
