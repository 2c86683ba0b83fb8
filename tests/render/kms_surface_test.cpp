// The GBM/KMS display platform where it can run here: there is no /dev/dri on this machine, so
// it must refuse with a clear error (no abort); and what needs no device: its mode choice, the
// format modifiers read from a plane's IN_FORMATS blob, and the EGL extension lookup both
// display platforms use.
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <drm_fourcc.h>
#include <gtest/gtest.h>
#include <xf86drmMode.h>

#include "firmware/core/error.hpp"
#include "platform/display/egl_context.hpp"
#include "platform/display/kms_surface.hpp"

namespace mimic::display {
namespace {

bool has_drm_card() {
  std::error_code ec;
  if (!std::filesystem::is_directory("/dev/dri", ec)) return false;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/dri", ec))
    if (entry.path().filename().string().starts_with("card")) return true;
  return false;
}

std::string error_of(const KmsOptions& options) {
  try {
    KmsSurface surface(options);
    return "no error: " + surface.describe();
  } catch (const Error& e) {
    return e.what();
  }
}

TEST(KmsSurface, NoCardIsAClearError) {
  if (has_drm_card()) GTEST_SKIP() << "this machine has a /dev/dri card";
  const std::string message = error_of(KmsOptions{});
  EXPECT_NE(message.find("no /dev/dri/card* device"), std::string::npos) << message;
  EXPECT_NE(message.find("surfaceless"), std::string::npos) << message;
}

TEST(KmsSurface, NamedCardMissingIsAClearError) {
  if (std::filesystem::exists("/dev/dri/card0")) GTEST_SKIP() << "/dev/dri/card0 exists here";
  KmsOptions options;
  options.device = "/dev/dri/card0";
  const std::string message = error_of(options);
  EXPECT_NE(message.find("/dev/dri/card0: cannot open the DRM card: No such file or directory"),
            std::string::npos)
      << message;
}

TEST(KmsSurface, NotAModeSettingDevice) {
  KmsOptions options;
  options.device = "/dev/null";
  const std::string message = error_of(options);
  EXPECT_NE(message.find("/dev/null: not a KMS (mode-setting) device"), std::string::npos)
      << message;
}

TEST(KmsModes, PreferredUnlessTheConfigNamesAnOfferedMode) {
  const ModeInfo modes[] = {{3840, 2160, 30, false},
                            {1920, 1080, 60, true},
                            {1920, 1080, 50, false},
                            {1280, 720, 60, false},
                            {1280, 720, 50, false}};
  EXPECT_EQ(choose_mode(modes, 5, KmsOptions{}), 1);
  KmsOptions options;
  options.width = 1280;
  options.height = 720;
  EXPECT_EQ(choose_mode(modes, 5, options), 3);  // the highest refresh at that size
  options.refresh_hz = 50;
  EXPECT_EQ(choose_mode(modes, 5, options), 4);
  options.width = 1024;
  options.height = 768;  // not offered: the preferred mode
  EXPECT_EQ(choose_mode(modes, 5, options), 1);
}

TEST(KmsModes, LargestWithoutAPreferredOne) {
  const ModeInfo modes[] = {{1280, 720, 60, false}, {1920, 1200, 60, false}, {640, 480, 60, false}};
  EXPECT_EQ(choose_mode(modes, 3, KmsOptions{}), 1);
  EXPECT_EQ(choose_mode(modes, 0, KmsOptions{}), -1);
}

// An IN_FORMATS blob as the kernel lays it out (drm_mode.h): the header, the formats, then the
// modifiers, each with a bit mask over a window of 64 formats starting at `offset`.
struct BlobModifier {
  std::uint64_t formats;
  std::uint32_t offset;
  std::uint64_t modifier;
};
std::vector<std::byte> in_formats_blob(const std::vector<std::uint32_t>& formats,
                                       const std::vector<BlobModifier>& modifiers) {
  drm_format_modifier_blob header{};
  header.version = FORMAT_BLOB_CURRENT;
  header.count_formats = static_cast<std::uint32_t>(formats.size());
  header.formats_offset = sizeof header;
  header.count_modifiers = static_cast<std::uint32_t>(modifiers.size());
  // Modifiers start 8-byte aligned, as the kernel places them.
  header.modifiers_offset =
      static_cast<std::uint32_t>((sizeof header + 4 * formats.size() + 7) / 8 * 8);
  std::vector<std::byte> blob(header.modifiers_offset +
                              modifiers.size() * sizeof(drm_format_modifier));
  std::memcpy(blob.data(), &header, sizeof header);
  std::memcpy(blob.data() + header.formats_offset, formats.data(), 4 * formats.size());
  for (std::size_t i = 0; i < modifiers.size(); ++i) {
    drm_format_modifier m{};
    m.formats = modifiers[i].formats;
    m.offset = modifiers[i].offset;
    m.modifier = modifiers[i].modifier;
    std::memcpy(blob.data() + header.modifiers_offset + i * sizeof m, &m, sizeof m);
  }
  return blob;
}

constexpr std::uint64_t kTiled = fourcc_mod_code(BROADCOM, 1);  // vc4's T-tiling

TEST(KmsModifiers, ThoseListedForTheFormatInBlobOrder) {
  // Formats 0 XRGB8888, 1 ARGB8888, 2 RGB565: linear for all, tiled for the first two, and an
  // INVALID entry (the "implicit" modifier) for XRGB8888 that is left out.
  const auto blob = in_formats_blob(
      {DRM_FORMAT_XRGB8888, DRM_FORMAT_ARGB8888, DRM_FORMAT_RGB565},
      {{0b111, 0, DRM_FORMAT_MOD_LINEAR}, {0b011, 0, kTiled}, {0b001, 0, DRM_FORMAT_MOD_INVALID}});
  EXPECT_EQ(scanout_modifiers(blob, DRM_FORMAT_XRGB8888),
            (std::vector<std::uint64_t>{DRM_FORMAT_MOD_LINEAR, kTiled}));
  EXPECT_EQ(scanout_modifiers(blob, DRM_FORMAT_RGB565),
            (std::vector<std::uint64_t>{DRM_FORMAT_MOD_LINEAR}));
  EXPECT_TRUE(scanout_modifiers(blob, DRM_FORMAT_NV12).empty());
}

TEST(KmsModifiers, AWindowBeyondTheFirst64Formats) {
  std::vector<std::uint32_t> formats(70, DRM_FORMAT_RGB565);
  formats[66] = DRM_FORMAT_XRGB8888;
  const auto blob = in_formats_blob(formats, {{1ull << 2, 64, kTiled}});  // 64 + 2 = format 66
  EXPECT_EQ(scanout_modifiers(blob, DRM_FORMAT_XRGB8888), (std::vector<std::uint64_t>{kTiled}));
}

TEST(KmsModifiers, ABlobThatDoesNotFitItsLengthGivesNone) {
  auto blob = in_formats_blob({DRM_FORMAT_XRGB8888}, {{1, 0, kTiled}});
  auto truncated = blob;
  truncated.resize(blob.size() - 1);
  EXPECT_TRUE(scanout_modifiers(truncated, DRM_FORMAT_XRGB8888).empty());
  EXPECT_TRUE(scanout_modifiers(std::span(blob.data(), 8), DRM_FORMAT_XRGB8888).empty());
  auto huge = blob;
  const std::uint32_t count = 1u << 30;
  std::memcpy(huge.data() + offsetof(drm_format_modifier_blob, count_modifiers), &count, 4);
  EXPECT_TRUE(scanout_modifiers(huge, DRM_FORMAT_XRGB8888).empty());
  auto version = blob;
  const std::uint32_t two = 2;
  std::memcpy(version.data(), &two, 4);
  EXPECT_TRUE(scanout_modifiers(version, DRM_FORMAT_XRGB8888).empty());
  EXPECT_EQ(scanout_modifiers(blob, DRM_FORMAT_XRGB8888), (std::vector<std::uint64_t>{kTiled}));
}

TEST(EglExtensions, WholeNamesOnly) {
  const char* list = "EGL_KHR_image_base EGL_KHR_surfaceless_context_x EGL_MESA_platform_gbm";
  EXPECT_TRUE(extension_listed(list, "EGL_KHR_image_base"));
  EXPECT_TRUE(extension_listed(list, "EGL_MESA_platform_gbm"));
  EXPECT_FALSE(extension_listed(list, "EGL_KHR_image"));
  EXPECT_FALSE(extension_listed(list, "EGL_KHR_surfaceless_context"));
  EXPECT_FALSE(extension_listed(list, "platform_gbm"));
  EXPECT_FALSE(extension_listed(list, ""));
  EXPECT_FALSE(extension_listed(nullptr, "EGL_KHR_image_base"));
  EXPECT_TRUE(extension_listed("EGL_KHR_image_base EGL_KHR_image", "EGL_KHR_image"));
}

}  // namespace
}  // namespace mimic::display
