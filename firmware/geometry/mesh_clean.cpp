#include "firmware/geometry/mesh_clean.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <numeric>
#include <vector>

#include "firmware/core/index.hpp"
#include "firmware/geometry/adjacency.hpp"

namespace mimic::geometry {
namespace {

// The bits of v's position with -0 made +0 (one position): equal keys are bit-identical
// positions, and the keys' lexicographic order is a total order even with NaNs (which check_mesh
// refuses later).
std::array<std::uint64_t, 3> position(const TriMesh& mesh, int v) {
  std::array<std::uint64_t, 3> key{};
  for (int c = 0; c < 3; ++c) {
    double x = mesh.V(v, c);
    if (x == 0.0) x = 0.0;
    std::memcpy(&key[static_cast<std::size_t>(c)], &x, sizeof x);
  }
  return key;
}

}  // namespace

CleanReport clean_mesh(TriMesh& mesh) {
  CleanReport report;
  const int n = mesh.vertex_count();
  // Weld by sorting: vertices of one position are adjacent in (position, index) order, and each
  // maps to the first (lowest index) of its run.
  std::vector<int> order(to_size(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto pa = position(mesh, a), pb = position(mesh, b);
    return pa != pb ? pa < pb : a < b;
  });
  Eigen::VectorXi remap(n);  // #V: the vertex each one is welded onto (itself if none)
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int v = order[k];
    if (k > 0 && position(mesh, order[k - 1]) == position(mesh, v)) {
      remap[v] = remap[order[k - 1]];
      ++report.welded;
    } else {
      remap[v] = v;
    }
  }
  // A weld that makes an edge of more than two faces between two vertices that already share a
  // neighbour is a surface touching itself (a pinch, as in the diplodocus sample), not a split
  // seam (whose copies' neighbours are split too): such welds are undone. (A weld onto a real
  // fin keeps its non-manifold edge, for check_mesh to name.)
  std::vector<std::vector<int>> ring;  // one-rings before welding, built when first needed
  auto share_a_neighbour = [&](int a, int b) {
    if (ring.empty()) {
      ring.resize(to_size(n));
      for (int f = 0; f < mesh.face_count(); ++f)
        for (int k = 0; k < 3; ++k)
          for (int j = 1; j < 3; ++j) ring[to_size(mesh.F(f, k))].push_back(mesh.F(f, (k + j) % 3));
      for (auto& r : ring) {
        std::sort(r.begin(), r.end());
        r.erase(std::unique(r.begin(), r.end()), r.end());
      }
    }
    const auto& ra = ring[to_size(a)];
    const auto& rb = ring[to_size(b)];
    std::vector<int> common;
    std::set_intersection(ra.begin(), ra.end(), rb.begin(), rb.end(), std::back_inserter(common));
    return !common.empty();
  };
  // Without a weld no edge changes, so there is nothing to undo.
  for (int round = 0; round < 8 && report.welded > 0; ++round) {
    auto welded_edge = [&](int f, int k) {
      return edge_key(remap[mesh.F(f, k)], remap[mesh.F(f, (k + 1) % 3)]);
    };
    auto collapses = [&](int f) {  // dropped below: its edges do not count
      const int a = remap[mesh.F(f, 0)], b = remap[mesh.F(f, 1)], c = remap[mesh.F(f, 2)];
      return a == b || b == c || a == c;
    };
    // Edges used by more than two faces, by sorting every face's edges.
    std::vector<std::uint64_t> edges;
    edges.reserve(static_cast<std::size_t>(mesh.face_count()) * 3);
    for (int f = 0; f < mesh.face_count(); ++f)
      for (int k = 0; k < 3 && !collapses(f); ++k) edges.push_back(welded_edge(f, k));
    std::sort(edges.begin(), edges.end());
    std::vector<std::uint64_t> crowded;
    for (std::size_t a = 0, b = 0; a < edges.size(); a = b) {
      while (b < edges.size() && edges[b] == edges[a]) ++b;
      if (b - a > 2) crowded.push_back(edges[a]);
    }
    if (crowded.empty()) break;
    bool undone = false;
    for (int f = 0; f < mesh.face_count(); ++f)
      for (int k = 0; k < 3 && !collapses(f); ++k) {
        if (!std::binary_search(crowded.begin(), crowded.end(), welded_edge(f, k))) continue;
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
  Eigen::VectorXi index = Eigen::VectorXi::Constant(n, -1);  // #V: old vertex -> new, -1 dropped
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
