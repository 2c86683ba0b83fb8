// The renderer's CPU-side pieces: slot packing, normals, framing, PNG round trip, comparison.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "firmware/core/index.hpp"
#include "firmware/render/framing.hpp"
#include "firmware/render/image_compare.hpp"
#include "firmware/render/normals.hpp"
#include "firmware/render/png.hpp"
#include "firmware/render/skin_attributes.hpp"

namespace mimic::render {
namespace {

// Vertex v of a flat #V by 3 array.
Eigen::Vector3f point(const std::vector<float>& xyz, int v) {
  const std::size_t at = to_size(3 * v);
  return {xyz[at], xyz[at + 1], xyz[at + 2]};
}

TEST(PackSkin, PacksIndexAndWeightFourToAnAttribute) {
  const std::vector<float> rest(2 * 3, 0.0f);
  const std::vector<std::uint16_t> index = {0, 1, 2, 3, 4, 2, 1, 0, 3, 4};
  const std::vector<float> weight = {0.5f, 0.25f, 0.25f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f};
  deform::BlendSkin skin{2, 5, 5, rest, index, weight};
  const PackedSkin p = pack_skin(skin);
  EXPECT_EQ(p.groups, 2);
  ASSERT_EQ(p.words.size(), 2u * 8);
  EXPECT_EQ(packed_index(p.words[1]), 1);
  EXPECT_NEAR(packed_weight(p.words[1]), 0.25f, 1e-5f);
  EXPECT_EQ(p.words[5], 0u);  // padding
  EXPECT_EQ(packed_index(p.words[8 + 4]), 4);
  EXPECT_NEAR(packed_weight(p.words[8 + 4]), 1.0f, 1e-6f);
}

TEST(PackSkin, RejectsBadWeightsAndIndices) {
  const std::vector<float> rest(3, 0.0f);
  const std::vector<std::uint16_t> index = {0, 7};
  const std::vector<float> weight = {0.5f, 0.5f};
  EXPECT_THROW(pack_skin(deform::BlendSkin{1, 2, 2, rest, index, weight}), Error);
  const std::vector<std::uint16_t> good = {0, 1};
  const std::vector<float> nan = {NAN, 1.0f};
  EXPECT_THROW(pack_skin(deform::BlendSkin{1, 2, 2, rest, good, nan}), Error);
  EXPECT_THROW(pack_skin(deform::BlendSkin{2, 2, 2, rest, good, weight}), Error);  // sizes
}

TEST(Normals, OfATetrahedronPointOutwards) {
  const std::vector<float> p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<std::int32_t> f = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  std::vector<float> n(12);
  vertex_normals(p, f, n);
  const float s = 1.0f / std::sqrt(3.0f);
  EXPECT_NEAR(n[0], -s, 1e-5f);
  EXPECT_NEAR(n[1], -s, 1e-5f);
  EXPECT_NEAR(n[2], -s, 1e-5f);
  for (int v = 0; v < 4; ++v) {
    const Eigen::Vector3f nv = point(n, v);
    EXPECT_NEAR(std::hypot(nv.x(), nv.y(), nv.z()), 1.0f, 1e-5f);
  }
}

TEST(Normals, RingsListTheOtherCornersOfEachFaceInOrder) {
  const std::vector<float> p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<std::int32_t> f = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  const VertexRings rings = vertex_rings(4, f);
  ASSERT_EQ(rings.first_count.size(), 8u);
  ASSERT_EQ(rings.corners.size(), 24u);
  // The normal from the rings is the normal vertex_normals gives.
  std::vector<float> n(12);
  vertex_normals(p, f, n);
  for (int v = 0; v < 4; ++v) {
    const int first = rings.first_count[to_size(2 * v)],
              count = rings.first_count[to_size(2 * v + 1)];
    EXPECT_EQ(count, 3);
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    const Eigen::Vector3f pv = point(p, v);
    for (int i = 0; i < count; ++i) {
      const std::size_t e = to_size(first + i);
      const int b = rings.corners[2 * e], c = rings.corners[2 * e + 1];
      EXPECT_NE(b, v);
      EXPECT_NE(c, v);
      sum += (point(p, b) - pv).cross(point(p, c) - pv);
    }
    sum.normalize();
    const Eigen::Vector3f nv = point(n, v);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], nv[c], 1e-5f) << v;
  }
}

TEST(Framing, UprightOnTheFloorAndCentred) {
  // A box 2 wide, 4 tall along model z, from z = 1 to 5.
  std::vector<float> rest;
  for (int i = 0; i < 8; ++i)
    rest.insert(rest.end(),
                {(i & 1) ? 1.0f : -1.0f, (i & 2) ? 0.5f : -0.5f, (i & 4) ? 5.0f : 1.0f});
  const Eigen::Matrix3f o = orientation_from(Eigen::Vector3f::UnitZ(), -Eigen::Vector3f::UnitY());
  const Framing f = frame_character(rest, o, 16.0f / 9.0f);
  EXPECT_NEAR(f.extent.y(), 4.0f, 1e-5f);
  for (std::size_t i = 0; i < rest.size(); i += 3) {
    const Eigen::Vector4f w = f.model * Eigen::Vector4f(rest[i], rest[i + 1], rest[i + 2], 1.0f);
    EXPECT_GE(w.y(), -1e-5f);
    const Eigen::Vector4f clip = f.projection * f.view * w;
    EXPECT_LE(std::abs(clip.x() / clip.w()), 1.0f);
    EXPECT_LE(std::abs(clip.y() / clip.w()), 1.0f);
  }
  EXPECT_THROW(orientation_from(Eigen::Vector3f::UnitZ(), Eigen::Vector3f::UnitZ()), Error);
  EXPECT_THROW(frame_character(rest, o, 0.0f), Error);
}

TEST(Png, RoundTripAndErrors) {
  Image image{5, 3, {}};
  for (int i = 0; i < 5 * 3 * 3; ++i) image.rgb.push_back(static_cast<std::uint8_t>(i * 7));
  const auto dir = std::filesystem::path(MIMIC_BINARY_DIR) / "render-output";
  std::filesystem::create_directories(dir);
  write_png(dir / "roundtrip.png", image);
  const Image back = read_png(dir / "roundtrip.png");
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_THROW(read_png(dir / "missing.png"), Error);
  write_png(dir / "truncated.png", image);
  std::filesystem::resize_file(dir / "truncated.png", 40);
  EXPECT_THROW(read_png(dir / "truncated.png"), Error);
  EXPECT_THROW(write_png(dir / "no-such-dir" / "x.png", image), Error);
}

TEST(CompareImages, CountsDifferencesAndSimilarity) {
  Image a{16, 16, std::vector<std::uint8_t>(16 * 16 * 3, 100)};
  Image b = a;
  EXPECT_EQ(compare_images(a, b).max_channel, 0);
  EXPECT_DOUBLE_EQ(compare_images(a, b).ssim, 1.0);
  for (int i = 0; i < 16 * 3; ++i) b.rgb[static_cast<std::size_t>(i)] = 200;  // one row
  const ImageDifference d = compare_images(a, b);
  EXPECT_EQ(d.max_channel, 100);
  EXPECT_NEAR(d.fraction_over, 1.0 / 16, 1e-9);
  EXPECT_LT(d.ssim, 0.99);
  EXPECT_FALSE(within(d, ImageTolerance{}));
  EXPECT_THROW(compare_images(a, Image{8, 8, std::vector<std::uint8_t>(8 * 8 * 3)}), Error);
}

}  // namespace
}  // namespace mimic::render
