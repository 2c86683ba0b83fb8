#include "firmware/deform/arap_spokes.hpp"

#include <algorithm>
#include <vector>

#include "firmware/core/index.hpp"
#include "firmware/geometry/laplacian.hpp"

namespace mimic::deform {

using geometry::TriMesh;

ArapSpokes arap_spokes(const TriMesh& rest) {
  return arap_spokes(geometry::cotangent_matrix(rest));
}

ArapSpokes arap_spokes(const Eigen::SparseMatrix<double>& L) {
  const auto nv = static_cast<int>(L.rows());
  double positive_sum = 0.0;
  long positive_count = 0;
  for (int j = 0; j < L.outerSize(); ++j) {
    for (geometry::SparseMatrix::InnerIterator it(L, j); it; ++it) {
      if (it.row() != j && it.value() > 0.0) {
        positive_sum += it.value();
        ++positive_count;
      }
    }
  }
  const double floor =
      positive_count > 0 ? 1e-6 * positive_sum / static_cast<double>(positive_count) : 1e-6;
  ArapSpokes s;
  s.offset.resize(nv + 1);
  std::vector<int> nb;
  std::vector<double> w;
  nb.reserve(to_size(L.nonZeros()));
  w.reserve(to_size(L.nonZeros()));
  // L is symmetric: column j lists the neighbours of j.
  for (int j = 0; j < L.outerSize(); ++j) {
    s.offset(j) = static_cast<int>(nb.size());
    for (geometry::SparseMatrix::InnerIterator it(L, j); it; ++it) {
      if (it.row() == j) continue;
      nb.push_back(static_cast<int>(it.row()));
      w.push_back(std::max(it.value(), floor));
    }
  }
  s.offset(nv) = static_cast<int>(nb.size());
  s.neighbor = Eigen::Map<Eigen::VectorXi>(nb.data(), static_cast<Eigen::Index>(nb.size()));
  s.weight = Eigen::Map<Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
  return s;
}

}  // namespace mimic::deform
