#include "firmware/deform/reduced_space.hpp"

#include <algorithm>
#include <limits>
#include <thread>
#include <utility>

#include <fmt/format.h>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/deform/blend.hpp"
#include "firmware/deform/isolines.hpp"

namespace mimic::deform {
namespace {

// Everything the skin needs of one field.
struct FieldIsolines {
  Eigen::VectorXd isovalues;
  Eigen::VectorXi band;
  IsolineLoops loops;
  NearestLoops nearest;
};

FieldIsolines field_isolines(const geometry::TriMesh& mesh, const geometry::FaceAdjacency& FF,
                             const geometry::VertexAdjacency& adjacency, const Eigen::VectorXd& h,
                             const ReducedSpaceOptions& options) {
  FieldIsolines out;
  out.isovalues = evenly_spaced_isovalues(h, options.isolines);
  out.band = isovalue_bands(h, out.isovalues);
  out.loops = isoline_loops(mesh, FF, out.band, options.isolines);
  if (options.controls == ControlMode::per_loop)
    out.nearest = nearest_loops(mesh, adjacency, h, out.isovalues, out.band, out.loops);
  return out;
}

// Eq. 2-3: xi_c,i = X_c^T M e_i (the spectral coefficient of coordinate c), w_i = |xi_.,i|,
// normalized to sum 1.
Eigen::VectorXd global_weights(const geometry::TriMesh& mesh, const Eigen::SparseMatrix<double>& M,
                               const Eigen::MatrixXd& E) {
  const Eigen::MatrixXd xi = E.transpose() * (M * mesh.V);  // n_e by 3
  Eigen::VectorXd w = xi.rowwise().norm();
  const double sum = w.sum();
  if (!(sum > 0.0))
    throw Error("reduced space: the fields do not reproduce the shape (zero weights)");
  return w / sum;
}

// first[i][j] = index of control (i, j, loop 0); controls of one isovalue are consecutive.
std::vector<std::vector<int>> number_controls(const std::vector<FieldIsolines>& fields,
                                              ControlMode mode, std::vector<Control>& controls) {
  std::vector<std::vector<int>> first(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    for (std::size_t j = 0; j < fields[i].loops.loop_count.size(); ++j) {
      first[i].push_back(static_cast<int>(controls.size()));
      const int loops = mode == ControlMode::per_loop ? fields[i].loops.loop_count[j] : 1;
      for (int l = 0; l < loops; ++l)
        controls.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), l});
    }
  }
  return first;
}

void crossed_triangles(const std::vector<FieldIsolines>& fields,
                       const std::vector<std::vector<int>>& first, ControlMode mode,
                       ReducedSpace& space) {
  std::vector<std::pair<int, int>> pairs;  // (triangle, control)
  for (std::size_t i = 0; i < fields.size(); ++i)
    for (std::size_t j = 0; j < fields[i].loops.triangles.size(); ++j)
      for (std::size_t k = 0; k < fields[i].loops.triangles[j].size(); ++k) {
        const int loop = mode == ControlMode::per_loop ? fields[i].loops.loop[j][k] : 0;
        pairs.emplace_back(fields[i].loops.triangles[j][k], first[i][j] + loop);
      }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<int> tris;
  space.crossed_offsets.assign(1, 0);
  space.crossed_controls.clear();
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    if (p == 0 || pairs[p].first != pairs[p - 1].first) {
      if (p > 0) space.crossed_offsets.push_back(static_cast<std::int32_t>(p));
      tris.push_back(pairs[p].first);
    }
    space.crossed_controls.push_back(pairs[p].second);
  }
  if (!pairs.empty()) space.crossed_offsets.push_back(static_cast<std::int32_t>(pairs.size()));
  space.crossed =
      Eigen::Map<const Eigen::VectorXi>(tris.data(), static_cast<Eigen::Index>(tris.size()));
}

