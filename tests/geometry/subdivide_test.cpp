#include "firmware/geometry/subdivide.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/geometry/adjacency.hpp"
#include "firmware/geometry/laplacian.hpp"
#include "firmware/geometry/mesh_check.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "tests/geometry/test_meshes.hpp"

using mimic::geometry::TriMesh;

TEST(LoopSubdivide, CountsFollowVPlusEAndFourF) {
  const TriMesh m = mimic::test::standing_torus(20, 10);
  const TriMesh s = mimic::geometry::loop_subdivide(m);
  const int edges = 3 * m.face_count() / 2;
  EXPECT_EQ(s.vertex_count(), m.vertex_count() + edges);
  EXPECT_EQ(s.face_count(), 4 * m.face_count());
  EXPECT_NO_THROW(mimic::geometry::check_mesh(s, "subdivided"));
}

TEST(LoopSubdivide, SmoothsTowardsTheLimitAndKeepsOrientation) {
  const TriMesh m = mimic::test::icosphere(1);
  const TriMesh s = mimic::geometry::loop_subdivide(m);
  // Loop shrinks a convex polyhedron: every new vertex lies inside the unit sphere, near it.
  const Eigen::VectorXd r = s.V.rowwise().norm();
  EXPECT_LT(r.maxCoeff(), 1.0);
  EXPECT_GT(r.minCoeff(), 0.85);
  // Outward orientation kept: the signed volume stays positive.
  double volume = 0;
  for (int f = 0; f < s.face_count(); ++f)
    volume +=
        Eigen::Vector3d(s.V.row(s.F(f, 0)))
            .dot(Eigen::Vector3d(s.V.row(s.F(f, 1))).cross(Eigen::Vector3d(s.V.row(s.F(f, 2))))) /
        6.0;
  EXPECT_GT(volume, 3.0);
  EXPECT_LT(volume, 4.0 * 3.14159265 / 3.0);
}

TEST(LoopSubdivide, FlatPatchStaysFlat) {
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  const TriMesh s = mimic::geometry::loop_subdivide(m);
  EXPECT_EQ(s.vertex_count(), 9);
  EXPECT_NEAR(s.V.col(2).cwiseAbs().maxCoeff(), 0.0, 1e-15);
  // Boundary edge points are midpoints.
  EXPECT_NEAR(s.V.col(0).maxCoeff(), 1.0, 1e-15);
}

TEST(OffFile, RoundTripIsExactAndErrorsNameTheLine) {
  const TriMesh m = mimic::test::standing_torus(12, 6);
  const auto dir = std::filesystem::path(::testing::TempDir());
  const auto path = dir / "torus.off";
  mimic::geometry::write_off(path, m);
  const TriMesh back = mimic::geometry::read_off(path);
  EXPECT_EQ(back.F, m.F);
  EXPECT_EQ((back.V - m.V).norm(), 0.0);

  const auto bad = dir / "bad.off";
  mimic::write_file_atomic(bad, std::string_view("OFF\n3 1 0\n0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n"));
  try {
    mimic::geometry::read_off(bad);
    FAIL() << "expected an error";
  } catch (const mimic::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.off:4: 'x' is not a vertex coordinate"),
              std::string::npos)
        << e.what();
  }
  mimic::write_file_atomic(bad, std::string_view("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"));
  EXPECT_THROW(mimic::geometry::read_off(bad), mimic::Error);
  mimic::write_file_atomic(bad, std::string_view("OFF\n999999999 1 0\n"));
  EXPECT_THROW(mimic::geometry::read_off(bad), mimic::Error);
  mimic::write_file_atomic(bad, std::string_view("OFF\n3 1 0\n0 0 0\n1 0 1e999\n0 1 0\n3 0 1 2\n"));
  EXPECT_THROW(mimic::geometry::read_off(bad), mimic::Error) << "out of range";

  // Writers that print a '+' sign or exponents are read; nothing else may follow a number.
  const auto signs = dir / "signs.off";
  mimic::write_file_atomic(
      signs, std::string_view("OFF\n3 1 0\n+0 -0.5 1e-3\n+1.5E+1 0 0\n0 1 0\n3 0 1 2\n"));
  const TriMesh s = mimic::geometry::read_off(signs);
  EXPECT_EQ(s.V(0, 0), 0.0);
  EXPECT_EQ(s.V(0, 1), -0.5);
  EXPECT_EQ(s.V(0, 2), 1e-3);
  EXPECT_EQ(s.V(1, 0), 15.0);
  mimic::write_file_atomic(bad, std::string_view("OFF\n3 1 0\n0 0 0\n1 0 1.0f\n0 1 0\n3 0 1 2\n"));
  EXPECT_THROW(mimic::geometry::read_off(bad), mimic::Error);
  mimic::write_file_atomic(bad, std::string_view("OFF\n3 1 0\n0 0 0\n1 0 ++1\n0 1 0\n3 0 1 2\n"));
  EXPECT_THROW(mimic::geometry::read_off(bad), mimic::Error);
}
