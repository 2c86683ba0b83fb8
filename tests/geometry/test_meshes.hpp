#pragma once
// Small analytic meshes for the geometry and deformation tests.
#include <cmath>
#include <map>
#include <utility>

#include "firmware/core/index.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::test {

// Unit icosphere: an icosahedron subdivided `levels` times, vertices projected onto the sphere.
inline geometry::TriMesh icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> V = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : V) v.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[to_size(a)] + V[to_size(b)]).normalized());
      return mid[key] = static_cast<int>(V.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : F) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    F = std::move(next);
  }
  geometry::TriMesh m;
  m.V.resize(static_cast<int>(V.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) m.V.row(static_cast<int>(i)) = V[i].transpose();
  m.F.resize(static_cast<int>(F.size()), 3);
  for (std::size_t i = 0; i < F.size(); ++i)
    m.F.row(static_cast<int>(i)) << F[i][0], F[i][1], F[i][2];
  return m;
}

// A torus standing upright: the ring (radius R) lies in the x-z plane, the tube has radius r.
// A height level z = c with |c| < R - r cuts it in two loops, with R - r < |c| < R + r in one.
inline geometry::TriMesh standing_torus(int ring, int tube, double R = 1.0, double r = 0.3) {
  geometry::TriMesh m;
  m.V.resize(ring * tube, 3);
  m.F.resize(2 * ring * tube, 3);
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < ring; ++i)
    for (int j = 0; j < tube; ++j) {
      // Offsets keep no vertex exactly on an evenly spaced isovalue.
      const double u = 2 * pi * (i + 0.31) / ring, v = 2 * pi * (j + 0.17) / tube;
      const double rad = R + r * std::cos(v);
      m.V.row(i * tube + j) << rad * std::cos(u), r * std::sin(v), rad * std::sin(u);
    }
  int f = 0;
  for (int i = 0; i < ring; ++i)
    for (int j = 0; j < tube; ++j) {
      const int a = i * tube + j, b = ((i + 1) % ring) * tube + j;
      const int c = ((i + 1) % ring) * tube + (j + 1) % tube, d = i * tube + (j + 1) % tube;
      m.F.row(f++) << a, b, c;
      m.F.row(f++) << a, c, d;
    }
  return m;
}

// A regular tetrahedron's surface.
inline geometry::TriMesh tetrahedron() {
  geometry::TriMesh m;
  m.V.resize(4, 3);
  m.V << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  m.F.resize(4, 3);
  m.F << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;
  return m;
}

}  // namespace mimic::test