// The local level (Au et al. 2007): the controls below and above the vertex, weights (1-s, s).
void fill_skin(const Eigen::MatrixXd& E, const std::vector<FieldIsolines>& fields,
               const std::vector<std::vector<int>>& first, ControlMode mode, ReducedSpace& space) {
  const Eigen::Index nv = E.rows();
  const int n_e = static_cast<int>(fields.size());
  space.skin_index.resize(nv, 2 * n_e);
  space.skin_weight.resize(nv, 2 * n_e);
  for (int i = 0; i < n_e; ++i) {
    const FieldIsolines& f = fields[to_size(i)];
    const std::vector<int>& first_control = first[to_size(i)];  // per isovalue of field i
    const int n_iso = static_cast<int>(f.isovalues.size());
    const double w = space.field_weights(i);
    for (Eigen::Index v = 0; v < nv; ++v) {
      const int b = f.band(v);
      int lower = -1, upper = -1;
      if (mode == ControlMode::per_loop) {
        if (b >= 1 && f.nearest.lower(v) >= 0)
          lower = first_control[to_size(b - 1)] + f.nearest.lower(v);
        if (b < n_iso && f.nearest.upper(v) >= 0)
          upper = first_control[to_size(b)] + f.nearest.upper(v);
      } else {
        if (b >= 1) lower = first_control[to_size(b - 1)];
        if (b < n_iso) upper = first_control[to_size(b)];
      }
      double s = 0.0;
      if (lower >= 0 && upper >= 0) {
        s = (E(v, i) - f.isovalues(b - 1)) / (f.isovalues(b) - f.isovalues(b - 1));
      } else if (upper >= 0) {
        lower = upper;
        s = 1.0;
      } else if (lower >= 0) {
        upper = lower;
      } else {
        throw Error(
            fmt::format("reduced space: vertex {} is reached by no isoline of field {}", v, i));
      }
      space.skin_index(v, 2 * i) = static_cast<std::uint16_t>(lower);
      space.skin_index(v, 2 * i + 1) = static_cast<std::uint16_t>(upper);
      space.skin_weight(v, 2 * i) = static_cast<float>(w * (1.0 - s));
      space.skin_weight(v, 2 * i + 1) = static_cast<float>(w * s);
    }
  }
}

}  // namespace

ReducedSpace reduced_space_from_fields(const geometry::TriMesh& mesh,
                                       const Eigen::SparseMatrix<double>& M, Eigenfields fields,
                                       const ReducedSpaceOptions& options, int threads) {
  if (options.isolines < 1) throw Error("reduced space: at least one isoline per field is needed");
  ReducedSpace space;
  space.options = options;
  space.E = std::move(fields.E);
  space.eigenvalues = std::move(fields.eigenvalues);
  space.field_weights = global_weights(mesh, M, space.E);

  const geometry::FaceAdjacency FF = geometry::face_adjacency(mesh);
  const geometry::VertexAdjacency adjacency = geometry::vertex_adjacency(mesh);
  const int n_e = space.field_count();
  std::vector<FieldIsolines> per_field(to_size(n_e));
  // Fields are independent: split them over the threads (the bake may use both cores).
  const int workers = std::clamp(threads, 1, n_e);
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> failure(to_size(workers));
  for (int t = 0; t < workers; ++t)
    pool.emplace_back([&, t] {
      try {
        for (int i = t; i < n_e; i += workers)
          per_field[to_size(i)] = field_isolines(mesh, FF, adjacency, space.E.col(i), options);
      } catch (...) {
        failure[to_size(t)] = std::current_exception();
      }
    });
  for (auto& th : pool) th.join();
  for (auto& f : failure)
    if (f) std::rethrow_exception(f);

  space.isovalues.resize(n_e, options.isolines);
  for (int i = 0; i < n_e; ++i)
    space.isovalues.row(i) = per_field[to_size(i)].isovalues.transpose();
  const auto first = number_controls(per_field, options.controls, space.controls);
  if (space.controls.size() > std::numeric_limits<std::uint16_t>::max())
    throw Error(
        fmt::format("reduced space: {} controls exceed the skin's 16-bit indices; use "
                    "fewer fields or isolines",
                    space.controls.size()));
  crossed_triangles(per_field, first, options.controls, space);
  fill_skin(space.E, per_field, first, options.controls, space);
  return space;
}

Eigen::SparseMatrix<double, Eigen::RowMajor> blend_matrix(const geometry::TriMesh& mesh,
                                                          const ReducedSpace& space) {
  const int nv = mesh.vertex_count();
  const int K = space.slots();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(to_size(nv) * to_size(K) * 4);
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < K; ++k) {
      const double w = space.skin_weight(v, k);
      if (w == 0.0) continue;
      const int c = space.skin_index(v, k);
      for (int a = 0; a < 3; ++a) t.emplace_back(v, 4 * c + a, w * mesh.V(v, a));
      t.emplace_back(v, 4 * c + 3, w);
    }
  Eigen::SparseMatrix<double, Eigen::RowMajor> W(nv, 4 * space.transform_count());
  W.setFromTriplets(t.begin(), t.end());  // duplicates (a control in two slots) are summed
  return W;
}

}  // namespace mimic::deform
