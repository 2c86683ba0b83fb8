#include "firmware/deform/arap_reference.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include <xxhash.h>
#include <Eigen/SparseCholesky>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"
#include "firmware/core/index.hpp"
#include "firmware/core/log.hpp"
#include "firmware/deform/quality.hpp"
#include "firmware/deform/solver_rotation.hpp"

namespace mimic::deform {

using geometry::TriMesh;
using geometry::Vertices;
using Targets = Eigen::Matrix<double, Eigen::Dynamic, 3>;
using Sparse = Eigen::SparseMatrix<double>;

namespace {

// Lpos: x^T Lpos x = sum over undirected edges w_ij |x_i - x_j|^2 (positive semi-definite).
Sparse positive_laplacian(const ArapSpokes& s, int n) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(to_size(s.neighbor.size() + n));
  for (int i = 0; i < n; ++i) {
    double diag = 0.0;
    for (int k = s.offset(i); k < s.offset(i + 1); ++k) {
      t.emplace_back(i, s.neighbor(k), -s.weight(k));
      diag += s.weight(k);
    }
    t.emplace_back(i, i, diag);
  }
  Sparse L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

// Phi: m by #V, row h averages the vertices of handle h.
Sparse centroid_operator(std::span<const Handle> handles, int n) {
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t h = 0; h < handles.size(); ++h) {
    const double w = 1.0 / static_cast<double>(handles[h].vertices.size());
    for (const int v : handles[h].vertices) t.emplace_back(static_cast<int>(h), v, w);
  }
  Sparse Phi(static_cast<Eigen::Index>(handles.size()), n);
  Phi.setFromTriplets(t.begin(), t.end());
  return Phi;
}

// Runs body(begin, end, part) over [0, n) in two halves, the second on a helper thread (the
// reference runs ~1000 iterations of two per-vertex passes; CI and this machine have 2 cores).
template <typename Body>
void two_halves(int n, const Body& body) {
  std::exception_ptr failure;
  std::thread helper([&] {
    try {
      body(n / 2, n, 1);
    } catch (...) {
      failure = std::current_exception();
    }
  });
  body(0, n / 2, 0);
  helper.join();
  if (failure) std::rethrow_exception(failure);
}

// Local step: one-ring rotations of X (3 #V by 3) and the ARAP energy of X with them.
double local_step(const TriMesh& rest, const ArapSpokes& s, const Vertices& X,
                  Eigen::MatrixX3d& R) {
  std::array<double, 2> energy{0.0, 0.0};
  two_halves(rest.vertex_count(), [&](int begin, int end, int part) {
    for (int i = begin; i < end; ++i) {
      const Eigen::Matrix3d Ri = fit_rotation(one_ring_covariance(rest, s, X, i));
      R.block<3, 3>(3 * i, 0) = Ri;
      for (int k = s.offset(i); k < s.offset(i + 1); ++k) {
        const int j = s.neighbor(k);
        const Eigen::Vector3d e = (rest.V.row(i) - rest.V.row(j)).transpose();
        const Eigen::Vector3d d = (X.row(i) - X.row(j)).transpose();
        energy[static_cast<std::size_t>(part)] += s.weight(k) * (d - Ri * e).squaredNorm();
      }
    }
  });
  return energy[0] + energy[1];
}

// Global step right-hand side: b_i = sum_j w_ij / 2 (R_i + R_j) (x_i - x_j), #V by 3.
Eigen::MatrixX3d rotated_edges(const TriMesh& rest, const ArapSpokes& s,
                               const Eigen::MatrixX3d& R) {
  Eigen::MatrixX3d b = Eigen::MatrixX3d::Zero(rest.vertex_count(), 3);
  two_halves(rest.vertex_count(), [&](int begin, int end, int) {
    for (int i = begin; i < end; ++i) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int k = s.offset(i); k < s.offset(i + 1); ++k) {
        const int j = s.neighbor(k);
        const Eigen::Vector3d e = (rest.V.row(i) - rest.V.row(j)).transpose();
        sum += 0.5 * s.weight(k) * (R.block<3, 3>(3 * i, 0) + R.block<3, 3>(3 * j, 0)) * e;
      }
      b.row(i) = sum.transpose();
    }
  });
  return b;
}

