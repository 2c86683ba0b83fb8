#include "firmware/render/framing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "firmware/core/error.hpp"

namespace mimic::render {
namespace {

float radians(float degrees) {
  return degrees * std::numbers::pi_v<float> / 180.0f;
}

}  // namespace

Eigen::Matrix3f orientation_from(const Eigen::Vector3f& up, const Eigen::Vector3f& front) {
  if (up.norm() < 1e-6f || front.norm() < 1e-6f)
    throw error_at("look", "up and front must be non-zero directions");
  const Eigen::Vector3f y = up.normalized();
  Eigen::Vector3f z = front - front.dot(y) * y;
  if (z.norm() < 1e-3f * front.norm()) throw error_at("look", "front must not be parallel to up");
  z.normalize();
  const Eigen::Vector3f x = y.cross(z);
  Eigen::Matrix3f rotation;
  rotation.row(0) = x;
  rotation.row(1) = y;
  rotation.row(2) = z;
  return rotation;
}

namespace {

Eigen::Matrix4f perspective(float fov_y, float aspect, float near, float far) {
  const float f = 1.0f / std::tan(fov_y / 2.0f);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = f / aspect;
  p(1, 1) = f;
  p(2, 2) = (far + near) / (near - far);
  p(2, 3) = 2.0f * far * near / (near - far);
  p(3, 2) = -1.0f;
  return p;
}

Eigen::Matrix4f look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target) {
  const Eigen::Vector3f back = (eye - target).normalized();
  const Eigen::Vector3f right = Eigen::Vector3f::UnitY().cross(back).normalized();
  const Eigen::Vector3f up = back.cross(right);
  Eigen::Matrix4f v = Eigen::Matrix4f::Identity();
  v.block<1, 3>(0, 0) = right.transpose();
  v.block<1, 3>(1, 0) = up.transpose();
  v.block<1, 3>(2, 0) = back.transpose();
  v(0, 3) = -right.dot(eye);
  v(1, 3) = -up.dot(eye);
  v(2, 3) = -back.dot(eye);
  return v;
}

}  // namespace

Eigen::Matrix4f upright_model(std::span<const float> rest, const Eigen::Matrix3f& rotation) {
  if (rest.size() < 3) throw error_at("framing", "the mesh has no vertices");
  const float orthogonality =
      (rotation * rotation.transpose() - Eigen::Matrix3f::Identity()).norm();
  if (!(orthogonality < 1e-3f) || !(rotation.determinant() > 0.0f))
    throw error_at("framing", "the display orientation is not a rotation (orthonormal, det +1)");
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (std::size_t i = 0; i + 2 < rest.size(); i += 3) {
    const Eigen::Vector3f p = rotation * Eigen::Vector3f(rest[i], rest[i + 1], rest[i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3f offset(-(lo.x() + hi.x()) / 2, -lo.y(), -(lo.z() + hi.z()) / 2);
  Eigen::Matrix4f model = Eigen::Matrix4f::Identity();
  model.block<3, 3>(0, 0) = rotation;
  model.block<3, 1>(0, 3) = offset;
  return model;
}

Framing frame_character(std::span<const float> rest, const Eigen::Matrix3f& orientation,
                        float aspect, const FramingOptions& options) {
  if (!(aspect > 0.0f)) throw error_at("framing", "the frame aspect must be positive");
  if (!(options.zoom > 0.0f)) throw error_at("framing", "zoom must be positive");
  Framing framing;
  framing.model = upright_model(rest, orientation);
  const Eigen::Matrix3f rotation = framing.model.block<3, 3>(0, 0);
  Eigen::Vector3f hi = Eigen::Vector3f::Zero();
  for (std::size_t i = 0; i + 2 < rest.size(); i += 3) {
    const Eigen::Vector3f p = rotation * Eigen::Vector3f(rest[i], rest[i + 1], rest[i + 2]) +
                              framing.model.block<3, 1>(0, 3);
    hi = hi.cwiseMax(p.cwiseAbs());
  }
  const float height = std::max(hi.y(), 1e-6f);
  const float room = options.room * height;
  framing.extent = Eigen::Vector3f(hi.x(), height, hi.z());
  const Eigen::Vector3f box_lo(-hi.x() - room, 0.0f, -hi.z() - room);
  const Eigen::Vector3f box_hi(hi.x() + room, height + room, hi.z() + room);
  const Eigen::Vector3f target(0.0f, height / 2.0f, 0.0f);

  // Fit: for each box corner p (relative to the target, in the camera's axes) the distance D
  // along the view direction must satisfy |p_x| <= t_x (D - p_z) and |p_y| <= t_y (D - p_z).
  const float elevation = radians(options.elevation_degrees);
  const Eigen::Vector3f back(0.0f, std::sin(elevation), std::cos(elevation));
  const Eigen::Vector3f right = Eigen::Vector3f::UnitY().cross(back).normalized();
  const Eigen::Vector3f cam_up = back.cross(right);
  const float ty = std::tan(radians(options.fov_y_degrees) / 2.0f) * (1.0f - options.margin);
  const float tx = ty * aspect;
  float distance = 0.0f;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3f p((corner & 1) ? box_hi.x() : box_lo.x(),
                            (corner & 2) ? box_hi.y() : box_lo.y(),
                            (corner & 4) ? box_hi.z() : box_lo.z());
    const Eigen::Vector3f d = p - target;
    const float px = d.dot(right), py = d.dot(cam_up), pz = d.dot(back);
    distance = std::max({distance, pz + std::abs(px) / tx, pz + std::abs(py) / ty});
  }
  distance /= options.zoom;
  framing.eye = target + distance * back;
  framing.view = look_at(framing.eye, target);
  const float radius = (box_hi - box_lo).norm();
  framing.projection =
      perspective(radians(options.fov_y_degrees), aspect,
                  std::max(distance - 2.0f * radius, distance * 0.05f), distance + 4.0f * radius);
  return framing;
}

}  // namespace mimic::render
