// The products of solver_data.hpp are assembled straight into the dense 4T-sized matrices from
// the structure of W instead of through generic sparse products: row v of W is
//   W_v = sum over v's distinct controls t of c_vt (e_t kron [x_v; 1])
// (c_vt the skin weights of control t summed over v's slots), so a row of S W (S a Laplacian-like
// stencil) is a short list of (control, 4-vector) pairs and every product is a sum of 4x4 (or
// 4x3) block outer products, one small one per vertex. Vertices are split over two threads, each
// with its own accumulators, summed at the end.
#include "firmware/deform/solver_data.hpp"

#include <algorithm>
#include <cstring>
#include <exception>
#include <numeric>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/SparseCore>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/deform/arap_spokes.hpp"
#include "firmware/deform/geodesic.hpp"
#include "firmware/geometry/laplacian.hpp"

namespace mimic::deform {

using geometry::TriMesh;

namespace {

constexpr int kThreads = 2;

// W by rows: vertex v's distinct controls ctrl[offset[v] .. offset[v+1]) with summed weights.
struct BlendRows {
  std::vector<int> offset, ctrl;
  std::vector<double> coef;
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> xh;  // [x_v 1]
  int transforms = 0;
};

BlendRows blend_rows(const TriMesh& mesh, const ReducedSpace& space) {
  const int nv = mesh.vertex_count();
  BlendRows b;
  b.transforms = space.transform_count();
  b.offset.reserve(static_cast<std::size_t>(nv) + 1);
  b.offset.push_back(0);
  b.xh.resize(nv, 4);
  b.xh.leftCols<3>() = mesh.V;
  b.xh.col(3).setOnes();
  for (int v = 0; v < nv; ++v) {
    const auto begin = b.ctrl.size();
    for (int k = 0; k < space.slots(); ++k) {
      const double w = space.skin_weight(v, k);
      if (w == 0.0) continue;
      const int t = space.skin_index(v, k);
      auto it = std::find(b.ctrl.begin() + static_cast<std::ptrdiff_t>(begin), b.ctrl.end(), t);
      if (it == b.ctrl.end()) {
        b.ctrl.push_back(t);
        b.coef.push_back(w);
      } else {
        b.coef[static_cast<std::size_t>(it - b.ctrl.begin())] += w;
      }
    }
    b.offset.push_back(static_cast<int>(b.ctrl.size()));
  }
  return b;
}

// The vertices in the order of their skin rows (lexicographic on the control indices): vertices
// that blend the same controls come together, so the dense 4T-sized accumulators are touched in
// the same few blocks for a run of vertices instead of all over (mesh order, e.g. after a Loop
// subdivision, jumps across the surface). The sums are the same up to round-off; the order is
// fixed, so bakes stay reproducible.
std::vector<int> locality_order(const ReducedSpace& space) {
  const int nv = static_cast<int>(space.skin_index.rows());
  std::vector<int> order(static_cast<std::size_t>(nv));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    for (int k = 0; k < space.slots(); ++k) {
      const int ia = space.skin_index(a, k), ib = space.skin_index(b, k);
      if (ia != ib) return ia < ib;
    }
    return a < b;
  });
  return order;
}

// A symmetric stencil by rows (self included): row v is sum over q of weight[q] * x_{nb[q]}.
struct Stencil {
  std::vector<int> offset, nb;
  std::vector<double> weight;
};

Stencil stencil_from(const Eigen::SparseMatrix<double>& S) {  // S symmetric: columns are rows
  Stencil s;
  s.offset.push_back(0);
  for (int j = 0; j < S.outerSize(); ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(S, j); it; ++it) {
      s.nb.push_back(static_cast<int>(it.row()));
      s.weight.push_back(it.value());
    }
    s.offset.push_back(static_cast<int>(s.nb.size()));
  }
  return s;
}

