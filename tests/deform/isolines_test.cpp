#include "firmware/deform/isolines.hpp"

#include <gtest/gtest.h>

#include <set>

#include "firmware/core/index.hpp"
#include "tests/geometry/test_meshes.hpp"

using mimic::deform::evenly_spaced_isovalues;
using mimic::deform::isoline_loops;
using mimic::deform::isovalue_bands;

TEST(Isolines, EvenlySpacedStrictlyInsideTheRange) {
  Eigen::VectorXd h(3);
  h << -1.0, 0.5, 3.0;
  const Eigen::VectorXd iso = evenly_spaced_isovalues(h, 4);
  EXPECT_DOUBLE_EQ(iso(0), -0.5);
  EXPECT_DOUBLE_EQ(iso(3), 2.5);
  const Eigen::VectorXi band = isovalue_bands(h, iso);
  EXPECT_EQ(band(0), 0);
  EXPECT_EQ(band(1), 2);
  EXPECT_EQ(band(2), 4);
}

TEST(Isolines, HeightFieldOnASphereCutsOneLoopAtTheRightTriangles) {
  const auto m = mimic::test::icosphere(3);
  const Eigen::VectorXd h = m.V.col(2) + 0.013 * m.V.col(0);  // tilted: no vertex on an isovalue
  const Eigen::VectorXd iso = evenly_spaced_isovalues(h, 10);
  const Eigen::VectorXi band = isovalue_bands(h, iso);
  const auto loops = isoline_loops(m, mimic::geometry::face_adjacency(m), band, 10);
  for (int j = 0; j < 10; ++j) {
    const std::vector<int>& tris = loops.triangles[mimic::to_size(j)];
    EXPECT_EQ(loops.loop_count[mimic::to_size(j)], 1) << j;
    // Exactly the triangles with vertices on both sides of the isovalue.
    std::set<int> expected;
    for (int f = 0; f < m.face_count(); ++f) {
      const double lo = std::min({h(m.F(f, 0)), h(m.F(f, 1)), h(m.F(f, 2))});
      const double hi = std::max({h(m.F(f, 0)), h(m.F(f, 1)), h(m.F(f, 2))});
      if (lo < iso(j) && hi >= iso(j)) expected.insert(f);
    }
    EXPECT_EQ(std::set<int>(tris.begin(), tris.end()), expected) << j;
  }
  // The equator (h near 0) is a long loop: more crossed triangles than near the poles.
  EXPECT_GT(loops.triangles[5].size(), 2 * loops.triangles[0].size());
}

TEST(Isolines, StandingTorusHasTwoLoopsBetweenTheHoleAndOneAbove) {
  const double R = 1.0, r = 0.3;
  const auto m = mimic::test::standing_torus(64, 16, R, r);
  const Eigen::VectorXd h = m.V.col(2);
  const Eigen::VectorXd iso = evenly_spaced_isovalues(h, 10);
  const Eigen::VectorXi band = isovalue_bands(h, iso);
  const auto loops = isoline_loops(m, mimic::geometry::face_adjacency(m), band, 10);
  for (int j = 0; j < 10; ++j) {
    const int expected = std::abs(iso(j)) < R - r ? 2 : 1;
    EXPECT_EQ(loops.loop_count[mimic::to_size(j)], expected) << "isovalue " << iso(j);
  }
  // Nearest loops: a vertex in a two-loop band picks the loop on its own side (x sign).
  const auto nearest =
      mimic::deform::nearest_loops(m, mimic::geometry::vertex_adjacency(m), h, iso, band, loops);
  for (int v = 0; v < m.vertex_count(); ++v) {
    const int b = band(v);
    // Near x = 0 (over the top of the ring) both loops are about as near: no expectation there.
    if (b < 1 || b > 9 || loops.loop_count[mimic::to_size(b - 1)] != 2 || std::abs(m.V(v, 0)) < 0.3)
      continue;
    ASSERT_GE(nearest.lower(v), 0) << v;
    // The loop's side: the x of its first triangle's first vertex.
    const auto& tris = loops.triangles[mimic::to_size(b - 1)];
    const auto& loop = loops.loop[mimic::to_size(b - 1)];
    const auto it = std::find(loop.begin(), loop.end(), nearest.lower(v));
    const int f = tris[mimic::to_size(it - loop.begin())];
    EXPECT_GT(m.V(m.F(f, 0), 0) * m.V(v, 0), 0.0) << v;
  }
  // Outside the outermost isovalues only one side exists.
  for (int v = 0; v < m.vertex_count(); ++v) {
    if (band(v) == 0) {
      EXPECT_EQ(nearest.lower(v), -1);
    }
    if (band(v) == 10) {
      EXPECT_EQ(nearest.upper(v), -1);
    }
    EXPECT_TRUE(nearest.lower(v) >= 0 || nearest.upper(v) >= 0);
  }
}