void check_problem(const TriMesh& rest, std::span<const Handle> handles, const Targets& targets,
                   const Vertices& initial) {
  if (handles.empty()) throw error_at("arap_reference", "needs at least one handle");
  if (targets.rows() != static_cast<Eigen::Index>(handles.size())) {
    throw error_at("arap_reference", "targets has " + std::to_string(targets.rows()) +
                                         " rows for " + std::to_string(handles.size()) +
                                         " handles");
  }
  handle_centroids(rest.V, handles);  // validates the handle vertex indices
  if (initial.rows() != 0 && initial.rows() != rest.vertex_count()) {
    throw error_at("arap_reference", "initial pose has " + std::to_string(initial.rows()) +
                                         " vertices, the mesh " +
                                         std::to_string(rest.vertex_count()));
  }
}

}  // namespace

ArapReferenceResult arap_reference(const TriMesh& rest, std::span<const Handle> handles,
                                   const Targets& targets, const Vertices& initial,
                                   const ArapReferenceOptions& options) {
  check_problem(rest, handles, targets, initial);
  const int n = rest.vertex_count();
  const ArapSpokes spokes = arap_spokes(rest);
  const Sparse L = positive_laplacian(spokes, n);
  const Sparse Phi = centroid_operator(handles, n);
  const double penalty = 1e6 * L.diagonal().mean();
  const Sparse A = L + penalty * Sparse(Phi.transpose() * Phi);
  const Eigen::SimplicialLDLT<Sparse> ldlt(A);
  if (ldlt.info() != Eigen::Success) {
    throw error_at("arap_reference", "the constrained Laplacian could not be factored");
  }
  const Eigen::MatrixX3d handle_rhs = penalty * (Phi.transpose() * targets);

  ArapReferenceResult out;
  out.X = initial.rows() != 0 ? initial : rest.V;
  Eigen::MatrixX3d R(3 * n, 3);
  double previous = local_step(rest, spokes, out.X, R);
  for (out.iterations = 1; out.iterations <= options.max_iterations; ++out.iterations) {
    const Eigen::MatrixX3d rhs = rotated_edges(rest, spokes, R) + handle_rhs;
    out.X = ldlt.solve(rhs);
    out.energy = local_step(rest, spokes, out.X, R);
    if (std::abs(previous - out.energy) <= options.tolerance * out.energy) {
      out.converged = true;
      break;
    }
    previous = out.energy;
  }
  out.iterations = std::min(out.iterations, options.max_iterations);
  return out;
}

std::uint64_t arap_reference_key(const TriMesh& rest, std::span<const Handle> handles,
                                 const Targets& targets, const ArapReferenceOptions& options) {
  XXH64_state_t* state = XXH64_createState();
  XXH64_reset(state, 0x6d696d6963726566ULL);  // "mimicref"
  XXH64_update(state, rest.V.data(), sizeof(double) * static_cast<std::size_t>(rest.V.size()));
  XXH64_update(state, rest.F.data(), sizeof(int) * static_cast<std::size_t>(rest.F.size()));
  for (const Handle& h : handles) {
    const auto count = static_cast<std::uint64_t>(h.vertices.size());
    XXH64_update(state, &count, sizeof count);
    XXH64_update(state, h.vertices.data(), sizeof(int) * h.vertices.size());
  }
  const Targets T = targets;  // contiguous copy (column-major)
  XXH64_update(state, T.data(), sizeof(double) * static_cast<std::size_t>(T.size()));
  XXH64_update(state, &options.max_iterations, sizeof options.max_iterations);
  XXH64_update(state, &options.tolerance, sizeof options.tolerance);
  const std::uint64_t key = XXH64_digest(state);
  XXH64_freeState(state);
  return key;
}

