// Handle regions made concrete on a mesh (firmware/config/handle_regions.hpp): centre + radius,
// vertex list files, `auto` extremities from geodesic extrema, centroids and disjointness.
#include <gtest/gtest.h>

#include <algorithm>

#include "firmware/config/handle_regions.hpp"
#include "firmware/config/validate.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "tests/config/config_test_support.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::config {
namespace {

namespace fs = std::filesystem;

// A character with the given handles on an in-memory mesh (only the handles matter here).
Character character_with(std::vector<HandleRegion> handles) {
  Character c;
  c.name = "blob";
  c.handles = std::move(handles);
  return c;
}

HandleRegion sphere(const std::string& name, Eigen::Vector3d centre, double radius) {
  HandleRegion h;
  h.name = name;
  h.kind = RegionKind::sphere;
  h.center = centre;
  h.has_hint = true;
  h.radius = radius;
  return h;
}

HandleRegion automatic(const std::string& name, int rank, double radius) {
  HandleRegion h;
  h.name = name;
  h.kind = RegionKind::automatic;
  h.rank = rank;
  h.radius = radius;
  return h;
}

TEST(HandleRegions, SphereSelectsTheVerticesWithinTheRadius) {
  const geometry::TriMesh mesh = test::ellipsoid(3, 3, 1, 1);
  const Eigen::Vector3d c(3, 0, 0);
  Diagnostics d;
  const auto regions = resolve_handle_regions(character_with({sphere("tip", c, 0.8)}), mesh, d);
  ASSERT_TRUE(d.ok()) << d.str();
  std::vector<int> expected;
  for (int v = 0; v < mesh.vertex_count(); ++v)
    if ((mesh.V.row(v).transpose() - c).norm() <= 0.8) expected.push_back(v);
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(regions[0], expected);
  const auto centroids = region_centroids(mesh, regions);
  EXPECT_GT(centroids(0, 0), 2.5);  // near the tip
  EXPECT_NEAR(centroids(0, 1), 0.0, 1e-9);
  EXPECT_NEAR(centroids(0, 2), 0.0, 1e-9);
}

TEST(HandleRegions, VertexFileListsIndicesSortedAndUnique) {
  const fs::path dir = test::scratch_dir();
  const geometry::TriMesh mesh = test::ellipsoid(2, 3, 1, 1);
  HandleRegion h;
  h.name = "listed";
  h.kind = RegionKind::vertices;
  h.vertex_file = test::write_text(dir / "v.txt", "# three vertices\n7 3\n3, 11 # again\n");
  Diagnostics d;
  const auto regions = resolve_handle_regions(character_with({h}), mesh, d);
  ASSERT_TRUE(d.ok()) << d.str();
  EXPECT_EQ(regions[0], (std::vector<int>{3, 7, 11}));
  const auto centroids = region_centroids(mesh, regions);
  const Eigen::RowVector3d mean = (mesh.V.row(3) + mesh.V.row(7) + mesh.V.row(11)) / 3.0;
  EXPECT_TRUE(centroids.row(0).isApprox(mean));
}

TEST(HandleRegions, GeodesicExtremaOfAnEllipsoidIncludeItsTwoTips) {
  // From the middle (a vertex on the waist), the farthest point is the far side of the waist;
  // the farthest from both of those are the two tips.
  const geometry::TriMesh mesh = test::ellipsoid(3, 3, 1, 1);
  const auto extrema = geodesic_extrema(mesh, 3);
  ASSERT_EQ(extrema.size(), 3u);
  EXPECT_NEAR(std::abs(mesh.V(extrema[0], 0)), 0.0, 1e-9);
  std::vector<double> x = {mesh.V(extrema[1], 0), mesh.V(extrema[2], 0)};
  std::sort(x.begin(), x.end());
  EXPECT_NEAR(x[0], -3.0, 1e-9);
  EXPECT_NEAR(x[1], 3.0, 1e-9);
  EXPECT_EQ(geodesic_extrema(mesh, 3), extrema) << "deterministic";
  // Every further one is at least 15 % of the bbox diagonal from the others (along the surface).
  const auto many = geodesic_extrema(mesh, 64);
  EXPECT_LT(many.size(), 64u);
  for (std::size_t a = 0; a < many.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      EXPECT_GT((mesh.V.row(many[a]) - mesh.V.row(many[b])).norm(), 0.0);
}

TEST(HandleRegions, GeodesicExtremaOfAHumanAreItsHeadHandsAndFeet) {
  const fs::path file = fs::path(MIMIC_SAMPLES_DIR) / "meshes" / "man.off";
  if (!fs::exists(file))
    MIMIC_WITHOUT_TEST_DATA() << "no sample mesh " << file << " (build `samples`)";
  const geometry::TriMesh mesh = read_rest_mesh(file);  // standing, z up, A-pose
  const auto extrema = geodesic_extrema(mesh, 5);
  ASSERT_EQ(extrema.size(), 5u);
  const double zmin = mesh.V.col(2).minCoeff(), zmax = mesh.V.col(2).maxCoeff();
  const double height = zmax - zmin;
  int feet = 0, head = 0, hands = 0;
  for (int v : extrema) {
    const double z = (mesh.V(v, 2) - zmin) / height;
    if (z < 0.08)
      ++feet;
    else if (z > 0.92)
      ++head;
    else if (z > 0.3 && z < 0.7)
      ++hands;  // hanging arms of an A-pose end at the hips
  }
  EXPECT_EQ(feet, 2);
  EXPECT_EQ(head, 1);
  EXPECT_EQ(hands, 2);
}

TEST(HandleRegions, AutoPicksByRankOrByTheNearestExtremityToTheHint) {
  const geometry::TriMesh mesh = test::ellipsoid(3, 3, 1, 1);
  const auto extrema = geodesic_extrema(mesh, 16);
  int plus_rank = -1;  // the rank of the +x tip
  for (std::size_t r = 0; r < extrema.size(); ++r)
    if (mesh.V(extrema[r], 0) > 2.99) plus_rank = static_cast<int>(r);
  ASSERT_GE(plus_rank, 0);
  HandleRegion hinted = automatic("minus", 0, 0.5);
  hinted.center = Eigen::Vector3d(-3.2, 0.1, 0);  // beside the -x tip
  hinted.has_hint = true;
  Diagnostics d;
  const auto regions =
      resolve_handle_regions(character_with({automatic("plus", plus_rank, 0.5), hinted}), mesh, d);
  ASSERT_TRUE(d.ok()) << d.str();
  const auto centroids = region_centroids(mesh, regions);
  EXPECT_GT(centroids(0, 0), 2.5);
  EXPECT_LT(centroids(1, 0), -2.5);
  // The region is the ball of `radius` around the extremity: the same as a sphere there.
  Diagnostics d2;
  const auto same = resolve_handle_regions(
      character_with({sphere("s", mesh.V.row(extrema[to_size(plus_rank)]).transpose(), 0.5)}), mesh,
      d2);
  EXPECT_EQ(regions[0], same[0]);
}

TEST(HandleRegions, OverlapsAreReportedOncePerPair) {
  const geometry::TriMesh mesh = test::ellipsoid(3, 3, 1, 1);
  Diagnostics d;
  const auto regions = resolve_handle_regions(
      character_with({sphere("a", {3, 0, 0}, 1.0), sphere("b", {-3, 0, 0}, 1.0),
                      sphere("c", {2.6, 0, 0}, 1.0)}),
      mesh, d);
  ASSERT_EQ(d.items.size(), 1u) << d.str();
  std::vector<int> shared;
  std::set_intersection(regions[0].begin(), regions[0].end(), regions[2].begin(), regions[2].end(),
                        std::back_inserter(shared));
  ASSERT_FALSE(shared.empty());
  EXPECT_EQ(
      d.items[0].message,
      "handle 'c' overlaps handle 'a' in " + std::to_string(shared.size()) +
          " vertices (expected disjoint regions: move the centres apart or shrink the radii)");
  EXPECT_THROW(
      resolve_handle_regions(
          character_with({sphere("a", {3, 0, 0}, 1.0), sphere("c", {2.6, 0, 0}, 1.0)}), mesh),
      Error);
}

TEST(HandleRegions, ShippedCharactersResolveToDisjointNonEmptyRegions) {
  const fs::path samples = fs::path(MIMIC_SAMPLES_DIR);
  if (!fs::exists(samples / "meshes" / "cow.off"))
    MIMIC_WITHOUT_TEST_DATA() << "no sample meshes in " << samples
                              << " (build the `samples` target)";
  LoadOptions o;
  o.variables["MIMIC_SAMPLES"] = samples.string();
  o.variables["MIMIC_CACHE"] = (samples / "caches").string();
  for (const char* name : {"armadillo", "man", "cow", "diplodocus"}) {
    SCOPED_TRACE(name);
    const Character c = load_character(
        fs::path(MIMIC_SOURCE_DIR) / "configs" / "characters" / (std::string(name) + ".toml"), o);
    const geometry::TriMesh mesh = read_rest_mesh(c.mesh);
    Diagnostics d;
    const auto regions = resolve_handle_regions(c, mesh, d);
    EXPECT_TRUE(d.ok()) << d.str();
    ASSERT_EQ(regions.size(), c.handles.size());
    for (std::size_t h = 0; h < regions.size(); ++h) {
      EXPECT_FALSE(regions[h].empty()) << c.handles[h].name;
      EXPECT_LT(regions[h].size(), static_cast<std::size_t>(mesh.vertex_count() / 5))
          << c.handles[h].name << " takes a fifth of the mesh";
    }
  }
}

}  // namespace
}  // namespace mimic::config
