#include "tests/render/render_support.hpp"

#include <cmath>
#include <cstdlib>
#include <numbers>

#include <Eigen/Geometry>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "firmware/render/png.hpp"

namespace mimic::render::testing {

deform::BlendSkin SkinnedMesh::skin() const {
  deform::BlendSkin s;
  s.vertex_count = static_cast<int>(rest.size() / 3);
  s.slots = slots;
  s.transform_count = transforms;
  s.rest = rest;
  s.index = index;
  s.weight = weight;
  return s;
}

std::filesystem::path sample_mesh(const std::string& name) {
  const std::filesystem::path path =
      std::filesystem::path(MIMIC_SAMPLES_DIR) / "meshes" / (name + ".off");
  return std::filesystem::exists(path) ? path : std::filesystem::path();
}

namespace {

void skin_bands(SkinnedMesh& m, const Eigen::Vector3f& up, int bands, int pad_slots) {
  const auto V = m.rest.size() / 3;
  float lo = INFINITY, hi = -INFINITY;
  for (std::size_t v = 0; v < V; ++v) {
    const float h = up.dot(Eigen::Vector3f(m.rest[3 * v], m.rest[3 * v + 1], m.rest[3 * v + 2]));
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  m.slots = 2 + pad_slots;
  m.transforms = bands;
  m.up = up;
  m.index.assign(V * static_cast<std::size_t>(m.slots), 0);
  m.weight.assign(V * static_cast<std::size_t>(m.slots), 0.0f);
  for (std::size_t v = 0; v < V; ++v) {
    const float h = up.dot(Eigen::Vector3f(m.rest[3 * v], m.rest[3 * v + 1], m.rest[3 * v + 2]));
    const float t = (h - lo) / (hi - lo) * static_cast<float>(bands - 1);
    const int below = std::clamp(static_cast<int>(std::floor(t)), 0, bands - 2);
    const float s = std::clamp(t - static_cast<float>(below), 0.0f, 1.0f);
    const std::size_t row = v * static_cast<std::size_t>(m.slots);
    // The padding slots come first and point at band 0 with weight 0: a zero weight must be
    // ignored wherever it sits.
    const std::size_t k = static_cast<std::size_t>(pad_slots);
    m.index[row + k] = static_cast<std::uint16_t>(below);
    m.weight[row + k] = 1.0f - s;
    m.index[row + k + 1] = static_cast<std::uint16_t>(below + 1);
    m.weight[row + k + 1] = s;
  }
}

}  // namespace

SkinnedMesh band_skin(const std::filesystem::path& off, const Eigen::Vector3f& up, int bands,
                      int pad_slots) {
  const geometry::TriMesh mesh = geometry::read_off(off);
  SkinnedMesh m;
  m.rest.resize(static_cast<std::size_t>(mesh.V.size()));
  for (int v = 0; v < mesh.vertex_count(); ++v)
    for (int c = 0; c < 3; ++c) m.rest[to_size(3 * v + c)] = static_cast<float>(mesh.V(v, c));
  m.faces.assign(mesh.F.data(), mesh.F.data() + mesh.F.size());
  skin_bands(m, up, bands, pad_slots);
  return m;
}

SkinnedMesh generated_figure(int bands) {
  // A surface of revolution about +y: a body of radius 0.25 with a head of radius 0.18 on top.
  constexpr int kRings = 64, kSegments = 48;
  constexpr float pi = std::numbers::pi_v<float>;
  SkinnedMesh m;
  auto radius = [&](float y) {
    const float body =
        0.25f * std::sqrt(std::max(0.0f, 1.0f - std::pow((y - 0.45f) / 0.47f, 2.0f)));
    const float head =
        0.17f * std::sqrt(std::max(0.0f, 1.0f - std::pow((y - 1.05f) / 0.17f, 2.0f)));
    return std::max({body, head, 0.07f * (y > 0.85f && y < 0.95f ? 1.0f : 0.0f)});
  };
  m.rest.insert(m.rest.end(), {0.0f, 0.0f, 0.0f});  // bottom pole
  for (int r = 1; r < kRings; ++r) {
    const float y = 1.22f * static_cast<float>(r) / kRings;
    for (int s = 0; s < kSegments; ++s) {
      const float a = 2.0f * pi * static_cast<float>(s) / kSegments;
      const float rad = std::max(radius(y), 0.02f);
      m.rest.insert(m.rest.end(), {rad * std::cos(a), y, rad * std::sin(a)});
    }
  }
  m.rest.insert(m.rest.end(), {0.0f, 1.22f, 0.0f});  // top pole
  const int top = static_cast<int>(m.rest.size() / 3) - 1;
  auto ring = [&](int r, int s) { return 1 + (r - 1) * kSegments + (s % kSegments); };
  for (int s = 0; s < kSegments; ++s)
    m.faces.insert(m.faces.end(), {0, ring(1, s + 1), ring(1, s)});
  for (int r = 1; r + 1 < kRings; ++r)
    for (int s = 0; s < kSegments; ++s) {
      m.faces.insert(m.faces.end(), {ring(r, s), ring(r, s + 1), ring(r + 1, s + 1)});
      m.faces.insert(m.faces.end(), {ring(r, s), ring(r + 1, s + 1), ring(r + 1, s)});
    }
  for (int s = 0; s < kSegments; ++s)
    m.faces.insert(m.faces.end(), {top, ring(kRings - 1, s), ring(kRings - 1, s + 1)});
  skin_bands(m, Eigen::Vector3f::UnitY(), bands, 0);
  return m;
}

std::vector<float> rest_pose(const SkinnedMesh& mesh) {
  std::vector<float> t(static_cast<std::size_t>(mesh.transforms) * 12, 0.0f);
  for (int i = 0; i < mesh.transforms; ++i)
    for (int r = 0; r < 3; ++r) t[to_size(i * 12 + r * 5)] = 1.0f;
  return t;
}

std::vector<float> bend_pose(const SkinnedMesh& mesh, float degrees) {
  // Heights of the band centres along up.
  const auto V = mesh.rest.size() / 3;
  float lo = INFINITY, hi = -INFINITY;
  for (std::size_t v = 0; v < V; ++v) {
    const float h =
        mesh.up.dot(Eigen::Vector3f(mesh.rest[3 * v], mesh.rest[3 * v + 1], mesh.rest[3 * v + 2]));
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  // Bend sideways on screen: about the axis up x (a vector not along up).
  Eigen::Vector3f side = mesh.up.cross(Eigen::Vector3f::UnitZ());
  if (side.norm() < 0.5f) side = mesh.up.cross(Eigen::Vector3f::UnitX());
  const Eigen::Vector3f axis = mesh.up.cross(side).normalized();
  std::vector<float> out(static_cast<std::size_t>(mesh.transforms) * 12);
  Eigen::Affine3f chain = Eigen::Affine3f::Identity();
  const float step =
      degrees / static_cast<float>(mesh.transforms - 1) * std::numbers::pi_v<float> / 180.0f;
  for (int b = 0; b < mesh.transforms; ++b) {
    if (b > 0) {
      const float h =
          lo + (hi - lo) * (static_cast<float>(b) - 0.5f) / static_cast<float>(mesh.transforms - 1);
      const Eigen::Vector3f pivot = h * mesh.up;
      chain = chain * Eigen::Translation3f(pivot) * Eigen::AngleAxisf(step, axis) *
              Eigen::Translation3f(-pivot);
    }
    const Eigen::Matrix<float, 3, 4> m = chain.matrix().topRows<3>();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) out[to_size(b * 12 + r * 4 + c)] = m(r, c);
  }
  return out;
}

void save_output(const std::string& name, const Image& image) {
  const std::filesystem::path dir = std::filesystem::path(MIMIC_BINARY_DIR) / "render-output";
  std::filesystem::create_directories(dir);
  write_png(dir / (name + ".png"), image);
}

std::string check_golden(const std::string& name, const Image& image,
                         const ImageTolerance& tolerance) {
  save_output(name, image);
  // Goldens are per rasterizer: llvmpipe's (Mesa's default) in golden/, softpipe's (the cross
  // builds' tests under qemu, tests/CMakeLists.txt) in golden/softpipe/.
  const char* driver = std::getenv("GALLIUM_DRIVER");
  std::filesystem::path dir =
      std::filesystem::path(MIMIC_SOURCE_DIR) / "tests" / "render" / "golden";
  if (driver != nullptr && std::string(driver) == "softpipe") dir /= "softpipe";
  const std::filesystem::path golden = dir / (name + ".png");
  const char* update = std::getenv("MIMIC_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    std::filesystem::create_directories(dir);
    write_png(golden, image);
    return "";
  }
  if (!std::filesystem::exists(golden))
    return golden.string() + " is missing: run with MIMIC_UPDATE_GOLDEN=1 to create it";
  const ImageDifference d = compare_images(read_png(golden), image, tolerance.threshold);
  if (within(d, tolerance)) return "";
  return name + " differs from its golden image: " + d.str();
}

}  // namespace mimic::render::testing

// Mesa's llvmpipe keeps some allocations for the life of the process (its shader cache and
// thread pool): LeakSanitizer would report them as ours. Its other checks stay on under ASan.
extern "C" const char* __lsan_default_options();
extern "C" const char* __lsan_default_options() {
  return "detect_leaks=0";
}
