#pragma once
// PNG files of rendered frames (libpng): written atomically (write_file_atomic), so a reader
// never sees half a frame; read back for golden-image tests.
#include <filesystem>

#include "firmware/render/image.hpp"

namespace mimic::render {

// Writes `image` as 8-bit RGB PNG. Throws mimic::Error naming the path when it cannot.
void write_png(const std::filesystem::path& path, const Image& image);

// Reads an 8-bit (or 16-bit, reduced) RGB/RGBA/grey PNG as RGB. Throws mimic::Error naming the
// path when it is missing, not a PNG, or corrupt.
Image read_png(const std::filesystem::path& path);

}  // namespace mimic::render
