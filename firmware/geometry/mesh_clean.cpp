#include "firmware/geometry/mesh_clean.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <cstring>
#include <unordered_map>
#include <vector>

#include "firmware/geometry/adjacency.hpp"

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
  // A weld that makes an edge of more than two faces between two vertices that already share a
  // neighbour is a surface touching itself (a pinch, as in the diplodocus sample), not a split
  // seam (whose copies' neighbours are split too): such welds are undone. (A weld onto a real
  // fin keeps its non-manifold edge, for check_mesh to name.)
  std::vector<std::vector<int>> ring;  // one-rings before welding, built when first needed
  auto share_a_neighbour = [&](int a, int b) {
    if (ring.empty()) {
      ring.resize(static_cast<std::size_t>(n));
      for (int f = 0; f < mesh.face_count(); ++f)
        for (int k = 0; k < 3; ++k)
          for (int j = 1; j < 3; ++j)
            ring[static_cast<std::size_t>(mesh.F(f, k))].push_back(mesh.F(f, (k + j) % 3));
      for (auto& r : ring) {
        std::sort(r.begin(), r.end());
        r.erase(std::unique(r.begin(), r.end()), r.end());
      }
    }
    const auto& ra = ring[static_cast<std::size_t>(a)];
    const auto& rb = ring[static_cast<std::size_t>(b)];
    std::vector<int> common;
    std::set_intersection(ra.begin(), ra.end(), rb.begin(), rb.end(), std::back_inserter(common));
    return !common.empty();
  };
  for (int round = 0; round < 8; ++round) {
    std::unordered_map<std::uint64_t, int> faces_of_edge;
    auto welded_edge = [&](int f, int k) {
      return edge_key(remap[mesh.F(f, k)], remap[mesh.F(f, (k + 1) % 3)]);
    };
    auto collapses = [&](int f) {  // dropped below: its edges do not count
      const int a = remap[mesh.F(f, 0)], b = remap[mesh.F(f, 1)], c = remap[mesh.F(f, 2)];
      return a == b || b == c || a == c;
    };
    for (int f = 0; f < mesh.face_count(); ++f)
      for (int k = 0; k < 3 && !collapses(f); ++k) ++faces_of_edge[welded_edge(f, k)];
    bool undone = false;
    for (int f = 0; f < mesh.face_count(); ++f)
      for (int k = 0; k < 3 && !collapses(f); ++k) {
        if (faces_of_edge[welded_edge(f, k)] <= 2) continue;
        for (int v : {mesh.F(f, k), mesh.F(f, (k + 1) % 3)})
          if (remap[v] != v && share_a_neighbour(v, remap[v])) {
            remap[v] = v;
            --report.welded;
            undone = true;
          }
      }
    if (!undone) break;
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
