#include "firmware/render/normals.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mimic::render {

void vertex_normals(std::span<const float> positions, std::span<const std::int32_t> faces,
                    std::span<float> normals) {
  std::fill(normals.begin(), normals.end(), 0.0f);
  const float* p = positions.data();
  float* n = normals.data();
  for (std::size_t f = 0; f + 2 < faces.size(); f += 3) {
    const auto a = static_cast<std::size_t>(faces[f]) * 3;
    const auto b = static_cast<std::size_t>(faces[f + 1]) * 3;
    const auto c = static_cast<std::size_t>(faces[f + 2]) * 3;
    const float e1[3] = {p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]};
    const float e2[3] = {p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]};
    // Twice the face area times its unit normal: larger faces weigh more.
    const float cross[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                            e1[0] * e2[1] - e1[1] * e2[0]};
    for (std::size_t corner : {a, b, c})
      for (std::size_t i = 0; i < 3; ++i) n[corner + i] += cross[i];
  }
  for (std::size_t v = 0; v + 2 < normals.size(); v += 3) {
    const float length = std::sqrt(n[v] * n[v] + n[v + 1] * n[v + 1] + n[v + 2] * n[v + 2]);
    if (length > 0.0f) {
      for (std::size_t i = 0; i < 3; ++i) n[v + i] /= length;
    } else {
      n[v] = 0.0f;
      n[v + 1] = 0.0f;
      n[v + 2] = 1.0f;
    }
  }
}

VertexRings vertex_rings(int vertex_count, std::span<const std::int32_t> faces) {
  const auto V = static_cast<std::size_t>(vertex_count);
  VertexRings rings;
  rings.first_count.assign(V * 2, 0);
  for (const std::int32_t v : faces) ++rings.first_count[static_cast<std::size_t>(v) * 2 + 1];
  std::int32_t next = 0;
  for (std::size_t v = 0; v < V; ++v) {
    rings.first_count[v * 2] = next;
    next += rings.first_count[v * 2 + 1];
  }
  rings.corners.assign(faces.size() * 2, 0);
  std::vector<std::int32_t> filled(V, 0);
  for (std::size_t f = 0; f + 2 < faces.size(); f += 3) {
    for (std::size_t k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(faces[f + k]);
      const auto entry = static_cast<std::size_t>(rings.first_count[v * 2] + filled[v]++);
      rings.corners[entry * 2] = faces[f + (k + 1) % 3];
      rings.corners[entry * 2 + 1] = faces[f + (k + 2) % 3];
    }
  }
  return rings;
}

}  // namespace mimic::render
