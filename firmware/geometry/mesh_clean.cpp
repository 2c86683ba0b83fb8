#include "firmware/geometry/mesh_clean.hpp"

#include <array>
#include <cstring>
#include <unordered_map>
#include <vector>

namespace mimic::geometry {
namespace {

struct PositionHash {
  std::size_t operator()(const std::array<double, 3>& p) const {
    std::uint64_t h = 1469598103934665603ull;
    for (double x : p) {
      if (x == 0.0) x = 0.0;  // -0 and +0 are one position
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
    }
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

}  // namespace

CleanReport clean_mesh(TriMesh& mesh) {
  CleanReport report;
  const int n = mesh.vertex_count();
  std::unordered_map<std::array<double, 3>, int, PositionHash> first;
  first.reserve(static_cast<std::size_t>(n) * 2);
  std::vector<int> remap(n);
  for (int v = 0; v < n; ++v) {
    std::array<double, 3> p{mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)};
    for (double& x : p)
      if (x == 0.0) x = 0.0;
    const auto [it, inserted] = first.emplace(p, v);
    remap[v] = it->second;
    if (!inserted) ++report.welded;
  }
  Faces F(mesh.face_count(), 3);
  int kept = 0;
  for (int f = 0; f < mesh.face_count(); ++f) {
    const int a = remap[mesh.F(f, 0)], b = remap[mesh.F(f, 1)], c = remap[mesh.F(f, 2)];
    if (a == b || b == c || a == c) {
      ++report.degenerate_faces;
      continue;
    }
    F.row(kept++) << a, b, c;
  }
  F.conservativeResize(kept, 3);
  std::vector<int> index(n, -1);
  for (int f = 0; f < kept; ++f)
    for (int k = 0; k < 3; ++k) index[F(f, k)] = 0;
  int next = 0;
  for (int v = 0; v < n; ++v)
    if (index[v] == 0) index[v] = next++;
  report.unreferenced = n - next - report.welded;
  if (report.unreferenced < 0) report.unreferenced = 0;
  Vertices V(next, 3);
  for (int v = 0; v < n; ++v)
    if (index[v] >= 0) V.row(index[v]) = mesh.V.row(v);
  for (int f = 0; f < kept; ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = index[F(f, k)];
  mesh.V = std::move(V);
  mesh.F = std::move(F);
  return report;
}

}  // namespace mimic::geometry
