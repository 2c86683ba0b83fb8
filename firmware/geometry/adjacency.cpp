#include "firmware/geometry/adjacency.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"

namespace mimic::geometry {

VertexAdjacency vertex_adjacency(const TriMesh& mesh) {
  const std::size_t n = to_size(mesh.V.rows());
  // Each directed half-edge (a -> b) of each face, both directions, then sort and unique per row.
  std::vector<int> count(n + 1, 0);
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) count[to_size(mesh.F(f, k)) + 1] += 2;
  VertexAdjacency adj;
  adj.offsets.assign(n + 1, 0);
  std::partial_sum(count.begin(), count.end(), adj.offsets.begin());
  std::vector<int> fill(adj.offsets.begin(), adj.offsets.end() - 1);
  std::vector<int> raw(to_size(adj.offsets.back()));
  for (int f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      int& at = fill[to_size(mesh.F(f, k))];
      raw[to_size(at++)] = mesh.F(f, (k + 1) % 3);
      raw[to_size(at++)] = mesh.F(f, (k + 2) % 3);
    }
  }
  adj.neighbors.reserve(raw.size() / 2);
  std::vector<int> offsets(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) {
    auto b = raw.begin() + adj.offsets[v];
    auto e = raw.begin() + adj.offsets[v + 1];
    std::sort(b, e);
    e = std::unique(b, e);
    adj.neighbors.insert(adj.neighbors.end(), b, e);
    offsets[v + 1] = static_cast<int>(adj.neighbors.size());
  }
  adj.offsets = std::move(offsets);
  return adj;
}

FaceAdjacency face_adjacency(const TriMesh& mesh) {
  const int nf = mesh.face_count();
  const int nv = mesh.vertex_count();
  // The 3 #F half-edges bucketed by their smaller vertex (a counting sort), each bucket (a
  // handful of edges) sorted by the larger vertex and the half-edge index: equal larger vertices
  // in a bucket are the faces of one edge, met in ascending edge order.
  std::vector<int> offset(to_size(nv) + 1, 0);
  auto ends = [&](int h) {
    const int f = h / 3, k = h % 3;
    const int a = mesh.F(f, (k + 1) % 3), b = mesh.F(f, (k + 2) % 3);
    return std::pair<int, int>(std::min(a, b), std::max(a, b));
  };
  for (int h = 0; h < 3 * nf; ++h) ++offset[to_size(ends(h).first) + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<std::pair<int, int>> bucket(to_size(nf) * 3);  // (larger, half)
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (int h = 0; h < 3 * nf; ++h) {
    const auto [lo, hi] = ends(h);
    bucket[to_size(fill[to_size(lo)]++)] = {hi, h};
  }
  FaceAdjacency FF = FaceAdjacency::Constant(nf, 3, -1);
  for (int v = 0; v < nv; ++v) {
    const auto b = bucket.begin() + offset[to_size(v)];
    const auto e = bucket.begin() + offset[to_size(v) + 1];
    std::sort(b, e);
    for (auto i = b; i != e;) {
      auto j = i + 1;
      while (j != e && j->first == i->first) ++j;
      if (j - i > 2) {
        throw Error("non-manifold edge (" + std::to_string(v) + ", " + std::to_string(i->first) +
                    ") is shared by " + std::to_string(j - i) + " faces");
      }
      if (j - i == 2) {
        const int h0 = i->second;
        const int h1 = (i + 1)->second;
        FF(h0 / 3, h0 % 3) = h1 / 3;
        FF(h1 / 3, h1 % 3) = h0 / 3;
      }
      i = j;
    }
  }
  return FF;
}

int connected_components(const TriMesh& mesh, Eigen::VectorXi* labels) {
  const int n = mesh.vertex_count();
  Eigen::VectorXi parent(n);  // union-find forest over the vertices
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int k = 1; k < 3; ++k) {
      const int a = find(mesh.F(f, 0));
      const int b = find(mesh.F(f, k));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  Eigen::VectorXi out(n);
  Eigen::VectorXi id = Eigen::VectorXi::Constant(n, -1);  // per root: its component, -1 unseen
  int count = 0;
  for (int v = 0; v < n; ++v) {
    const int r = find(v);
    if (id[r] < 0) id[r] = count++;
    out(v) = id[r];
  }
  if (labels) *labels = std::move(out);
  return count;
}

}  // namespace mimic::geometry
