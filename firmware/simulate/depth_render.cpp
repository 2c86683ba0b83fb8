#include "firmware/simulate/depth_render.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace mimic::simulate {

using capture::kDepthHeight;
using capture::kDepthPixels;
using capture::kDepthWidth;

namespace {

using FloatVertices = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
constexpr auto kPixels = static_cast<std::size_t>(kDepthPixels);

// |cos| of the angle between a triangle's normal and the ray to its centroid.
float incidence_cosine(const Eigen::Vector3f& A, const Eigen::Vector3f& B,
                       const Eigen::Vector3f& C) {
  const Eigen::Vector3f nrm = (B - A).cross(C - A);
  const Eigen::Vector3f ray = A + B + C;
  const float denom = nrm.norm() * ray.norm();
  return denom > 0 ? std::abs(nrm.dot(ray)) / denom : 0.0f;
}

// The rasterizer, compiled once per set of outputs so a view that asks for fewer pays nothing for
// the rest.
template <bool kCosine, bool kPerson, bool kVertex>
void rasterize(const capture::Intrinsics& K, const FloatVertices& P, const geometry::Faces& F,
               DepthImage& image, std::uint8_t person_id) {
  constexpr float kNear = 100.0f;  // mm: nothing closer is drawn (no clipping needed for a sensor)
  const auto n = static_cast<std::size_t>(P.rows());
  std::vector<float> su(n), sv(n), iz(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    const float z = P(r, 2);
    iz[i] = z > kNear ? 1.0f / z : 0.0f;
    su[i] = static_cast<float>(K.cx - K.fx * double{P(r, 0)} * double{iz[i]});
    sv[i] = static_cast<float>(K.cy - K.fy * double{P(r, 1)} * double{iz[i]});
  }
  float* zb = image.z.data();
  float* cb = kCosine ? image.cosine.data() : nullptr;
  std::uint8_t* pb = kPerson ? image.person.data() : nullptr;
  std::int32_t* vb = kVertex ? image.vertex.data() : nullptr;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int ia = F(f, 0), ib = F(f, 1), ic = F(f, 2);
    const auto a = static_cast<std::size_t>(ia), b = static_cast<std::size_t>(ib),
               c = static_cast<std::size_t>(ic);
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
        const auto px = static_cast<float>(u), py = static_cast<float>(v);
        const float w0 = ((x1 - px) * (y2 - py) - (x2 - px) * (y1 - py)) * inv_area;
        const float w1 = ((x2 - px) * (y0 - py) - (x0 - px) * (y2 - py)) * inv_area;
        const float w2 = 1.0f - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float inv = w0 * iz[a] + w1 * iz[b] + w2 * iz[c];
        if (inv <= 0) continue;
        const float z = 1.0f / inv;
        const auto i = static_cast<std::size_t>(v * kDepthWidth + u);
        if (zb[i] == 0 || z < zb[i]) {
          zb[i] = z;
          if constexpr (kCosine) {
            if (cosine < 0) cosine = incidence_cosine(P.row(ia), P.row(ib), P.row(ic));
            cb[i] = cosine;
          }
          if constexpr (kPerson) pb[i] = person_id;
          if constexpr (kVertex) vb[i] = w0 >= w1 ? (w0 >= w2 ? ia : ic) : (w1 >= w2 ? ib : ic);
        }
      }
    }
  }
}

}  // namespace

void DepthImage::clear(bool with_vertex) {
  z.assign(kPixels, 0.0f);
  cosine.assign(kPixels, 0.0f);
  person.assign(kPixels, kNoPerson);
  if (with_vertex)
    vertex.assign(kPixels, -1);
  else
    vertex.clear();
}

void draw_triangles(const capture::Intrinsics& K, const FloatVertices& P, const geometry::Faces& F,
                    DepthImage& image, const DrawLabels& l) {
  if (l.vertex)
    rasterize<true, true, true>(K, P, F, image, l.person_id);
  else if (l.person)
    rasterize<true, true, false>(K, P, F, image, l.person_id);
  else if (l.cosine)
    rasterize<true, false, false>(K, P, F, image, kNoPerson);
  else
    rasterize<false, false, false>(K, P, F, image, kNoPerson);
}

void draw_triangles(const capture::Intrinsics& K, const FloatVertices& P, const geometry::Faces& F,
                    DepthImage& image, bool with_cosine) {
  DrawLabels labels;
  labels.cosine = with_cosine;
  draw_triangles(K, P, F, image, labels);
}

void draw_plane(const capture::Intrinsics& K, const Eigen::Vector3d& n, double d, DepthImage& image,
                bool with_cosine) {
  for (int v = 0; v < kDepthHeight; ++v) {
    for (int u = 0; u < kDepthWidth; ++u) {
      // The ray through (u, v) is t * ((cx - u)/fx, (cy - v)/fy, 1); its depth is t.
      const Eigen::Vector3d ray((K.cx - u) / K.fx, (K.cy - v) / K.fy, 1.0);
      const double nd = n.dot(ray);
      if (std::abs(nd) < 1e-12) continue;
      const double t = d / nd;
      if (t <= 100.0) continue;
      const auto i = static_cast<std::size_t>(v * kDepthWidth + u);
      const auto z = static_cast<float>(t);
      if (image.z[i] == 0 || z < image.z[i]) {
        image.z[i] = z;
        if (with_cosine) image.cosine[i] = static_cast<float>(std::abs(nd) / ray.norm());
      }
    }
  }
}

}  // namespace mimic::simulate
