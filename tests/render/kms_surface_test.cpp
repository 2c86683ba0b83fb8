// The GBM/KMS display platform where it can run here: there is no /dev/dri on this machine, so
// it must refuse with a clear error (no abort); and its mode choice, which needs no device.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "firmware/core/error.hpp"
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

}  // namespace
}  // namespace mimic::display
