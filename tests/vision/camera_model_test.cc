// The camera corruption model against independent references: measured noise statistics, OpenCV's
// own projectPoints for the lens, closed forms for blur widths, vignetting and the tone curve.
#include "vision/camera_model.h"
#include "vision/flat_image.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace formsim::vision {
namespace {

constexpr int kW = 320, kH = 240;

Intrinsics intrinsics() { return Intrinsics::from_hfov(kW, kH, deg_to_rad(60.0)); }

ImageRgba flat(int r, int g, int b, int w = kW, int h = kH) {
  return testing::flat_rgba(r, g, b, w, h);
}

std::uint8_t& at(ImageRgba& im, int u, int v, int c) {
  return im.pixels[(static_cast<std::size_t>(v) * static_cast<std::size_t>(im.width) +
                    static_cast<std::size_t>(u)) *
                       4u +
                   static_cast<std::size_t>(c)];
}
int at(const ImageRgba& im, int u, int v, int c) {
  return im.pixels[(static_cast<std::size_t>(v) * static_cast<std::size_t>(im.width) +
                    static_cast<std::size_t>(u)) *
                       4u +
                   static_cast<std::size_t>(c)];
}

ImageRgba corrupt(const CameraEffects& e, ImageRgba im, double yaw_rate_rad_s = 0.0,
                  std::uint64_t seed = 1) {
  const CameraModel model(e, intrinsics(), im.width, im.height);
  RngStream rng(seed);
  model.apply(im, yaw_rate_rad_s, rng);
  return im;
}

struct Moments {
  double mean = 0.0, var = 0.0;
};
Moments channel_moments(const ImageRgba& im, int c) {
  double s = 0.0, s2 = 0.0;
  const double n = static_cast<double>(im.width) * im.height;
  for (std::size_t i = static_cast<std::size_t>(c); i < im.pixels.size(); i += 4) {
    s += im.pixels[i];
    s2 += double(im.pixels[i]) * im.pixels[i];
  }
  const double mean = s / n;
  return {mean, s2 / n - mean * mean};
}

bool all_alpha_255(const ImageRgba& im) {
  for (std::size_t i = 3; i < im.pixels.size(); i += 4)
    if (im.pixels[i] != 255) return false;
  return true;
}

TEST(CameraModel, DefaultEffectsAreIdentity) {
  ImageRgba im;
  im.resize(kW, kH);
  RngStream fill(7);
  for (auto& b : im.pixels) b = static_cast<std::uint8_t>(fill.next_u64() >> 56);  // alpha too
  const ImageRgba before = im;
  const CameraModel model(CameraEffects{}, intrinsics(), kW, kH);
  EXPECT_TRUE(model.is_identity());
  RngStream rng(1);
  model.apply(im, 3.0, rng);
  EXPECT_EQ(im.pixels, before.pixels);

  // Drops and latency are not pixel operators.
  CameraEffects e;
  e.frame_drop_prob = 0.5;
  e.latency_frames = 3;
  EXPECT_TRUE(CameraModel(e, intrinsics(), kW, kH).is_identity());
  e.read_noise_dn = 1.0;
  EXPECT_FALSE(CameraModel(e, intrinsics(), kW, kH).is_identity());
}

TEST(CameraModel, RejectsWrongImageSize) {
  CameraEffects e;
  e.gain = 2.0;
  const CameraModel model(e, intrinsics(), kW, kH);
  ImageRgba im = flat(10, 10, 10, kW / 2, kH);
  RngStream rng(1);
  EXPECT_THROW(model.apply(im, 0.0, rng), std::invalid_argument);
  EXPECT_THROW(CameraModel(e, intrinsics(), 0, kH), std::invalid_argument);
}

TEST(CameraModel, ReadNoiseHasTheSetSigma) {
  for (const double sigma : {4.0, 10.0, 20.0}) {
    CameraEffects e;
    e.read_noise_dn = sigma;
    const ImageRgba im = corrupt(e, flat(128, 128, 128), 0.0, 42);
    EXPECT_TRUE(all_alpha_255(im));
    for (int c = 0; c < 3; ++c) {
      const Moments m = channel_moments(im, c);
      // Rounding to integers adds 1/12 DN^2.
      const double expected_sd = std::sqrt(sigma * sigma + 1.0 / 12.0);
      EXPECT_NEAR(std::sqrt(m.var), expected_sd, 0.05 * sigma) << "sigma " << sigma << " c " << c;
      EXPECT_NEAR(m.mean, 128.0, 0.5) << "sigma " << sigma << " c " << c;
    }
  }
}

TEST(CameraModel, ReadNoiseIsGaussianInTheTails) {
  const double sigma = 20.0;
  CameraEffects e;
  e.read_noise_dn = sigma;
  const ImageRgba im = corrupt(e, flat(128, 128, 128), 0.0, 5);
  const double n = 3.0 * kW * kH;
  // The rounded value d differs from 128 by more than k DN when |noise| >= k + 0.5.
  for (const int k : {0, 20, 40, 60, 70, 80}) {
    double count = 0.0, above = 0.0;
    for (std::size_t i = 0; i < im.pixels.size(); ++i) {
      const int d = int(im.pixels[i]) - 128;
      if (i % 4 != 3 && std::abs(d) > k) {
        count += 1.0;
        if (d > 0) above += 1.0;
      }
    }
    const double p = std::erfc((k + 0.5) / (sigma * std::sqrt(2.0)));
    EXPECT_NEAR(count / n, p, 4.0 * std::sqrt(p * (1.0 - p) / n) + 1e-5) << "k " << k;
    // Both tails: as many above as below.
    EXPECT_NEAR(above, count / 2, 4.0 * std::sqrt(count / 4) + 1.0) << "k " << k;
  }
  // The normals are the 2^16 quantiles, which end at +-4.325 sigma (camera_model.h).
  int largest = 0;
  for (std::size_t i = 0; i < im.pixels.size(); ++i)
    if (i % 4 != 3) largest = std::max(largest, std::abs(int(im.pixels[i]) - 128));
  EXPECT_LE(largest, static_cast<int>(std::ceil(4.325 * sigma + 0.5)));
  EXPECT_GE(largest, static_cast<int>(3.5 * sigma));
}

TEST(CameraModel, ShotNoiseVarianceScalesWithSignal) {
  CameraEffects e;
  e.shot_noise_dn_per_dn = 0.5;
  const ImageRgba dark = corrupt(e, flat(50, 50, 50), 0.0, 3);
  const ImageRgba bright = corrupt(e, flat(200, 200, 200), 0.0, 4);
  for (int c = 0; c < 3; ++c) {
    const double v_dark = channel_moments(dark, c).var - 1.0 / 12.0;
    const double v_bright = channel_moments(bright, c).var - 1.0 / 12.0;
    EXPECT_NEAR(v_bright / v_dark, 200.0 / 50.0, 0.1 * 4.0) << "c " << c;
    EXPECT_NEAR(v_dark, 0.5 * 50.0, 0.1 * 25.0);
    EXPECT_NEAR(v_bright, 0.5 * 200.0, 0.1 * 100.0);
    EXPECT_NEAR(channel_moments(bright, c).mean, 200.0, 0.5);
  }
}

// A bright Gaussian dot at the continuous pixel coordinate p on black.
ImageRgba dot_at(const Vec2& p) {
  ImageRgba im = flat(0, 0, 0);
  const double s = 1.2;
  for (int v = int(p.y()) - 6; v <= int(p.y()) + 6; ++v)
    for (int u = int(p.x()) - 6; u <= int(p.x()) + 6; ++u) {
      const double du = u + 0.5 - p.x(), dv = v + 0.5 - p.y();
      const double val = 250.0 * std::exp(-(du * du + dv * dv) / (2 * s * s));
      for (int c = 0; c < 3; ++c) at(im, u, v, c) = static_cast<std::uint8_t>(std::lround(val));
    }
  return im;
}

// Intensity-weighted centroid in continuous pixel coordinates (centres at +0.5).
Vec2 centroid(const ImageRgba& im) {
  double s = 0, su = 0, sv = 0;
  for (int v = 0; v < im.height; ++v)
    for (int u = 0; u < im.width; ++u) {
      const double w = at(im, u, v, 1);
      s += w;
      su += w * (u + 0.5);
      sv += w * (v + 0.5);
    }
  return {su / s, sv / s};
}

TEST(CameraModel, DistortionMatchesOpenCvProjectPoints) {
  const Intrinsics k = intrinsics();
  // OpenCV puts pixel centres at integers, so its principal point is ours minus 0.5.
  const cv::Matx33d K(k.fx_px, 0, k.cx_px - 0.5, 0, k.fy_px, k.cy_px - 0.5, 0, 0, 1);
  // Points in our camera frame C (x forward, y left, z up).
  const std::vector<Vec3> points_C{{2.0, 0.0, 0.0},    {1.0, -0.3, 0.2}, {1.5, 0.65, 0.45},
                                   {1.0, -0.5, -0.37}, {3.0, 0.6, -1.2}, {1.0, 0.1, 0.05},
                                   {1.0, 0.52, 0.0}};
  struct Lens {
    LensDistortion d;
    const char* name;
  };
  const std::vector<Lens> lenses{
      {{-0.28, 0.07, 0.01, 0.002, -0.0015}, "barrel"},
      {{0.15, -0.02, 0.0, -0.003, 0.002}, "pincushion"},
  };
  for (const Lens& lens : lenses) {
    CameraEffects e;
    e.distortion = lens.d;
    const CameraModel model(e, k, kW, kH);
    const cv::Mat dist =
        (cv::Mat_<double>(1, 5) << lens.d.k1, lens.d.k2, lens.d.p1, lens.d.p2, lens.d.k3);
    std::vector<cv::Point3d> object;
    for (const Vec3& p : points_C) object.emplace_back(-p.y(), -p.z(), p.x());
    std::vector<cv::Point2d> projected;
    cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, projected);
    for (std::size_t i = 0; i < points_C.size(); ++i) {
      const Vec2 pinhole = project_C(k, points_C[i]);
      ImageRgba im = dot_at(pinhole);
      RngStream rng(1);
      model.apply(im, 0.0, rng);
      const Vec2 c = centroid(im);
      // OpenCV's pixel index coordinates back to ours.
      const Vec2 expected(projected[i].x + 0.5, projected[i].y + 0.5);
      EXPECT_NEAR(c.x(), expected.x(), 0.5) << lens.name << " point " << i;
      EXPECT_NEAR(c.y(), expected.y(), 0.5) << lens.name << " point " << i;
      // The lens really moved the dot (not a vacuous pass) except on the axis.
      if ((pinhole - Vec2(k.cx_px, k.cy_px)).norm() > 50.0) {
        EXPECT_GT((expected - pinhole).norm(), 0.5) << lens.name << " point " << i;
      }
    }
  }
}

