#include "firmware/deform/split_ldlt.hpp"

#include <algorithm>
#include <thread>

namespace mimic::deform {
namespace {

// The stored strictly-lower factor: column j's rows Li[Lp[j] .. Lp[j] + count(j)), ascending.
struct Columns {
  const int* Lp;
  const int* Li;
  const int* nnz;  // per-column counts when uncompressed, else null
  const double* Lx;
  int begin(int j) const { return Lp[j]; }
  int end(int j) const { return nnz ? Lp[j] + nnz[j] : Lp[j + 1]; }
};

Columns columns_of(const SplitLdltSolve::Ldlt& ldlt) {
  const auto& L = ldlt.matrixL().nestedExpression();
  return {L.outerIndexPtr(), L.innerIndexPtr(), L.innerNonZeroPtr(), L.valuePtr()};
}

}  // namespace

SplitLdltSolve::SplitLdltSolve(const Ldlt& ldlt) : ldlt_(ldlt) {
  const Columns L = columns_of(ldlt);
  n_ = static_cast<int>(ldlt.rows());
  const auto n = static_cast<std::size_t>(n_);
  // Elimination tree: the parent of j is the first (smallest) row below the diagonal in column j.
  std::vector<int> parent(n, -1);
  std::vector<double> work(n), subtree(n);
  double total = 0.0;
  for (int j = 0; j < n_; ++j) {
    if (L.end(j) > L.begin(j)) parent[static_cast<std::size_t>(j)] = L.Li[L.begin(j)];
    work[static_cast<std::size_t>(j)] = 1.0 + (L.end(j) - L.begin(j));
    total += work[static_cast<std::size_t>(j)];
  }
  subtree = work;
  std::vector<std::vector<int>> children(n);
  std::vector<int> open;          // roots of the subtrees not yet given to a group or cut
  for (int j = 0; j < n_; ++j) {  // parent > j: children are summed before their parent is read
    const int p = parent[static_cast<std::size_t>(j)];
    if (p >= 0) {
      subtree[static_cast<std::size_t>(p)] += subtree[static_cast<std::size_t>(j)];
      children[static_cast<std::size_t>(p)].push_back(j);
    } else {
      open.push_back(j);
    }
  }
  // Cut the largest open subtree at its root (the root becomes serial, its children open) until
  // the open subtrees split into two bins of nearly equal work (largest first into the lighter
  // bin), keeping the cut that gives the least serial + larger-bin work.
  double serial_work = 0.0;
  double best_span = total + 1.0;
  std::vector<int> best_open;
  auto by_work = [&](int a, int b) {
    const double wa = subtree[static_cast<std::size_t>(a)],
                 wb = subtree[static_cast<std::size_t>(b)];
    return wa != wb ? wa > wb : a < b;
  };
  // Bounded planning: a chain at the top of the tree (a separator) takes a step per column, and a
  // bushy tree opens many subtrees at once (then the bins balance anyway).
  for (int step = 0;; ++step) {
    std::sort(open.begin(), open.end(), by_work);
    double bins[2] = {0.0, 0.0};
    for (const int r : open)
      bins[bins[1] < bins[0] ? 1 : 0] += subtree[static_cast<std::size_t>(r)];
    const double span = serial_work + std::max(bins[0], bins[1]);
    if (span < best_span) {
      best_span = span;
      best_open = open;
    }
    // Deeper cuts cannot pay once the serial part is a quarter of the work.
    if (open.empty() || step >= 8000 || open.size() > 512 || serial_work > 0.25 * total) break;
    const int r = open.front();
    open.erase(open.begin());
    serial_work += work[static_cast<std::size_t>(r)];
    for (const int c : children[static_cast<std::size_t>(r)]) open.push_back(c);
  }
  // The columns outside best_open's subtrees are the serial ones (marked below by group -1).
  std::sort(best_open.begin(), best_open.end(), by_work);
  // Each open subtree goes whole to the lighter bin; mark its nodes by walking down from its root.
  std::vector<signed char> group(n, -1);
  double bins[2] = {0.0, 0.0};
  std::vector<int> stack;
  for (const int r : best_open) {
    const int g = bins[1] < bins[0] ? 1 : 0;
    bins[g] += subtree[static_cast<std::size_t>(r)];
    stack.assign(1, r);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      group[static_cast<std::size_t>(v)] = static_cast<signed char>(g);
      for (const int c : children[static_cast<std::size_t>(v)]) stack.push_back(c);
    }
  }
  split_.assign(n, 0);
  for (int j = 0; j < n_; ++j) {
    const int g = group[static_cast<std::size_t>(j)];
    if (g < 0) {
      serial_.push_back(j);
      continue;
    }
    columns_[g].push_back(j);
    int p = L.begin(j);
    while (p < L.end(j) && group[static_cast<std::size_t>(L.Li[p])] == g) ++p;
    split_[static_cast<std::size_t>(j)] = p;
  }
  double serial_total = 0.0;
  for (const int j : serial_) serial_total += work[static_cast<std::size_t>(j)];
  serial_share_ = serial_total / total;
  larger_share_ = std::max(bins[0], bins[1]) / total;
  y_.resize(n);
  for (auto& c : carry_) c.assign(n, 0.0);
}

