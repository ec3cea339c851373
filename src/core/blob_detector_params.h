#pragma once
// The colour-blob detector's thresholds and noise filters (plain data: model::World holds them as
// the world's `detector` section, vision::BlobDetector applies them).
namespace formsim {

// How a colour's mask is made. threshold: every pixel with the hue, saturation_min and value_min.
// hysteresis: those pixels are seeds, and the mask is every 8-connected region of weak pixels
// (within weak_hue_tolerance_deg of the hue, weak_saturation_min, weak_value_min) that holds a
// seed, so the unlit side of a marker lit from one side joins its lit side instead of falling
// under value_min, and its noisier hue stays in (Canny's hysteresis, on colour). The opening,
// when on, opens the weak mask before the seeds are looked for. Each weak floor is at most its
// strong one.
enum class BlobMask { threshold, hysteresis };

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
  BlobMask mask = BlobMask::threshold;
  // Hysteresis only: the weak pixels' floors (each at most its strong one).
  // Measured on the demo diamond with 30-40 DN of read noise, a 3 px median and a 2 px opening:
  // the strong floors leave a marker's dim, noisier side out (a lit-side bias), these do not.
  int weak_value_min = 12;  // of 255: a marker in ambient light of 0.05 stays above
  int weak_saturation_min = 100;
  double weak_hue_tolerance_deg = 24.0;  // only regions holding a seed count, so wider is safe
};

}  // namespace formsim