TEST(CameraModel, BarrelCornersBeyondTheRenderedFrameAreBlack) {
  CameraEffects e;
  e.distortion.k1 = -0.05;
  const ImageRgba barrel = corrupt(e, flat(200, 200, 200));
  EXPECT_EQ(at(barrel, 0, 0, 0), 0);  // its source lies outside the pinhole frame
  EXPECT_EQ(at(barrel, kW - 1, kH - 1, 2), 0);
  EXPECT_EQ(at(barrel, kW / 2, kH / 2, 0), 200);  // the centre is untouched
  EXPECT_EQ(at(barrel, kW / 2, 8, 0), 200);       // near the top edge it still sees the frame
  EXPECT_TRUE(all_alpha_255(barrel));
  // Pincushion looks inside the frame everywhere: no black, and a flat field stays flat.
  e.distortion.k1 = 0.05;
  const ImageRgba pincushion = corrupt(e, flat(200, 200, 200));
  EXPECT_EQ(pincushion.pixels, flat(200, 200, 200).pixels);
}

struct LineProfile {
  double centroid = 0, width_moment = 0, flux = 0;
  int half_max_columns = 0;
};
LineProfile line_profile(const ImageRgba& im, int row) {
  LineProfile p;
  double su = 0, su2 = 0, peak = 0;
  for (int u = 0; u < im.width; ++u) {
    const double w = at(im, u, row, 0);
    p.flux += w;
    su += w * u;
    su2 += w * u * u;
    peak = std::max(peak, w);
  }
  p.centroid = su / p.flux;
  const double var = su2 / p.flux - p.centroid * p.centroid;
  // A box of length L sampled over unit pixels has variance (L^2 + 1) / 12.
  p.width_moment = std::sqrt(std::max(12.0 * var - 1.0, 0.0));
  for (int u = 0; u < im.width; ++u)
    if (at(im, u, row, 0) >= peak / 2.0) ++p.half_max_columns;
  return p;
}

