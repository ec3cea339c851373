#include "vision/png_codec.h"

#include <png.h>

#include <csetjmp>
#include <cstring>
#include <limits>

#include "formsim/error.h"

// libpng directly rather than OpenCV's imgcodecs: imgcodecs maps about 140 shared libraries
// (GDAL, HEIF, DICOM...) into every process that links it, most of formsim's start-up.

namespace formsim::vision {

namespace {

// A PNG's width and height: big-endian at bytes 16 and 20, in the IHDR chunk that must come
// first after the 8-byte signature.
bool png_size_is(const char* png, std::size_t size, int width_px, int height_px) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size < 24 || std::memcmp(png, kSignature, 8) != 0 || std::memcmp(png + 12, "IHDR", 4) != 0)
    return false;
  auto be32 = [png](int at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(png[at + i]);
    return v;
  };
  return be32(16) == static_cast<std::uint32_t>(width_px) &&
         be32(20) == static_cast<std::uint32_t>(height_px);
}

// libpng reports errors by longjmp to png_jmpbuf; the handlers only keep it quiet.
void png_error_quiet(png_structp png, png_const_charp) { png_longjmp(png, 1); }
void png_warning_quiet(png_structp, png_const_charp) {}

void png_append(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))
      ->append(reinterpret_cast<const char*>(data), length);
}
void png_flush_none(png_structp) {}

struct ReadCursor {
  const unsigned char* at;
  std::size_t left;
};

void png_read_memory(png_structp png, png_bytep data, png_size_t length) {
  auto* c = static_cast<ReadCursor*>(png_get_io_ptr(png));
  if (length > c->left) png_error(png, "truncated");
  std::memcpy(data, c->at, length);
  c->at += length;
  c->left -= length;
}

// The setjmp frames hold no object with a destructor: a longjmp out of libpng skips none.
bool encode(const std::uint8_t* rgba, int width_px, int height_px, std::string* out) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_error_quiet, png_warning_quiet);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, png_append, png_flush_none);
  png_set_compression_level(png, 3);  // recordings favour speed over the last few % of size
  png_set_IHDR(png, info, static_cast<png_uint_32>(width_px), static_cast<png_uint_32>(height_px),
               8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t row = static_cast<std::size_t>(width_px) * 4;
  for (int y = 0; y < height_px; ++y) png_write_row(png, rgba + row * static_cast<std::size_t>(y));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool decode(const char* data, std::size_t size, int width_px, int height_px, std::uint8_t* out) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, png_error_quiet, png_warning_quiet);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  ReadCursor cursor{reinterpret_cast<const unsigned char*>(data), size};
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, &cursor, png_read_memory);
  png_read_info(png, info);
  png_uint_32 w = 0, h = 0;
  int depth = 0, color = 0, interlace = 0;
  png_get_IHDR(png, info, &w, &h, &depth, &color, &interlace, nullptr, nullptr);
  const bool ok = w == static_cast<png_uint_32>(width_px) &&
                  h == static_cast<png_uint_32>(height_px) && depth == 8 &&
                  color == PNG_COLOR_TYPE_RGB_ALPHA;
  if (ok) {
    const int passes = png_set_interlace_handling(png);
    png_read_update_info(png, info);
    const std::size_t row = static_cast<std::size_t>(width_px) * 4;
    for (int pass = 0; pass < passes; ++pass)
      for (int y = 0; y < height_px; ++y)
        png_read_row(png, out + row * static_cast<std::size_t>(y), nullptr);
    png_read_end(png, nullptr);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return ok;
}

}  // namespace

std::string encode_png_rgba(const std::uint8_t* rgba, int width_px, int height_px) {
  if (width_px <= 0 || height_px <= 0) throw Error("the PNG encoder needs a non-empty image");
  std::string png;
  if (!encode(rgba, width_px, height_px, &png)) throw Error("the PNG encoder failed");
  return png;
}

std::optional<std::vector<std::uint8_t>> decode_png_rgba(const char* png, std::size_t size,
                                                         int width_px, int height_px) {
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
      !png_size_is(png, size, width_px, height_px))
    return std::nullopt;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(width_px) * 4 *
                                static_cast<std::size_t>(height_px));
  if (!decode(png, size, width_px, height_px, out.data())) return std::nullopt;
  return out;
}

}  // namespace formsim::vision
