#include "firmware/deform/solver_data.hpp"

#include <algorithm>
#include <span>
#include <vector>

#include <Eigen/SparseCore>

#include "firmware/core/error.hpp"
#include "firmware/deform/handles.hpp"
#include "firmware/deform/quality.hpp"
#include "firmware/geometry/laplacian.hpp"

namespace mimic::deform {

using geometry::TriMesh;
using Sparse = Eigen::SparseMatrix<double>;
using Triplets = std::vector<Eigen::Triplet<double>>;

namespace {

Sparse sparse_from(Triplets& t, Eigen::Index rows, Eigen::Index cols) {
  Sparse S(rows, cols);
  S.setFromTriplets(t.begin(), t.end());  // duplicates are summed
  return S;
}

// Covariance map rows: for the edge i -> j (e = V_i - V_j) owned by rotation g, the local step's
// S_g gets e (x'_i - x'_j)^T; as a matrix on the unknowns that is G = W^T B with
// B(i, 3g+a) += e[a], B(j, 3g+a) -= e[a] (times the edge weight).
void add_edge(Triplets& B, const TriMesh& mesh, int i, int j, int g, double w) {
  for (int a = 0; a < 3; ++a) {
    const double e = w * (mesh.V(i, a) - mesh.V(j, a));
    B.emplace_back(i, 3 * g + a, e);
    B.emplace_back(j, 3 * g + a, -e);
  }
}

RowMatrixXd dense(const Sparse& S) { return RowMatrixXd(S); }

}  // namespace

SolverData paper_solver_data(const TriMesh& mesh, const ReducedSpace& space) {
  const int nv = mesh.vertex_count();
  const int n_iso = space.isoline_count();
  const int groups = space.field_count() * n_iso;  // one rotation per isovalue (paper's isoline)
  auto group_of = [&](int control) {
    const Control& c = space.controls[static_cast<std::size_t>(control)];
    return c.field * n_iso + c.isovalue;
  };
  const Sparse W = blend_matrix(mesh, space);
  const Sparse L = geometry::cotangent_matrix(mesh);
  const Sparse LW = L * W;
  const Eigen::MatrixX3d delta = L * mesh.V;  // rest Laplacian coordinates
  const double scale = 1.0 / std::max(delta.squaredNorm(), 1e-300);

  // W_delta: vertex v's rotation blends its skin controls' isovalue rotations (Eq. 2-3 weights).
  Triplets D;
  D.reserve(static_cast<std::size_t>(nv) * space.slots() * 3);
  for (int v = 0; v < nv; ++v) {
    for (int k = 0; k < space.slots(); ++k) {
      const double w = space.skin_weight(v, k);
      if (w == 0.0) continue;
      const int g = group_of(space.skin_index(v, k));
      for (int a = 0; a < 3; ++a) D.emplace_back(v, 3 * g + a, w * delta(v, a));
    }
  }
  // R_delta: each isovalue's rotation is fitted on the edges of its crossed triangles.
  Triplets B;
  for (int c = 0; c < space.crossed_count(); ++c) {
    const int f = space.crossed(c);
    std::vector<int> seen;
    for (int q = space.crossed_offsets[static_cast<std::size_t>(c)];
         q < space.crossed_offsets[static_cast<std::size_t>(c) + 1]; ++q) {
      const int g = group_of(space.crossed_controls[static_cast<std::size_t>(q)]);
      if (std::find(seen.begin(), seen.end(), g) != seen.end()) continue;
      seen.push_back(g);
      for (int e = 0; e < 3; ++e) add_edge(B, mesh, mesh.F(f, e), mesh.F(f, (e + 1) % 3), g, 1.0);
    }
  }
  SolverData data;
  data.A0 = dense(Sparse(LW.transpose() * LW)) * scale;
  data.K = dense(Sparse(LW.transpose() * sparse_from(D, nv, 3 * groups))) * scale;
  data.G = dense(Sparse(W.transpose() * sparse_from(B, nv, 3 * groups)));
  return data;
}

SolverData arap_solver_data(const TriMesh& mesh, const ReducedSpace& space,
                            const SolverDataOptions& options) {
  const int nv = mesh.vertex_count();
  const int k = std::clamp(options.arap_clusters, 1, nv);
  const Eigen::VectorXi cluster = geodesic_voronoi(mesh, farthest_point_samples(mesh, k));
  const ArapSpokes s = arap_spokes(mesh);
  Triplets Lt, B;
  double rest_energy = 0.0;
  for (int i = 0; i < nv; ++i) {
    if (cluster(i) < 0) throw error_at("arap_solver_data", "mesh has more than one component");
    double diag = 0.0;
    for (int q = s.offset(i); q < s.offset(i + 1); ++q) {
      const int j = s.neighbor(q);
      Lt.emplace_back(i, j, -s.weight(q));
      diag += s.weight(q);
      add_edge(B, mesh, i, j, cluster(i), s.weight(q));
      rest_energy += 0.5 * s.weight(q) * (mesh.V.row(i) - mesh.V.row(j)).squaredNorm();
    }
    Lt.emplace_back(i, i, diag);
  }
  const Sparse W = blend_matrix(mesh, space);
  const Sparse Lpos = sparse_from(Lt, nv, nv);
  const double scale = 1.0 / std::max(rest_energy, 1e-300);
  SolverData data;
  data.A0 = dense(Sparse(W.transpose() * Sparse(Lpos * W))) * scale;
  data.G = dense(Sparse(W.transpose() * sparse_from(B, nv, 3 * k)));
  data.K = data.G * (0.5 * scale);
  return data;
}

std::string solver_section(std::string_view solver, std::string_view part) {
  return "solver." + std::string(solver) + "." + std::string(part);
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
  add_data(writer, "paper", paper_solver_data(mesh, space));
  add_data(writer, "arap", arap_solver_data(mesh, space, options));
}

}  // namespace mimic::deform
