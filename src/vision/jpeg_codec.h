#pragma once
// The camera model's JPEG stage: RGBA pixels compressed at a quality and decoded back, through
// libjpeg-turbo directly (baseline tables, 4:2:0 chroma, the integer DCT, fancy upsampling: the
// bytes OpenCV's imencode/imdecode give with the same library) without OpenCV's imgcodecs, whose
// codec libraries are most of a process's start-up.
#include <array>
#include <cstdint>
#include <vector>

namespace formsim::vision {

// The quantisation tables libjpeg's jpeg_set_quality(quality, baseline) makes: [0] luminance,
// [1] chrominance, in natural (row-major) order. Throws formsim::Error unless quality is in
// [1, 100].
using JpegQuantTables = std::array<std::array<std::uint16_t, 64>, 2>;
JpegQuantTables jpeg_quant_tables(int quality);

// The real codec: encodes with libjpeg and decodes the result (see jpeg_artifacts.h for the
// same pixels without the entropy coding).
class JpegRoundTrip {
 public:
  // `rgba`: height_px rows of width_px * 4 bytes, tightly packed; the alpha bytes are ignored
  // and come back 255. `quality` in [1, 100]. Throws formsim::Error if libjpeg fails.
  void apply(std::uint8_t* rgba, int width_px, int height_px, int quality);

  // The compressed bytes of the last apply().
  const std::vector<std::uint8_t>& last_jpeg() const { return jpeg_; }

 private:
  std::vector<std::uint8_t> jpeg_;
};

}  // namespace formsim::vision
