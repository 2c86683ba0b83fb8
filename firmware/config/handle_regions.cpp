#include "firmware/config/handle_regions.hpp"

#include <algorithm>
#include <charconv>
#include <functional>
#include <limits>
#include <queue>

#include <fmt/format.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"
#include "firmware/geometry/adjacency.hpp"

namespace mimic::config {

namespace {

// Edge-path (Dijkstra) distances from `source` over the mesh's edges; unreachable = +inf.
std::vector<double> edge_distances(const geometry::TriMesh& mesh,
                                   const geometry::VertexAdjacency& adj, int source) {
  std::vector<double> dist(static_cast<std::size_t>(mesh.vertex_count()),
                           std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[static_cast<std::size_t>(source)] = 0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[static_cast<std::size_t>(u)]) continue;
    for (int e = adj.offsets[static_cast<std::size_t>(u)];
         e < adj.offsets[static_cast<std::size_t>(u) + 1]; ++e) {
      const int v = adj.neighbors[static_cast<std::size_t>(e)];
      const double nd = d + (mesh.V.row(u) - mesh.V.row(v)).norm();
      if (nd < dist[static_cast<std::size_t>(v)]) {
        dist[static_cast<std::size_t>(v)] = nd;
        queue.emplace(nd, v);
      }
    }
  }
  return dist;
}

std::vector<int> sphere_region(const geometry::TriMesh& mesh, const Eigen::RowVector3d& c,
                               double radius) {
  std::vector<int> out;
  for (int v = 0; v < mesh.vertex_count(); ++v)
    if ((mesh.V.row(v) - c).norm() <= radius) out.push_back(v);
  return out;
}

int nearest_vertex(const geometry::TriMesh& mesh, const Eigen::RowVector3d& p) {
  int best = 0;
  (mesh.V.rowwise() - p).rowwise().squaredNorm().minCoeff(&best);
  return best;
}

// Whitespace-separated 0-based indices; '#' comments. Errors name the file:line:column.
std::vector<int> read_vertex_file(const HandleRegion& h, int vertex_count, Diagnostics& diag) {
  std::vector<int> out;
  std::string text;
  try {
    text = read_regular_file(h.vertex_file, input_limit::table);
  } catch (const Error& e) {
    diag.error(h.where, fmt::format("handle '{}': cannot read the vertex file {} (expected a "
                                    "text file of vertex indices)",
                                    h.name, e.what()));
    return out;
  }
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < text.size();) {
    const char ch = text[i];
    if (ch == '\n') {
      ++line;
      line_start = ++i;
    } else if (ch == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (ch == ' ' || ch == '\t' || ch == '\r' || ch == ',') {
      ++i;
    } else {
      std::size_t end = i;
      while (end < text.size() && !std::strchr(" \t\r\n,#", text[end])) ++end;
      long long v = -1;
      auto [ptr, ec] = std::from_chars(text.data() + i, text.data() + end, v);
      const Where w{h.vertex_file.string(), line, static_cast<int>(i - line_start) + 1};
      if (ec != std::errc() || ptr != text.data() + end) {
        diag.error(w, fmt::format("'{}' is not a vertex index (expected an integer)",
                                  text.substr(i, end - i)));
      } else if (v < 0 || v >= vertex_count) {
        diag.error(
            w, fmt::format("vertex {} is out of range (expected 0 .. {})", v, vertex_count - 1));
      } else {
        out.push_back(static_cast<int>(v));
      }
      i = end;
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void check_disjoint(const Character& character, const std::vector<Region>& regions, int n,
                    Diagnostics& diag) {
  std::vector<int> owner(static_cast<std::size_t>(n), -1);
  for (std::size_t h = 0; h < regions.size(); ++h) {
    std::vector<int> shared(regions.size(), 0);
    for (int v : regions[h]) {
      int& o = owner[static_cast<std::size_t>(v)];
      if (o >= 0)
        ++shared[static_cast<std::size_t>(o)];
      else
        o = static_cast<int>(h);
    }
    for (std::size_t o = 0; o < regions.size(); ++o)
      if (shared[o] > 0)
        diag.error(character.handles[h].where,
                   fmt::format("handle '{}' overlaps handle '{}' in {} vertices (expected "
                               "disjoint regions: move the centres apart or shrink the radii)",
                               character.handles[h].name, character.handles[o].name, shared[o]));
  }
}

}  // namespace

std::vector<int> geodesic_extrema(const geometry::TriMesh& mesh, int count) {
  std::vector<int> out;
  if (mesh.vertex_count() == 0 || count <= 0) return out;
  const auto adj = geometry::vertex_adjacency(mesh);
  const Eigen::RowVector3d centre = mesh.V.colwise().mean();
  // dist: the edge-path distance to the nearest of {middle, extremities found so far}.
  auto dist = edge_distances(mesh, adj, nearest_vertex(mesh, centre));
  const double spacing = 0.15 * geometry::bbox_diagonal(mesh.V);
  while (static_cast<int>(out.size()) < count) {
    int best = -1;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      const double d = dist[static_cast<std::size_t>(v)];
      if (std::isfinite(d) && (best < 0 || d > dist[static_cast<std::size_t>(best)])) best = v;
    }
    if (best < 0 || dist[static_cast<std::size_t>(best)] < spacing) break;
    out.push_back(best);
    const auto from = edge_distances(mesh, adj, best);
    for (std::size_t v = 0; v < dist.size(); ++v) dist[v] = std::min(dist[v], from[v]);
  }
  return out;
}

std::vector<Region> resolve_handle_regions(const Character& character,
                                           const geometry::TriMesh& mesh, Diagnostics& diag) {
  std::vector<Region> regions(character.handles.size());
  std::vector<int> extrema;
  for (std::size_t i = 0; i < character.handles.size(); ++i) {
    const HandleRegion& h = character.handles[i];
    const std::size_t reported = diag.items.size();
    if (h.kind == RegionKind::vertices) {
      regions[i] = read_vertex_file(h, mesh.vertex_count(), diag);
    } else if (h.kind == RegionKind::sphere) {
      regions[i] = sphere_region(mesh, h.center.transpose(), h.radius);
    } else {
      if (extrema.empty()) extrema = geodesic_extrema(mesh, 16);
      int pick = -1;
      if (h.has_hint) {
        double best = std::numeric_limits<double>::infinity();
        for (int v : extrema) {
          const double d = (mesh.V.row(v) - h.center.transpose()).norm();
          if (d < best) best = d, pick = v;
        }
      } else if (h.rank < static_cast<int>(extrema.size())) {
        pick = extrema[static_cast<std::size_t>(h.rank)];
      }
      if (pick < 0) {
        diag.error(h.where, fmt::format("handle '{}': the mesh has {} geodesic extremities "
                                        "(expected rank < {})",
                                        h.name, extrema.size(), extrema.size()));
        continue;
      }
      regions[i] = sphere_region(mesh, mesh.V.row(pick), h.radius);
    }
    if (regions[i].empty() && h.kind != RegionKind::vertices) {
      const Eigen::RowVector3d c = h.center.transpose();
      const double nearest =
          mesh.vertex_count() ? (mesh.V.rowwise() - c).rowwise().norm().minCoeff() : 0.0;
      diag.error(h.where, fmt::format("handle '{}' selects no vertex (radius {} around [{}, {}, "
                                      "{}]; the nearest vertex is {:.4g} away: expected a centre "
                                      "on the mesh or a larger radius)",
                                      h.name, h.radius, c.x(), c.y(), c.z(), nearest));
    } else if (regions[i].empty() && diag.items.size() == reported) {
      diag.error(h.where, fmt::format("handle '{}': its vertex file lists no vertex (expected "
                                      "at least one index)",
                                      h.name));
    }
  }
  check_disjoint(character, regions, mesh.vertex_count(), diag);
  return regions;
}

std::vector<Region> resolve_handle_regions(const Character& character,
                                           const geometry::TriMesh& mesh) {
  Diagnostics diag;
  auto regions = resolve_handle_regions(character, mesh, diag);
  if (!diag.ok()) {
    std::string s = diag.str();
    s.pop_back();
    throw Error(s);
  }
  return regions;
}

Eigen::Matrix<double, Eigen::Dynamic, 3> region_centroids(const geometry::TriMesh& mesh,
                                                          const std::vector<Region>& regions) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> c =
      Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(static_cast<Eigen::Index>(regions.size()), 3);
  for (std::size_t i = 0; i < regions.size(); ++i) {
    for (int v : regions[i]) c.row(static_cast<Eigen::Index>(i)) += mesh.V.row(v);
    if (!regions[i].empty()) c.row(static_cast<Eigen::Index>(i)) /= double(regions[i].size());
  }
  return c;
}

}  // namespace mimic::config
