#include "firmware/geometry/mesh_check.hpp"

#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/geometry/adjacency.hpp"
#include "firmware/geometry/mesh_clean.hpp"
#include "tests/geometry/test_meshes.hpp"

using mimic::Error;
using mimic::geometry::check_mesh;
using mimic::geometry::TriMesh;
using ::testing::HasSubstr;

namespace {

std::string message_of(const TriMesh& m) {
  try {
    check_mesh(m, "shape.obj");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TriMesh two_tetrahedra() {
  TriMesh a = mimic::test::tetrahedron();
  TriMesh m;
  m.V.resize(8, 3);
  m.V << a.V, (a.V.array() + 5.0).matrix();
  m.F.resize(8, 3);
  m.F << a.F, (a.F.array() + 4).matrix();
  return m;
}

}  // namespace

TEST(MeshCheck, AcceptsClosedManifoldMeshes) {
  EXPECT_NO_THROW(check_mesh(mimic::test::icosphere(2), "sphere"));
  EXPECT_NO_THROW(check_mesh(mimic::test::standing_torus(24, 12), "torus"));
}

TEST(MeshCheck, RefusesNonManifoldEdgeNamingIt) {
  TriMesh m = mimic::test::tetrahedron();
  m.V.conservativeResize(5, 3);
  m.V.row(4) << 3, 3, 3;
  m.F.conservativeResize(5, 3);
  m.F.row(4) << 0, 1, 4;  // a third face on edge (0, 1)
  EXPECT_THAT(message_of(m), HasSubstr("shape.obj: non-manifold edge (0, 1) is shared by 3 faces"));
}

TEST(MeshCheck, RefusesSeveralComponentsGivingSizes) {
  EXPECT_THAT(message_of(two_tetrahedra()), HasSubstr("2 connected components (largest: 4, 4"));
  mimic::geometry::MeshCheckOptions allow;
  allow.allow_several_components = true;
  EXPECT_NO_THROW(check_mesh(two_tetrahedra(), "x", allow));
}

TEST(MeshCheck, RefusesZeroAreaFaceNamingIt) {
  TriMesh m = mimic::test::icosphere(1);
  // Move vertex 0 of face 3 onto the midpoint of its other two vertices: collinear.
  const int a = m.F(3, 0), b = m.F(3, 1), c = m.F(3, 2);
  m.V.row(a) = 0.5 * (m.V.row(b) + m.V.row(c));
  EXPECT_THAT(message_of(m), HasSubstr("has zero area"));
}

TEST(MeshCheck, RefusesBadIndicesRepeatsAndUnusedVertices) {
  TriMesh m = mimic::test::tetrahedron();
  m.F(2, 1) = 9;
  EXPECT_THAT(message_of(m), HasSubstr("face 2 uses vertex 9, expected 0..3"));
  m = mimic::test::tetrahedron();
  m.F(1, 1) = m.F(1, 0);
  EXPECT_THAT(message_of(m), HasSubstr("face 1 repeats a vertex"));
  m = mimic::test::icosphere(1);
  m.V.conservativeResize(m.V.rows() + 1, 3);
  m.V.row(m.V.rows() - 1) << 0, 0, 0;
  EXPECT_THAT(message_of(m), HasSubstr("is used by no face"));
}

TEST(MeshClean, WeldsSplitVerticesAndDropsCollapsedFacesAndUnused) {
  // The tetrahedron with every face using its own three copies of the corners (as importers do at
  // normal seams), plus a face that collapses once welded and a stray vertex.
  const TriMesh t = mimic::test::tetrahedron();
  TriMesh m;
  m.V.resize(14, 3);
  m.F.resize(5, 3);
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 3; ++k) {
      m.V.row(3 * f + k) = t.V.row(t.F(f, k));
      m.F(f, k) = 3 * f + k;
    }
  m.V.row(12) = t.V.row(0);
  m.V.row(13) << 7, 7, 7;
  m.F.row(4) << 0, 12, 1;  // 0 and 12 weld: collapses
  const auto report = mimic::geometry::clean_mesh(m);
  EXPECT_EQ(m.vertex_count(), 4);
  EXPECT_EQ(m.face_count(), 4);
  EXPECT_EQ(report.welded, 9);
  EXPECT_EQ(report.degenerate_faces, 1);
  EXPECT_NO_THROW(check_mesh(m, "welded"));
  EXPECT_NEAR((m.V - t.V).norm(), 0.0, 0.0);  // first occurrences keep the original order
}

TEST(MeshClean, KeepsApartVerticesThatOnlyTouch) {
  // Two fans of two faces, around edges (C, A) and (C, B), with A and B at one position (the
  // diplodocus sample touches itself like this): welding A and B would give edge (C, A) four
  // faces, so they stay apart.
  TriMesh m;
  m.V.resize(7, 3);
  m.V << 0, 0, 0,                      // C
      1, 0, 0,                         // A
      0.5, 1, 0, 0.5, -1, 0, 1, 0, 0,  // B, where A is
      0.5, 0, 1, 0.5, 0, -1;
  m.F.resize(4, 3);
  m.F << 0, 1, 2, 1, 0, 3, 0, 4, 5, 4, 0, 6;
  const TriMesh before = m;
  const auto report = mimic::geometry::clean_mesh(m);
  EXPECT_EQ(report.welded, 0);
  EXPECT_EQ(m.F, before.F);
  EXPECT_EQ(m.V, before.V);
  EXPECT_NO_THROW(check_mesh(m, "touching"));
}

TEST(MeshClean, NonFinitePositionsAreNotWeldedAndCheckRefusesThem) {
  // The weld sorts positions by their bits: NaNs keep that a total order (two bit-identical NaNs
  // may weld), and check_mesh names the problem.
  TriMesh m = mimic::test::icosphere(1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.V.row(3) << nan, 0, 0;
  m.V.row(7) << nan, 0, 0;
  const int before = m.vertex_count();
  const auto report = mimic::geometry::clean_mesh(m);
  EXPECT_EQ(m.vertex_count(), before - report.welded);
  EXPECT_THAT(message_of(m), HasSubstr("not finite"));
}

TEST(Adjacency, FaceNeighboursAreMutualAndComponentsCounted) {
  const TriMesh m = mimic::test::icosphere(2);
  const auto FF = mimic::geometry::face_adjacency(m);
  for (int f = 0; f < m.face_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int g = FF(f, k);
      ASSERT_GE(g, 0);
      EXPECT_TRUE(FF(g, 0) == f || FF(g, 1) == f || FF(g, 2) == f);
    }
  const auto adj = mimic::geometry::vertex_adjacency(m);
  EXPECT_EQ(adj.neighbors.size(),
            3 * mimic::to_size(m.face_count()));  // closed: #E = 3#F/2, two directions
  EXPECT_EQ(mimic::geometry::connected_components(two_tetrahedra()), 2);
}
