#include "firmware/render/image.hpp"

#include <GLES3/gl3.h>
#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic::render {

Image read_pixels(const FrameTarget& target) {
  if (target.width <= 0 || target.height <= 0)
    throw error_at("read_pixels", "no frame has been drawn yet");
  const auto w = static_cast<std::size_t>(target.width);
  const auto h = static_cast<std::size_t>(target.height);
  std::vector<std::uint8_t> rgba(w * h * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, target.framebuffer);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, target.width, target.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw error_at("read_pixels", fmt::format("glReadPixels failed (GL error 0x{:04x})", e));
  Image image{target.width, target.height, std::vector<std::uint8_t>(w * h * 3)};
  for (std::size_t y = 0; y < h; ++y) {
    const std::uint8_t* src = rgba.data() + (h - 1 - y) * w * 4;
    std::uint8_t* dst = image.rgb.data() + y * w * 3;
    for (std::size_t x = 0; x < w; ++x)
      for (std::size_t c = 0; c < 3; ++c) dst[x * 3 + c] = src[x * 4 + c];
  }
  return image;
}

}  // namespace mimic::render
