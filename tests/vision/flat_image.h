#pragma once
// A camera frame of one opaque colour, for the camera model's tests.
#include <cstdint>

#include "core/image.h"

namespace formsim::testing {

inline ImageRgba flat_rgba(int r, int g, int b, int w, int h) {
  ImageRgba im;
  im.resize(w, h);
  for (std::size_t i = 0; i < im.pixels.size(); i += 4) {
    im.pixels[i] = static_cast<std::uint8_t>(r);
    im.pixels[i + 1] = static_cast<std::uint8_t>(g);
    im.pixels[i + 2] = static_cast<std::uint8_t>(b);
    im.pixels[i + 3] = 255;
  }
  return im;
}

}  // namespace formsim::testing
