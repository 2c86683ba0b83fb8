#pragma once
// A triangle mesh in the shape notation used throughout mimic (after libigl):
//   V  #V by 3 vertex positions (double: the bake's precision; the runtime uses float copies)
//   F  #F by 3 vertex indices of each triangle, counter-clockwise seen from outside
#include <Eigen/Core>

namespace mimic::geometry {

using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct TriMesh {
  Vertices V;
  Faces F;

  int vertex_count() const { return static_cast<int>(V.rows()); }
  int face_count() const { return static_cast<int>(F.rows()); }
};

// Length of the diagonal of the axis-aligned bounding box of V (0 for an empty mesh).
double bbox_diagonal(const Vertices& V);

}  // namespace mimic::geometry
