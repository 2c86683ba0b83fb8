#pragma once
// The discrete Laplace-Beltrami operator of a triangle mesh, cotangent weights (paper §4.2).
#include <Eigen/SparseCore>

#include "firmware/geometry/mesh.hpp"

namespace mimic::geometry {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Inputs:
//   mesh  V #V by 3, F #F by 3
// Output:
//   L  #V by #V symmetric cotangent matrix, L(i,j) = (cot a_ij + cot b_ij) / 2 for an edge ij,
//      L(i,i) = -sum_j L(i,j): negative semi-definite, rows sum to zero (libigl's convention).
SparseMatrix cotangent_matrix(const TriMesh& mesh);

// The sparsity pattern of cotangent_matrix (each vertex's neighbours and itself, sorted, values
// zero) from the connectivity alone: what a fill-reducing ordering of L needs.
SparseMatrix laplacian_pattern(const TriMesh& mesh);

// Per half-edge cotangent weights: C #F by 3, C(f,k) = cot(angle at corner k of face f) / 2,
// the weight of the edge opposite corner k (edge (F(f,(k+1)%3), F(f,(k+2)%3))).
Eigen::MatrixX3d cotangent_weights(const TriMesh& mesh);

// Lumped (barycentric) mass matrix: M #V by #V diagonal, M(i,i) = one third of the area of the
// triangles around vertex i.
SparseMatrix mass_matrix(const TriMesh& mesh);

// Triangle areas: A #F.
Eigen::VectorXd face_areas(const TriMesh& mesh);

}  // namespace mimic::geometry
