#include "firmware/deform/eigenfields.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <Spectra/SymGEigsShiftSolver.h>
#include <fmt/format.h>
#include <Eigen/SparseCholesky>

#include "firmware/core/error.hpp"
#include "firmware/deform/split_ldlt.hpp"

namespace mimic::deform {
namespace {

// y = (A - sigma B)^-1 x with a simplicial LDLT, the operator Spectra's shift-invert mode needs.
// A - sigma B is positive definite for sigma < 0, so LDLT is stable and faster than SparseLU.
// The factor's symbolic analysis may come made (EigenfieldsSymbolic); the numeric one is made here.
class ShiftInvertLdlt {
 public:
  using Scalar = double;
  ShiftInvertLdlt(const Eigen::SparseMatrix<double>& A, const Eigen::SparseMatrix<double>& B,
                  EigenfieldsSymbolic::Ldlt* analyzed)
      : A_(A), B_(B), ldlt_(analyzed ? analyzed : &own_), analyzed_(analyzed != nullptr) {}
  Eigen::Index rows() const { return A_.rows(); }
  Eigen::Index cols() const { return A_.cols(); }
  void set_shift(double sigma) {
    const Eigen::SparseMatrix<double> S = A_ - sigma * B_;
    split_.reset();
    if (analyzed_) {
      ldlt_->factorize(S);
    } else {
      ldlt_->compute(S);
    }
    if (ldlt_->info() != Eigen::Success)
      throw Error(
          fmt::format("eigenfields: cannot factor the shifted Laplacian (shift {:.3g})", sigma));
    split_ = std::make_unique<SplitLdltSolve>(*ldlt_);
  }
  // The solve runs on two threads (split_ldlt.hpp): it is most of the bake's eigensolve.
  void perform_op(const double* x_in, double* y_out) const { split_->solve(x_in, y_out); }

 private:
  const Eigen::SparseMatrix<double>& A_;
  const Eigen::SparseMatrix<double>& B_;
  SplitLdltSolve::Ldlt own_;
  SplitLdltSolve::Ldlt* ldlt_;
  bool analyzed_;
  std::unique_ptr<SplitLdltSolve> split_;
};

// y = B x for the diagonal (lumped) mass matrix: Spectra's generic sparse product would walk it
// as a self-adjoint sparse matrix on every operation.
class DiagonalProduct {
 public:
  using Scalar = double;
  explicit DiagonalProduct(const Eigen::SparseMatrix<double>& B) : d_(B.diagonal()) {}
  Eigen::Index rows() const { return d_.size(); }
  Eigen::Index cols() const { return d_.size(); }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<Eigen::VectorXd>(y_out, d_.size()) =
        d_.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x_in, d_.size()));
  }

 private:
  Eigen::VectorXd d_;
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

EigenfieldsSymbolic::EigenfieldsSymbolic(const Eigen::SparseMatrix<double>& pattern)
    : ldlt_(std::make_unique<Ldlt>()), size_(pattern.rows()) {
  ldlt_->analyzePattern(pattern);
}

Eigenfields eigenfields(const Eigen::SparseMatrix<double>& L, const Eigen::SparseMatrix<double>& M,
                        int count, EigenfieldsSymbolic* symbolic) {
  const Eigen::Index n = L.rows();
  const int wanted = count + 1;
  if (count < 1 || wanted >= n)
    throw Error(fmt::format("eigenfields: {} fields asked of a mesh of {} vertices", count, n));
  const Eigen::SparseMatrix<double> A = -L;
  const double area = M.diagonal().sum();
  // Eigenvalues scale as 1/area; this shift sits just below the zero eigenvalue.
  const double sigma = -1e-2 / area;
  if (symbolic && symbolic->size() != n)
    throw Error(fmt::format("eigenfields: a symbolic analysis of {} unknowns for a Laplacian of {}",
                            symbolic->size(), n));
  for (Eigen::Index j = 0; j < M.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(M, j); it; ++it)
      if (it.row() != j && it.value() != 0.0)
        throw Error("eigenfields: the mass matrix must be diagonal (lumped)");
  ShiftInvertLdlt op(A, M, symbolic ? &symbolic->ldlt() : nullptr);
  DiagonalProduct bop(M);
  // A few more pairs than wanted: single-vector Lanczos resolves a repeated eigenvalue (a
  // symmetric shape's) only through round-off, and the copies it finds last sit at the end of the
  // converged set; asking for spare pairs keeps every copy of the wanted ones.
  const int asked = static_cast<int>(std::min<Eigen::Index>(n - 1, wanted + 4));
  // Lanczos basis size: Spectra wants more than 2 asked; every restart then sweeps the basis
  // (#V by ncv) a few times per operation, which at 104k vertices costs as much as the solve, so
  // a few above the minimum is fastest (bench_bake; docs/architecture.md has the sizes tried).
  const int ncv = static_cast<int>(std::min<Eigen::Index>(n, 2 * asked + 8));
  Spectra::SymGEigsShiftSolver<ShiftInvertLdlt, DiagonalProduct, Spectra::GEigsMode::ShiftInvert>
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
