#include "firmware/deform/bake.hpp"

#include <chrono>

#include "firmware/core/atomic_file.hpp"
#include "firmware/geometry/laplacian.hpp"
#include "firmware/geometry/mesh_check.hpp"

// The solvers add their precomputed matrices to the cache (solver_data.hpp, the solver work).
#if __has_include("firmware/deform/solver_data.hpp")
#include "firmware/deform/solver_data.hpp"
#define MIMIC_HAVE_SOLVER_DATA 1
#endif

namespace mimic::deform {
namespace {

// Times consecutive phases into a BakeReport and announces each to the progress callback.
class PhaseClock {
 public:
  PhaseClock(BakeReport* report, const BakeProgress& progress) : report_(report), progress_(progress) {}
  void start(const std::string& name) {
    stop();
    name_ = name;
    begin_ = std::chrono::steady_clock::now();
    if (progress_) progress_(name);
  }
  void stop() {
    if (name_.empty()) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin_).count();
    if (report_) {
      report_->phases.push_back({name_, s});
      report_->total_seconds += s;
    }
    name_.clear();
  }
  ~PhaseClock() { stop(); }

 private:
  BakeReport* report_;
  const BakeProgress& progress_;
  std::string name_;
  std::chrono::steady_clock::time_point begin_;
};

template <typename T>
std::span<const T> all(const T* data, Eigen::Index size) {
  return {data, static_cast<std::size_t>(size)};
}

}  // namespace

BakeParams bake_params(const ReducedSpaceOptions& options) {
  return {options.fields, options.isolines, static_cast<std::int32_t>(options.controls), 0};
}

ReducedSpace build_reduced_space(const geometry::TriMesh& mesh, const ReducedSpaceOptions& options,
                                 BakeReport* report, const BakeProgress& progress) {
  PhaseClock clock(report, progress);
  clock.start("check");
  geometry::check_mesh(mesh, "bake");
  clock.start("laplacian");
  const geometry::SparseMatrix L = geometry::cotangent_matrix(mesh);
  const geometry::SparseMatrix M = geometry::mass_matrix(mesh);
  clock.start("eigenfields");
  Eigenfields fields = eigenfields(L, M, options.fields);
  clock.start("isolines");
  return reduced_space_from_fields(mesh, M, std::move(fields), options);
}

CacheWriter cache_sections(const geometry::TriMesh& mesh, const ReducedSpace& space) {
  CacheWriter w;
  const Eigen::Index nv = mesh.V.rows(), nf = mesh.F.rows();
  const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> Vf = mesh.V.cast<float>();
  w.add("mesh.V", all(Vf.data(), Vf.size()), nv, 3);
  w.add("mesh.F", all(mesh.F.data(), mesh.F.size()), nf, 3);
  w.add("skin.index", all(space.skin_index.data(), space.skin_index.size()), nv, space.slots());
  w.add("skin.weight", all(space.skin_weight.data(), space.skin_weight.size()), nv, space.slots());
  const RowMatrixXf E = space.E.cast<float>();
  w.add("fields.E", all(E.data(), E.size()), nv, space.field_count());
  w.add("fields.lambda", all(space.eigenvalues.data(), space.eigenvalues.size()), space.field_count(), 1);
  w.add("fields.weights", all(space.field_weights.data(), space.field_weights.size()),
        space.field_count(), 1);
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> iso = space.isovalues;
  w.add("fields.iso", all(iso.data(), iso.size()), space.field_count(), space.isoline_count());
  static_assert(sizeof(Control) == 3 * sizeof(std::int32_t));
  w.add("controls", std::span(reinterpret_cast<const std::int32_t*>(space.controls.data()),
                              space.controls.size() * 3),
        space.transform_count(), 3);
  w.add("crossed.tri", all(space.crossed.data(), space.crossed.size()), space.crossed_count(), 1);
  w.add("crossed.offsets", std::span<const std::int32_t>(space.crossed_offsets),
        static_cast<std::int64_t>(space.crossed_offsets.size()), 1);
  w.add("crossed.controls", std::span<const std::int32_t>(space.crossed_controls),
        static_cast<std::int64_t>(space.crossed_controls.size()), 1);
  return w;
}

BakeReport bake(const geometry::TriMesh& mesh, const ReducedSpaceOptions& options,
                std::uint64_t source_hash, const std::filesystem::path& cache_path,
                const BakeProgress& progress) {
  BakeReport report;
  const ReducedSpace space = build_reduced_space(mesh, options, &report, progress);
  PhaseClock clock(&report, progress);
  clock.start("sections");
  CacheWriter writer = cache_sections(mesh, space);
#ifdef MIMIC_HAVE_SOLVER_DATA
  clock.start("solver");
  add_solver_sections(mesh, space, writer);
#endif
  clock.start("write");
  CacheInfo info;
  info.source_hash = source_hash;
  info.params = bake_params(options);
  const std::vector<std::byte> bytes = writer.serialize(info);
  write_file_atomic(cache_path, std::span<const std::byte>(bytes));
  clock.stop();
  report.vertices = mesh.vertex_count();
  report.faces = mesh.face_count();
  report.transforms = space.transform_count();
  report.crossed_triangles = space.crossed_count();
  report.cache_bytes = bytes.size();
  return report;
}

}  // namespace mimic::deform
