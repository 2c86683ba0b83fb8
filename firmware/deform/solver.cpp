// The reduced solver behind solver.hpp: one engine over the quadratic of solver_data.hpp; the
// kinds differ only in the precomputed matrices (A0, K, G) read from the cache:
//   paper  Eq. 8-9: Laplacian least squares, Laplacian coordinates rotated by W_delta R_delta;
//   arap   the ARAP energy in the same reduced space, rotations on geodesic clusters (FAST).
//
// Per handle set (precompute_handles): A = A0 + h U U^T, U = (Phi W)^T (4T by m), factored once
// (Cholesky); then everything a frame needs is folded into small dense matrices:
//   R = M1 r + M2 C + m0     (4T by 3: M1 = A^-1 K, M2 = A^-1 h U; float at run time)
//   S = P r + Q C + p0       (3k by 3: P = G^T M1, Q = G^T M2), S's block j is rotation j's
//                            covariance, so an iteration (local step) costs O(k^2), independent
//                            of #V and of T, and R is formed once at the end of the frame.
#include "firmware/deform/solver.hpp"

#include <algorithm>
#include <string>

#include <fmt/format.h>

#include <Eigen/Cholesky>

#include "firmware/core/error.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/dense_product.hpp"
#include "firmware/deform/solver_rotation.hpp"

