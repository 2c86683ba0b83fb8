#include "firmware/deform/eigenfields.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic::deform {
namespace {

// y = (A - sigma B)^-1 x with a simplicial LDLT, the operator Spectra's shift-invert mode needs.
// A - sigma B is positive definite for sigma < 0, so LDLT is stable and faster than SparseLU.
class ShiftInvertLdlt {
 public:
  using Scalar = double;
  ShiftInvertLdlt(const Eigen::SparseMatrix<double>& A, const Eigen::SparseMatrix<double>& B)
      : A_(A), B_(B) {}
  Eigen::Index rows() const { return A_.rows(); }
  Eigen::Index cols() const { return A_.cols(); }
  void set_shift(double sigma) {
    const Eigen::SparseMatrix<double> S = A_ - sigma * B_;
    ldlt_.compute(S);
    if (ldlt_.info() != Eigen::Success)
      throw Error(fmt::format("eigenfields: cannot factor the shifted Laplacian (shift {:.3g})", sigma));
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, A_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, A_.rows());
    y.noalias() = ldlt_.solve(x);
  }

 private:
  const Eigen::SparseMatrix<double>& A_;
  const Eigen::SparseMatrix<double>& B_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt_;
};

void fix_signs(Eigen::MatrixXd& E) {
  for (Eigen::Index c = 0; c < E.cols(); ++c) {
    // The first entry within round-off of the largest magnitude decides: a symmetric shape has
    // mirrored entries of equal magnitude, and the lowest index is a stable choice among them.
    const double top = E.col(c).cwiseAbs().maxCoeff();
    Eigen::Index r = 0;
    while (std::abs(E(r, c)) < top * (1.0 - 1e-8)) ++r;
    if (E(r, c) < 0.0) E.col(c) = -E.col(c);
  }
}

}  // namespace

Eigenfields eigenfields(const Eigen::SparseMatrix<double>& L, const Eigen::SparseMatrix<double>& M,
                        int count) {
  const Eigen::Index n = L.rows();
  const int wanted = count + 1;
  if (count < 1 || wanted >= n)
    throw Error(fmt::format("eigenfields: {} fields asked of a mesh of {} vertices", count, n));
  const Eigen::SparseMatrix<double> A = -L;
  const double area = M.diagonal().sum();
  // Eigenvalues scale as 1/area; this shift sits just below the zero eigenvalue.
  const double sigma = -1e-2 / area;
  ShiftInvertLdlt op(A, M);
  Spectra::SparseSymMatProd<double> bop(M);
  // A few more pairs than wanted: single-vector Lanczos resolves a repeated eigenvalue (a
  // symmetric shape's) only through round-off, and the copies it finds last sit at the end of the
  // converged set; asking for spare pairs keeps every copy of the wanted ones.
  const int asked = static_cast<int>(std::min<Eigen::Index>(n - 1, wanted + 4));
  const int ncv = static_cast<int>(std::min<Eigen::Index>(n, std::max(2 * asked + 1, 40)));
  Spectra::SymGEigsShiftSolver<ShiftInvertLdlt, Spectra::SparseSymMatProd<double>,
                               Spectra::GEigsMode::ShiftInvert>
      solver(op, bop, asked, ncv, sigma);
  // A fixed start vector (Spectra's default is random with a fixed seed; be explicit).
  const Eigen::VectorXd start = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  solver.init(start.data());
  solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10, Spectra::SortRule::SmallestAlge);
  if (solver.info() != Spectra::CompInfo::Successful)
    throw Error(fmt::format("eigenfields: Spectra did not converge on {} eigenpairs", wanted));
  const Eigen::VectorXd values = solver.eigenvalues();  // ascending (SmallestAlge)
  const Eigen::MatrixXd vectors = solver.eigenvectors();
  Eigenfields out;
  out.eigenvalues = values.segment(1, count);  // the constant one (values(0)) dropped
  out.E = vectors.middleCols(1, count);
  fix_signs(out.E);
  return out;
}

}  // namespace mimic::deform
