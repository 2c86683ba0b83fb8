#include "tests/solve/test_meshes.hpp"

#include <map>
#include <utility>
#include <vector>

namespace mimic::testing {

geometry::TriMesh elongated_sphere(int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::RowVector3d> V = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                       {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                       {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::RowVector3i> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[static_cast<std::size_t>(a)] + V[static_cast<std::size_t>(b)]) / 2.0);
      return mid[key] = static_cast<int>(V.size()) - 1;
    };
    std::vector<Eigen::RowVector3i> next;
    for (const auto& f : F) {
      const int a = midpoint(f(0), f(1)), b = midpoint(f(1), f(2)), c = midpoint(f(2), f(0));
      next.push_back({f(0), a, c});
      next.push_back({f(1), b, a});
      next.push_back({f(2), c, b});
      next.push_back({a, b, c});
    }
    F = std::move(next);
  }
  geometry::TriMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  mesh.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) {
    const Eigen::RowVector3d p = V[i].normalized();
    mesh.V.row(static_cast<Eigen::Index>(i)) << 3.0 * p(0), p(1), p(2);
  }
  for (std::size_t i = 0; i < F.size(); ++i) mesh.F.row(static_cast<Eigen::Index>(i)) = F[i];
  return mesh;
}

std::filesystem::path sample_mesh(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::path(MIMIC_SAMPLES_DIR) / "meshes" / (name + ".off");
  return std::filesystem::exists(p) ? p : std::filesystem::path{};
}

}  // namespace mimic::testing
