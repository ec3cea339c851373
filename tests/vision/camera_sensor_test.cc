// The camera model's sensor-side effects against independent references: auto exposure's
// settling time against the speeds it was given, the Bayer mosaic and demosaic against OpenCV's
// cv::demosaicing called directly (and against the colour of a flat patch, which a wrong pattern
// mapping would swap), noise per photosite, and lateral chromatic aberration on a dot pattern.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "vision/camera_model.h"
#include "vision/flat_image.h"

namespace formsim::vision {
namespace {

constexpr int kW = 160, kH = 120;

Intrinsics intrinsics(int w = kW, int h = kH) {
  return Intrinsics::from_hfov(w, h, deg_to_rad(48.8));
}

ImageRgba flat(int r, int g, int b, int w = kW, int h = kH) {
  return testing::flat_rgba(r, g, b, w, h);
}

int at(const ImageRgba& im, int u, int v, int c) {
  return im.pixels[(static_cast<std::size_t>(v) * static_cast<std::size_t>(im.width) +
                    static_cast<std::size_t>(u)) *
                       4u +
                   static_cast<std::size_t>(c)];
}

double mean_of(const ImageRgba& im) {
  double s = 0.0;
  for (std::size_t i = 0; i < im.pixels.size(); i += 4)
    s += im.pixels[i] + im.pixels[i + 1] + im.pixels[i + 2];
  return s / (3.0 * im.width * im.height);
}

// ---------------------------------------------------------------------------------------------
// Auto exposure

// A step in scene brightness of S stops settles in |S| / speed seconds: the frames after the step
// are 2^(speed x dt) brighter (or darker) each until the metered mean is back at the target.
TEST(AutoExposure, StepSettlesInStopsOverSpeed) {
  CameraEffects e;
  e.auto_exposure.enabled = true;
  e.auto_exposure.target_mean_dn = 100.0;
  e.auto_exposure.up_ev_s = 4.0;    // 2 stops in 0.5 s
  e.auto_exposure.down_ev_s = 1.0;  // 2 stops in 2 s
  const double dt = 0.05;           // 20 frames per second
  const CameraModel model(e, intrinsics(), kW, kH);
  CameraState state;
  RngStream rng(1);
  const auto frame = [&](int dn) {
    ImageRgba im = flat(dn, dn, dn);
    model.apply(im, 0.0, rng, state, dt);
    return mean_of(im);
  };
  // The first frame is taken at the settled exposure: a 50 DN scene comes out at 100.
  EXPECT_NEAR(frame(50), 100.0, 0.6);
  EXPECT_NEAR(state.auto_exposure_ev, 1.0, 1e-9);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(frame(50), 100.0, 0.6);

  // A fresh camera settled on 100 DN; then the scene darkens by 2 stops (100 -> 25 DN).
  state = {};
  EXPECT_NEAR(frame(100), 100.0, 0.6);  // settles at 0 EV
  EXPECT_NEAR(state.auto_exposure_ev, 0.0, 1e-9);
  int frames_to_settle = -1;
  for (int k = 0; k < 40; ++k) {
    const double out = frame(25);
    // Frame k after the step is taken at min(k x up x dt, 2) stops.
    const double ev = std::min(k * 4.0 * dt, 2.0);
    EXPECT_NEAR(out, 25.0 * std::exp2(ev), 0.6) << "frame " << k;
    if (frames_to_settle < 0 && std::fabs(out - 100.0) < 0.6) frames_to_settle = k;
  }
  EXPECT_NEAR(frames_to_settle * dt, 2.0 / 4.0, 1e-9);  // 2 stops at 4 EV/s

  // Back to 100 DN: the exposure comes down at 1 EV/s, 2 s.
  frames_to_settle = -1;
  for (int k = 0; k < 60; ++k) {
    const double out = frame(100);
    const double ev = std::max(2.0 - k * 1.0 * dt, 0.0);
    EXPECT_NEAR(out, std::min(100.0 * std::exp2(ev), 255.0), 0.6) << "frame " << k;
    if (frames_to_settle < 0 && std::fabs(out - 100.0) < 0.6) frames_to_settle = k;
  }
  EXPECT_NEAR(frames_to_settle * dt, 2.0 / 1.0, 1e-9);
}

TEST(AutoExposure, StaysInItsLimitsAndMetersItsWindowOnly) {
  CameraEffects e;
  e.auto_exposure.enabled = true;
  e.auto_exposure.target_mean_dn = 100.0;
  e.auto_exposure.max_ev = 1.0;
  e.auto_exposure.metering_fraction = 0.5;  // the centred 80 x 60 window
  const CameraModel model(e, intrinsics(), kW, kH);
  CameraState state;
  RngStream rng(1);
  // Bright outside the window, 10 DN inside: the camera wants +3.3 EV but stops at +1.
  ImageRgba im = flat(250, 250, 250);
  for (int v = 30; v < 90; ++v)
    for (int u = 40; u < 120; ++u)
      for (int c = 0; c < 3; ++c)
        im.pixels[(static_cast<std::size_t>(v) * kW + static_cast<std::size_t>(u)) * 4 +
                  static_cast<std::size_t>(c)] = 10;
  model.apply(im, 0.0, rng, state, 0.1);
  EXPECT_DOUBLE_EQ(state.auto_exposure_ev, 1.0);
  EXPECT_EQ(at(im, 80, 60, 0), 20);
  EXPECT_EQ(at(im, 0, 0, 0), 255);  // clipped
}

// ---------------------------------------------------------------------------------------------
// Bayer

struct PatternCase {
  BayerPattern pattern;
  std::array<int, 4> cfa;  // channel of (u % 2) + 2 (v % 2)
  int code;                // OpenCV's code for this sensor layout (RGB output)
};
// OpenCV names a layout by its second row's second and third photosites (imgproc's Bayer docs).
const std::array<PatternCase, 4> kPatterns = {{
    {BayerPattern::rggb, {0, 1, 1, 2}, cv::COLOR_BayerBG2RGB},
    {BayerPattern::bggr, {2, 1, 1, 0}, cv::COLOR_BayerRG2RGB},
    {BayerPattern::grbg, {1, 0, 2, 1}, cv::COLOR_BayerGB2RGB},
    {BayerPattern::gbrg, {1, 2, 0, 1}, cv::COLOR_BayerGR2RGB},
}};

int method_offset(Demosaic d) {
  switch (d) {
    case Demosaic::vng:
      return cv::COLOR_BayerBG2RGB_VNG - cv::COLOR_BayerBG2RGB;
    case Demosaic::edge_aware:
      return cv::COLOR_BayerBG2RGB_EA - cv::COLOR_BayerBG2RGB;
    case Demosaic::bilinear:
      break;
  }
  return 0;
}

// A smooth colour picture with a few sharp edges.
ImageRgba test_picture() {
  ImageRgba im = flat(0, 0, 0);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      std::uint8_t* p = im.row(v) + 4 * u;
      p[0] = static_cast<std::uint8_t>(40 + u);
      p[1] = static_cast<std::uint8_t>(60 + v);
      p[2] = static_cast<std::uint8_t>((u > 60 && u < 90 && v > 30 && v < 70) ? 220 : 30);
    }
  return im;
}

TEST(Bayer, MatchesOpenCvDemosaicingOfTheMosaicForEveryPatternAndMethod) {
  const ImageRgba in = test_picture();
  for (const PatternCase& pc : kPatterns)
    for (const Demosaic d : {Demosaic::bilinear, Demosaic::vng, Demosaic::edge_aware}) {
      CameraEffects e;
      e.bayer = pc.pattern;
      e.demosaic = d;
      const CameraModel model(e, intrinsics(), kW, kH);
      ImageRgba out = in;
      RngStream rng(1);
      model.apply(out, 0.0, rng);
      // The reference: the mosaic built here, demosaiced by OpenCV directly.
      cv::Mat mosaic(kH, kW, CV_8UC1), rgb;
      for (int v = 0; v < kH; ++v)
        for (int u = 0; u < kW; ++u)
          mosaic.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(
              at(in, u, v, pc.cfa[static_cast<std::size_t>((u & 1) + 2 * (v & 1))]));
      cv::demosaicing(mosaic, rgb, pc.code + method_offset(d));
      int differing = 0;
      for (int v = 0; v < kH; ++v)
        for (int u = 0; u < kW; ++u)
          for (int c = 0; c < 3; ++c) differing += at(out, u, v, c) != rgb.at<cv::Vec3b>(v, u)[c];
      EXPECT_EQ(differing, 0) << "pattern " << int(pc.pattern) << " method " << int(d);
      EXPECT_NE(out.pixels, in.pixels);  // the edges fringe
    }
}

// The mapping from pattern to OpenCV code is not circular: a flat colour comes back as itself
// away from the border (a swapped pattern would swap red and blue, or mix them into green).
TEST(Bayer, FlatColourComesBackAsItself) {
  for (const PatternCase& pc : kPatterns)
    for (const Demosaic d : {Demosaic::bilinear, Demosaic::vng, Demosaic::edge_aware}) {
      CameraEffects e;
      e.bayer = pc.pattern;
      e.demosaic = d;
      const ImageRgba out = [&] {
        ImageRgba im = flat(200, 100, 30);
        RngStream rng(1);
        CameraModel(e, intrinsics(), kW, kH).apply(im, 0.0, rng);
        return im;
      }();
      for (const auto& [u, v] : {std::pair{10, 10}, std::pair{81, 60}, std::pair{150, 111}}) {
        EXPECT_EQ(at(out, u, v, 0), 200) << int(pc.pattern) << " " << int(d);
        EXPECT_EQ(at(out, u, v, 1), 100) << int(pc.pattern) << " " << int(d);
        EXPECT_EQ(at(out, u, v, 2), 30) << int(pc.pattern) << " " << int(d);
      }
    }
}

// Noise is drawn per photosite: with bilinear demosaicing, a red photosite keeps its own noisy
// value (sigma = read noise) while its green is the mean of four independent neighbours
// (sigma / 2).
TEST(Bayer, NoiseIsPerPhotosite) {
  CameraEffects e;
  e.bayer = BayerPattern::rggb;
  e.read_noise_dn = 8.0;
  const CameraModel model(e, intrinsics(), kW, kH);
  ImageRgba im = flat(100, 100, 100);
  RngStream rng(3);
  model.apply(im, 0.0, rng);
  double s_r = 0, s2_r = 0, s_g = 0, s2_g = 0, n = 0;
  for (int v = 2; v < kH - 2; v += 2)
    for (int u = 2; u < kW - 2; u += 2) {  // red sites of RGGB
      const double r = at(im, u, v, 0), g = at(im, u, v, 1);
      s_r += r;
      s2_r += r * r;
      s_g += g;
      s2_g += g * g;
      n += 1;
    }
  const double sd_r = std::sqrt(s2_r / n - (s_r / n) * (s_r / n));
  const double sd_g = std::sqrt(s2_g / n - (s_g / n) * (s_g / n));
  EXPECT_NEAR(sd_r, 8.0, 0.5);
  EXPECT_NEAR(sd_g, 4.0, 0.4);
  EXPECT_NEAR(s_r / n, 100.0, 0.5);
}

// ---------------------------------------------------------------------------------------------
// Chromatic aberration

// White dots on a grid: each channel's dot centroid moves radially from the principal point by
// (scale - 1) x its distance.
TEST(ChromaticAberration, ScalesEachChannelRadiallyAboutThePrincipalPoint) {
  constexpr int w = 320, h = 240;
  const Intrinsics k = intrinsics(w, h);
  ImageRgba im = flat(0, 0, 0, w, h);
  std::vector<Vec2> dots;
  for (int gy = 0; gy < 5; ++gy)
    for (int gx = 0; gx < 7; ++gx) dots.emplace_back(25.0 + 45.0 * gx, 22.0 + 49.0 * gy);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double s = 0.0;
      for (const Vec2& d : dots) {
        const double dx = u + 0.5 - d.x(), dy = v + 0.5 - d.y();
        s += std::exp(-(dx * dx + dy * dy) / (2.0 * 1.5 * 1.5));
      }
      for (int c = 0; c < 3; ++c)
        im.row(v)[4 * u + c] = static_cast<std::uint8_t>(std::lround(std::min(s, 1.0) * 250.0));
    }
  CameraEffects e;
  e.chromatic_scale = {1.01, 1.0, 0.985};
  const CameraModel model(e, k, w, h);
  RngStream rng(1);
  ImageRgba out = im;
  model.apply(out, 0.0, rng);
  const Vec2 pp(k.cx_px, k.cy_px);
  for (const Vec2& d : dots)
    for (int c = 0; c < 3; ++c) {
      const Vec2 expected = pp + (d - pp) * e.chromatic_scale[c];
      double s = 0, su = 0, sv = 0;
      for (int v = int(expected.y()) - 7; v <= int(expected.y()) + 7; ++v)
        for (int u = int(expected.x()) - 7; u <= int(expected.x()) + 7; ++u) {
          if (u < 0 || v < 0 || u >= w || v >= h) continue;
          const double val = at(out, u, v, c);
          s += val;
          su += val * (u + 0.5);
          sv += val * (v + 0.5);
        }
      ASSERT_GT(s, 0.0);
      const Vec2 got(su / s, sv / s);
      EXPECT_NEAR(got.x(), expected.x(), 0.1) << "dot " << d.transpose() << " channel " << c;
      EXPECT_NEAR(got.y(), expected.y(), 0.1) << "dot " << d.transpose() << " channel " << c;
    }
  // The outermost dots move by well over the tolerance (r ~ 170 px: 1.7 px red, 2.6 px blue).
  EXPECT_GT((dots.front() - pp).norm() * 0.015, 2.0);
  // Green is untouched.
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) ASSERT_EQ(at(out, u, v, 1), at(im, u, v, 1));
}

}  // namespace
}  // namespace formsim::vision
