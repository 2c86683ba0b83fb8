#include "firmware/render/png.hpp"

#include <cerrno>
#include <csetjmp>
#include <cstring>
#include <string>

#include <png.h>
#include <unistd.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"

namespace mimic::render {
namespace {

// libpng reports errors through a callback that must not return: it longjmps back to the
// setjmp in the caller, which then throws with the message kept here.
struct PngIo {
  std::string error;
  int fd = -1;
  const std::string* bytes = nullptr;
  std::size_t offset = 0;
};

void on_error(png_structp png, png_const_charp message) {
  static_cast<PngIo*>(png_get_error_ptr(png))->error = message;
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

void write_to_fd(png_structp png, png_bytep data, png_size_t length) {
  auto* io = static_cast<PngIo*>(png_get_io_ptr(png));
  while (length > 0) {
    const ssize_t n = ::write(io->fd, data, length);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) png_error(png, std::strerror(errno));
    data += n;
    length -= static_cast<png_size_t>(n);
  }
}
void flush_fd(png_structp) {}

void read_from_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* io = static_cast<PngIo*>(png_get_io_ptr(png));
  if (io->offset + length > io->bytes->size()) png_error(png, "the file ends early");
  std::memcpy(data, io->bytes->data() + io->offset, length);
  io->offset += length;
}

// Owns the libpng structs (RAII).
struct WriteStruct {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~WriteStruct() { png_destroy_write_struct(&png, &info); }
};
struct ReadStruct {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStruct() { png_destroy_read_struct(&png, &info, nullptr); }
};

void encode(int fd, const Image& image, PngIo& io) {
  WriteStruct s;
  io.fd = fd;
  s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &io, on_error, on_warning);
  if (s.png == nullptr) throw Error("libpng: out of memory");
  s.info = png_create_info_struct(s.png);
  if (s.info == nullptr) throw Error("libpng: out of memory");
  if (setjmp(png_jmpbuf(s.png))) throw Error("libpng: " + io.error);
  png_set_write_fn(s.png, &io, write_to_fd, flush_fd);
  png_set_IHDR(s.png, s.info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(s.png, s.info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(s.png, image.rgb.data() + static_cast<std::size_t>(y) *
                                                static_cast<std::size_t>(image.width) * 3);
  png_write_end(s.png, nullptr);
}

}  // namespace

void write_png(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() !=
          static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    throw error_at(path.string(), "the image to write is empty or its size does not match");
  write_file_atomic(path, [&](int fd) {
    PngIo io;
    try {
      encode(fd, image, io);
    } catch (const Error& e) {
      throw error_at(path.string(), e.what());
    }
  });
}

Image read_png(const std::filesystem::path& path) {
  const std::string bytes = read_regular_file(path, input_limit::image);
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    throw error_at(path.string(), "not a PNG file (bad signature)");
  PngIo io;
  io.bytes = &bytes;
  ReadStruct s;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &io, on_error, on_warning);
  if (s.png == nullptr) throw error_at(path.string(), "libpng: out of memory");
  s.info = png_create_info_struct(s.png);
  if (s.info == nullptr) throw error_at(path.string(), "libpng: out of memory");
  Image image;
  if (setjmp(png_jmpbuf(s.png))) throw error_at(path.string(), "corrupt PNG: " + io.error);
  png_set_read_fn(s.png, &io, read_from_bytes);
  png_read_info(s.png, s.info);
  // Whatever the file holds, hand back 8-bit RGB.
  png_set_strip_16(s.png);
  png_set_strip_alpha(s.png);
  png_set_palette_to_rgb(s.png);
  png_set_gray_to_rgb(s.png);
  png_set_expand_gray_1_2_4_to_8(s.png);
  png_read_update_info(s.png, s.info);
  image.width = static_cast<int>(png_get_image_width(s.png, s.info));
  image.height = static_cast<int>(png_get_image_height(s.png, s.info));
  if (png_get_rowbytes(s.png, s.info) != static_cast<std::size_t>(image.width) * 3)
    throw error_at(path.string(), "unsupported PNG pixel layout");
  image.rgb.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                   3);
  for (int y = 0; y < image.height; ++y)
    png_read_row(
        s.png,
        image.rgb.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) * 3,
        nullptr);
  png_read_end(s.png, nullptr);
  return image;
}

}  // namespace mimic::render
