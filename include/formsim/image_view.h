#pragma once
// A camera frame as a controller or detector sees it: RGBA8, tightly packed rows of
// stride_bytes, row 0 the top of the picture. `owner` keeps the pixels alive for as long as a
// copy of the view exists (the Python package hands it to NumPy, so that the array needs no
// copy); without an owner the pixels are only valid during the call that received the view.
#include <cstdint>
#include <memory>

namespace formsim {

struct ImageView {
  const std::uint8_t* rgba = nullptr;
  int width_px = 0;
  int height_px = 0;
  int stride_bytes = 0;
  std::shared_ptr<const void> owner;

  bool empty() const { return rgba == nullptr || width_px <= 0 || height_px <= 0; }
};

}  // namespace formsim
