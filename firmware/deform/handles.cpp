#include "firmware/deform/handles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <span>
#include <utility>

#include <Eigen/Geometry>

#include "firmware/core/error.hpp"
#include "firmware/deform/quality.hpp"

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

std::vector<Handle> extremity_handles(const TriMesh& mesh, int count, double radius) {
  if (count < 1 || count > mesh.vertex_count()) {
    throw error_at("--handles", "expected 1.." + std::to_string(mesh.vertex_count()) +
                                    " handles, got " + std::to_string(count));
  }
  const std::vector<int> seeds = farthest_point_samples(mesh, count);
  const Graph g = edge_graph(mesh);
  const double inf = std::numeric_limits<double>::infinity();
  const double r = radius * geometry::bbox_diagonal(mesh.V);
  std::vector<Handle> handles;
  std::vector<double> ball(static_cast<std::size_t>(mesh.vertex_count()), inf);
  for (const int s : seeds) {
    relax_from(g, s, ball, r);
    Handle h;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      if (ball[static_cast<std::size_t>(v)] <= r) h.vertices.push_back(v);
    }
    std::fill(ball.begin(), ball.end(), inf);
    handles.push_back(std::move(h));
  }
  return handles;
}

namespace {

// Bbox axes ordered by extent, longest first.
std::array<Eigen::RowVector3d, 3> bbox_axes(const TriMesh& mesh) {
  const Eigen::RowVector3d extent = mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff();
  std::array<int, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return extent(a) > extent(b); });
  std::array<Eigen::RowVector3d, 3> axes;
  for (int k = 0; k < 3; ++k)
    axes[static_cast<std::size_t>(k)] =
        Eigen::RowVector3d::Unit(order[static_cast<std::size_t>(k)]);
  return axes;
}

// Scales the moves of `pose` (relative to rest) so that none exceeds `cap`.
void cap_moves(Targets& pose, const Targets& rest, double cap) {
  const double longest = (pose - rest).rowwise().norm().maxCoeff();
  if (longest > cap) pose = rest + (pose - rest) * (cap / longest);
}

}  // namespace

std::vector<ScriptedPose> scripted_poses(const TriMesh& mesh, const std::vector<Handle>& handles) {
  const double d = geometry::bbox_diagonal(mesh.V);
  const auto [a1, a2, a3] = bbox_axes(mesh);
  const Targets rest = handle_centroids(mesh.V, handles);
  const Eigen::RowVector3d centroid = mesh.V.colwise().mean();
  const Eigen::Index m = rest.rows();

  ScriptedPose kung_fu{"kung_fu", rest};
  kung_fu.targets.row(0) += 0.30 * d * a3;
  if (m > 1) kung_fu.targets.row(1) += 0.15 * d * a2 + 0.10 * d * a1;

  ScriptedPose lean{"lean", rest};
  double reach = 0.0;
  for (Eigen::Index h = 0; h < m; ++h) {
    if ((rest.row(h) - centroid).dot(a1) > 0.0) {
      reach = std::max(reach, (rest.row(h) - centroid).cross(a3).norm());
    }
  }
  if (reach > 0.0) {
    const double angle = std::min(2.0 * std::asin(std::min(1.0, 0.25 * d / (2.0 * reach))), 0.6);
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle, a3.transpose()).toRotationMatrix();
    for (Eigen::Index h = 0; h < m; ++h) {
      const Eigen::RowVector3d p = rest.row(h) - centroid;
      if (p.dot(a1) > 0.0) lean.targets.row(h) = centroid + (turn * p.transpose()).transpose();
    }
  }

  ScriptedPose head_down{"head_down", rest};
  Eigen::Index top = 0;
  (rest * a1.transpose()).maxCoeff(&top);
  head_down.targets.row(top) += -0.20 * d * a1 + 0.15 * d * a3;

  std::vector<ScriptedPose> poses{kung_fu, lean, head_down};
  for (ScriptedPose& p : poses) cap_moves(p.targets, rest, 0.30 * d);
  return poses;
}

Targets scripted_targets(const Targets& rest_targets, const std::vector<ScriptedPose>& poses,
                         int frame, int frames, int* pose_index) {
  if (frames < 2) throw error_at("--frames", "expected at least 2 frames");
  std::vector<const Targets*> keys{&rest_targets};
  for (const ScriptedPose& p : poses) keys.push_back(&p.targets);
  keys.push_back(&rest_targets);
  const int segments = static_cast<int>(keys.size()) - 1;
  const int f = std::clamp(frame, 0, frames - 1);
  auto start = [&](int s) {
    return static_cast<int>(std::lround(static_cast<double>(s) * (frames - 1) / segments));
  };
  int s = 0;
  while (s + 1 < segments && f >= start(s + 1)) ++s;
  if (pose_index) {
    *pose_index = -1;
    for (int k = 0; k < static_cast<int>(poses.size()); ++k) {
      if (f == start(k + 1) && start(k + 1) != start(k)) *pose_index = k;
    }
  }
  const int a = start(s), b = start(s + 1);
  const double u = b > a ? static_cast<double>(f - a) / (b - a) : 1.0;
  const double e = u * u * (3.0 - 2.0 * u);
  return (1.0 - e) * *keys[static_cast<std::size_t>(s)] +
         e * *keys[static_cast<std::size_t>(s) + 1];
}

}  // namespace mimic::deform
