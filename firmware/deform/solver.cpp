// The reduced solvers behind solver.hpp. Both are one engine over the quadratic of
// solver_data.hpp; they differ in the precomputed matrices (A0, K, G) read from the cache:
//   "paper"  Eq. 8-9: Laplacian least squares, Laplacian coordinates rotated by W_delta R_delta;
//   "arap"   the ARAP energy in the same reduced space, rotations on geodesic clusters (FAST).
//
// Per handle set (set_handles): A = A0 + h U U^T, U = (Phi W)^T (4T by m), factored once
// (Cholesky); then everything a frame needs is folded into small dense matrices:
//   R = M1 r + M2 C + m0     (4T by 3: M1 = A^-1 K, M2 = A^-1 h U; float at run time)
//   S = P r + Q C + p0       (3k by 3: P = G^T M1, Q = G^T M2), S's block j is rotation j's
//                            covariance, so an iteration (local step) costs O(k^2), independent
//                            of #V and of T, and R is formed once at the end of the frame.
#include "firmware/deform/solver.hpp"

#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "firmware/core/error.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/dense_product.hpp"
#include "firmware/deform/solver_rotation.hpp"

namespace mimic::deform {

namespace {

using ConstRowMap =
    Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

class ReducedSolver final : public Solver {
 public:
  ReducedSolver(std::string name, const CharacterCache& cache, const SolverOptions& options)
      : name_(std::move(name)),
        options_(options),
        skin_(cache.skin()),
        transforms_(cache.transform_count()),
        A0_(map(cache, "A0", 4 * transforms_, 4 * transforms_)),
        K_(map(cache, "K", 4 * transforms_, -1)),
        G_(map(cache, "G", 4 * transforms_, K_.cols())) {
    if (K_.cols() % 3 != 0 || K_.cols() == 0) {
      throw error_at(cache.path().string(), "section " + solver_section(name_, "K") + " has " +
                                                std::to_string(K_.cols()) +
                                                " columns, expected a positive multiple of 3");
    }
    if (options_.iterations == 0) options_.iterations = default_iterations(name_);
    if (options_.iterations < 1) {
      throw error_at("solver iterations",
                     "expected >= 1, got " + std::to_string(options_.iterations));
    }
    const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> rest(
        skin_.rest.data(), skin_.vertex_count, 3);
    const double diagonal =
        (rest.colwise().maxCoeff() - rest.colwise().minCoeff()).cast<double>().norm();
    handle_scale_ =
        options_.handle_weight * options_.handle_weight / std::max(diagonal * diagonal, 1e-300);
  }

  void set_handles(std::span<const Handle> handles) override {
    const Eigen::Index n4 = A0_.rows();
    const Eigen::Index m = static_cast<Eigen::Index>(handles.size());
    const Eigen::MatrixXd U = handle_rows(handles);
    Eigen::MatrixXd A = A0_;
    A.noalias() += handle_scale_ * U * U.transpose();
    // A0 is singular along a common translation of all transforms (W's rows sum to one); the
    // handles fix it, and a tiny pull towards the identity keeps an empty handle set solvable
    // without moving the rest solution.
    const double ridge = 1e-9 * A0_.trace() / static_cast<double>(n4);
    A.diagonal().array() += ridge;
    const Eigen::LLT<Eigen::MatrixXd> llt(A);
    if (llt.info() != Eigen::Success) {
      throw error_at("solver " + name_, "the reduced system could not be factorized");
    }
    Eigen::MatrixXd identity = Eigen::MatrixXd::Zero(n4, 3);
    for (Eigen::Index t = 0; t < n4 / 4; ++t) {
      for (int c = 0; c < 3; ++c) identity(4 * t + c, c) = ridge;
    }
    const Eigen::MatrixXd M1 = llt.solve(Eigen::MatrixXd(K_));
    const Eigen::MatrixXd M2 = llt.solve(handle_scale_ * U);
    const Eigen::MatrixXd m0 = llt.solve(identity);
    // Formed in double, used in float: a frame is a few small dense products whose results are
    // rotations to fit and float transforms, and float halves their cost (twice the SIMD lanes).
    P_ = (G_.transpose() * M1).cast<float>();
    Q_ = G_.transpose() * M2;
    p0_ = G_.transpose() * m0;
    M1_ = M1.cast<float>();
    M2_ = M2.cast<float>();
    m0_ = m0.cast<float>();
    handle_count_ = m;
    reset();
  }

