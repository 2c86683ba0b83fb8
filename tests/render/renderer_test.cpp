// The renderer on the EGL surfaceless platform (Mesa llvmpipe here): golden images of the rest
// pose and a bent pose of two characters (plus a generated figure that needs no sample data),
// the GPU blend against the CPU reconstruction, and the framing at several aspects.
#include <ostream>

#include <gtest/gtest.h>

#include "firmware/render/framing.hpp"
#include "firmware/render/renderer.hpp"
#include "platform/display/offscreen_surface.hpp"
#include "tests/render/render_support.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::render {
namespace {

struct Sample {
  const char* name;
  Eigen::Vector3f up;
  Eigen::Vector3f front;
  Eigen::Vector3f colour;
};

// The CGAL armadillo stands along +y facing -z; the man along +z facing -y.
const Sample kArmadillo{
    "armadillo", Eigen::Vector3f::UnitY(), -Eigen::Vector3f::UnitZ(), {0.62f, 0.30f, 0.17f}};
const Sample kMan{
    "man", Eigen::Vector3f::UnitZ(), -Eigen::Vector3f::UnitY(), {0.25f, 0.42f, 0.58f}};

// For gtest's messages: the sample's name, not its bytes.
void PrintTo(const Sample& s, std::ostream* os) {
  *os << s.name;
}

Look look_of(const Sample& s) {
  Look look;
  look.orientation = orientation_from(s.up, s.front);
  look.colour = s.colour;
  return look;
}

Image draw(const testing::SkinnedMesh& mesh, const Look& look, std::span<const float> transforms,
           BlendPath path = BlendPath::gpu, int width = 320, int height = 240) {
  display::OffscreenSurface surface(width, height);
  Renderer renderer(surface, RendererOptions{path, 4});
  renderer.set_character(mesh.character(), look);
  EXPECT_TRUE(renderer.render(transforms));
  return read_pixels(renderer.last_target());
}

class Golden : public ::testing::TestWithParam<Sample> {};

TEST_P(Golden, RestAndBentPose) {
  const Sample& s = GetParam();
  const auto path = testing::sample_mesh(s.name);
  if (path.empty()) MIMIC_WITHOUT_TEST_DATA() << "sample mesh " << s.name << " not fetched";
  const testing::SkinnedMesh mesh = testing::band_skin(path, s.up, 8);
  const Image rest = draw(mesh, look_of(s), testing::rest_pose(mesh));
  const Image bent = draw(mesh, look_of(s), testing::bend_pose(mesh, 50.0f));
  EXPECT_EQ(testing::check_golden(std::string(s.name) + "_rest", rest), "");
  EXPECT_EQ(testing::check_golden(std::string(s.name) + "_bent", bent), "");
  // The bend must show: the two frames are not the same picture.
  EXPECT_LT(compare_images(rest, bent).ssim, 0.95);
}

INSTANTIATE_TEST_SUITE_P(Samples, Golden, ::testing::Values(kArmadillo, kMan),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(GoldenFigure, ToleranceCatchesASmallChange) {
  // The golden tolerance must not hide a real change: a bend 8 degrees further, or the albedo
  // a little darker, both fail against the golden of the original picture.
  const testing::SkinnedMesh mesh = testing::generated_figure(6);
  Look look;
  look.colour = {0.30f, 0.55f, 0.35f};
  const Image bent = draw(mesh, look, testing::bend_pose(mesh, 60.0f));
  const Image further = draw(mesh, look, testing::bend_pose(mesh, 68.0f));
  Look darker = look;
  darker.colour *= 0.8f;
  const Image dark = draw(mesh, darker, testing::bend_pose(mesh, 60.0f));
  EXPECT_FALSE(within(compare_images(bent, further), ImageTolerance{}))
      << compare_images(bent, further).str();
  EXPECT_FALSE(within(compare_images(bent, dark), ImageTolerance{}))
      << compare_images(bent, dark).str();
}

TEST(GoldenFigure, RestAndBentPose) {
  const testing::SkinnedMesh mesh = testing::generated_figure(6);
  Look look;
  look.colour = {0.30f, 0.55f, 0.35f};
  const Image rest = draw(mesh, look, testing::rest_pose(mesh));
  const Image bent = draw(mesh, look, testing::bend_pose(mesh, 60.0f));
  EXPECT_EQ(testing::check_golden("figure_rest", rest), "");
  EXPECT_EQ(testing::check_golden("figure_bent", bent), "");
  EXPECT_LT(compare_images(rest, bent).ssim, 0.97);
}

TEST(BlendPaths, GpuBlendMatchesCpuReconstruction) {
  const testing::SkinnedMesh figure = testing::generated_figure(6);
  const auto transforms = testing::bend_pose(figure, 60.0f);
  const Image gpu = draw(figure, Look{}, transforms, BlendPath::gpu);
  const Image cpu = draw(figure, Look{}, transforms, BlendPath::cpu);
  const ImageDifference d = compare_images(gpu, cpu);
  EXPECT_TRUE(within(d, ImageTolerance{})) << d.str();
  testing::save_output("figure_bent_cpu", cpu);
}

TEST(BlendPaths, GpuNormalsFollowTheBlendedSurfaceUnderStretch) {
  // Bands scaled alternately wide and narrow across the body: the surface between two bands
  // tilts, which normals taken from the blended transforms alone would miss (visible bands); the
  // GPU's normal pass recomputes them from the blended positions, as the CPU path does.
  const testing::SkinnedMesh figure = testing::generated_figure(8);
  std::vector<float> transforms = testing::rest_pose(figure);
  for (int b = 0; b < figure.transforms; ++b) {
    const float widen = b % 2 == 0 ? 1.0f : 1.7f;
    transforms[static_cast<std::size_t>(b) * 12 + 0] = widen;   // x scale
    transforms[static_cast<std::size_t>(b) * 12 + 10] = widen;  // z scale
  }
  const Image gpu = draw(figure, Look{}, transforms, BlendPath::gpu);
  const Image cpu = draw(figure, Look{}, transforms, BlendPath::cpu);
  const ImageDifference d = compare_images(gpu, cpu);
  EXPECT_TRUE(within(d, ImageTolerance{})) << d.str();
  testing::save_output("figure_stretched_gpu", gpu);
}

TEST(BlendPaths, GpuBlendMatchesCpuOnSampleWithPaddedSlots) {
  const auto path = testing::sample_mesh(kArmadillo.name);
  if (path.empty()) MIMIC_WITHOUT_TEST_DATA() << "sample mesh armadillo not fetched";
  // 2 + 5 slots: two uvec4 attributes, zero weights in front of the real ones.
  const testing::SkinnedMesh mesh = testing::band_skin(path, kArmadillo.up, 8, 5);
  const auto transforms = testing::bend_pose(mesh, -45.0f);
  const Image gpu = draw(mesh, look_of(kArmadillo), transforms, BlendPath::gpu);
  const Image cpu = draw(mesh, look_of(kArmadillo), transforms, BlendPath::cpu);
  const ImageDifference d = compare_images(gpu, cpu);
  EXPECT_TRUE(within(d, ImageTolerance{})) << d.str();
}

TEST(Framing, FillsTheFrameAtAnyAspect) {
  const testing::SkinnedMesh figure = testing::generated_figure(4);
  for (auto [w, h] : {std::pair{320, 240}, std::pair{160, 320}, std::pair{400, 120}}) {
    const Image image = draw(figure, Look{}, testing::rest_pose(figure), BlendPath::gpu, w, h);
    // Find the figure's bounding box: pixels far from the backdrop colour of their row.
    int x0 = w, x1 = -1, y0 = h, y1 = -1;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int r = image.at(x, y, 0), g = image.at(x, y, 1), b = image.at(x, y, 2);
        // The default look's albedo is warm (red well above blue); the backdrop is cool grey.
        if (r - b > 40 && r > g) {
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
      }
    ASSERT_GE(x1, 0) << w << "x" << h << ": the figure is not in the frame";
    // Inside the frame, centred, and filling the tighter dimension.
    EXPECT_GT(x0, 0);
    EXPECT_LT(x1, w - 1);
    EXPECT_GT(y0, 0);
    EXPECT_LT(y1, h - 1);
    const double fill_y = static_cast<double>(y1 - y0) / h,
                 fill_x = static_cast<double>(x1 - x0) / w;
    EXPECT_GT(std::max(fill_x, fill_y), 0.6) << w << "x" << h;
    EXPECT_NEAR((x0 + x1) / 2.0, w / 2.0, w * 0.08) << w << "x" << h;
  }
}

TEST(Renderer, FollowsASurfaceResize) {
  const testing::SkinnedMesh figure = testing::generated_figure(4);
  display::OffscreenSurface surface(200, 100);
  Renderer renderer(surface);
  renderer.set_character(figure.character(), Look{});
  ASSERT_TRUE(renderer.render(testing::rest_pose(figure)));
  EXPECT_EQ(read_pixels(renderer.last_target()).width, 200);
  surface.resize(120, 160);
  ASSERT_TRUE(renderer.render(testing::rest_pose(figure)));
  const Image image = read_pixels(renderer.last_target());
  EXPECT_EQ(image.width, 120);
  EXPECT_EQ(image.height, 160);
}

TEST(Renderer, SendsOnlyTheTransformsAFrame) {
  const testing::SkinnedMesh figure = testing::generated_figure(6);
  display::OffscreenSurface surface(64, 64);
  Renderer gpu(surface, RendererOptions{BlendPath::gpu, 0});
  gpu.set_character(figure.character(), Look{});
  ASSERT_TRUE(gpu.render(testing::rest_pose(figure)));
  EXPECT_EQ(gpu.last_upload_bytes(), 6u * 12 * sizeof(float));
}

TEST(Renderer, RejectsBadInput) {
  testing::SkinnedMesh figure = testing::generated_figure(4);
  display::OffscreenSurface surface(64, 64);
  Renderer renderer(surface);
  EXPECT_THROW(renderer.render(testing::rest_pose(figure)), Error);  // no character yet
  renderer.set_character(figure.character(), Look{});
  EXPECT_THROW(renderer.render(std::vector<float>(5)), Error);  // not T x 12
  testing::SkinnedMesh bad = figure;
  bad.faces[7] = static_cast<std::int32_t>(bad.rest.size());  // vertex out of range
  try {
    renderer.set_character(bad.character(), Look{});
    FAIL() << "a face with a vertex out of range was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("face 2 corner 1"), std::string::npos) << e.what();
  }
  bad = figure;
  bad.index[3] = 99;  // transform index >= T
  EXPECT_THROW(renderer.set_character(bad.character(), Look{}), Error);
  Look tilted;
  tilted.orientation(0, 0) = 2.0f;  // not a rotation
  EXPECT_THROW(renderer.set_character(figure.character(), tilted), Error);
}

}  // namespace
}  // namespace mimic::render
