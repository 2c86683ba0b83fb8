// `mimic sheet CHARACTER --preset P -o sheet.png` (the paper's Fig. 3 as a PNG): the tool writes a
// valid PNG of the asked size in which every handle's colour is present twice over: flat in the
// lines and labels, and shaded over its region of the mesh.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/geometry/mesh_io.hpp"
#include "firmware/render/png.hpp"
#include "firmware/tools/support_canvas.hpp"
#include "tests/config/config_test_support.hpp"

namespace mimic::test {
namespace {

namespace fs = std::filesystem;

double to_linear(std::uint8_t v) {
  const double s = v / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}
std::uint8_t to_srgb8(double linear) {
  const double s = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::lround(s * 255));
}

struct Counts {
  int flat = 0;    // exactly the colour (lines, label text)
  int shaded = 0;  // the colour times a shade in [0.3, 1] (the region on the mesh)
};

Counts count(const render::Image& img, const Eigen::Vector3f& colour) {
  Counts c;
  const Eigen::Vector3d col = colour.cast<double>();
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      bool flat = true;
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) {
        flat = flat && std::abs(int(img.at(x, y, k)) - int(to_srgb8(col[k]))) <= 1;
        p[k] = to_linear(img.at(x, y, k));
      }
      if (flat) {
        ++c.flat;
        continue;
      }
      const double s = p.dot(col) / col.squaredNorm();
      if (s >= 0.29 && s <= 1.01 && (p - s * col).norm() < 0.01) ++c.shaded;
    }
  return c;
}

TEST(SheetTool, WritesAPngWithEveryHandleColour) {
  const fs::path dir = scratch_dir();
  geometry::write_off(dir / "blob.off", ellipsoid(4, 3, 1, 1));
  write_text(
      dir / "blob.toml",
      "name = \"blob\"\nmesh = \"blob.off\"\ncache = \"blob.cache\"\npresets = [\"p.toml\"]\n"
      "color = [0.9, 0.9, 0.9]\n"
      "[[handle]]\nname = \"plus\"\ncenter = [3, 0, 0]\nradius = 0.6\n"
      "[[handle]]\nname = \"minus\"\ncenter = [-3, 0, 0]\nradius = 0.6\n"
      "[[handle]]\nname = \"front\"\ncenter = [0, 0, 1]\nradius = 0.4\nanchor = true\n"
      "[[handle]]\nname = \"side\"\ncenter = [1.5, 0, 0.866]\nradius = 0.3\n");
  write_text(dir / "p.toml",
             "name = \"p\"\n[[map]]\nhandle = \"plus\"\njoint = \"HandLeft\"\n"
             "[[map]]\nhandle = \"minus\"\njoints = [\"HandRight\", \"FootRight\"]\n"
             "axes = \"xy\"\nscale = 1.5\n");
  const fs::path png = dir / "sheet.png";
  const auto r = run_mimic("sheet " + quoted(dir / "blob.toml") + " --preset p -o " + quoted(png) +
                           " --width 900 --height 560");
  ASSERT_EQ(r.status, 0) << r.output;
  const render::Image img = render::read_png(png);
  ASSERT_EQ(img.width, 900);
  ASSERT_EQ(img.height, 560);

  // plus and minus: mapped (lines, mask labels, names); front: an anchor (grey); side: free.
  const Eigen::Vector3f colours[] = {tools::kHandlePalette[0], tools::kHandlePalette[1],
                                     tools::kAnchorColour, tools::kHandlePalette[3]};
  const int min_flat[] = {300, 300, 30, 30};  // two lines, or a name only
  for (int h = 0; h < 4; ++h) {
    const Counts c = count(img, colours[h]);
    EXPECT_GT(c.flat, min_flat[h]) << "handle " << h << " lines and labels";
    EXPECT_GT(c.shaded, 150) << "handle " << h << " region on the mesh";
  }
  // A colour the sheet does not use is absent (the counts above can fail).
  const Counts unused = count(img, tools::kHandlePalette[5]);
  EXPECT_LT(unused.flat + unused.shaded, 10);

  // A preset the character does not have: a clear error, no file.
  const auto bad = run_mimic("sheet " + quoted(dir / "blob.toml") + " --preset nope -o " +
                             quoted(dir / "bad.png"));
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("has no preset 'nope' (expected one of: p)"), std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

}  // namespace
}  // namespace mimic::test