  void solve(const Eigen::Matrix<double, Eigen::Dynamic, 3>& targets,
             std::span<float> transforms) override {
    if (handle_count_ < 0) throw error_at("solver " + name_, "solve() before set_handles()");
    if (targets.rows() != handle_count_) {
      throw error_at("solver " + name_, "got " + std::to_string(targets.rows()) + " targets for " +
                                            std::to_string(handle_count_) + " handles");
    }
    if (transforms.size() != static_cast<std::size_t>(transforms_) * kTransformFloats) {
      throw error_at("solver " + name_, "transforms has " + std::to_string(transforms.size()) +
                                            " floats, expected " +
                                            std::to_string(transforms_ * kTransformFloats));
    }
    const MatrixX3f offset_S = (Q_ * targets + p0_).cast<float>();
    for (int it = 0; it < options_.iterations; ++it) {
      multiply_three_columns(P_, r_, S_);
      S_ += offset_S;
      local_step();
    }
    multiply_three_columns(M1_, r_, R_);
    R_.noalias() += M2_ * targets.cast<float>();
    R_ += m0_;
    for (int t = 0; t < transforms_; ++t) {
      for (int c = 0; c < 3; ++c) {
        for (int a = 0; a < 4; ++a) {
          transforms[static_cast<std::size_t>(t * kTransformFloats + c * 4 + a)] = R_(4 * t + a, c);
        }
      }
    }
  }

  void reset() override {
    const Eigen::Index k = K_.cols() / 3;
    rotations_.assign(static_cast<std::size_t>(k), Eigen::Quaterniond::Identity());
    r_.setZero(3 * k, 3);
    for (Eigen::Index j = 0; j < k; ++j) r_.block<3, 3>(3 * j, 0).setIdentity();
  }

 private:
  ConstRowMap map(const CharacterCache& cache, const char* part, Eigen::Index rows,
                  Eigen::Index cols) {
    const std::string section = solver_section(name_, part);
    const std::span<const double> data = cache.section_f64(section, rows, cols);
    const Eigen::Index c = cols >= 0 ? cols : cache.section(section).cols;
    return ConstRowMap(data.data(), rows, c);
  }

  // U = (Phi W)^T: column h averages the W rows of handle h's vertices (from the skin).
  Eigen::MatrixXd handle_rows(std::span<const Handle> handles) const {
    Eigen::MatrixXd U =
        Eigen::MatrixXd::Zero(A0_.rows(), static_cast<Eigen::Index>(handles.size()));
    for (std::size_t h = 0; h < handles.size(); ++h) {
      const std::vector<int>& vs = handles[h].vertices;
      if (vs.empty()) throw error_at("handle " + std::to_string(h), "has no vertices");
      const double share = 1.0 / static_cast<double>(vs.size());
      for (const int v : vs) {
        if (v < 0 || v >= skin_.vertex_count) {
          throw error_at("handle " + std::to_string(h), "vertex " + std::to_string(v) +
                                                            " outside 0.." +
                                                            std::to_string(skin_.vertex_count - 1));
        }
        const auto p = static_cast<std::size_t>(v);
        const Eigen::Vector4d x(skin_.rest[3 * p], skin_.rest[3 * p + 1], skin_.rest[3 * p + 2],
                                1.0);
        for (int k = 0; k < skin_.slots; ++k) {
          const std::size_t slot =
              p * static_cast<std::size_t>(skin_.slots) + static_cast<std::size_t>(k);
          const int t = skin_.index[slot];
          U.block<4, 1>(4 * t, static_cast<Eigen::Index>(h)) += share * skin_.weight[slot] * x;
        }
      }
    }
    return U;
  }

  // Fits every rotation to its covariance S_j (block j of S) and stores R_j^T in r.
  void local_step() {
    for (std::size_t j = 0; j < rotations_.size(); ++j) {
      const auto row = static_cast<Eigen::Index>(3 * j);
      const Eigen::Matrix3d A = S_.block<3, 3>(row, 0).transpose().cast<double>();
      refine_rotation(A, rotations_[j], 3);
      r_.block<3, 3>(row, 0) = rotations_[j].toRotationMatrix().transpose().cast<float>();
    }
  }

  std::string name_;
  SolverOptions options_;
  BlendSkin skin_;
  int transforms_;
  ConstRowMap A0_, K_, G_;
  double handle_scale_ = 0.0;
  Eigen::Index handle_count_ = -1;  // set_handles() not called yet
  using MatrixX3f = Eigen::Matrix<float, Eigen::Dynamic, 3>;
  using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMatrixXf M1_, P_;  // 4T by 3k, 3k by 3k
  Eigen::MatrixXf M2_;  // 4T by m
  Eigen::MatrixXd Q_;   // 3k by m (targets stay double until the offset is formed)
  MatrixX3f m0_;        // 4T by 3
  Eigen::Matrix<double, Eigen::Dynamic, 3> p0_;
  MatrixX3f r_, S_, R_;
  std::vector<Eigen::Quaterniond> rotations_;
};

}  // namespace

std::string solver_section(std::string_view solver, std::string_view part) {
  return "solver." + std::string(solver) + "." + std::string(part);
}

int default_iterations(std::string_view solver) {
  return solver == "arap" ? 16 : 8;
}

std::unique_ptr<Solver> make_solver(std::string_view name, const CharacterCache& cache,
                                    const SolverOptions& options) {
  if (name != "paper" && name != "arap") {
    throw error_at("solver", "unknown solver '" + std::string(name) + "', expected paper or arap");
  }
  return std::make_unique<ReducedSolver>(std::string(name), cache, options);
}

}  // namespace mimic::deform
