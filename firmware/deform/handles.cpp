#include "firmware/deform/handles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <Eigen/Geometry>

#include "firmware/core/error.hpp"
#include "firmware/deform/geodesic.hpp"
#include "firmware/deform/quality.hpp"

namespace mimic::deform {

using geometry::TriMesh;

std::vector<Handle> extremity_handles(const TriMesh& mesh, int count, double radius) {
  if (count < 1 || count > mesh.vertex_count()) {
    throw error_at("--handles", "expected 1.." + std::to_string(mesh.vertex_count()) +
                                    " handles, got " + std::to_string(count));
  }
  const std::vector<int> seeds = farthest_point_samples(mesh, count);
  std::vector<Handle> handles;
  for (std::vector<int>& ball :
       geodesic_balls(mesh, seeds, radius * geometry::bbox_diagonal(mesh.V)))
    handles.push_back(Handle{std::move(ball)});
  return handles;
}

namespace {

// Bbox axes ordered by extent, longest first.
std::array<Eigen::RowVector3d, 3> bbox_axes(const TriMesh& mesh) {
  const Eigen::RowVector3d extent = mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff();
  std::array<int, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return extent(a) > extent(b); });
  std::array<Eigen::RowVector3d, 3> axes;
  for (int k = 0; k < 3; ++k)
    axes[static_cast<std::size_t>(k)] =
        Eigen::RowVector3d::Unit(order[static_cast<std::size_t>(k)]);
  return axes;
}

// Scales the moves of `pose` (relative to rest) so that none exceeds `cap`.
void cap_moves(Targets& pose, const Targets& rest, double cap) {
  const double longest = (pose - rest).rowwise().norm().maxCoeff();
  if (longest > cap) pose = rest + (pose - rest) * (cap / longest);
}

}  // namespace

std::vector<ScriptedPose> scripted_poses(const TriMesh& mesh, const std::vector<Handle>& handles) {
  const double d = geometry::bbox_diagonal(mesh.V);
  const auto [a1, a2, a3] = bbox_axes(mesh);
  const Targets rest = handle_centroids(mesh.V, handles);
  const Eigen::RowVector3d centroid = mesh.V.colwise().mean();
  const Eigen::Index m = rest.rows();

  ScriptedPose kung_fu{"kung_fu", rest};
  kung_fu.targets.row(0) += 0.30 * d * a3;
  if (m > 1) kung_fu.targets.row(1) += 0.15 * d * a2 + 0.10 * d * a1;

  ScriptedPose lean{"lean", rest};
  double reach = 0.0;
  for (Eigen::Index h = 0; h < m; ++h) {
    if ((rest.row(h) - centroid).dot(a1) > 0.0) {
      reach = std::max(reach, (rest.row(h) - centroid).cross(a3).norm());
    }
  }
  if (reach > 0.0) {
    const double angle = std::min(2.0 * std::asin(std::min(1.0, 0.25 * d / (2.0 * reach))), 0.6);
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle, a3.transpose()).toRotationMatrix();
    for (Eigen::Index h = 0; h < m; ++h) {
      const Eigen::RowVector3d p = rest.row(h) - centroid;
      if (p.dot(a1) > 0.0) lean.targets.row(h) = centroid + (turn * p.transpose()).transpose();
    }
  }

  ScriptedPose head_down{"head_down", rest};
  Eigen::Index top = 0;
  (rest * a1.transpose()).maxCoeff(&top);
  head_down.targets.row(top) += -0.20 * d * a1 + 0.15 * d * a3;

  std::vector<ScriptedPose> poses{kung_fu, lean, head_down};
  for (ScriptedPose& p : poses) cap_moves(p.targets, rest, 0.30 * d);
  return poses;
}

Targets scripted_targets(const Targets& rest_targets, const std::vector<ScriptedPose>& poses,
                         int frame, int frames, int* pose_index) {
  if (frames < 2) throw error_at("--frames", "expected at least 2 frames");
  std::vector<const Targets*> keys{&rest_targets};
  for (const ScriptedPose& p : poses) keys.push_back(&p.targets);
  keys.push_back(&rest_targets);
  const int segments = static_cast<int>(keys.size()) - 1;
  const int f = std::clamp(frame, 0, frames - 1);
  auto start = [&](int s) {
    return static_cast<int>(std::lround(static_cast<double>(s) * (frames - 1) / segments));
  };
  int s = 0;
  while (s + 1 < segments && f >= start(s + 1)) ++s;
  if (pose_index) {
    *pose_index = -1;
    for (int k = 0; k < static_cast<int>(poses.size()); ++k) {
      if (f == start(k + 1) && start(k + 1) != start(k)) *pose_index = k;
    }
  }
  const int a = start(s), b = start(s + 1);
  const double u = b > a ? static_cast<double>(f - a) / (b - a) : 1.0;
  const double e = u * u * (3.0 - 2.0 * u);
  return (1.0 - e) * *keys[static_cast<std::size_t>(s)] +
         e * *keys[static_cast<std::size_t>(s) + 1];
}

}  // namespace mimic::deform
