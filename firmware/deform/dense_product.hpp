#pragma once
// The one dense product of the reduced solvers' frame, out = A b with b of three columns (the
// local step's S = P r and the transforms R = M1 r): a kernel that reads each row of A once and
// keeps three accumulators per row in SIMD registers (two rows at a time, so each chunk of b is
// loaded once for both). Eigen's lazy product computes one dot product at a time, which made it
// the frame's largest cost (bench_solver's BM_Solve measures the frame).
#include <Eigen/Core>

namespace mimic::deform {

using RowMatrixXfD = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MatrixX3fD = Eigen::Matrix<float, Eigen::Dynamic, 3>;  // column-major: columns contiguous

// out = A b.  A rows by n (row-major), b n by 3, out rows by 3 (resized).
void multiply_three_columns(const RowMatrixXfD& A, const MatrixX3fD& b, MatrixX3fD& out);

}  // namespace mimic::deform