TEST(CameraModel, MotionBlurSpreadsAVerticalLineByRateTimesExposureTimesFx) {
  ImageRgba line = flat(0, 0, 0);
  for (int v = 0; v < kH; ++v)
    for (int c = 0; c < 3; ++c) at(line, 160, v, c) = 255;
  const double fx = intrinsics().fx_px;
  struct Case {
    double rate_rad_s, exposure_s;
  };
  for (const Case& cs : {Case{1.0, 0.02}, Case{-2.5, 0.01}, Case{0.5, 0.1}, Case{4.0, 0.003}}) {
    CameraEffects e;
    e.exposure_time_s = cs.exposure_s;
    const ImageRgba im = corrupt(e, line, cs.rate_rad_s);
    const double blur_px = std::fabs(cs.rate_rad_s) * cs.exposure_s * fx;
    for (const int row : {0, 120, kH - 1}) {
      const LineProfile p = line_profile(im, row);
      EXPECT_NEAR(p.width_moment, blur_px, 1.0) << "rate " << cs.rate_rad_s;
      EXPECT_NEAR(p.half_max_columns, blur_px, 1.0) << "rate " << cs.rate_rad_s;
      EXPECT_NEAR(p.centroid, 160.0, 0.1);              // centred on the mid-exposure view
      EXPECT_NEAR(p.flux, 255.0, 0.5 * (blur_px + 2));  // light is conserved up to rounding
    }
  }
  // No rotation: no blur at all.
  CameraEffects e;
  e.exposure_time_s = 0.05;
  EXPECT_FALSE(CameraModel(e, intrinsics(), kW, kH).is_identity());
  EXPECT_EQ(corrupt(e, line, 0.0).pixels, line.pixels);
}

