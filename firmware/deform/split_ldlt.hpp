#pragma once
// Solves with a sparse LDLT factor on two threads. The eigensolve of the bake applies
// (A - sigma M)^-1 some fifty times, and each application is two triangular solves over the
// factor, bound by memory traffic on one core. The factor's elimination tree says which columns
// depend on which: a column's non-zeros lie on its ancestors. So the tree is cut into a small top
// part (the "serial" columns, the separators near the root) and two groups of whole subtrees of
// about equal work; the groups' forward and backward substitutions are independent, and only the
// serial columns wait for both.
//
// Bit-reproducible: the cut depends only on the factor's structure, each thread's order is fixed
// and the two threads' contributions to a serial row are added in a fixed order.
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>

namespace mimic::deform {

class SplitLdltSolve {
 public:
  using Ldlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>;

  // Plans the cut for a computed factor (which must outlive this object).
  explicit SplitLdltSolve(const Ldlt& ldlt);

  // x = (L D L^T)^-1 b in the original ordering, as ldlt.solve(b). x and b do not overlap.
  void solve(const double* b, double* x) const;

  // The share of the factor's non-zeros in the serial part, and the larger group's share (for
  // tests and the curious): a good cut has both small, the second near one half.
  double serial_share() const { return serial_share_; }
  double larger_group_share() const { return larger_share_; }

 private:
  void forward(int group, double* y, double* carry) const;
  void backward(int group, double* y) const;

  const Ldlt& ldlt_;
  int n_ = 0;
  std::vector<int> columns_[2];  // each group's columns, ascending
  std::vector<int> serial_;      // the serial columns, ascending
  // For a group column j, the entries of L's column j that lie on serial rows start at split_[j]
  // (row indices ascend, and serial rows come after the subtree's own).
  std::vector<int> split_;
  mutable std::vector<double> y_, carry_[2];
  double serial_share_ = 0.0, larger_share_ = 0.0;
};

}  // namespace mimic::deform
