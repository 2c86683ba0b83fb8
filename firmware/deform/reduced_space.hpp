#pragma once
// The reduced space of the deformation (paper §3.1): eigenfields of the cotangent Laplacian, their
// isolines, one affine control transform per isoline loop (or per isovalue), and the two-level
// interpolation X = W R (Eq. 2-3) that blends those transforms into vertex positions.
//
// The bake (bake.hpp) builds a ReducedSpace from a mesh; the solvers' precomputation consumes it
// (solver_data.hpp) and the cache stores its arrays (cache.hpp).
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "firmware/deform/eigenfields.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::deform {

// How the isolines become control transforms.
enum class ControlMode : std::int32_t {
  // One transform per connected loop of an isovalue's level set (the default: a level set of a
  // higher eigenvector is several loops in different limbs; design.md measured this better).
  per_loop = 0,
  // One transform per isovalue, shared by all its loops (the paper as written).
  per_isovalue = 1,
};

struct ReducedSpaceOptions {
  int fields = 8;     // n_e: eigenfields kept (the constant one is dropped)
  int isolines = 10;  // n_iso: isovalues per field, evenly spaced over the field's range
  ControlMode controls = ControlMode::per_loop;
};

// One control transform T_t: the isoline loop `loop` of isovalue `isovalue` of field `field`.
// loop is the loop's index among that isovalue's loops (0 in per_isovalue mode).
struct Control {
  std::int32_t field = 0;
  std::int32_t isovalue = 0;
  std::int32_t loop = 0;
};

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXu16 = Eigen::Matrix<std::uint16_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct ReducedSpace {
  ReducedSpaceOptions options;

  // Fields (Eq. 2): E  #V by n_e generalized eigenvectors L e = lambda M e, M-orthonormal
  // (e^T M e = 1), the constant one dropped, each signed so its entry of largest magnitude is
  // positive (reproducible bakes). eigenvalues  n_e, ascending, the magnitudes of L's (L is
  // negative semi-definite in libigl's convention; these are -lambda >= 0).
  Eigen::MatrixXd E;
  Eigen::VectorXd eigenvalues;

  // Eq. 2-3 global field weights: w_i = |(x^T M e_i, y^T M e_i, z^T M e_i)|, normalized to sum 1.
  Eigen::VectorXd field_weights;  // n_e

  // isovalues  n_e by n_iso: isovalue j of field i, ascending in j, strictly inside the range.
  Eigen::MatrixXd isovalues;

  // T controls (the reduced unknowns: 4 per coordinate each, R_c = T by 4).
  std::vector<Control> controls;

  // Crossed triangles: crossed  #C triangle indices (ascending) cut by at least one isoline;
  // the controls of crossed triangle c are crossed_controls[crossed_offsets[c] ..
  // crossed_offsets[c+1]) (CSR; a triangle can be cut by isolines of several fields).
  Eigen::VectorXi crossed;
  std::vector<std::int32_t> crossed_offsets;   // #C + 1
  std::vector<std::int32_t> crossed_controls;  // crossed_offsets.back()

  // The two-level interpolation as a blend skin, K = 2 n_e slots per vertex: for field i, the
  // slots 2i and 2i+1 hold the controls of the isolines below and above the vertex's field value
  // (the loop nearest to it), with weights w_i (1 - s) and w_i s (s the local fraction between
  // the two isovalues). A vertex outside the outermost isovalues, or in a band component touched
  // by only one isoline, gives w_i to that control and 0 to the other slot. Rows sum to 1.
  RowMatrixXu16 skin_index;  // #V by K, < T
  RowMatrixXf skin_weight;   // #V by K

  int field_count() const { return static_cast<int>(E.cols()); }
  int isoline_count() const { return static_cast<int>(isovalues.cols()); }
  int transform_count() const { return static_cast<int>(controls.size()); }
  int slots() const { return static_cast<int>(skin_index.cols()); }
  int crossed_count() const { return static_cast<int>(crossed.size()); }
};

// Builds the isolines, their loops, the controls, the crossed triangles and the skin from the
// eigenfields (the part of the bake after the eigensolve). Fields run on up to `threads` threads.
//   mesh    V #V by 3, F #F by 3 (check_mesh passed)
//   M       #V by #V lumped mass (for the Eq. 2 projections)
//   fields  from eigenfields(), n_e = options.fields
// Throws mimic::Error when the controls would not fit the skin's 16-bit indices.
ReducedSpace reduced_space_from_fields(const geometry::TriMesh& mesh,
                                       const Eigen::SparseMatrix<double>& M, Eigenfields fields,
                                       const ReducedSpaceOptions& options, int threads = 2);

// The sparse interpolation matrix of X = W R, with the rest positions folded in:
//   W  #V by 4T, W(v, 4t + a) = sum over slots k of v with index t of weight(v,k) * [x_v y_v z_v
//   1]_a
// so for each output coordinate c, X_c = W R_c with R_c the T by 4 stack (flattened row-major)
// of row c of every control's 3x4 [A | t]. Identity transforms give back V.
//   mesh   the rest mesh the space was built on (V #V by 3)
Eigen::SparseMatrix<double, Eigen::RowMajor> blend_matrix(const geometry::TriMesh& mesh,
                                                          const ReducedSpace& space);

}  // namespace mimic::deform