// The positive (clamped) ARAP Laplacian as a stencil: diag sum_j w_ij, off-diagonal -w_ij.
Stencil stencil_from(const ArapSpokes& spokes, int nv) {
  Stencil s;
  s.offset.push_back(0);
  for (int i = 0; i < nv; ++i) {
    double diag = 0.0;
    for (int q = spokes.offset(i); q < spokes.offset(i + 1); ++q) {
      s.nb.push_back(spokes.neighbor(q));
      s.weight.push_back(-spokes.weight(q));
      diag += spokes.weight(q);
    }
    s.nb.push_back(i);
    s.weight.push_back(diag);
    s.offset.push_back(static_cast<int>(s.nb.size()));
  }
  return s;
}

// One sparse row in the control space: (control, 4-vector) pairs, accumulated in a dense scratch.
class ControlRow {
 public:
  explicit ControlRow(int transforms) : slot_(static_cast<std::size_t>(transforms), -1) {}
  void clear() {
    for (const int t : ctrl_) slot_[static_cast<std::size_t>(t)] = -1;
    ctrl_.clear();
    val_.clear();
  }
  void add(int t, const Eigen::Vector4d& y) {
    int& s = slot_[static_cast<std::size_t>(t)];
    if (s < 0) {
      s = static_cast<int>(ctrl_.size());
      ctrl_.push_back(t);
      val_.push_back(y);
    } else {
      val_[static_cast<std::size_t>(s)] += y;
    }
  }
  // Adds row v of W times `scale`.
  void add_blend_row(const BlendRows& W, int v, double scale) {
    const Eigen::Vector4d x = W.xh.row(v).transpose();
    for (int q = W.offset[static_cast<std::size_t>(v)];
         q < W.offset[static_cast<std::size_t>(v) + 1]; ++q) {
      add(W.ctrl[static_cast<std::size_t>(q)], (scale * W.coef[static_cast<std::size_t>(q)]) * x);
    }
  }
  std::size_t size() const { return ctrl_.size(); }
  int ctrl(std::size_t i) const { return ctrl_[i]; }
  const Eigen::Vector4d& val(std::size_t i) const { return val_[i]; }

 private:
  std::vector<int> slot_;
  std::vector<int> ctrl_;
  std::vector<Eigen::Vector4d, Eigen::aligned_allocator<Eigen::Vector4d>> val_;
};

