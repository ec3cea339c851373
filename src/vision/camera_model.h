#pragma once
// The CPU camera corruption model: turns the renderer's ideal pinhole RGBA picture into what a
// real camera delivers (core/camera_effects.h lists the operators and their order). OpenCV stays
// inside the .cc.
//
// Pixel convention (core/pinhole.h): continuous pixel coordinates have their origin at the
// top-left corner of the top-left pixel, so pixel (i, j) has its centre at (i + 0.5, j + 0.5).
// A scene point whose pinhole projection is p = (u, v) has normalised coordinates
// x = (u - cx) / fx, y = (v - cy) / fy; after the lens it lands at the continuous pixel coordinate
// (cx + fx x_d, cy + fy y_d) with (x_d, y_d) = distort_normalised(x, y). (OpenCV's projectPoints
// puts pixel centres at integers: its cx is ours minus 0.5.)
#include <memory>
#include <vector>

#include "core/camera_effects.h"
#include "core/image.h"
#include "core/pinhole.h"
#include "core/rng.h"

namespace formsim::vision {

// What one camera carries from frame to frame: the auto-exposure offset. One per robot camera.
struct CameraState {
  bool metered = false;           // the first frame was metered
  double auto_exposure_ev = 0.0;  // offset on top of exposure_ev, in stops
};

// One camera's pixel operators for one image size. Immutable after construction: the
// constructor precomputes the distortion remap tables, the vignetting x exposure x gain x white
// balance gain map and the gamma table.
//
// Thread safety: apply() reuses scratch buffers held inside the model, so one CameraModel must
// not be applied from two threads at once; give each thread (each robot camera) its own model.
// OpenCV may split remap/blur rows over its own threads (the result does not depend on that);
// trials call cv::setNumThreads(1), since they parallelise by processes.
//
// Operators run in the order core/camera_effects.h gives, each skipped when off: distortion
// (bilinear, with exact weights, through taps that invert distort_normalised; where the lens sees
// beyond the rendered pinhole frame, e.g. barrel corners, the pixel is black), chromatic aberration
// (a bilinear radial rescale of the red and blue planes about the principal point, edge pixels
// replicated), defocus (Gaussian), motion blur, then per value: vignetting x 2^exposure_ev x
// 2^auto_exposure x gain x white balance, shot + read noise, clip to [0, 255], gamma, one
// rounding to 8 bits; then salt-and-pepper and JPEG (jpeg_artifacts.h). With a Bayer pattern the
// per-value stage runs per photosite on the mosaic (one colour per pixel), which is rounded to 8
// bits and demosaiced by cv::demosaicing before the gamma.
//
// Auto exposure meters the noise-free signal after the optics and the fixed gains, times this
// frame's 2^auto_exposure, over the centred metering window (mean of r, g, b), unclipped.
//
// Noise: standard normals from a table of the 2^16 quantiles (to +-4.325 sigma, at unit
// variance), one 16-bit draw each.
//
// Determinism: all randomness comes from the RngStream passed in (never cv::randn), drawn in a
// fixed order: the noise of every value in row-major order (r, g, b per pixel, or one per
// photosite with a Bayer pattern; four normals per 64-bit word), then one salt-and-pepper word per
// pixel (two when the pixel is hit). Arithmetic is float, rounded to 8 bits once. The lens remap,
// the defocus blur (gaussian_blur.h) and the per-value stage give the same bits on every x86-64
// (their AVX2 and baseline paths do the same operations); OpenCV's float kernels for chromatic
// aberration and motion blur pick SIMD paths by CPU, which could change the last float bit and so,
// at an exact rounding tie, one DN: with those on, the same machine type gives identical bytes,
// whatever cv::setNumThreads says.
class CameraModel {
 public:
  // Throws std::invalid_argument for a non-positive size or focal length.
  CameraModel(const CameraEffects& effects, const Intrinsics& k, int width_px, int height_px);
  ~CameraModel();
  CameraModel(CameraModel&&) noexcept;
  CameraModel& operator=(CameraModel&&) noexcept;
  CameraModel(const CameraModel&) = delete;
  CameraModel& operator=(const CameraModel&) = delete;

  // No pixel operator is on: apply() leaves the image untouched. Frame drops and latency are not
  // pixel operators (see FrameDelayLine).
  bool is_identity() const;

  // Corrupts `image` (width_px x height_px, else std::invalid_argument) in place; alpha becomes
  // 255. `yaw_rate_rad_s`: the camera's angular velocity about its vertical axis (body yaw rate +
  // pan rate), for motion blur; positive = turning left (CCW), which moves the scene to the right
  // in the image. The blur is a centred horizontal box of |yaw_rate| * exposure_time_s * fx_px
  // pixels (the picture is the mid-exposure view), so its sign does not matter. `rng`: seeded per
  // (robot, tick) by the caller.
  void apply(ImageRgba& image, double yaw_rate_rad_s, RngStream& rng) const;
  // The same for a camera with state (auto exposure): `state` is read for this frame's exposure
  // and updated from its metering for the next frame, `frame_period_s` apart. Without auto
  // exposure the state is untouched and this is the overload above.
  void apply(ImageRgba& image, double yaw_rate_rad_s, RngStream& rng, CameraState& state,
             double frame_period_s) const;

  int width_px() const;
  int height_px() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Frame drops and latency, one per robot camera. push() takes this tick's (already corrupted)
// frame and returns the frame delivered to the software this tick, or nullptr when none arrives
// (that frame was dropped, or the latency pipeline is not filled yet): at tick t it delivers the
// frame pushed at tick t - latency_frames unless that frame was dropped. Each pushed frame is
// dropped with probability drop_prob, decided at push time by one rng.uniform01() draw (no draw
// when drop_prob is 0).
class FrameDelayLine {
 public:
  // Throws std::invalid_argument unless latency_frames >= 0 and 0 <= drop_prob <= 1.
  FrameDelayLine(int latency_frames, double drop_prob);

  // With latency 0 the result is &frame itself (no copy); otherwise it points into the line's own
  // storage. Either way it stays valid until the next push() (and, for latency 0, while `frame`
  // lives unchanged).
  const ImageRgba* push(const ImageRgba& frame, RngStream& rng);

  int latency_frames() const { return latency_frames_; }
  double drop_prob() const { return drop_prob_; }

 private:
  int latency_frames_;
  double drop_prob_;
  long long tick_ = 0;  // pushes so far
  // Ring of latency_frames + 1 slots: the frame pushed at tick t lives in slot t % size.
  std::vector<ImageRgba> slots_;
  std::vector<bool> arrived_;  // the frame in that slot was not dropped
};

}  // namespace formsim::vision
