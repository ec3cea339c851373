#pragma once
// What a JPEG round trip does to a frame, without the round trip: the camera model's JPEG stage.
//
// A JPEG encode + decode changes pixels only in its lossy steps (colour conversion to YCbCr, 4:2:0
// chroma subsampling, the DCT and its quantisation, the inverse DCT, upsampling, conversion back);
// the Huffman coding in between is lossless, and on a noisy frame it costs more than the rest put
// together. JpegArtifacts runs only the lossy steps, in the same integer arithmetic as
// libjpeg-turbo's defaults (jpeg_set_quality with baseline tables, the islow DCT, fancy
// upsampling), so it gives the bytes of JpegRoundTrip (jpeg_codec.h), which the tests check at
// every quality and size. Frames 4 pixels wide or less (where libjpeg upsamples differently) go
// through JpegRoundTrip itself.
#include <cstdint>
#include <vector>

#include "vision/jpeg_codec.h"

namespace formsim::vision {

class JpegArtifacts {
 public:
  // `quality` in [1, 100], else formsim::Error.
  explicit JpegArtifacts(int quality);

  // `rgba`: height_px rows of width_px * 4 bytes, tightly packed; the alpha bytes are ignored
  // and come back 255. Throws formsim::Error for an empty frame or one over JPEG's 65500-pixel
  // side. Reuses scratch buffers: one object per thread.
  void apply(std::uint8_t* rgba, int width_px, int height_px);

  int quality() const { return quality_; }

  // The quantiser of one table, as libjpeg-turbo divides: a coefficient c becomes
  // sign(c) ((|c| + corr) recip >> shift), then is multiplied back by q.
  struct Quantiser {
    alignas(32) std::int32_t q[64];
    alignas(32) std::uint32_t recip[64];
    alignas(32) std::uint32_t corr[64];
    alignas(32) std::uint32_t shift[64];
  };

 private:
  int quality_;
  Quantiser luma_{}, chroma_{};
  std::vector<std::uint8_t> y_, cb_, cr_;  // padded planes (see the .cc)
  std::vector<std::uint8_t> row_cb_, row_cr_;
  std::vector<std::int32_t> colsum_, up_cb_, up_cr_;
  JpegRoundTrip narrow_;  // frames <= 4 px wide
};

}  // namespace formsim::vision
