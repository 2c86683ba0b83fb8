#include "firmware/geometry/import.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "tests/support/test_data.hpp"

using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(::testing::TempDir()) / name;
  mimic::write_file_atomic(p, std::string_view(text));
  return p;
}

std::string import_error(const fs::path& p) {
  try {
    mimic::geometry::import_mesh(p);
  } catch (const mimic::Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A tetrahedron whose faces each use their own vertex copies (an OBJ with per-face normals).
const char* kSplitTetraObj =
    "v 1 1 1\nv 1 -1 -1\nv -1 1 -1\n"
    "v 1 1 1\nv -1 -1 1\nv 1 -1 -1\n"
    "v 1 1 1\nv -1 1 -1\nv -1 -1 1\n"
    "v 1 -1 -1\nv -1 -1 1\nv -1 1 -1\n"
    "f 1 2 3\nf 4 5 6\nf 7 8 9\nf 10 11 12\n";

const char* kTetraOff =
    "OFF\n4 4 0\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n";

}  // namespace

TEST(Import, WeldsTheVerticesAssimpSplits) {
  const auto r = mimic::geometry::import_mesh(write("split.obj", kSplitTetraObj));
  EXPECT_EQ(r.mesh.vertex_count(), 4);
  EXPECT_EQ(r.mesh.face_count(), 4);
  EXPECT_EQ(r.clean.welded, 8);
}

TEST(Import, ReadsOffPlyAndStl) {
  EXPECT_EQ(mimic::geometry::import_mesh(write("tetra.off", kTetraOff)).mesh.vertex_count(), 4);
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n";
  EXPECT_EQ(mimic::geometry::import_mesh(write("tetra.ply", ply)).mesh.vertex_count(), 4);
  std::string stl = "solid t\n";
  const double V[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  const int F[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  for (const auto& f : F) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (int k : f)
      stl += "vertex " + std::to_string(V[k][0]) + " " + std::to_string(V[k][1]) + " " +
             std::to_string(V[k][2]) + "\n";
    stl += "endloop\nendfacet\n";
  }
  stl += "endsolid t\n";
  const auto r = mimic::geometry::import_mesh(write("tetra.stl", stl));
  EXPECT_EQ(r.mesh.vertex_count(), 4);  // STL stores three corners per facet: all welded
  EXPECT_EQ(r.mesh.face_count(), 4);
}

TEST(Import, ReadsGlbAndFbxBoxes) {
  const fs::path glb = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
  const fs::path gltf = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf";
  const fs::path fbx = "/usr/share/assimp/models/FBX/box.fbx";
  if (!fs::exists(glb) || !fs::exists(fbx) || !fs::exists(gltf))
    MIMIC_WITHOUT_TEST_DATA() << "assimp-testmodels not installed";
  for (const auto& p : {glb, gltf, fbx}) {
    const auto r = mimic::geometry::import_mesh(p);
    EXPECT_EQ(r.mesh.vertex_count(), 8) << p;  // 24 split corners of a cube, welded
    EXPECT_EQ(r.mesh.face_count(), 12) << p;
  }
}

TEST(Import, RefusesNonManifoldMeshNamingFileAndEdge) {
  const auto p = write("fin.obj", std::string(kSplitTetraObj) + "v 3 3 3\nf 1 2 13\n");
  EXPECT_THAT(import_error(p), HasSubstr("fin.obj: non-manifold edge"));
}

TEST(Import, RefusesSeveralComponents) {
  const auto p = write("two.obj", std::string(kSplitTetraObj) +
                                      "v 11 11 11\nv 11 9 9\nv 9 11 9\nv 9 9 11\n"
                                      "f 13 14 15\nf 13 16 14\nf 13 15 16\nf 14 16 15\n");
  EXPECT_THAT(import_error(p), HasSubstr("two.obj: the mesh has 2 connected components"));
}

TEST(Import, RefusesZeroAreaFaces) {
  // A square pyramid whose apex lies in the base plane on an edge midpoint: two collinear faces.
  const auto p = write("flat.off",
                       "OFF\n5 6 0\n0 0 0\n2 0 0\n2 2 0\n0 2 0\n1 0 0\n"
                       "3 0 1 2\n3 0 2 3\n3 0 4 1\n3 1 4 2\n3 2 4 3\n3 3 4 0\n");
  EXPECT_THAT(import_error(p), HasSubstr("flat.off: face"));
  EXPECT_THAT(import_error(p), HasSubstr("zero area"));
}

TEST(Import, RefusesUnreadableFiles) {
  EXPECT_THAT(import_error("/nonexistent/dir/ghost.obj"), HasSubstr("ghost.obj: no such file"));
  const auto garbage = write("garbage.glb", std::string("\x01\x02\x03 this is not a mesh"));
  EXPECT_THAT(import_error(garbage), HasSubstr("garbage.glb: cannot read the mesh"));
  const auto empty = write("empty.obj", "# nothing\n");
  const std::string e = import_error(empty);
  EXPECT_THAT(e, HasSubstr("empty.obj: "));
  EXPECT_THAT(e, ::testing::AnyOf(HasSubstr("no triangles"), HasSubstr("cannot read")));
}

// Found by fuzz_mesh: assimp's PLY loader loops for ever on a header without end_header, so
// the file is refused before assimp reads it (without that, this test hangs until ctest stops it).
TEST(Import, RefusesAPlyHeaderThatNeverEnds) {
  const auto p =
      write("unended.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n3 0 3 2\n");
  EXPECT_THAT(import_error(p), HasSubstr("unended.ply: no PLY end_header"));
  // Nor one whose end_header has another character before or after it on its line (found by
  // fuzz_mesh too); trailing blanks and a CR are fine, as assimp reads them.
  const std::string body = "\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\n";
  EXPECT_THAT(import_error(write("trailing.ply", header + "end_header`" + body)),
              HasSubstr("trailing.ply: no PLY end_header"));
  EXPECT_THAT(import_error(write("inside.ply", header + "send_header" + body)),
              HasSubstr("inside.ply: no PLY end_header"));
  EXPECT_EQ(mimic::geometry::import_mesh(write("blank.ply", header + "end_header \r" + body))
                .mesh.vertex_count(),
            4);
}

TEST(Import, OffFilesKeepTheirIndexingAndReportTheLine) {
  // OFF goes through our indexed reader: no duplicate vertices to weld, file:line diagnostics.
  const auto r = mimic::geometry::import_mesh(write("tetra-indexed.off", kTetraOff));
  EXPECT_EQ(r.mesh.vertex_count(), 4);
  EXPECT_EQ(r.mesh.face_count(), 4);
  EXPECT_EQ(r.clean.welded, 0);
  const auto bad = write("bad-index.off",
                         "OFF\n4 4 0\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n"
                         "3 0 1 2\n3 0 3 1\n3 0 2 9\n3 1 3 2\n");
  EXPECT_THAT(import_error(bad), HasSubstr("bad-index.off:"));
}
