#pragma once
// A CPU z-buffer for the simulator: triangles and planes given in a view's camera space (mm,
// core/skeleton.hpp axes) are rasterized at the Kinect's 640x480 pixel centres through its
// intrinsics, with perspective-correct depth and, per pixel, the cosine between the viewing ray
// and the surface normal (for grazing-angle holes).
//
//   z       480*640 depth along the optical axis, mm (0 = nothing seen)
//   cosine  480*640 |cos| of the incidence angle
#include <vector>

#include <Eigen/Core>

#include "firmware/capture/sensor_model.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::simulate {

struct DepthImage {
  std::vector<float> z;
  std::vector<float> cosine;
  void clear();  // sized to 640x480, nothing seen
};

// Draws triangles F over vertices P (#P by 3, this view's camera space, mm); with_cosine = false
// skips the normals (the projector's view only needs depth).
void draw_triangles(const capture::Intrinsics& K,
                    const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& P,
                    const geometry::Faces& F, DepthImage& image, bool with_cosine = true);

// Draws the plane n . p = d (camera space, n unit) where it lies in front of the view.
void draw_plane(const capture::Intrinsics& K, const Eigen::Vector3d& n, double d, DepthImage& image,
                bool with_cosine = true);

}  // namespace mimic::simulate
