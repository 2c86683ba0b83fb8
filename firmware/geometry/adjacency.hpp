#pragma once
// Mesh connectivity used by the checks, the isolines and the subdivision.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "firmware/geometry/mesh.hpp"

namespace mimic::geometry {

// Vertex one-rings in compressed rows: the neighbours of vertex v are
//   neighbors[offsets[v] .. offsets[v+1]), ascending, each edge once per direction.
struct VertexAdjacency {
  std::vector<int> offsets;    // #V + 1
  std::vector<int> neighbors;  // 2 #E
};
VertexAdjacency vertex_adjacency(const TriMesh& mesh);

// Across each triangle edge: FF #F by 3, FF(f,k) is the face sharing the edge opposite corner k
// (edge (F(f,(k+1)%3), F(f,(k+2)%3))), or -1 on a boundary. Edges of more than two faces are
// non-manifold: face_adjacency throws mimic::Error for them (check_mesh reports them first).
using FaceAdjacency = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
FaceAdjacency face_adjacency(const TriMesh& mesh);

// Connected components over shared vertices: labels #V (0-based, in order of first vertex),
// returns the number of components (an isolated vertex is a component of its own).
int connected_components(const TriMesh& mesh, Eigen::VectorXi* labels = nullptr);

// Undirected edge key (a < b) packed in 64 bits.
inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

}  // namespace mimic::geometry