namespace mimic::deform {

namespace {

using ConstRowMap =
    Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

std::string where(SolverKind kind) {
  return fmt::format("solver {}", solver_name(kind));
}

// U = (Phi W)^T: column h averages the W rows of handle h's vertices (from the skin).
Eigen::MatrixXd handle_rows(const SolverSections& s, std::span<const Handle> handles) {
  const BlendSkin& skin = s.skin;
  Eigen::MatrixXd U =
      Eigen::MatrixXd::Zero(4 * s.transforms, static_cast<Eigen::Index>(handles.size()));
  for (std::size_t h = 0; h < handles.size(); ++h) {
    const std::vector<int>& vs = handles[h].vertices;
    if (vs.empty()) throw error_at(fmt::format("handle {}", h), "has no vertices");
    const double share = 1.0 / static_cast<double>(vs.size());
    for (const int v : vs) {
      if (v < 0 || v >= skin.vertex_count) {
        throw error_at(fmt::format("handle {}", h),
                       fmt::format("vertex {} outside 0..{}", v, skin.vertex_count - 1));
      }
      const auto p = static_cast<std::size_t>(v);
      const Eigen::Vector4d x(skin.rest[3 * p], skin.rest[3 * p + 1], skin.rest[3 * p + 2], 1.0);
      for (int k = 0; k < skin.slots; ++k) {
        const std::size_t slot =
            p * static_cast<std::size_t>(skin.slots) + static_cast<std::size_t>(k);
        const int t = skin.index[slot];
        U.block<4, 1>(4 * t, static_cast<Eigen::Index>(h)) += share * skin.weight[slot] * x;
      }
    }
  }
  return U;
}

// Fits every rotation to its covariance S_j (block j of S) and stores R_j^T in r.
void local_step(SolveState& st) {
  for (std::size_t j = 0; j < st.rotations.size(); ++j) {
    const auto row = static_cast<Eigen::Index>(3 * j);
    const Eigen::Matrix3d A = st.S.block<3, 3>(row, 0).transpose().cast<double>();
    refine_rotation(A, st.rotations[j], 3);
    st.r.block<3, 3>(row, 0) = st.rotations[j].toRotationMatrix().transpose().cast<float>();
  }
}

}  // namespace

std::string solver_section(std::string_view solver, std::string_view part) {
  return "solver." + std::string(solver) + "." + std::string(part);
}

SolverSections solver_sections(const CharacterCache& cache, SolverKind kind,
                               const SolverOptions& options) {
  SolverSections s;
  s.kind = kind;
  s.iterations = options.iterations == 0 ? default_iterations(kind) : options.iterations;
  if (s.iterations < 1)
    throw error_at("solver iterations", fmt::format("expected >= 1, got {}", options.iterations));
  if (!(options.handle_weight > 0.0))
    throw error_at("solver handle weight",
                   fmt::format("expected > 0, got {}", options.handle_weight));
  s.skin = cache.skin();
  s.transforms = cache.transform_count();
  const std::int64_t n4 = 4 * static_cast<std::int64_t>(s.transforms);
  const std::string name(solver_name(kind));
  s.A0 = cache.section_f64(solver_section(name, "A0"), n4, n4);
  const std::int64_t cols = cache.section(solver_section(name, "K")).cols;
  if (cols % 3 != 0 || cols == 0) {
    throw error_at(cache.path().string(),
                   fmt::format("section {} has {} columns, expected a positive multiple of 3",
                               solver_section(name, "K"), cols));
  }
  s.K = cache.section_f64(solver_section(name, "K"), n4, cols);
  s.G = cache.section_f64(solver_section(name, "G"), n4, cols);
  s.rotations = static_cast<int>(cols / 3);
  const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> rest(
      s.skin.rest.data(), s.skin.vertex_count, 3);
  const double diagonal =
      (rest.colwise().maxCoeff() - rest.colwise().minCoeff()).cast<double>().norm();
  s.handle_scale =
      options.handle_weight * options.handle_weight / std::max(diagonal * diagonal, 1e-300);
  return s;
}

HandleSystem precompute_handles(const SolverSections& s, std::span<const Handle> handles) {
  const Eigen::Index n4 = 4 * static_cast<Eigen::Index>(s.transforms);
  const Eigen::Index k3 = 3 * static_cast<Eigen::Index>(s.rotations);
  const ConstRowMap A0(s.A0.data(), n4, n4), K(s.K.data(), n4, k3), G(s.G.data(), n4, k3);
  const Eigen::MatrixXd U = handle_rows(s, handles);
  Eigen::MatrixXd A = A0;
  A.noalias() += s.handle_scale * U * U.transpose();
  // A0 is singular along a common translation of all transforms (W's rows sum to one); the
  // handles fix it, and a tiny pull towards the identity keeps an empty handle set solvable
  // without moving the rest solution.
  const double ridge = 1e-9 * A0.trace() / static_cast<double>(n4);
  A.diagonal().array() += ridge;
  const Eigen::LLT<Eigen::MatrixXd> llt(A);
  if (llt.info() != Eigen::Success)
    throw error_at(where(s.kind), "the reduced system could not be factorized");
  Eigen::MatrixXd identity = Eigen::MatrixXd::Zero(n4, 3);
  for (Eigen::Index t = 0; t < n4 / 4; ++t) {
    for (int c = 0; c < 3; ++c) identity(4 * t + c, c) = ridge;
  }
  const Eigen::MatrixXd M1 = llt.solve(Eigen::MatrixXd(K));
  // No handles: M2 has no columns (Eigen's triangular solve reads element (0, 0) of an empty
  // right-hand side, which UBSan rightly refuses).
  const Eigen::MatrixXd M2 =
      U.cols() > 0 ? Eigen::MatrixXd(llt.solve(s.handle_scale * U)) : Eigen::MatrixXd(n4, 0);
  const Eigen::MatrixXd m0 = llt.solve(identity);
  HandleSystem sys;
  sys.kind = s.kind;
  sys.iterations = s.iterations;
  sys.transforms = s.transforms;
  sys.rotations = s.rotations;
  sys.handles = static_cast<int>(handles.size());
  // Formed in double, used in float: a frame is a few small dense products whose results are
  // rotations to fit and float transforms, and float halves their cost (twice the SIMD lanes).
  sys.P = (G.transpose() * M1).cast<float>();
  sys.Q = G.transpose() * M2;
  sys.p0 = G.transpose() * m0;
  sys.M1 = M1.cast<float>();
  sys.M2 = M2.cast<float>();
  sys.m0 = m0.cast<float>();
  return sys;
}

SolveState make_solve_state(const HandleSystem& sys) {
  const Eigen::Index k3 = 3 * static_cast<Eigen::Index>(sys.rotations);
  SolveState st;
  st.rotations.resize(static_cast<std::size_t>(sys.rotations));
  st.r.resize(k3, 3);
  st.S.resize(k3, 3);
  st.offset.resize(k3, 3);
  st.offset_d.resize(k3, 3);
  st.targets.resize(sys.handles, 3);
  st.R.resize(4 * static_cast<Eigen::Index>(sys.transforms), 3);
  reset(st);
  return st;
}

void reset(SolveState& st) {
  std::fill(st.rotations.begin(), st.rotations.end(), Eigen::Quaterniond::Identity());
  st.r.setZero();
  for (Eigen::Index j = 0; j < st.r.rows() / 3; ++j) st.r.block<3, 3>(3 * j, 0).setIdentity();
}

void solve(const HandleSystem& sys, SolveState& st, const Targets& targets,
           std::span<float> transforms) {
  if (targets.rows() != sys.handles) {
    throw error_at(where(sys.kind),
                   fmt::format("got {} targets for {} handles", targets.rows(), sys.handles));
  }
  if (transforms.size() != static_cast<std::size_t>(sys.transforms) * kTransformFloats) {
    throw error_at(where(sys.kind),
                   fmt::format("transforms has {} floats, expected {}", transforms.size(),
                               sys.transforms * kTransformFloats));
  }
  if (st.rotations.size() != static_cast<std::size_t>(sys.rotations) ||
      st.R.rows() != 4 * static_cast<Eigen::Index>(sys.transforms) ||
      st.targets.rows() != sys.handles) {
    throw error_at(where(sys.kind), "the solve state was made for another handle system");
  }
  // Lazy (coefficient-wise) products: no blocking workspace, and these are tiny (m columns).
  st.offset_d.noalias() = sys.Q.lazyProduct(targets);
  st.offset_d += sys.p0;
  st.offset = st.offset_d.cast<float>();
  for (int it = 0; it < sys.iterations; ++it) {
    multiply_three_columns(sys.P, st.r, st.S);
    st.S += st.offset;
    local_step(st);
  }
  multiply_three_columns(sys.M1, st.r, st.R);
  st.targets = targets.cast<float>();
  st.R.noalias() += sys.M2.lazyProduct(st.targets);
  st.R += sys.m0;
  for (int t = 0; t < sys.transforms; ++t) {
    for (int c = 0; c < 3; ++c) {
      for (int a = 0; a < 4; ++a) {
        transforms[static_cast<std::size_t>(t * kTransformFloats + c * 4 + a)] = st.R(4 * t + a, c);
      }
    }
  }
}

}  // namespace mimic::deform
