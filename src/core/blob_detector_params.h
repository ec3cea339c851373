#pragma once
// The colour-blob detector's thresholds and noise filters (plain data: model::World holds them as
// the world's `detector` section, vision::BlobDetector applies them).
namespace formsim {

struct BlobDetectorParams {
  double hue_tolerance_deg = 12.0;  // marker hues are 30 degrees apart at the closest
  int saturation_min = 140;  // of 255: rejects the grey floor, walls, the SICK and highlights
  int value_min = 50;        // of 255: a marker lit by ambient light alone stays above
  double area_min_px = 3.0;  // smaller blobs are noise
  // Noise filters, off at 0: a median blur of the picture (odd kernel, px) before the HSV
  // threshold, and a morphological opening (square kernel, px) of each colour mask after it,
  // which removes isolated noise pixels that would otherwise join the marker's blob.
  int median_px = 0;
  int open_px = 0;
};

}  // namespace formsim
