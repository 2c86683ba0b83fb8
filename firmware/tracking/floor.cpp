#include "firmware/tracking/floor.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace mimic::tracking {
namespace {

constexpr double kBinMm = 20;
// Cells this close to the peak's height are fitted, then this close to the first fit (far floor
// is noisy: two disparity steps at 4 m are some 25 mm of height from 1 m up).
constexpr double kBandMm[2] = {60, 35};

// The floor area (m^2) one cell covers if it lies on a plane with normal `up`: its footprint on
// the image ((step z / f)^2) over the cosine between its viewing ray and that normal.
double cell_area_m2(const Eigen::Vector3f& p, const Eigen::Vector3d& up, double focal) {
  const double z = p.z();
  const double side = kGridStep * z / focal;
  const double cosine = std::abs(up.dot(p.cast<double>())) / p.cast<double>().norm();
  // Capped: a wall seen at a slant is not a floor of ten times its image.
  return side * side * 1e-6 / std::max(cosine, 0.3);
}

struct Peak {
  bool found = false;
  double height = 0;  // along up (negative: below the camera), mm
  double area = 0;    // m^2 in the peak's window
};

// The lowest peak of at least min_area of the height histogram along `up`; `stride` thins the
// cells (the up search votes with a subsample).
Peak lowest_peak(const DepthGrid& grid, const Eigen::Vector3d& up, const FloorOptions& o,
                 int stride, std::vector<double>& histogram) {
  const double lo = -o.max_camera_height_mm, hi = -o.min_camera_height_mm;
  const int bins = static_cast<int>(std::ceil((hi - lo) / kBinMm));
  histogram.assign(static_cast<std::size_t>(bins), 0.0);
  const double focal = 0.5 * (grid.intrinsics.fx + grid.intrinsics.fy);
  for (int cv = 0; cv < kGridHeight; cv += stride)
    for (int cu = 0; cu < kGridWidth; cu += stride) {
      const std::size_t c = static_cast<std::size_t>(cv * kGridWidth + cu);
      if (grid.z[c] == 0) continue;
      const double h = up.dot(grid.point[c].cast<double>());
      if (h < lo || h >= hi) continue;
      const int b = static_cast<int>((h - lo) / kBinMm);
      histogram[static_cast<std::size_t>(b)] +=
          cell_area_m2(grid.point[c], up, focal) * stride * stride;
    }
  const auto window = [&](int b) {
    double s = 0;
    for (int k = std::max(0, b - 1); k <= std::min(bins - 1, b + 1); ++k)
      s += histogram[static_cast<std::size_t>(k)];
    return s;
  };
  Peak peak;
  for (int b = 0; b < bins; ++b) {
    if (window(b) < o.min_area_m2) continue;
    while (b + 1 < bins && window(b + 1) > window(b)) ++b;  // climb to the top of this peak
    peak.found = true;
    peak.area = window(b);
    double sum = 0, weight = 0;
    for (int k = std::max(0, b - 1); k <= std::min(bins - 1, b + 1); ++k) {
      sum += histogram[static_cast<std::size_t>(k)] * (lo + (k + 0.5) * kBinMm);
      weight += histogram[static_cast<std::size_t>(k)];
    }
    peak.height = sum / weight;
    break;
  }
  return peak;
}

// The sharpest floor-like peak over a grid of up directions: tilt about camera x, roll about z.
Eigen::Vector3d search_up(const DepthGrid& grid, const FloorOptions& o,
                          std::vector<double>& histogram) {
  constexpr double kStepDeg = 2;
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  double best_area = 0;
  for (double t = -o.max_search_tilt_deg; t <= o.max_search_tilt_deg + 1e-9; t += kStepDeg)
    for (double r = -o.max_search_roll_deg; r <= o.max_search_roll_deg + 1e-9; r += kStepDeg) {
      const double tr = t * M_PI / 180, rr = r * M_PI / 180;
      const Eigen::Vector3d up(std::sin(rr), std::cos(rr) * std::cos(tr),
                               std::cos(rr) * std::sin(tr));
      const Peak p = lowest_peak(grid, up, o, 3, histogram);
      if (p.found && p.area > best_area) {
        best_area = p.area;
        best = up;
      }
    }
  return best;
}

}  // namespace

FloorFrame floor_frame(const FloorPlane& floor) {
  const Eigen::Vector3d up = floor.normal.normalized();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ() - up.z() * up;
  if (forward.norm() < 1e-6) forward = -Eigen::Vector3d::UnitY() + up.y() * up;  // looking down
  forward.normalize();
  FloorFrame f;
  f.rotation.row(0) = up.cross(forward).transpose();  // across: camera x laid on the floor
  f.rotation.row(1) = up.transpose();
  f.rotation.row(2) = forward.transpose();
  f.d = floor.d;
  return f;
}

std::optional<FloorPlane> find_floor(const DepthGrid& grid, const Eigen::Vector3d& up_hint,
                                     const FloorOptions& o, FloorScratch& scratch) {
  if (grid.valid == 0) return std::nullopt;
  Eigen::Vector3d up = up_hint;
  const bool searched = !(up.norm() > 0.5);
  if (searched) up = search_up(grid, o, scratch.histogram);
  if (!(up.norm() > 0.5)) return std::nullopt;
  up.normalize();
  const Peak peak = lowest_peak(grid, up, o, 1, scratch.histogram);
  if (!peak.found) return std::nullopt;

  // Least squares through the peak's cells, twice (the second time around the first plane).
  FloorPlane plane;
  plane.normal = up;
  plane.d = -peak.height;
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int n = 0;
    scratch.inliers.clear();
    for (int c = 0; c < kGridCells; ++c) {
      if (grid.z[static_cast<std::size_t>(c)] == 0) continue;
      const Eigen::Vector3d p = grid.point[static_cast<std::size_t>(c)].cast<double>();
      if (std::abs(plane.height(p)) > kBandMm[pass]) continue;
      scratch.inliers.push_back(c);
      mean += p;
      ++n;
    }
    if (n < 30) break;
    mean /= n;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const int c : scratch.inliers) {
      const Eigen::Vector3d q = grid.point[static_cast<std::size_t>(c)].cast<double>() - mean;
      cov += q * q.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::Vector3d normal = eig.eigenvectors().col(0);
    if (normal.dot(up) < 0) normal = -normal;
    // A thin or nearly collinear patch (a strip of floor at the image's bottom) fixes no normal.
    const bool flat = eig.eigenvalues()(0) < 0.05 * eig.eigenvalues()(1);
    // A searched direction must be the plane's own: the search's best vote for a plane outside
    // its range (a wall seen from below) is a slanted cut through it, not a floor.
    if (searched && pass == 0 && flat && normal.dot(up) < std::cos(4.0 * M_PI / 180))
      return std::nullopt;
    if (flat && normal.dot(up) >= std::cos(o.max_correction_deg * M_PI / 180))
      plane.normal = normal;
    plane.d = -plane.normal.dot(mean);
  }
  if (plane.d < o.min_camera_height_mm || plane.d > o.max_camera_height_mm) return std::nullopt;
  return plane;
}

Eigen::Vector3d up_from_gravity(const Eigen::Vector3d& gravity) {
  const double g = gravity.norm();
  if (!(g > 0.5 * capture::kStandardGravity && g < 1.5 * capture::kStandardGravity))
    return Eigen::Vector3d::Zero();
  return -gravity / g;
}

}  // namespace mimic::tracking
