#pragma once
// The floor: the plane people stand on, from the accelerometer's gravity and the depth. The camera
// may be tilted and 0.6 .. 1.8 m above the floor; gravity may be missing (a dump without
// accelerometer files, a sensor that never reported one).
//
// With an up direction (gravity's opposite, or the last floor's normal), the floor is the lowest
// horizontal surface of some area: a histogram of the cells' heights along `up` (each cell
// weighted by the floor area it covers), the lowest peak of at least min_area_m2, then a
// least-squares plane through that peak's cells, refitted once in a narrower band (the normal may
// turn from `up` by at most max_correction_deg: an accelerometer is a degree or two off). Without
// one, the up direction is searched (a Hough vote over tilt and roll) for the sharpest such peak.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "firmware/tracking/depth_grid.hpp"

namespace mimic::tracking {

struct FloorPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();  // unit, pointing up, camera axes
  double d = 0;  // normal . p + d = 0 on the floor (camera mm); d is the camera's height over it
  double height(const Eigen::Vector3d& p) const { return normal.dot(p) + d; }
  double height(const Eigen::Vector3f& p) const {
    return height(Eigen::Vector3d(p.cast<double>()));
  }
};

// The floor frame of PlayArea: origin on the floor below the sensor, x across (camera x laid on
// the floor), y up, z away from the sensor along the floor; millimetres.
struct FloorFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // rows: across, up, forward
  double d = 0;
  Eigen::Vector3d to_floor(const Eigen::Vector3d& p) const {
    Eigen::Vector3d q = rotation * p;
    q.y() += d;
    return q;
  }
  Eigen::Vector3d to_camera(const Eigen::Vector3d& q) const {
    Eigen::Vector3d r = q;
    r.y() -= d;
    return rotation.transpose() * r;
  }
};
FloorFrame floor_frame(const FloorPlane& floor);

struct FloorOptions {
  double min_camera_height_mm = 450;  // a kiosk's sensor stands 0.6 .. 1.8 m high
  double max_camera_height_mm = 2400;
  double min_area_m2 = 0.6;         // the floor must show at least this much of itself
  double max_correction_deg = 6;    // how far the fitted normal may turn from the up direction
  double max_search_tilt_deg = 40;  // without an up direction: tilt searched (the motor: 27)
  double max_search_roll_deg = 16;  // and roll (a kiosk stands level, more or less)
};

struct FloorScratch {
  std::vector<double> histogram;
  std::vector<int> inliers;
};

// The floor seen in `grid`, given an up direction in camera axes (unit; zero when unknown).
// Returns nullopt when no floor is visible.
std::optional<FloorPlane> find_floor(const DepthGrid& grid, const Eigen::Vector3d& up,
                                     const FloorOptions& options, FloorScratch& scratch);

// Up (unit, camera axes) from the accelerometer's gravity (m/s^2, pointing down); zero when the
// reading is missing or implausible (not about 1 g).
Eigen::Vector3d up_from_gravity(const Eigen::Vector3d& gravity);

}  // namespace mimic::tracking
