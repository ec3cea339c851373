#pragma once
// CPU images. Row 0 is the top row of the picture; pixels are RGBA8, tightly packed.
#include <cstdint>
#include <vector>

#include "formsim/image_view.h"

namespace formsim {

struct ImageRgba {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // width * height * 4 bytes

  void resize(int w, int h) {
    width = w;
    height = h;
    pixels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4u, 0);
  }
  std::uint8_t* row(int y) { return pixels.data() + static_cast<std::size_t>(y) * width * 4u; }
  const std::uint8_t* row(int y) const {
    return pixels.data() + static_cast<std::size_t>(y) * width * 4u;
  }
};

// A view of `image` without an owner (valid while `image` lives unchanged).
inline ImageView view_of(const ImageRgba& image) {
  return {image.pixels.data(), image.width, image.height, image.width * 4, nullptr};
}

}  // namespace formsim
