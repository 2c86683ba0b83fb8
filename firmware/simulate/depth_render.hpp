#pragma once
// A CPU z-buffer for the simulator: triangles and planes given in a view's camera space (mm,
// core/skeleton.hpp axes) are rasterized at the Kinect's 640x480 pixel centres through its
// intrinsics, with perspective-correct depth and, per pixel, the cosine between the viewing ray
// and the surface normal (for grazing-angle holes), and on request whose surface won the pixel.
//
//   z       480*640 depth along the optical axis, mm (0 = nothing seen)
//   cosine  480*640 |cos| of the incidence angle (views drawn with cosines)
//   person  480*640 the person whose body won the pixel, kNoPerson for none (views drawn with
//           labels: the floor, walls and clutter are nobody)
//   vertex  480*640 the body's vertex nearest to where the pixel's ray meets the winning triangle
//           (the vertex of largest barycentric weight), -1 for none; empty unless asked for
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "firmware/capture/sensor_model.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::simulate {

inline constexpr std::uint8_t kNoPerson = 255;

struct DepthImage {
  std::vector<float> z;
  std::vector<float> cosine;
  std::vector<std::uint8_t> person;
  std::vector<std::int32_t> vertex;
  // Sized to 640x480, nothing seen; `vertex` sized only with_vertex (else emptied).
  void clear(bool with_vertex = false);
};

// What a draw writes besides depth, where its triangles win.
struct DrawLabels {
  bool cosine = true;
  bool person = false;  // write person_id into image.person
  std::uint8_t person_id = kNoPerson;
  bool vertex = false;  // write the nearest vertex into image.vertex (which must be sized)
};

// Draws triangles F over vertices P (#P by 3, this view's camera space, mm).
void draw_triangles(const capture::Intrinsics& K,
                    const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& P,
                    const geometry::Faces& F, DepthImage& image, const DrawLabels& labels);
// The same without labels; with_cosine = false for depth alone (the projector's view).
void draw_triangles(const capture::Intrinsics& K,
                    const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& P,
                    const geometry::Faces& F, DepthImage& image, bool with_cosine = true);

// Draws the plane n . p = d (camera space, n unit) where it lies in front of the view. Labels are
// left alone: a plane is nobody, and draws before any person.
void draw_plane(const capture::Intrinsics& K, const Eigen::Vector3d& n, double d, DepthImage& image,
                bool with_cosine = true);

}  // namespace mimic::simulate