// L y = y on the group's columns; contributions to serial rows go to `carry`.
void SplitLdltSolve::forward(int group, double* y, double* carry) const {
  const Columns L = columns_of(ldlt_);
  for (const int j : columns_[group]) {
    const double yj = y[j];
    const int s = split_[static_cast<std::size_t>(j)], e = L.end(j);
    for (int p = L.begin(j); p < s; ++p) y[L.Li[p]] -= L.Lx[p] * yj;
    for (int p = s; p < e; ++p) carry[L.Li[p]] -= L.Lx[p] * yj;
  }
}

// L^T y = y on the group's columns, descending (the serial rows are final by then).
void SplitLdltSolve::backward(int group, double* y) const {
  const Columns L = columns_of(ldlt_);
  const std::vector<int>& cols = columns_[group];
  for (auto it = cols.rbegin(); it != cols.rend(); ++it) {
    const int j = *it;
    double sum = 0.0;
    for (int p = L.begin(j), e = L.end(j); p < e; ++p) sum += L.Lx[p] * y[L.Li[p]];
    y[j] -= sum;
  }
}

void SplitLdltSolve::solve(const double* b, double* x) const {
  const Columns L = columns_of(ldlt_);
  const auto n = static_cast<Eigen::Index>(n_);
  Eigen::Map<Eigen::VectorXd> y(y_.data(), n);
  y = ldlt_.permutationP() * Eigen::Map<const Eigen::VectorXd>(b, n);
  double* yd = y_.data();
  {
    std::thread other([&] { forward(1, yd, carry_[1].data()); });
    forward(0, yd, carry_[0].data());
    other.join();
  }
  for (const int j : serial_) {
    const auto i = static_cast<std::size_t>(j);
    yd[j] += carry_[0][i];
    yd[j] += carry_[1][i];
    carry_[0][i] = carry_[1][i] = 0.0;
    const double yj = yd[j];
    for (int p = L.begin(j), e = L.end(j); p < e; ++p) yd[L.Li[p]] -= L.Lx[p] * yj;
  }
  y.array() /= ldlt_.vectorD().array();
  for (auto it = serial_.rbegin(); it != serial_.rend(); ++it) {
    const int j = *it;
    double sum = 0.0;
    for (int p = L.begin(j), e = L.end(j); p < e; ++p) sum += L.Lx[p] * yd[L.Li[p]];
    yd[j] -= sum;
  }
  {
    std::thread other([&] { backward(1, yd); });
    backward(0, yd);
    other.join();
  }
  Eigen::Map<Eigen::VectorXd>(x, n) = ldlt_.permutationPinv() * y;
}

}  // namespace mimic::deform
