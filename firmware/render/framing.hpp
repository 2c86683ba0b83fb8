#pragma once
// Where the character stands and where the camera looks from: the character upright on a floor
// at world y = 0, facing the camera, framed to fill the screen at any aspect.
//   rest         #V by 3 rest positions (model space), row-major
//   orientation  3 by 3 rotation model -> view (x right on screen, y up, z towards the viewer),
//                as config::DisplayTransform::rotation
//   aspect       width / height of the frame
#include <cstdint>
#include <span>

#include <Eigen/Core>

namespace mimic::render {

struct Framing {
  Eigen::Matrix4f model = Eigen::Matrix4f::Identity();       // model -> world
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();        // world -> camera
  Eigen::Matrix4f projection = Eigen::Matrix4f::Identity();  // camera -> clip (perspective)
  Eigen::Vector3f eye = Eigen::Vector3f::Zero();             // camera position, world
  Eigen::Vector3f extent = Eigen::Vector3f::Zero();          // world box half sizes (x, height, z)
};

struct FramingOptions {
  float fov_y_degrees = 28.0f;     // a long lens: little perspective distortion, like an exhibit
  float elevation_degrees = 9.0f;  // looking slightly down, so the floor and shadow show
  float room = 0.10f;    // the box grows by this fraction of its height each side: limbs move
  float margin = 0.04f;  // of the frame kept free at the tightest side
  float zoom = 1.0f;     // > 1 fills more of the frame
};

// The rotation that turns model `up` to +y and model `front` (the way the character faces) to +z.
// Throws mimic::Error when either is zero or they are parallel.
Eigen::Matrix3f orientation_from(const Eigen::Vector3f& up, const Eigen::Vector3f& front);

// The model matrix alone (rotated, box centred on x/z, lowest point at y = 0).
// Throws mimic::Error when rest is empty or orientation is not a rotation.
Eigen::Matrix4f upright_model(std::span<const float> rest, const Eigen::Matrix3f& orientation);

// Throws mimic::Error as upright_model does, or when aspect <= 0.
Framing frame_character(std::span<const float> rest, const Eigen::Matrix3f& orientation,
                        float aspect, const FramingOptions& options = {});

}  // namespace mimic::render
