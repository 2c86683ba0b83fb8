#pragma once
// Isolines of a scalar field on a mesh (paper §3.1): isovalues, the triangles each isoline crosses,
// its loops (one isovalue's level set can be several closed curves), and for each vertex the loop
// of the isolines just below and just above it (the local level of the two-level interpolation).
#include <vector>

#include <Eigen/Core>

#include "firmware/geometry/adjacency.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

// n isovalues evenly spaced strictly inside the range of h: min + (j + 1/2) (max - min) / n.
Eigen::VectorXd evenly_spaced_isovalues(const Eigen::VectorXd& h, int n);

// band #V: the number of isovalues <= h(v), so vertex v lies between isovalues band-1 and band.
// An edge (u, v) is crossed by isovalue j when min(band) <= j < max(band), a triangle when one of
// its edges is.
Eigen::VectorXi isovalue_bands(const Eigen::VectorXd& h, const Eigen::VectorXd& isovalues);

// The crossed triangles of each isovalue and their loops: loops are the connected components of
// the crossed triangles of one isovalue, joined across the crossed edges they share (so each loop
// is one closed curve of the level set).
struct IsolineLoops {
  std::vector<std::vector<int>> triangles;  // per isovalue: crossed triangles, ascending
  std::vector<std::vector<int>> loop;       // per isovalue: the loop of each of those triangles
  std::vector<int> loop_count;              // per isovalue
};
IsolineLoops isoline_loops(const geometry::TriMesh& mesh, const geometry::FaceAdjacency& FF,
                           const Eigen::VectorXi& band, int isovalue_count);

// For each vertex, the loop of the isovalue below it (band - 1) and above it (band) that is
// nearest along the mesh without leaving the vertex's band (Dijkstra from the isoline crossings),
// or -1 when none reaches it (outside the outermost isovalues, or a band component that touches
// only one side).
struct NearestLoops {
  Eigen::VectorXi lower;  // #V
  Eigen::VectorXi upper;  // #V
};
NearestLoops nearest_loops(const geometry::TriMesh& mesh,
                           const geometry::VertexAdjacency& adjacency, const Eigen::VectorXd& h,
                           const Eigen::VectorXd& isovalues, const Eigen::VectorXi& band,
                           const IsolineLoops& loops);

}  // namespace mimic::deform
