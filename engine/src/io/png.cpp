#include <png.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "gloam/error.hpp"
#include "gloam/exr.hpp"
#include "gloam/output.hpp"

namespace gloam {
namespace {

// libpng reports errors by longjmp; the message is kept in a plain buffer because nothing
// with a destructor may live in the frames the jump skips.
struct PngErrorState {
  char message[256] = "unknown libpng error";
};

void onPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message ? message : "(null)");
  png_longjmp(png, 1);
}

// Warnings (e.g. about ancillary chunks) are not failures; libpng's default prints them to
// stderr, which a library must not do behind the host's back.
void onPngWarning(png_structp, png_const_charp) {}

// libpng's output: appended to the std::string behind the io pointer. Nothing with a
// destructor is alive when png_error() jumps out of here.
void onPngWrite(png_structp png, png_bytep data, png_size_t size) {
  bool ok = true;
  try {
    static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<char*>(data), size);
  } catch (...) {
    ok = false;
  }
  if (!ok) png_error(png, "out of memory");
}
void onPngFlush(png_structp) {}

// All libpng calls live here, in a frame with only trivially destructible locals, so that a
// longjmp out of libpng back to the setjmp below skips no destructor.
bool encode(std::string* out, uint32_t width, uint32_t height, png_bytepp rows,
            PngErrorState* state) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, state, onPngError, onPngWarning);
  if (png == nullptr) {
    std::snprintf(state->message, sizeof(state->message), "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(state->message, sizeof(state->message), "out of memory");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, onPngWrite, onPngFlush);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // The pixels are already sRGB-encoded; saying so stops viewers from guessing a gamma.
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void writePng(const std::string& path, uint32_t width, uint32_t height,
              const std::vector<uint8_t>& rgba8) {
  const std::string prefix = "cannot write PNG '" + path + "': ";
  if (width == 0 || height == 0) {
    throw Error(prefix + "zero size (" + std::to_string(width) + "x" + std::to_string(height) +
                ")");
  }
  const size_t expected = size_t(width) * height * 4;
  if (rgba8.size() != expected) {
    throw Error(prefix + "got " + std::to_string(rgba8.size()) + " bytes for a " +
                std::to_string(width) + "x" + std::to_string(height) + " RGBA8 image, expected " +
                std::to_string(expected));
  }

  // libpng takes non-const row pointers but only reads them when writing without transforms.
  std::vector<png_bytep> rows(height);
  for (uint32_t y = 0; y < height; ++y) {
    rows[y] = const_cast<png_bytep>(rgba8.data() + size_t(y) * width * 4);
  }

  // Encoded in memory, then written as a whole (gloam/output.hpp): the old way wrote the
  // target in place and removed it on failure, whatever it was.
  std::string bytes;
  PngErrorState state;
  if (!encode(&bytes, width, height, rows.data(), &state)) throw Error(prefix + state.message);
  writeFileAtomically(path, bytes, "PNG");
}

}  // namespace gloam
