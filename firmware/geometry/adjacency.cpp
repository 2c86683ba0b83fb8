#include "firmware/geometry/adjacency.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "firmware/core/error.hpp"

namespace mimic::geometry {

VertexAdjacency vertex_adjacency(const TriMesh& mesh) {
  const int n = mesh.vertex_count();
  // Each directed half-edge (a -> b) of each face, both directions, then sort and unique per row.
  std::vector<int> count(n + 1, 0);
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) count[mesh.F(f, k) + 1] += 2;
  VertexAdjacency adj;
  adj.offsets.assign(n + 1, 0);
  std::partial_sum(count.begin(), count.end(), adj.offsets.begin());
  std::vector<int> fill(adj.offsets.begin(), adj.offsets.end() - 1);
  std::vector<int> raw(adj.offsets.back());
  for (int f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k);
      raw[fill[v]++] = mesh.F(f, (k + 1) % 3);
      raw[fill[v]++] = mesh.F(f, (k + 2) % 3);
    }
  }
  adj.neighbors.reserve(raw.size() / 2);
  std::vector<int> offsets(n + 1, 0);
  for (int v = 0; v < n; ++v) {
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
  // Sort the 3 #F half-edges by undirected key; equal keys are the faces of one edge.
  std::vector<std::pair<std::uint64_t, int>> half(static_cast<std::size_t>(nf) * 3);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      half[f * 3 + k] = {edge_key(mesh.F(f, (k + 1) % 3), mesh.F(f, (k + 2) % 3)), f * 3 + k};
  std::sort(half.begin(), half.end());
  FaceAdjacency FF = FaceAdjacency::Constant(nf, 3, -1);
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i + 1;
    while (j < half.size() && half[j].first == half[i].first) ++j;
    if (j - i > 2) {
      const int a = static_cast<int>(half[i].first >> 32);
      const int b = static_cast<int>(half[i].first & 0xffffffffu);
      throw Error("non-manifold edge (" + std::to_string(a) + ", " + std::to_string(b) +
                  ") is shared by " + std::to_string(j - i) + " faces");
    }
    if (j - i == 2) {
      const int h0 = half[i].second;
      const int h1 = half[i + 1].second;
      FF(h0 / 3, h0 % 3) = h1 / 3;
      FF(h1 / 3, h1 % 3) = h0 / 3;
    }
    i = j;
  }
  return FF;
}

int connected_components(const TriMesh& mesh, Eigen::VectorXi* labels) {
  const int n = mesh.vertex_count();
  std::vector<int> parent(n);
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
  std::vector<int> id(n, -1);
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
