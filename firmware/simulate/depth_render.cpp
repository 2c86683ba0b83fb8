#include "firmware/simulate/depth_render.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace mimic::simulate {

using capture::kDepthHeight;
using capture::kDepthPixels;
using capture::kDepthWidth;

namespace {
// |cos| of the angle between a triangle's normal and the ray to its centroid.
float incidence_cosine(const Eigen::Vector3f& A, const Eigen::Vector3f& B,
                       const Eigen::Vector3f& C) {
  const Eigen::Vector3f nrm = (B - A).cross(C - A);
  const Eigen::Vector3f ray = A + B + C;
  const float denom = nrm.norm() * ray.norm();
  return denom > 0 ? std::abs(nrm.dot(ray)) / denom : 0.0f;
}
}  // namespace

void DepthImage::clear() {
  z.assign(kDepthPixels, 0.0f);
  cosine.assign(kDepthPixels, 0.0f);
}

void draw_triangles(const capture::Intrinsics& K,
                    const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& P,
                    const geometry::Faces& F, DepthImage& image, bool with_cosine) {
  constexpr float kNear = 100.0f;  // mm: nothing closer is drawn (no clipping needed for a sensor)
  // Per vertex: its pixel position (su, sv) and inverse depth iz (0: too near to draw), #P each.
  Eigen::VectorXf su(P.rows()), sv(P.rows()), iz(P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const float z = P(i, 2);
    iz[i] = z > kNear ? 1.0f / z : 0.0f;
    su[i] = static_cast<float>(K.cx - K.fx * P(i, 0) * iz[i]);
    sv[i] = static_cast<float>(K.cy - K.fy * P(i, 1) * iz[i]);
  }
  float* zb = image.z.data();
  float* cb = image.cosine.data();
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (iz[a] == 0 || iz[b] == 0 || iz[c] == 0) continue;
    const float x0 = su[a], y0 = sv[a], x1 = su[b], y1 = sv[b], x2 = su[c], y2 = sv[c];
    const float area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    if (std::abs(area) < 1e-12f) continue;
    const int u_lo = std::max(0, static_cast<int>(std::ceil(std::min({x0, x1, x2}))));
    const int u_hi =
        std::min(kDepthWidth - 1, static_cast<int>(std::floor(std::max({x0, x1, x2}))));
    const int v_lo = std::max(0, static_cast<int>(std::ceil(std::min({y0, y1, y2}))));
    const int v_hi =
        std::min(kDepthHeight - 1, static_cast<int>(std::floor(std::max({y0, y1, y2}))));
    if (u_lo > u_hi || v_lo > v_hi) continue;
    float cosine = -1.0f;  // computed at the first pixel the triangle wins (most win none)
    const float inv_area = 1.0f / area;
    for (int v = v_lo; v <= v_hi; ++v) {
      for (int u = u_lo; u <= u_hi; ++u) {
        const float px = static_cast<float>(u), py = static_cast<float>(v);
        const float w0 = ((x1 - px) * (y2 - py) - (x2 - px) * (y1 - py)) * inv_area;
        const float w1 = ((x2 - px) * (y0 - py) - (x0 - px) * (y2 - py)) * inv_area;
        const float w2 = 1.0f - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float inv = w0 * iz[a] + w1 * iz[b] + w2 * iz[c];
        if (inv <= 0) continue;
        const float z = 1.0f / inv;
        const int i = v * kDepthWidth + u;
        if (zb[i] == 0 || z < zb[i]) {
          zb[i] = z;
          if (with_cosine) {
            if (cosine < 0) cosine = incidence_cosine(P.row(a), P.row(b), P.row(c));
            cb[i] = cosine;
          }
        }
      }
    }
  }
}

void draw_plane(const capture::Intrinsics& K, const Eigen::Vector3d& n, double d, DepthImage& image,
                bool with_cosine) {
  float* zb = image.z.data();
  float* cb = image.cosine.data();
  for (int v = 0; v < kDepthHeight; ++v) {
    for (int u = 0; u < kDepthWidth; ++u) {
      // The ray through (u, v) is t * ((cx - u)/fx, (cy - v)/fy, 1); its depth is t.
      const Eigen::Vector3d ray((K.cx - u) / K.fx, (K.cy - v) / K.fy, 1.0);
      const double nd = n.dot(ray);
      if (std::abs(nd) < 1e-12) continue;
      const double t = d / nd;
      if (t <= 100.0) continue;
      const int i = v * kDepthWidth + u;
      const auto z = static_cast<float>(t);
      if (zb[i] == 0 || z < zb[i]) {
        zb[i] = z;
        if (with_cosine) cb[i] = static_cast<float>(std::abs(nd) / ray.norm());
      }
    }
  }
}

}  // namespace mimic::simulate
