#pragma once
// The propagation fields of the paper (§3.1, Eq. 2): the low-frequency generalized eigenvectors
// of the cotangent Laplacian, L e = lambda M e.
#include <memory>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace mimic::deform {

struct Eigenfields {
  Eigen::MatrixXd E;            // #V by n: M-orthonormal eigenvectors, constant one dropped
  Eigen::VectorXd eigenvalues;  // n ascending, >= 0 (of -L: L is negative semi-definite)
};

// The symbolic half of the factorization the eigensolve makes (the fill-reducing ordering and the
// elimination tree): it needs only the pattern of L (geometry::laplacian_pattern, from the
// connectivity), so the bake computes it beside the Laplacian's values. The result of eigenfields()
// is the same with or without it.
class EigenfieldsSymbolic {
 public:
  using Ldlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
  explicit EigenfieldsSymbolic(const Eigen::SparseMatrix<double>& pattern);
  Ldlt& ldlt() { return *ldlt_; }
  Eigen::Index size() const { return size_; }

 private:
  std::unique_ptr<Ldlt> ldlt_;
  Eigen::Index size_ = 0;
};

// Inputs:
//   L  #V by #V cotangent matrix (geometry::cotangent_matrix, negative semi-definite)
//   M  #V by #V diagonal lumped mass matrix (geometry::mass_matrix)
//   count  n fields to keep
// Computes the n + 1 smallest eigenpairs of -L x = lambda M x by Spectra shift-invert around a
// small negative shift (L is singular: a shift of 0 cannot be factored), with a sparse LDLT of
// -L - sigma M; drops the first (constant) one and signs each eigenvector so its entry of largest
// magnitude is positive (ties: the lowest index), so two bakes of one mesh agree bit for bit.
// Throws mimic::Error when Spectra does not converge.
//   symbolic  optional: made from L's pattern beforehand (and used up here)
Eigenfields eigenfields(const Eigen::SparseMatrix<double>& L, const Eigen::SparseMatrix<double>& M,
                        int count, EigenfieldsSymbolic* symbolic = nullptr);

}  // namespace mimic::deform
