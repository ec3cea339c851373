#pragma once
// What the camera does to the rendered picture before the blob detector sees it (Gazebo's noise
// and lens vocabulary, Webots' image effects). Plain data: model::World holds it, the vision
// module's CameraModel applies it to the RGBA readback on the CPU, so every GL driver gives the
// same corrupted image. Every operator is off at its default.
#include "core/math.h"

namespace formsim {

// Brown–Conrady lens distortion in normalised image coordinates (x = (u - cx) / fx, ...):
// x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2), and likewise for y,
// as OpenCV's projectPoints defines it.
struct LensDistortion {
  double k1 = 0.0, k2 = 0.0, k3 = 0.0, p1 = 0.0, p2 = 0.0;
  bool any() const { return k1 != 0.0 || k2 != 0.0 || k3 != 0.0 || p1 != 0.0 || p2 != 0.0; }
};

// Distorted normalised coordinates of the undistorted normalised point xy.
inline Vec2 distort_normalised(const LensDistortion& d, const Vec2& xy) {
  const double x = xy.x(), y = xy.y(), r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

// Automatic exposure: a stateful controller per camera that steers an exposure offset (EV, on top
// of exposure_ev) so that the mean of the metered region approaches target_mean_dn, at most
// up_ev_s (brightening, towards a darker scene) or down_ev_s (darkening) per second of frames,
// within [min_ev, max_ev]. The camera's first frame is metered and taken at the settled exposure
// (the camera was on before the trial); afterwards each frame uses the exposure its predecessors
// chose, so a step in scene brightness settles in |log2 step| / speed seconds.
struct AutoExposure {
  bool enabled = false;
  double target_mean_dn = 110.0;       // linear signal mean (mean of r, g, b before gamma), DN
  double metering_fraction = 1.0;      // centred window, this fraction of width and height
  double up_ev_s = 2.0;                // EV per second while the exposure rises
  double down_ev_s = 2.0;              // EV per second while it falls
  double min_ev = -6.0, max_ev = 6.0;  // limits of the offset
};

// A colour filter array: the sensor samples one colour per photosite, noise is added per
// photosite, and OpenCV's cv::demosaicing rebuilds the three channels.
enum class BayerPattern { none, rggb, bggr, grbg, gbrg };  // the top-left 2 x 2 cell, row-major
enum class Demosaic { bilinear, vng, edge_aware };         // OpenCV's BayerXX2RGB, _VNG, _EA

// CMOS rolling shutter: row r of H is exposed readout_s * r / (H - 1) after the first (top row
// first unless bottom_to_top). The renderer draws the frame as `bands` horizontal bands, each at
// its own time within the last physics tick's motion.
struct RollingShutter {
  double readout_s = 0.0;  // first to last row; 0: global shutter
  bool bottom_to_top = false;
  int bands = 8;
  bool on() const { return readout_s > 0.0; }
};

struct CameraEffects {
  LensDistortion distortion;
  // Lateral chromatic aberration: channel c's picture is scaled radially about the principal
  // point by chromatic_scale[c] (r, g, b); 1 is none.
  Vec3 chromatic_scale{1.0, 1.0, 1.0};
  AutoExposure auto_exposure;
  BayerPattern bayer = BayerPattern::none;
  Demosaic demosaic = Demosaic::bilinear;
  RollingShutter rolling_shutter;
  // Applied in this order: optics (distortion, chromatic aberration, defocus, motion blur,
  // vignetting), then the per-pixel sensor response (the Bayer mosaic when on, exposure and auto
  // exposure, gain, white balance, shot and read noise per value or photosite) clipped once to
  // [0, 255], the demosaic, then gamma, salt-and-pepper, JPEG. The rolling shutter acts in the
  // renderer, before all of them.
  double exposure_ev = 0.0;           // exposure in stops: signal x 2^ev
  double gain = 1.0;                  // linear gain on the signal
  Vec3 white_balance{1.0, 1.0, 1.0};  // per-channel (r, g, b) gains: colour temperature drift
  double vignetting = 0.0;            // relative fall-off at the image corner: 1 - v (r/r_corner)^2
  double gamma = 1.0;                 // output = 255 (signal/255)^(1/gamma)
  double read_noise_dn = 0.0;         // Gaussian read noise sigma, in DN (8-bit digital numbers)
  double shot_noise_dn_per_dn = 0.0;  // shot noise variance per DN of signal (sigma^2 = k * DN)
  double salt_pepper_prob = 0.0;      // probability that a pixel is forced to 0 or 255
  double defocus_sigma_px = 0.0;      // Gaussian defocus blur sigma, in pixels
  double exposure_time_s = 0.0;       // motion blur: the camera's angular velocity over this time
  int jpeg_quality = 0;               // 0: off; 1..100 compress and decompress at this quality
  double frame_drop_prob = 0.0;       // a frame is lost with this probability
  int latency_frames = 0;             // frames arrive this many camera ticks late

  bool any_pixel_operator() const {
    return distortion.any() || exposure_ev != 0.0 || gain != 1.0 ||
           white_balance != Vec3(1.0, 1.0, 1.0) || vignetting != 0.0 || gamma != 1.0 ||
           read_noise_dn != 0.0 || shot_noise_dn_per_dn != 0.0 || salt_pepper_prob != 0.0 ||
           defocus_sigma_px != 0.0 || exposure_time_s != 0.0 || jpeg_quality != 0 ||
           chromatic_scale != Vec3(1.0, 1.0, 1.0) || auto_exposure.enabled ||
           bayer != BayerPattern::none;
  }
};

}  // namespace formsim