// Runs body(begin, end, thread) over [0, n) on kThreads threads and rethrows a failure.
template <typename Body>
void parallel_ranges(int n, const Body& body) {
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> failure(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    pool.emplace_back([&, t] {
      try {
        body(n * t / kThreads, n * (t + 1) / kThreads, t);
      } catch (...) {
        failure[static_cast<std::size_t>(t)] = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (auto& f : failure)
    if (f) std::rethrow_exception(f);
}

// Per-thread dense accumulators, summed into the first.
struct Accumulators {
  std::vector<RowMatrixXd> A, K;
  Accumulators(Eigen::Index n4, Eigen::Index kcols) {
    for (int t = 0; t < kThreads; ++t) {
      A.push_back(RowMatrixXd::Zero(n4, n4));
      K.push_back(RowMatrixXd::Zero(n4, kcols));
    }
  }
  void reduce() {
    for (int t = 1; t < kThreads; ++t) {
      A[0] += A[static_cast<std::size_t>(t)];
      K[0] += K[static_cast<std::size_t>(t)];
    }
  }
};

// Four doubles as one GCC/Clang vector (two SSE2 or NEON registers, one AVX register): the 4x4
// and 4x3 block updates below are written with it because the compiler leaves Eigen's fixed-size
// blocks of a dynamic row-major matrix scalar here.
typedef double Lanes4d __attribute__((vector_size(32)));

inline Lanes4d load4(const double* p) {
  Lanes4d v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store4(double* p, Lanes4d v) {
  std::memcpy(p, &v, sizeof v);
}

// A += u y^T on the blocks (t, s) of two control rows with t <= s: the upper block triangle of a
// sum known to be symmetric (mirror_upper completes it), half the work of the full product.
void add_outer_upper(RowMatrixXd& A, const ControlRow& u, const ControlRow& y) {
  const Eigen::Index stride = A.cols();
  for (std::size_t i = 0; i < u.size(); ++i) {
    const Eigen::Vector4d& ui = u.val(i);
    const int t = u.ctrl(i);
    double* rows = A.data() + 4 * t * stride;
    for (std::size_t j = 0; j < y.size(); ++j) {
      const int s = y.ctrl(j);
      if (s < t) continue;
      const Lanes4d yj = load4(y.val(j).data());
      double* b = rows + 4 * s;
      for (int r = 0; r < 4; ++r) store4(b + r * stride, load4(b + r * stride) + ui[r] * yj);
    }
  }
}

// Copies the upper block triangle's transposes below the diagonal.
void mirror_upper(RowMatrixXd& A) {
  const Eigen::Index n = A.rows() / 4;
  for (Eigen::Index t = 0; t < n; ++t)
    for (Eigen::Index s = t + 1; s < n; ++s)
      A.block<4, 4>(4 * s, 4 * t) = A.block<4, 4>(4 * t, 4 * s).transpose();
}

// K(:, 3g .. 3g+2) += u d^T for each (g, d) of `blocks` (a 3-vector per rotation).
void add_rotation_outer(RowMatrixXd& K, const ControlRow& u,
                        std::span<const std::pair<int, Eigen::Vector3d>> blocks) {
  for (std::size_t i = 0; i < u.size(); ++i) {
    const Eigen::Vector4d& ui = u.val(i);
    double* rows = K.data() + 4 * u.ctrl(i) * K.cols();
    for (const auto& [g, d] : blocks) {
      double* b = rows + 3 * g;
      for (int r = 0; r < 4; ++r, b += K.cols())
        for (int c = 0; c < 3; ++c) b[c] += ui[r] * d[c];
    }
  }
}

}  // namespace

SolverData paper_solver_data(const TriMesh& mesh, const ReducedSpace& space) {
  return paper_solver_data(mesh, space, geometry::cotangent_matrix(mesh));
}

SolverData paper_solver_data(const TriMesh& mesh, const ReducedSpace& space,
                             const Eigen::SparseMatrix<double>& L) {
  const int nv = mesh.vertex_count();
  const int n_iso = space.isoline_count();
  const int groups = space.field_count() * n_iso;  // one rotation per isovalue (paper's isoline)
  auto group_of = [&](int control) {
    const Control& c = space.controls[static_cast<std::size_t>(control)];
    return c.field * n_iso + c.isovalue;
  };
  const BlendRows W = blend_rows(mesh, space);
  const std::vector<int> order = locality_order(space);
  const Stencil S = stencil_from(L);
  const Eigen::MatrixX3d delta = L * mesh.V;  // rest Laplacian coordinates
  const double scale = 1.0 / std::max(delta.squaredNorm(), 1e-300);
  const Eigen::Index n4 = 4 * space.transform_count();

  // A0 = (L W)^T (L W), K = (L W)^T D with D(v, 3g+a) = W_delta(v, g) delta_v[a]: W_delta blends
  // vertex v's skin controls' isovalue rotations (Eq. 2-3 weights).
  Accumulators acc(n4, 3 * groups);
  parallel_ranges(nv, [&](int begin, int end, int t) {
    ControlRow lw(space.transform_count());
    std::vector<std::pair<int, Eigen::Vector3d>> d;
    RowMatrixXd& A = acc.A[static_cast<std::size_t>(t)];
    RowMatrixXd& K = acc.K[static_cast<std::size_t>(t)];
    for (int o = begin; o < end; ++o) {
      const int v = order[static_cast<std::size_t>(o)];
      lw.clear();
      for (int q = S.offset[static_cast<std::size_t>(v)];
           q < S.offset[static_cast<std::size_t>(v) + 1]; ++q) {
        lw.add_blend_row(W, S.nb[static_cast<std::size_t>(q)],
                         S.weight[static_cast<std::size_t>(q)]);
      }
      add_outer_upper(A, lw, lw);
      d.clear();
      for (int k = 0; k < space.slots(); ++k) {
        const double w = space.skin_weight(v, k);
        if (w == 0.0) continue;
        const int g = group_of(space.skin_index(v, k));
        const Eigen::Vector3d dv = w * delta.row(v).transpose();
        auto it = std::find_if(d.begin(), d.end(), [&](const auto& p) { return p.first == g; });
        if (it == d.end()) {
          d.emplace_back(g, dv);
        } else {
          it->second += dv;
        }
      }
      add_rotation_outer(K, lw, d);
    }
  });
  acc.reduce();
  mirror_upper(acc.A[0]);

  // G = W^T B, B the edges of each isovalue's crossed triangles (the R_delta fit): an edge i -> j
  // (e = V_i - V_j) of rotation g adds (W_i - W_j)^T e^T to G's block g.
  RowMatrixXd G = RowMatrixXd::Zero(n4, 3 * groups);
  ControlRow diff(space.transform_count());
  std::vector<int> seen;
  for (int c = 0; c < space.crossed_count(); ++c) {
    const int f = space.crossed(c);
    seen.clear();
    for (const std::int32_t control : csr_row(space.crossed_offsets, space.crossed_controls, c)) {
      const int g = group_of(control);
      if (std::find(seen.begin(), seen.end(), g) != seen.end()) continue;
      seen.push_back(g);
      for (int e = 0; e < 3; ++e) {
        const int i = mesh.F(f, e), j = mesh.F(f, (e + 1) % 3);
        diff.clear();
        diff.add_blend_row(W, i, 1.0);
        diff.add_blend_row(W, j, -1.0);
        const std::pair<int, Eigen::Vector3d> block{g, (mesh.V.row(i) - mesh.V.row(j)).transpose()};
        add_rotation_outer(G, diff, std::span(&block, 1));
      }
    }
  }
  SolverData data;
  data.A0 = std::move(acc.A[0]) * scale;
  data.K = std::move(acc.K[0]) * scale;
  data.G = std::move(G);
  return data;
}

SolverData arap_solver_data(const TriMesh& mesh, const ReducedSpace& space,
                            const SolverDataOptions& options) {
  return arap_solver_data(mesh, space, geometry::cotangent_matrix(mesh), options);
}

SolverData arap_solver_data(const TriMesh& mesh, const ReducedSpace& space,
                            const Eigen::SparseMatrix<double>& L,
                            const SolverDataOptions& options) {
  return arap_solver_data(mesh, space, L, arap_rotation_clusters(mesh, options.arap_clusters));
}

Eigen::VectorXi arap_rotation_clusters(const TriMesh& mesh, int count) {
  const int k = std::clamp(count, 1, mesh.vertex_count());
  Eigen::VectorXi cluster = geodesic_voronoi(mesh, farthest_point_samples(mesh, k));
  for (int i = 0; i < mesh.vertex_count(); ++i) {
    if (cluster(i) < 0) throw error_at("arap_solver_data", "mesh has more than one component");
  }
  return cluster;
}

SolverData arap_solver_data(const TriMesh& mesh, const ReducedSpace& space,
                            const Eigen::SparseMatrix<double>& L, const Eigen::VectorXi& cluster) {
  const int nv = mesh.vertex_count();
  if (cluster.size() != nv || nv == 0 || cluster.minCoeff() < 0) {
    throw error_at("arap_solver_data", "expected a rotation cluster for each of the " +
                                           std::to_string(nv) + " vertices");
  }
  const int k = cluster.maxCoeff() + 1;
  const ArapSpokes spokes = arap_spokes(L);
  const Stencil S = stencil_from(spokes, nv);
  const BlendRows W = blend_rows(mesh, space);
  const std::vector<int> order = locality_order(space);
  const Eigen::Index n4 = 4 * space.transform_count();

  // A0 = W^T Lpos W = sum_i W_i^T (Lpos W)_i; G = W^T B with B the covariance map: the spoke
  // i -> j of cluster(i) adds w_ij e_ij (e_ij = V_i - V_j) to row i and -w_ij e_ij to row j, both
  // in block cluster(i). Gathered by rows, row i of B is w_ij e_ij in block cluster(i) and in
  // block cluster(j) for each neighbour j (w and -e are symmetric): one or two blocks a vertex.
  Accumulators acc(n4, 3 * k);
  std::vector<double> energy(kThreads, 0.0);
  parallel_ranges(nv, [&](int begin, int end, int t) {
    ControlRow wi(space.transform_count()), lw(space.transform_count());
    std::vector<std::pair<int, Eigen::Vector3d>> b;
    RowMatrixXd& A = acc.A[static_cast<std::size_t>(t)];
    RowMatrixXd& G = acc.K[static_cast<std::size_t>(t)];
    for (int o = begin; o < end; ++o) {
      const int i = order[static_cast<std::size_t>(o)];
      wi.clear();
      wi.add_blend_row(W, i, 1.0);
      lw.clear();
      for (int q = S.offset[static_cast<std::size_t>(i)];
           q < S.offset[static_cast<std::size_t>(i) + 1]; ++q) {
        lw.add_blend_row(W, S.nb[static_cast<std::size_t>(q)],
                         S.weight[static_cast<std::size_t>(q)]);
      }
      add_outer_upper(A, wi, lw);
      b.clear();
      auto add_block = [&](int g, const Eigen::Vector3d& e) {
        auto it = std::find_if(b.begin(), b.end(), [&](const auto& p) { return p.first == g; });
        if (it == b.end()) {
          b.emplace_back(g, e);
        } else {
          it->second += e;
        }
      };
      for (int q = spokes.offset(i); q < spokes.offset(i + 1); ++q) {
        const int j = spokes.neighbor(q);
        const Eigen::Vector3d e = (mesh.V.row(i) - mesh.V.row(j)).transpose();
        energy[static_cast<std::size_t>(t)] += 0.5 * spokes.weight(q) * e.squaredNorm();
        add_block(cluster(i), spokes.weight(q) * e);
        add_block(cluster(j), spokes.weight(q) * e);
      }
      add_rotation_outer(G, wi, b);
    }
  });
  acc.reduce();
  mirror_upper(acc.A[0]);
  double rest_energy = 0.0;
  for (const double e : energy) rest_energy += e;
  const double scale = 1.0 / std::max(rest_energy, 1e-300);
  SolverData data;
  data.A0 = std::move(acc.A[0]) * scale;
  data.G = std::move(acc.K[0]);
  data.K = data.G * (0.5 * scale);
  return data;
}
namespace {

void add_data(CacheWriter& writer, std::string_view name, const SolverData& d) {
  auto add = [&](std::string_view part, const RowMatrixXd& m) {
    writer.add(solver_section(name, part),
               std::span<const double>(m.data(), static_cast<std::size_t>(m.size())), m.rows(),
               m.cols());
  };
  add("A0", d.A0);
  add("K", d.K);
  add("G", d.G);
}

}  // namespace

void add_solver_sections(const TriMesh& mesh, const ReducedSpace& space, CacheWriter& writer,
                         const SolverDataOptions& options) {
  add_solver_sections(mesh, space, geometry::cotangent_matrix(mesh),
                      arap_rotation_clusters(mesh, options.arap_clusters), writer);
}

void add_solver_sections(const TriMesh& mesh, const ReducedSpace& space,
                         const Eigen::SparseMatrix<double>& L, const Eigen::VectorXi& clusters,
                         CacheWriter& writer) {
  // The two precomputations overlap (their serial parts too).
  SolverData paper;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      paper = paper_solver_data(mesh, space, L);
    } catch (...) {
      failure = std::current_exception();
    }
  });
  SolverData arap;
  try {
    arap = arap_solver_data(mesh, space, L, clusters);
  } catch (...) {
    worker.join();
    throw;
  }
  worker.join();
  if (failure) std::rethrow_exception(failure);
  add_data(writer, "paper", paper);
  add_data(writer, "arap", arap);
}

}  // namespace mimic::deform
