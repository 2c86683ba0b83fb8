#include "firmware/deform/isolines.hpp"

#include <algorithm>
#include <numeric>
#include <queue>

#include "firmware/core/index.hpp"

namespace mimic::deform {
namespace {

int find_root(Eigen::VectorXi& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

struct Seed {
  double distance;
  int vertex;
  int label;
  bool operator>(const Seed& o) const {
    return distance != o.distance ? distance > o.distance : vertex > o.vertex;
  }
};

// Multi-source Dijkstra restricted to edges inside one band; labels #V, -1 where unreached.
// A band component (vertices of one band connected inside it) whose seeds all carry one label
// takes that label without the Dijkstra (most do: one loop per isoline in that part of the
// mesh); only components seeded by several loops run it, which gives the same labels as running
// it everywhere, since it never crosses from one component to another.
Eigen::VectorXi propagate(const geometry::TriMesh& mesh, const geometry::VertexAdjacency& adj,
                          const Eigen::VectorXi& band, std::vector<Seed> all_seeds) {
  const int n = mesh.vertex_count();
  Eigen::VectorXi label = Eigen::VectorXi::Constant(n, -1);
  Eigen::VectorXi component = Eigen::VectorXi::Constant(n, -1);  // #V: its band component
  std::vector<int> stack;
  int components = 0;
  for (int v0 = 0; v0 < n; ++v0) {
    if (component[v0] >= 0) continue;
    component[v0] = components;
    stack.push_back(v0);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (const int w : csr_row(adj.offsets, adj.neighbors, v)) {
        if (band(w) != band(v) || component[w] >= 0) continue;
        component[w] = components;
        stack.push_back(w);
      }
    }
    ++components;
  }
  constexpr int kNone = -1, kSeveral = -2;
  Eigen::VectorXi only = Eigen::VectorXi::Constant(components, kNone);  // per component: its label
  for (const Seed& s : all_seeds) {
    int& o = only[component[s.vertex]];
    if (o == kNone) {
      o = s.label;
    } else if (o != s.label) {
      o = kSeveral;
    }
  }
  for (int v = 0; v < n; ++v) {
    const int o = only[component[v]];
    if (o >= 0) label(v) = o;
  }
  std::vector<Seed> seeds;
  for (const Seed& s : all_seeds) {
    if (only[component[s.vertex]] == kSeveral) seeds.push_back(s);
  }
  Eigen::VectorXd best = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  std::priority_queue<Seed, std::vector<Seed>, std::greater<>> queue(std::greater<>{},
                                                                     std::move(seeds));
  while (!queue.empty()) {
    const Seed s = queue.top();
    queue.pop();
    if (label(s.vertex) >= 0) continue;
    label(s.vertex) = s.label;
    for (const int w : csr_row(adj.offsets, adj.neighbors, s.vertex)) {
      if (band(w) != band(s.vertex) || label(w) >= 0) continue;
      const double d = s.distance + (mesh.V.row(w) - mesh.V.row(s.vertex)).norm();
      if (d < best[w]) {
        best[w] = d;
        queue.push({d, w, s.label});
      }
    }
  }
  return label;
}

}  // namespace

Eigen::VectorXd evenly_spaced_isovalues(const Eigen::VectorXd& h, int n) {
  const double lo = h.minCoeff(), hi = h.maxCoeff();
  Eigen::VectorXd iso(n);
  for (int j = 0; j < n; ++j) iso(j) = lo + (j + 0.5) * (hi - lo) / n;
  return iso;
}

Eigen::VectorXi isovalue_bands(const Eigen::VectorXd& h, const Eigen::VectorXd& isovalues) {
  Eigen::VectorXi band(h.size());
  const double* b = isovalues.data();
  const double* e = b + isovalues.size();
  for (Eigen::Index v = 0; v < h.size(); ++v)
    band(v) = static_cast<int>(std::upper_bound(b, e, h(v)) - b);
  return band;
}

IsolineLoops isoline_loops(const geometry::TriMesh& mesh, const geometry::FaceAdjacency& FF,
                           const Eigen::VectorXi& band, int isovalue_count) {
  IsolineLoops out;
  out.triangles.resize(to_size(isovalue_count));
  out.loop.resize(to_size(isovalue_count));
  out.loop_count.assign(to_size(isovalue_count), 0);
  for (int f = 0; f < mesh.face_count(); ++f) {
    const int b0 = band(mesh.F(f, 0)), b1 = band(mesh.F(f, 1)), b2 = band(mesh.F(f, 2));
    const int lo = std::min({b0, b1, b2}), hi = std::max({b0, b1, b2});
    for (int j = lo; j < hi; ++j) out.triangles[to_size(j)].push_back(f);
  }
  // Per face: its index among the crossed triangles of the isovalue at hand (-1: not crossed).
  Eigen::VectorXi slot = Eigen::VectorXi::Constant(mesh.F.rows(), -1);
  for (int j = 0; j < isovalue_count; ++j) {
    const std::vector<int>& tris = out.triangles[to_size(j)];
    const int count = static_cast<int>(tris.size());
    for (int i = 0; i < count; ++i) slot[tris[to_size(i)]] = i;
    Eigen::VectorXi parent(count);  // union-find over the crossed triangles
    std::iota(parent.begin(), parent.end(), 0);
    for (int i = 0; i < count; ++i) {
      const int f = tris[to_size(i)];
      for (int k = 0; k < 3; ++k) {
        const int a = band(mesh.F(f, (k + 1) % 3)), b = band(mesh.F(f, (k + 2) % 3));
        const int g = FF(f, k);
        if (g < 0 || std::min(a, b) > j || std::max(a, b) <= j) continue;  // edge not cut by j
        const int ra = find_root(parent, i), rb = find_root(parent, slot[g]);
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
      }
    }
    // Loops numbered in order of their first (lowest-index) triangle: reproducible.
    Eigen::VectorXi id = Eigen::VectorXi::Constant(count, -1);  // per root: its loop
    std::vector<int>& loop = out.loop[to_size(j)];
    int& loop_count = out.loop_count[to_size(j)];
    loop.resize(tris.size());
    for (int i = 0; i < count; ++i) {
      const int r = find_root(parent, i);
      if (id[r] < 0) id[r] = loop_count++;
      loop[to_size(i)] = id[r];
    }
    for (int f : tris) slot[f] = -1;
  }
  return out;
}

NearestLoops nearest_loops(const geometry::TriMesh& mesh,
                           const geometry::VertexAdjacency& adjacency, const Eigen::VectorXd& h,
                           const Eigen::VectorXd& isovalues, const Eigen::VectorXi& band,
                           const IsolineLoops& loops) {
  // Labels encode (isovalue, loop) as an offset into a running numbering per isovalue.
  const int n_iso = static_cast<int>(isovalues.size());
  std::vector<int> first(to_size(n_iso) + 1, 0);
  for (std::size_t j = 0; j < to_size(n_iso); ++j) first[j + 1] = first[j] + loops.loop_count[j];
  std::vector<Seed> lower_seeds, upper_seeds;
  for (int j = 0; j < n_iso; ++j) {
    const std::vector<int>& tris = loops.triangles[to_size(j)];
    const std::vector<int>& loop = loops.loop[to_size(j)];
    const int first_label = first[to_size(j)];
    for (std::size_t i = 0; i < tris.size(); ++i) {
      const int f = tris[i];
      const int label = first_label + loop[i];
      for (int k = 0; k < 3; ++k) {
        int u = mesh.F(f, (k + 1) % 3), v = mesh.F(f, (k + 2) % 3);
        if (band(u) > band(v)) std::swap(u, v);
        if (band(u) > j || band(v) <= j) continue;
        // The isoline cuts edge (u, v) at fraction t from u; seed each end with its distance.
        const double t = (isovalues(j) - h(u)) / (h(v) - h(u));
        const double length = (mesh.V.row(v) - mesh.V.row(u)).norm();
        if (band(v) == j + 1) lower_seeds.push_back({(1.0 - t) * length, v, label});
        if (band(u) == j) upper_seeds.push_back({t * length, u, label});
      }
    }
  }
  NearestLoops out;
  out.lower = propagate(mesh, adjacency, band, std::move(lower_seeds));
  out.upper = propagate(mesh, adjacency, band, std::move(upper_seeds));
  // Back from the running numbering to the loop index within the isovalue.
  for (auto* labels : {&out.lower, &out.upper})
    for (Eigen::Index v = 0; v < labels->size(); ++v) {
      int& l = (*labels)(v);
      if (l < 0) continue;
      const int j =
          static_cast<int>(std::upper_bound(first.begin(), first.end(), l) - first.begin()) - 1;
      l -= first[to_size(j)];
    }
  return out;
}

}  // namespace mimic::deform