TEST(CameraModel, VignettingDarkensTheCornersTo1MinusV) {
  for (const double v : {0.3, 0.6}) {
    CameraEffects e;
    e.vignetting = v;
    const ImageRgba im = corrupt(e, flat(200, 200, 200));
    const double centre = at(im, kW / 2, kH / 2, 1);
    EXPECT_EQ(centre, 200);
    const std::vector<std::pair<int, int>> corners{
        {0, 0}, {kW - 1, 0}, {0, kH - 1}, {kW - 1, kH - 1}};
    for (const auto& [u, w] : corners) {
      EXPECT_NEAR(at(im, u, w, 1) / centre, 1.0 - v, 0.02 * (1.0 - v)) << "v " << v;
    }
    // Exact value at one pixel: gain 1 - v (r / r_corner)^2 from the pixel centre.
    const double du = 40.5 - 160.0, dv = 30.5 - 120.0;
    const double g = 1.0 - v * (du * du + dv * dv) / (160.0 * 160.0 + 120.0 * 120.0);
    EXPECT_EQ(at(im, 40, 30, 0), std::lround(200.0 * g));
  }
}

// Rounds a value that the test knows is not near a rounding tie.
long safe_round(double x) {
  const double frac = x - std::floor(x);
  EXPECT_GT(std::fabs(frac - 0.5), 0.01) << x << " is too close to a tie for an exact test";
  return std::lround(x);
}

TEST(CameraModel, ExposureGainWhiteBalanceGammaAndSaturation) {
  {
    CameraEffects e;
    e.exposure_ev = 0.5;
    e.gain = 1.1;
    e.white_balance = {1.2, 1.0, 0.8};
    const ImageRgba im = corrupt(e, flat(60, 100, 200));
    const double g = std::sqrt(2.0) * 1.1;
    EXPECT_EQ(at(im, 5, 5, 0), safe_round(60 * g * 1.2));
    EXPECT_EQ(at(im, 5, 5, 1), safe_round(100 * g));
    EXPECT_EQ(at(im, 5, 5, 2), safe_round(200 * g * 0.8));
    EXPECT_TRUE(all_alpha_255(im));
  }
  {  // Saturation: brighter than 255 clips.
    CameraEffects e;
    e.exposure_ev = 1.0;
    e.white_balance = {1.0, 0.5, 1.0};
    const ImageRgba im = corrupt(e, flat(100, 200, 200));
    EXPECT_EQ(at(im, 7, 9, 0), 200);
    EXPECT_EQ(at(im, 7, 9, 1), 200);
    EXPECT_EQ(at(im, 7, 9, 2), 255);
  }
  {  // Gamma alone, and after a gain.
    CameraEffects e;
    e.gamma = 2.2;
    const ImageRgba im = corrupt(e, flat(30, 100, 250));
    for (const auto& [c, in] : std::vector<std::pair<int, int>>{{0, 30}, {1, 100}, {2, 250}})
      EXPECT_EQ(at(im, 3, 3, c), safe_round(255.0 * std::pow(in / 255.0, 1.0 / 2.2)));
    e.gain = 1.3;
    const ImageRgba im2 = corrupt(e, flat(30, 100, 250));
    EXPECT_EQ(at(im2, 3, 3, 0), safe_round(255.0 * std::pow(30 * 1.3 / 255.0, 1.0 / 2.2)));
    EXPECT_EQ(at(im2, 3, 3, 1), safe_round(255.0 * std::pow(100 * 1.3 / 255.0, 1.0 / 2.2)));
    EXPECT_EQ(at(im2, 3, 3, 2), 255);
    e.gamma = 0.5;  // gamma < 1 darkens
    const ImageRgba im3 = corrupt(e, flat(30, 100, 250));
    EXPECT_EQ(at(im3, 3, 3, 1), safe_round(255.0 * std::pow(100 * 1.3 / 255.0, 2.0)));
  }
}

