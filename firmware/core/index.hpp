#pragma once
// Where Eigen's signed indices (Eigen::Index, the int vertex ids in F, joint and transform ids with
// -1 for "none") subscript a std::vector or std::array, whose subscripts are std::size_t: one named
// conversion at that boundary instead of static_casts inside expressions. The indices it converts
// are never negative; builds with assertions (dev, asan) check that.
#include <cassert>
#include <concepts>
#include <cstddef>

namespace mimic {

constexpr std::size_t to_size(std::signed_integral auto i) noexcept {
  assert(i >= 0);
  return static_cast<std::size_t>(i);
}

}  // namespace mimic
