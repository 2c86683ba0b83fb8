#include "firmware/deform/reduced_space.hpp"

#include <gtest/gtest.h>

#include <random>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/deform/blend.hpp"
#include "firmware/geometry/laplacian.hpp"
#include "tests/geometry/test_meshes.hpp"

using namespace mimic::deform;

namespace {

mimic::geometry::TriMesh shape() {
  return mimic::test::standing_torus(64, 16);
}

ReducedSpace build_reduced_space(const mimic::geometry::TriMesh& m, const ReducedSpaceOptions& o) {
  const auto M = mimic::geometry::mass_matrix(m);
  return reduced_space_from_fields(
      m, M, eigenfields(mimic::geometry::cotangent_matrix(m), M, o.fields), o);
}

std::vector<float> rest_of(const mimic::geometry::TriMesh& m) {
  std::vector<float> r(mimic::to_size(m.V.size()));
  for (int v = 0; v < m.vertex_count(); ++v)
    for (int c = 0; c < 3; ++c) r[mimic::to_size(3 * v + c)] = static_cast<float>(m.V(v, c));
  return r;
}

BlendSkin skin_of(const ReducedSpace& s, const std::vector<float>& rest) {
  return {static_cast<int>(s.skin_index.rows()),
          s.slots(),
          s.transform_count(),
          rest,
          {s.skin_index.data(), static_cast<std::size_t>(s.skin_index.size())},
          {s.skin_weight.data(), static_cast<std::size_t>(s.skin_weight.size())}};
}

}  // namespace

TEST(ReducedSpace, SkinRowsSumToOneAndIndexValidControls) {
  const auto m = shape();
  const ReducedSpace s = build_reduced_space(m, {});
  ASSERT_EQ(s.slots(), 16);
  EXPECT_NEAR(s.field_weights.sum(), 1.0, 1e-12);
  for (int v = 0; v < m.vertex_count(); ++v) {
    EXPECT_NEAR(s.skin_weight.row(v).cast<double>().sum(), 1.0, 1e-6) << v;
    EXPECT_GE(s.skin_weight.row(v).minCoeff(), 0.0f);
    EXPECT_LT(s.skin_index.row(v).cast<int>().maxCoeff(), s.transform_count());
    // Slots 2i and 2i+1 belong to field i.
    for (int k = 0; k < 16; ++k) EXPECT_EQ(s.controls[s.skin_index(v, k)].field, k / 2);
  }
  // Crossed-triangle lists point at controls of isolines that do cross them.
  ASSERT_EQ(s.crossed_offsets.size(), static_cast<std::size_t>(s.crossed_count()) + 1);
  for (int c = 0; c < s.crossed_count(); ++c)
    for (const std::int32_t control : mimic::csr_row(s.crossed_offsets, s.crossed_controls, c)) {
      const Control& ctl = s.controls[mimic::to_size(control)];
      const double iso = s.isovalues(ctl.field, ctl.isovalue);
      double lo = 1e300, hi = -1e300;
      for (int j = 0; j < 3; ++j) {
        lo = std::min(lo, s.E(m.F(s.crossed(c), j), ctl.field));
        hi = std::max(hi, s.E(m.F(s.crossed(c), j), ctl.field));
      }
      EXPECT_TRUE(lo < iso && iso <= hi);
    }
}

TEST(ReducedSpace, PerLoopHasMoreControlsThanPerIsovalue) {
  const auto m = shape();
  ReducedSpaceOptions o;
  o.controls = ControlMode::per_isovalue;
  const ReducedSpace a = build_reduced_space(m, o);
  EXPECT_EQ(a.transform_count(), 80);
  const ReducedSpace b = build_reduced_space(m, {});
  EXPECT_GT(b.transform_count(), 80);
  int loops_of_two = 0;
  for (const Control& c : b.controls) loops_of_two += c.loop > 0;
  EXPECT_GT(loops_of_two, 0);
}