TEST(CameraModel, SaltAndPepperHitsTheSetFraction) {
  const double p = 0.05;
  CameraEffects e;
  e.salt_pepper_prob = p;
  const ImageRgba im = corrupt(e, flat(128, 100, 60), 0.0, 9);
  double salt = 0, pepper = 0, other = 0;
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      const int r = at(im, u, v, 0), g = at(im, u, v, 1), b = at(im, u, v, 2);
      if (r == 255 && g == 255 && b == 255)
        salt += 1;
      else if (r == 0 && g == 0 && b == 0)
        pepper += 1;
      else if (r != 128 || g != 100 || b != 60)
        other += 1;
    }
  const double n = double(kW) * kH;
  EXPECT_EQ(other, 0);
  EXPECT_NEAR(salt + pepper, n * p, 3.0 * std::sqrt(n * p * (1 - p)));
  const double hit = salt + pepper;
  EXPECT_NEAR(salt, hit / 2, 3.0 * std::sqrt(hit / 4));
  EXPECT_TRUE(all_alpha_255(im));

  e.salt_pepper_prob = 1.0;
  const ImageRgba all = corrupt(e, flat(128, 100, 60));
  for (int v = 0; v < kH; v += 7)
    for (int u = 0; u < kW; u += 5) EXPECT_TRUE(at(all, u, v, 0) == 0 || at(all, u, v, 0) == 255);
}

// 10-90 % rise distance of a dark-to-bright step along row `row`, by linear interpolation.
double rise_width_px(const ImageRgba& im, int row, double lo, double hi) {
  auto crossing = [&](double level) {
    for (int u = 1; u < im.width; ++u) {
      const double a = at(im, u - 1, row, 1), b = at(im, u, row, 1);
      if (a < level && b >= level) return u - 1 + (level - a) / (b - a);
    }
    return -1.0;
  };
  return crossing(lo + 0.9 * (hi - lo)) - crossing(lo + 0.1 * (hi - lo));
}

TEST(CameraModel, DefocusWidensAStepEdgeBy2_56Sigma) {
  ImageRgba step = flat(20, 20, 20);
  for (int v = 0; v < kH; ++v)
    for (int u = kW / 2; u < kW; ++u)
      for (int c = 0; c < 3; ++c) at(step, u, v, c) = 220;
  EXPECT_LT(rise_width_px(step, 100, 20, 220), 1.0);
  double previous = 0.0;
  for (const double sigma : {1.5, 3.0, 5.0}) {
    CameraEffects e;
    e.defocus_sigma_px = sigma;
    const ImageRgba im = corrupt(e, step);
    const double width = rise_width_px(im, 100, 20, 220);
    EXPECT_NEAR(width, 2.563 * sigma, 0.15 * 2.563 * sigma) << "sigma " << sigma;
    EXPECT_GT(width, previous);
    previous = width;
  }
}

double psnr_db(const ImageRgba& a, const ImageRgba& b) {
  double se = 0.0, n = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    if (i % 4 == 3) continue;
    const double d = double(a.pixels[i]) - b.pixels[i];
    se += d * d;
    n += 1;
  }
  return 10.0 * std::log10(255.0 * 255.0 / (se / n));
}

TEST(CameraModel, JpegLosesLittleAtHighQualityMoreAtLowAndIsDeterministic) {
  ImageRgba smooth;
  smooth.resize(kW, kH);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      at(smooth, u, v, 0) = static_cast<std::uint8_t>(128 + 100 * std::sin(2 * kPi * u / 80.0));
      at(smooth, u, v, 1) = static_cast<std::uint8_t>(128 + 100 * std::cos(2 * kPi * v / 60.0));
      at(smooth, u, v, 2) = static_cast<std::uint8_t>(40 + (u + v) / 3);
      at(smooth, u, v, 3) = 255;
    }
  CameraEffects e;
  e.jpeg_quality = 90;
  const ImageRgba q90 = corrupt(e, smooth);
  e.jpeg_quality = 10;
  const ImageRgba q10 = corrupt(e, smooth);
  const double p90 = psnr_db(smooth, q90), p10 = psnr_db(smooth, q10);
  EXPECT_GT(p90, 30.0);
  EXPECT_LT(p10, p90);
  EXPECT_NE(q90.pixels, smooth.pixels);  // it really went through the codec
  EXPECT_TRUE(all_alpha_255(q10));
  e.jpeg_quality = 90;
  EXPECT_EQ(corrupt(e, smooth).pixels, q90.pixels);
}

