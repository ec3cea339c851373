// vision::BlobDetector on a small RGBA image of fuzz-chosen size (up to 64 x 64) with detector
// parameters in the ranges the world schema accepts (either mask) and up to 8 targets, each of
// one hue or two (a two-band marker); the rest of the input is the pixels (zero when it runs
// out). Checks what callers rely on: at most one blob per target, in target order, inside the
// image.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vision/blob_detector.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace formsim;
  FuzzedDataProvider in(data, size);
  ImageRgba image;
  image.resize(in.ConsumeIntegralInRange(1, 64), in.ConsumeIntegralInRange(1, 64));

  BlobDetectorParams p;  // ranges as in io/world_schema.cc's detector section
  p.hue_tolerance_deg = in.ConsumeFloatingPointInRange(0.001, 90.0);
  p.saturation_min = in.ConsumeIntegralInRange(0, 255);
  p.value_min = in.ConsumeIntegralInRange(0, 255);
  p.area_min_px = in.ConsumeFloatingPointInRange(0.0, 5000.0);
  const int median = in.ConsumeIntegralInRange(0, 7);  // 0 or odd 3..15
  p.median_px = median == 0 ? 0 : 2 * median + 1;
  p.open_px = in.ConsumeIntegralInRange(0, 15);
  if (in.ConsumeBool()) {  // the whole schema range: the detector caps each weak floor itself
    p.mask = BlobMask::hysteresis;
    p.weak_value_min = in.ConsumeIntegralInRange(0, 255);
    p.weak_saturation_min = in.ConsumeIntegralInRange(0, 255);
    p.weak_hue_tolerance_deg = in.ConsumeFloatingPointInRange(0.001, 90.0);
  }

  std::vector<vision::ColorTarget> targets(in.ConsumeIntegralInRange(0, 8));
  for (std::size_t i = 0; i < targets.size(); ++i) {
    targets[i].id = static_cast<int>(i) + 1;
    targets[i].hue_deg = in.ConsumeFloatingPointInRange(0.0, 360.0);
    if (in.ConsumeBool())  // a two-band marker
      targets[i].lower_hue_deg = in.ConsumeFloatingPointInRange(0.0, 360.0);
  }
  const std::vector<std::uint8_t> px = in.ConsumeRemainingBytes<std::uint8_t>();
  for (std::size_t i = 0; i < px.size() && i < image.pixels.size(); ++i) image.pixels[i] = px[i];

  vision::BlobDetector detector(p);
  std::vector<Blob> blobs;
  for (int pass = 0; pass < 2; ++pass) {  // the second pass reuses the detector's buffers
    blobs.clear();
    detector.detect(image, targets, blobs);
    if (blobs.size() > targets.size()) __builtin_trap();
    int last_id = 0;
    for (const Blob& b : blobs) {
      if (b.color_id <= last_id || b.color_id > static_cast<int>(targets.size())) __builtin_trap();
      last_id = b.color_id;
      if (b.left_px < 0 || b.top_px < 0 || b.right_px > image.width || b.bottom_px > image.height ||
          b.left_px >= b.right_px || b.top_px >= b.bottom_px)
        __builtin_trap();
      if (!(b.cx_px >= b.left_px && b.cx_px <= b.right_px && b.cy_px >= b.top_px &&
            b.cy_px <= b.bottom_px))
        __builtin_trap();
    }
  }
  return 0;
}
