#include "vision/png_codec.h"

#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "formsim/error.h"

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

}  // namespace

// OpenCV reads four channels as BGRA and swaps to RGBA in the file, and back on decoding: RGBA
// bytes in give the same bytes out.
std::string encode_png_rgba(const std::uint8_t* rgba, int width_px, int height_px) {
  const cv::Mat m(height_px, width_px, CV_8UC4, const_cast<std::uint8_t*>(rgba));
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", m, png, {cv::IMWRITE_PNG_COMPRESSION, 3}))
    throw Error("the PNG encoder failed");
  return {reinterpret_cast<const char*>(png.data()), png.size()};
}

std::optional<std::vector<std::uint8_t>> decode_png_rgba(const char* png, std::size_t size,
                                                         int width_px, int height_px) {
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
      !png_size_is(png, size, width_px, height_px))
    return std::nullopt;
  const cv::Mat in(1, static_cast<int>(size), CV_8UC1, const_cast<char*>(png));
  cv::Mat m;
  try {
    m = cv::imdecode(in, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  if (m.empty() || m.type() != CV_8UC4 || m.cols != width_px || m.rows != height_px)
    return std::nullopt;
  const std::size_t row = static_cast<std::size_t>(width_px) * 4;
  std::vector<std::uint8_t> out(row * static_cast<std::size_t>(height_px));
  for (int y = 0; y < height_px; ++y)
    std::memcpy(out.data() + row * static_cast<std::size_t>(y), m.ptr(y), row);
  return out;
}

}  // namespace formsim::vision