TEST(ReducedSpace, IdentityTransformsReproduceTheRestPose) {
  const auto m = shape();
  const double diag = mimic::geometry::bbox_diagonal(m.V);
  for (const auto mode : {ControlMode::per_loop, ControlMode::per_isovalue}) {
    ReducedSpaceOptions o;
    o.controls = mode;
    const ReducedSpace s = build_reduced_space(m, o);
    const std::vector<float> rest = rest_of(m);
    const std::vector<float> T = identity_transforms(s.transform_count());
    std::vector<float> out(rest.size());
    blend_vertices(skin_of(s, rest), T, out);
    double worst = 0;
    for (int v = 0; v < m.vertex_count(); ++v)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(double(out[mimic::to_size(3 * v + c)]) - m.V(v, c)));
    EXPECT_LT(worst, 1e-6 * diag);
    // The same through the sparse W: X_c = W R_c.
    const auto W = blend_matrix(m, s);
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd Rc(4 * s.transform_count());
      for (int t = 0; t < s.transform_count(); ++t)
        for (int a = 0; a < 4; ++a) Rc(4 * t + a) = T[mimic::to_size(12 * t + 4 * c + a)];
      EXPECT_LT((W * Rc - m.V.col(c)).cwiseAbs().maxCoeff(), 1e-6 * diag);
    }
  }
}

TEST(ReducedSpace, BlendMatchesTheSparseMatrixForRandomTransforms) {
  const auto m = shape();
  const ReducedSpace s = build_reduced_space(m, {});
  const std::vector<float> rest = rest_of(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> d(-1.0f, 1.0f);
  std::vector<float> T(12 * mimic::to_size(s.transform_count()));
  for (float& x : T) x = d(rng);
  std::vector<float> out(rest.size());
  blend_vertices(skin_of(s, rest), T, out);
  const auto W = blend_matrix(m, s);
  for (int c = 0; c < 3; ++c) {
    Eigen::VectorXd Rc(4 * s.transform_count());
    for (int t = 0; t < s.transform_count(); ++t)
      for (int a = 0; a < 4; ++a) Rc(4 * t + a) = T[mimic::to_size(12 * t + 4 * c + a)];
    const Eigen::VectorXd x = W * Rc;
    for (int v = 0; v < m.vertex_count(); ++v)
      EXPECT_NEAR(out[mimic::to_size(3 * v + c)], x(v), 2e-5) << v;
  }
  // A common affine transform of every control moves the mesh by that transform (rows sum to 1).
  for (int t = 0; t < s.transform_count(); ++t) {
    const float A[12] = {0, -1, 0, 0.5f, 1, 0, 0, -2, 0, 0, 2, 1};
    std::copy(A, A + 12, T.begin() + 12 * t);
  }
  blend_vertices(skin_of(s, rest), T, out);
  for (int v = 0; v < m.vertex_count(); ++v) {
    const std::size_t at = mimic::to_size(3 * v);
    EXPECT_NEAR(out[at + 0], -m.V(v, 1) + 0.5, 1e-5);
    EXPECT_NEAR(out[at + 1], m.V(v, 0) - 2.0, 1e-5);
    EXPECT_NEAR(out[at + 2], 2.0 * m.V(v, 2) + 1.0, 1e-5);
  }
}

TEST(ReducedSpace, BlendRefusesMismatchedArrays) {
  const auto m = shape();
  const ReducedSpace s = build_reduced_space(m, {});
  const std::vector<float> rest = rest_of(m);
  std::vector<float> out(rest.size());
  std::vector<float> T = identity_transforms(s.transform_count() - 1);
  EXPECT_THROW(blend_vertices(skin_of(s, rest), T, out), mimic::Error);
  T = identity_transforms(s.transform_count());
  out.pop_back();
  EXPECT_THROW(blend_vertices(skin_of(s, rest), T, out), mimic::Error);
}