namespace {

constexpr char kRefMagic[8] = {'M', 'I', 'M', 'I', 'C', 'R', 'E', 'F'};
constexpr std::uint32_t kRefVersion = 1;

struct RefHeader {
  char magic[8];
  std::uint32_t version;
  std::uint32_t converged;
  std::uint64_t key;
  std::uint64_t vertex_count;
  std::int64_t iterations;
  double energy;
};

std::string encode(const ArapReferenceResult& r, std::uint64_t key) {
  RefHeader h{};
  std::memcpy(h.magic, kRefMagic, sizeof h.magic);
  h.version = kRefVersion;
  h.converged = r.converged ? 1 : 0;
  h.key = key;
  h.vertex_count = static_cast<std::uint64_t>(r.X.rows());
  h.iterations = r.iterations;
  h.energy = r.energy;
  const std::size_t payload = sizeof(double) * static_cast<std::size_t>(r.X.size());
  std::string bytes(sizeof h + payload + sizeof(std::uint64_t), '\0');
  std::memcpy(bytes.data(), &h, sizeof h);
  std::memcpy(bytes.data() + sizeof h, r.X.data(), payload);
  const std::uint64_t sum = XXH64(bytes.data(), sizeof h + payload, 0);
  std::memcpy(bytes.data() + sizeof h + payload, &sum, sizeof sum);
  return bytes;
}

// Throws an Error naming `path` unless `bytes` is a complete reference for `key` and n vertices.
ArapReferenceResult decode(const std::string& bytes, std::uint64_t key, int n,
                           const std::filesystem::path& path) {
  const std::string where = path.string();
  RefHeader h{};
  if (bytes.size() < sizeof h) throw error_at(where, "truncated reference header");
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kRefMagic, sizeof h.magic) != 0) {
    throw error_at(where, "not a mimic ARAP reference (bad magic)");
  }
  if (h.version != kRefVersion) {
    throw error_at(where, "reference format version " + std::to_string(h.version) + ", expected " +
                              std::to_string(kRefVersion));
  }
  if (h.key != key || h.vertex_count != static_cast<std::uint64_t>(n)) {
    throw error_at(where, "reference of another mesh, handle set or pose");
  }
  const std::size_t payload = sizeof(double) * 3 * static_cast<std::size_t>(n);
  if (bytes.size() != sizeof h + payload + sizeof(std::uint64_t)) {
    throw error_at(where, "reference has " + std::to_string(bytes.size()) + " bytes, expected " +
                              std::to_string(sizeof h + payload + sizeof(std::uint64_t)));
  }
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + sizeof h + payload, sizeof sum);
  if (sum != XXH64(bytes.data(), sizeof h + payload, 0)) {
    throw error_at(where, "reference checksum mismatch (corrupt file)");
  }
  ArapReferenceResult r;
  r.X.resize(n, 3);
  std::memcpy(r.X.data(), bytes.data() + sizeof h, payload);
  r.energy = h.energy;
  r.iterations = static_cast<int>(h.iterations);
  r.converged = h.converged != 0;
  return r;
}

}  // namespace

ArapReferenceResult cached_arap_reference(const std::filesystem::path& dir, const TriMesh& rest,
                                          std::span<const Handle> handles, const Targets& targets,
                                          const ArapReferenceOptions& options) {
  const std::uint64_t key = arap_reference_key(rest, handles, targets, options);
  const std::filesystem::path path = dir / fmt::format("arap-{:016x}.ref", key);
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    try {
      return decode(read_regular_file(path, input_limit::cache), key, rest.vertex_count(), path);
    } catch (const Error& e) {
      log::warn("{}; recomputing it", e.what());
    }
  }
  ArapReferenceResult r = arap_reference(rest, handles, targets, {}, options);
  std::filesystem::create_directories(dir, ec);
  if (ec) throw error_at(dir.string(), "cannot create the reference directory: " + ec.message());
  const std::string bytes = encode(r, key);
  write_file_atomic(path, std::as_bytes(std::span(bytes.data(), bytes.size())));
  return r;
}

}  // namespace mimic::deform