CameraEffects everything() {
  CameraEffects e;
  e.distortion.k1 = -0.1;
  e.distortion.p1 = 0.001;
  e.exposure_ev = 0.3;
  e.white_balance = {1.05, 1.0, 0.93};
  e.vignetting = 0.3;
  e.gamma = 1.8;
  e.read_noise_dn = 8.0;
  e.shot_noise_dn_per_dn = 0.5;
  e.salt_pepper_prob = 0.002;
  e.defocus_sigma_px = 0.8;
  e.exposure_time_s = 0.01;
  e.jpeg_quality = 80;
  return e;
}

TEST(CameraModel, SameSeedSameBytesDifferentSeedDifferentBytes) {
  ImageRgba scene = dot_at({100.3, 80.7});
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW / 3; ++u) at(scene, u, v, 2) = 180;
  const CameraModel model(everything(), intrinsics(), kW, kH);
  auto run = [&](std::uint64_t seed) {
    ImageRgba im = scene;
    RngStream rng = RngStream::for_purpose(seed, 0, 2, "camera");
    model.apply(im, 1.5, rng);
    return im;
  };
  const ImageRgba a = run(11), b = run(11), c = run(12);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(a.pixels, c.pixels);
  EXPECT_NE(a.pixels, scene.pixels);
  // A moved-from model still works through its new owner.
  CameraModel moved(everything(), intrinsics(), kW, kH);
  CameraModel other = std::move(moved);
  ImageRgba im = scene;
  RngStream rng = RngStream::for_purpose(11, 0, 2, "camera");
  other.apply(im, 1.5, rng);
  EXPECT_EQ(im.pixels, a.pixels);
}

ImageRgba numbered(int t) {
  ImageRgba im = flat(t % 256, (t / 256) % 256, 0, 4, 3);
  return im;
}
int number_of(const ImageRgba& im) { return im.pixels[0] + 256 * im.pixels[1]; }

TEST(FrameDelayLine, LatencyDeliversTheFrameFromKTicksAgo) {
  for (const int k : {1, 3}) {
    FrameDelayLine line(k, 0.0);
    RngStream rng(1);
    for (int t = 0; t < 50; ++t) {
      const ImageRgba f = numbered(t);
      const ImageRgba* out = line.push(f, rng);
      if (t < k) {
        EXPECT_EQ(out, nullptr) << "k " << k << " t " << t;
      } else {
        ASSERT_NE(out, nullptr) << "k " << k << " t " << t;
        EXPECT_EQ(number_of(*out), t - k);
      }
    }
  }
}

TEST(FrameDelayLine, DropsAtTheSetRate) {
  const int n = 2000;
  const double p = 0.3;
  for (const int k : {0, 2}) {
    FrameDelayLine line(k, p);
    RngStream rng = RngStream::for_purpose(3, 0, 1, "frame-drop");
    int delivered = 0;
    for (int t = 0; t < n; ++t) {
      const ImageRgba f = numbered(t);
      if (const ImageRgba* out = line.push(f, rng)) {
        ++delivered;
        EXPECT_EQ(number_of(*out), t - k);
      }
    }
    const double frames = n - k;
    EXPECT_NEAR(frames - delivered, frames * p, 3.0 * std::sqrt(frames * p * (1 - p)));
  }
}

TEST(FrameDelayLine, NoDropNoLatencyPassesTheFrameThrough) {
  FrameDelayLine line(0, 0.0);
  RngStream rng(1);
  for (int t = 0; t < 5; ++t) {
    const ImageRgba f = numbered(t);
    EXPECT_EQ(line.push(f, rng), &f);
  }
  EXPECT_THROW(FrameDelayLine(-1, 0.0), std::invalid_argument);
  EXPECT_THROW(FrameDelayLine(0, 1.5), std::invalid_argument);
}

}  // namespace
}  // namespace formsim::vision
