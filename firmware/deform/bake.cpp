#include "firmware/deform/bake.hpp"

#include <chrono>
#include <exception>
#include <memory>
#include <thread>

#include "firmware/core/atomic_file.hpp"
#include "firmware/deform/cache_writer.hpp"
#include "firmware/deform/solver_data.hpp"
#include "firmware/geometry/laplacian.hpp"
#include "firmware/geometry/mesh_check.hpp"

namespace mimic::deform {
namespace {

// Times consecutive phases into a BakeReport and announces each to the progress callback.
class PhaseClock {
 public:
  PhaseClock(BakeReport* report, const BakeProgress& progress)
      : report_(report), progress_(progress) {}
  void start(const std::string& name) {
    stop();
    name_ = name;
    begin_ = std::chrono::steady_clock::now();
    if (progress_) progress_(name);
  }
  void stop() {
    if (name_.empty()) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin_).count();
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

}  // namespace

BakeParams bake_params(const ReducedSpaceOptions& options) {
  return {options.fields, options.isolines, static_cast<std::int32_t>(options.controls), 0};
}

namespace {

// The space from the Laplacian and mass the caller already has (the bake reuses L).
ReducedSpace space_from(const geometry::TriMesh& mesh, const geometry::SparseMatrix& L,
                        const geometry::SparseMatrix& M, const ReducedSpaceOptions& options,
                        PhaseClock& clock, EigenfieldsSymbolic* symbolic = nullptr) {
  clock.start("eigenfields");
  Eigenfields fields = eigenfields(L, M, options.fields, symbolic);
  clock.start("isolines");
  return reduced_space_from_fields(mesh, M, std::move(fields), options);
}

}  // namespace

ReducedSpace build_reduced_space(const geometry::TriMesh& mesh, const ReducedSpaceOptions& options,
                                 BakeReport* report, const BakeProgress& progress) {
  PhaseClock clock(report, progress);
  clock.start("check");
  geometry::check_mesh(mesh, "bake");
  clock.start("laplacian");
  const geometry::SparseMatrix L = geometry::cotangent_matrix(mesh);
  const geometry::SparseMatrix M = geometry::mass_matrix(mesh);
  return space_from(mesh, L, M, options, clock);
}

BakeReport bake(const geometry::TriMesh& mesh, const ReducedSpaceOptions& options,
                std::uint64_t source_hash, const std::filesystem::path& cache_path,
                const BakeProgress& progress) {
  BakeReport report;
  PhaseClock clock(&report, progress);
  clock.start("check");
  geometry::check_mesh(mesh, "bake");
  clock.start("laplacian");
  // The eigensolve's fill-reducing ordering needs only the connectivity: it runs beside the
  // Laplacian's values.
  std::unique_ptr<EigenfieldsSymbolic> symbolic;
  std::exception_ptr symbolic_failure;
  std::thread symbolic_worker([&] {
    try {
      symbolic = std::make_unique<EigenfieldsSymbolic>(geometry::laplacian_pattern(mesh));
    } catch (...) {
      symbolic_failure = std::current_exception();
    }
  });
  geometry::SparseMatrix L, M;
  try {
    L = geometry::cotangent_matrix(mesh);
    M = geometry::mass_matrix(mesh);
  } catch (...) {
    symbolic_worker.join();
    throw;
  }
  symbolic_worker.join();
  if (symbolic_failure) std::rethrow_exception(symbolic_failure);
  // The arap solver's rotation clusters need only the mesh: they run beside the eigensolve.
  Eigen::VectorXi clusters;
  std::exception_ptr cluster_failure;
  std::thread cluster_worker([&] {
    try {
      clusters = arap_rotation_clusters(mesh, SolverDataOptions{}.arap_clusters);
    } catch (...) {
      cluster_failure = std::current_exception();
    }
  });
  ReducedSpace space;
  try {
    space = space_from(mesh, L, M, options, clock, symbolic.get());
  } catch (...) {
    cluster_worker.join();
    throw;
  }
  cluster_worker.join();
  if (cluster_failure) std::rethrow_exception(cluster_failure);
  clock.start("sections");
  CacheWriter writer = standard_sections(mesh, space);
  clock.start("solver");
  add_solver_sections(mesh, space, L, clusters, writer);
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
