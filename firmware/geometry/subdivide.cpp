#include "firmware/geometry/subdivide.hpp"

#include <cmath>
#include <unordered_map>
#include <vector>

#include "firmware/core/index.hpp"
#include "firmware/geometry/adjacency.hpp"

namespace mimic::geometry {
namespace {

struct EdgeTable {
  std::unordered_map<std::uint64_t, int> index;  // edge key -> edge number
  std::vector<std::array<int, 2>> ends;          // per edge, its two vertices
  std::vector<std::array<int, 2>> opposite;      // per edge, opposite vertices (-1: boundary)
};

EdgeTable edge_table(const TriMesh& mesh) {
  EdgeTable t;
  t.index.reserve(static_cast<std::size_t>(mesh.face_count()) * 2);
  for (int f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, (k + 1) % 3), b = mesh.F(f, (k + 2) % 3), c = mesh.F(f, k);
      const auto [it, inserted] = t.index.emplace(edge_key(a, b), static_cast<int>(t.ends.size()));
      if (inserted) {
        t.ends.push_back({a, b});
        t.opposite.push_back({c, -1});
      } else {
        t.opposite[to_size(it->second)][1] = c;
      }
    }
  }
  return t;
}

}  // namespace

TriMesh loop_subdivide(const TriMesh& mesh) {
  const int nv = mesh.vertex_count();
  const EdgeTable edges = edge_table(mesh);
  const int ne = static_cast<int>(edges.ends.size());
  TriMesh out;
  out.V.setZero(nv + ne, 3);

  // Old vertices: interior rule over the one-ring, boundary rule over the two boundary neighbours.
  Eigen::VectorXi valence = Eigen::VectorXi::Zero(nv), boundary_count = Eigen::VectorXi::Zero(nv);
  Vertices ring_sum = Vertices::Zero(nv, 3), boundary_sum = Vertices::Zero(nv, 3);
  for (int e = 0; e < ne; ++e) {
    const auto [a, b] = edges.ends[to_size(e)];
    ++valence[a];
    ++valence[b];
    ring_sum.row(a) += mesh.V.row(b);
    ring_sum.row(b) += mesh.V.row(a);
    if (edges.opposite[to_size(e)][1] < 0) {
      ++boundary_count[a];
      ++boundary_count[b];
      boundary_sum.row(a) += mesh.V.row(b);
      boundary_sum.row(b) += mesh.V.row(a);
    }
  }
  for (int v = 0; v < nv; ++v) {
    if (boundary_count[v] == 2) {
      out.V.row(v) = 0.75 * mesh.V.row(v) + 0.125 * boundary_sum.row(v);
    } else if (boundary_count[v] > 0 || valence[v] < 3) {
      out.V.row(v) = mesh.V.row(v);  // a corner of the boundary stays put
    } else {
      const double n = valence[v];
      const double beta = valence[v] == 3 ? 3.0 / 16.0 : 3.0 / (8.0 * n);
      out.V.row(v) = (1.0 - n * beta) * mesh.V.row(v) + beta * ring_sum.row(v);
    }
  }
  // Edge points.
  for (int e = 0; e < ne; ++e) {
    const auto [a, b] = edges.ends[to_size(e)];
    const auto [c, d] = edges.opposite[to_size(e)];
    if (d < 0) {
      out.V.row(nv + e) = 0.5 * (mesh.V.row(a) + mesh.V.row(b));
    } else {
      out.V.row(nv + e) =
          0.375 * (mesh.V.row(a) + mesh.V.row(b)) + 0.125 * (mesh.V.row(c) + mesh.V.row(d));
    }
  }
  // Four faces per face, orientation kept.
  out.F.resize(mesh.face_count() * 4, 3);
  for (int f = 0; f < mesh.face_count(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    const int ab = nv + edges.index.at(edge_key(a, b));
    const int bc = nv + edges.index.at(edge_key(b, c));
    const int ca = nv + edges.index.at(edge_key(c, a));
    out.F.row(4 * f + 0) << a, ab, ca;
    out.F.row(4 * f + 1) << b, bc, ab;
    out.F.row(4 * f + 2) << c, ca, bc;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  return out;
}

}  // namespace mimic::geometry
