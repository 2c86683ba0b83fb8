#pragma once
// Where Eigen's signed indices (Eigen::Index, the int vertex ids in F, joint and transform ids with
// -1 for "none") subscript a std::vector or std::array, whose subscripts are std::size_t: one named
// conversion at that boundary instead of static_casts inside expressions. The indices it converts
// are never negative; builds with assertions (dev, asan) check that.
#include <cassert>
#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

namespace mimic {

constexpr std::size_t to_size(std::signed_integral auto i) noexcept {
  assert(i >= 0);
  return static_cast<std::size_t>(i);
}

// Row i of a compressed-row list (the one-rings of geometry::VertexAdjacency, the controls of a
// crossed triangle): values[offsets[i] .. offsets[i + 1]), offsets signed as the rows' ids are.
template <class Value, std::signed_integral Offset>
std::span<const Value> csr_row(const std::vector<Offset>& offsets, const std::vector<Value>& values,
                               std::signed_integral auto i) {
  const std::size_t begin = to_size(offsets[to_size(i)]);
  const std::size_t end = to_size(offsets[to_size(i) + 1]);
  return std::span<const Value>(values).subspan(begin, end - begin);
}

}  // namespace mimic
