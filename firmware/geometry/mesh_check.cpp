#include "firmware/geometry/mesh_check.hpp"

#include <algorithm>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/geometry/adjacency.hpp"

namespace mimic::geometry {

// mesh.hpp's one function lives with the checks, its first user, so that mimic_geometry_mesh
// (the importer's and the cache's part of geometry) needs no Laplacian.
double bbox_diagonal(const Vertices& V) {
  if (V.rows() == 0) return 0.0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

namespace {

void check_indices(const TriMesh& mesh, const std::string& where) {
  const int n = mesh.vertex_count();
  std::vector<char> used(to_size(n), 0);
  for (int f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k);
      if (v < 0 || v >= n)
        throw error_at(where, fmt::format("face {} uses vertex {}, expected 0..{}", f, v, n - 1));
      used[to_size(v)] = 1;
    }
    if (mesh.F(f, 0) == mesh.F(f, 1) || mesh.F(f, 1) == mesh.F(f, 2) ||
        mesh.F(f, 0) == mesh.F(f, 2))
      throw error_at(where, fmt::format("face {} repeats a vertex ({} {} {})", f, mesh.F(f, 0),
                                        mesh.F(f, 1), mesh.F(f, 2)));
  }
  const auto unused = std::find(used.begin(), used.end(), 0);
  if (unused != used.end())
    throw error_at(where, fmt::format("vertex {} is used by no face", unused - used.begin()));
  if (!mesh.V.allFinite()) throw error_at(where, "a vertex position is not finite");
}

void check_areas(const TriMesh& mesh, const std::string& where, double min_relative_area) {
  const double d = bbox_diagonal(mesh.V);
  const double min_area = min_relative_area * d * d;
  for (int f = 0; f < mesh.face_count(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0));
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1));
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    if (!(area > min_area))
      throw error_at(where, fmt::format("face {} has zero area ({:.3g}, vertices {} {} {} are "
                                        "collinear); the bake needs non-degenerate triangles",
                                        f, area, mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)));
  }
}

void check_components(const TriMesh& mesh, const std::string& where) {
  Eigen::VectorXi labels;
  const int count = connected_components(mesh, &labels);
  if (count <= 1) return;
  std::vector<int> sizes(to_size(count), 0);
  for (const int label : labels) ++sizes[to_size(label)];
  std::sort(sizes.rbegin(), sizes.rend());
  if (sizes.size() > 5) sizes.resize(5);
  throw error_at(where, fmt::format("the mesh has {} connected components (largest: {} vertices); "
                                    "the bake needs one connected surface",
                                    count, fmt::join(sizes, ", ")));
}

}  // namespace

void check_mesh(const TriMesh& mesh, const std::string& where, const MeshCheckOptions& options) {
  if (mesh.vertex_count() < 4 || mesh.face_count() < 4)
    throw error_at(where,
                   fmt::format("the mesh has {} vertices and {} faces, expected a surface of "
                               "at least 4 of each",
                               mesh.vertex_count(), mesh.face_count()));
  check_indices(mesh, where);
  check_areas(mesh, where, options.min_relative_area);
  try {
    face_adjacency(mesh);
  } catch (const Error& e) {
    throw error_at(where, e.what());
  }
  if (!options.allow_several_components) check_components(mesh, where);
}

}  // namespace mimic::geometry
