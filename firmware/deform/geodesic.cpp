#include "firmware/deform/geodesic.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <span>
#include <string>
#include <utility>

#include "firmware/core/error.hpp"

namespace mimic::deform {

using geometry::TriMesh;

namespace {

struct Graph {
  std::vector<int> offset, neighbor;
  std::vector<double> length;
};

// The undirected edge graph in CSR form, built by counting (no global sort: this runs on every
// bake for the rotation clusters): each vertex's face neighbours, then a small sort per vertex.
Graph edge_graph(const TriMesh& mesh) {
  const auto nv = static_cast<std::size_t>(mesh.vertex_count());
  std::vector<int> count(nv + 1, 0);
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) count[static_cast<std::size_t>(mesh.F(f, k)) + 1] += 2;
  std::partial_sum(count.begin(), count.end(), count.begin());
  std::vector<int> raw(static_cast<std::size_t>(count.back()));
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (int f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::size_t>(mesh.F(f, k));
      raw[static_cast<std::size_t>(fill[a]++)] = mesh.F(f, (k + 1) % 3);
      raw[static_cast<std::size_t>(fill[a]++)] = mesh.F(f, (k + 2) % 3);
    }
  }
  Graph g;
  g.offset.reserve(nv + 1);
  g.offset.push_back(0);
  g.neighbor.reserve(raw.size() / 2 + nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const auto begin = raw.begin() + count[v], end = raw.begin() + count[v + 1];
    std::sort(begin, end);
    const auto last = std::unique(begin, end);
    for (auto it = begin; it != last; ++it) {
      g.neighbor.push_back(*it);
      g.length.push_back((mesh.V.row(static_cast<Eigen::Index>(v)) - mesh.V.row(*it)).norm());
    }
    g.offset.push_back(static_cast<int>(g.neighbor.size()));
  }
  return g;
}

// Lowers `dist` from the sources wherever that shortens it (a pruned Dijkstra: regions closer to
// earlier sources are not revisited, so farthest-point sampling stays near O(#V log #V)).
// Stops expanding beyond `limit`. With `region`, a vertex reached takes the region of the vertex
// it was reached from (the sources' regions set by the caller): a geodesic Voronoi partition.
void relax_from(const Graph& g, std::span<const int> sources, std::vector<double>& dist,
                double limit, Eigen::VectorXi* region = nullptr) {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (const int source : sources) {
    dist[static_cast<std::size_t>(source)] = 0.0;
    queue.emplace(0.0, source);
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[static_cast<std::size_t>(v)] || d > limit) continue;
    for (int k = g.offset[static_cast<std::size_t>(v)];
         k < g.offset[static_cast<std::size_t>(v) + 1]; ++k) {
      const int u = g.neighbor[static_cast<std::size_t>(k)];
      const double nd = d + g.length[static_cast<std::size_t>(k)];
      if (nd < dist[static_cast<std::size_t>(u)]) {
        dist[static_cast<std::size_t>(u)] = nd;
        if (region != nullptr) (*region)(u) = (*region)(v);
        queue.emplace(nd, u);
      }
    }
  }
}

void relax_from(const Graph& g, int source, std::vector<double>& dist, double limit) {
  relax_from(g, std::span<const int>(&source, 1), dist, limit);
}

int argmax(const std::vector<double>& d) {
  return static_cast<int>(std::max_element(d.begin(), d.end()) - d.begin());
}

}  // namespace

std::vector<int> farthest_point_samples(const TriMesh& mesh, int count) {
  if (count < 1 || count > mesh.vertex_count()) {
    throw error_at("farthest_point_samples", "expected 1.." + std::to_string(mesh.vertex_count()) +
                                                 " samples, got " + std::to_string(count));
  }
  const Graph g = edge_graph(mesh);
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::RowVector3d centroid = mesh.V.colwise().mean();
  int first = 0;
  (mesh.V.rowwise() - centroid).rowwise().squaredNorm().maxCoeff(&first);

  std::vector<double> dist(static_cast<std::size_t>(mesh.vertex_count()), inf);
  std::vector<int> seeds{first};
  relax_from(g, seeds[0], dist, inf);
  while (static_cast<int>(seeds.size()) < count) {
    seeds.push_back(argmax(dist));
    relax_from(g, seeds.back(), dist, inf);
  }
  return seeds;
}

Eigen::VectorXi geodesic_voronoi(const TriMesh& mesh, const std::vector<int>& seeds) {
  const Graph g = edge_graph(mesh);
  std::vector<double> dist(static_cast<std::size_t>(mesh.vertex_count()),
                           std::numeric_limits<double>::infinity());
  Eigen::VectorXi region = Eigen::VectorXi::Constant(mesh.vertex_count(), -1);
  for (std::size_t s = 0; s < seeds.size(); ++s) region(seeds[s]) = static_cast<int>(s);
  relax_from(g, seeds, dist, std::numeric_limits<double>::infinity(), &region);
  return region;
}

std::vector<std::vector<int>> geodesic_balls(const TriMesh& mesh, const std::vector<int>& seeds,
                                             double radius) {
  const Graph g = edge_graph(mesh);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<int>> balls;
  balls.reserve(seeds.size());
  std::vector<double> ball(static_cast<std::size_t>(mesh.vertex_count()), inf);
  for (const int s : seeds) {
    relax_from(g, s, ball, radius);
    std::vector<int> inside;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      if (ball[static_cast<std::size_t>(v)] <= radius) inside.push_back(v);
    }
    std::fill(ball.begin(), ball.end(), inf);
    balls.push_back(std::move(inside));
  }
  return balls;
}

}  // namespace mimic::deform
