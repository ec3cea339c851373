#include "vision/camera_model.h"

#include "vision/gaussian_blur.h"
#include "vision/jpeg_artifacts.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/normal_quantile.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace formsim::vision {
namespace {

// Standard normals from 16 random bits each: the 2^16 quantiles Phi^-1((i + 0.5) / 2^16), which
// reach +-4.325, rescaled to unit variance (they lack 0.002 % of it beyond). Every quantile is
// right to 2^-16 of probability, symmetric, zero mean; one table look-up per value, with no
// branch and no rejection: a frame's 57 600 draws take about half a ziggurat's time.
class NormalTable {
 public:
  static constexpr std::size_t kSize = std::size_t{1} << 16;

  static const NormalTable& get() {
    static const NormalTable t;
    return t;
  }

  std::array<float, kSize> z{};

 private:
  NormalTable() {
    std::array<double, kSize / 2> half{};  // the lower half; the upper is its mirror image
    double sum_sq = 0.0;
    for (std::size_t i = 0; i < kSize / 2; ++i) {
      half[i] = normal_quantile((static_cast<double>(i) + 0.5) / static_cast<double>(kSize));
      sum_sq += 2.0 * half[i] * half[i];
    }
    const double scale = 1.0 / std::sqrt(sum_sq / static_cast<double>(kSize));
    for (std::size_t i = 0; i < kSize / 2; ++i) {
      z[i] = static_cast<float>(half[i] * scale);
      z[kSize - 1 - i] = -z[i];
    }
  }
};

// Fills out[0, n) with standard normals from rng, four per 64-bit word, from its highest 16 bits
// down.
void fill_normals(RngStream& rng, float* out, std::size_t n) {
  const std::array<float, NormalTable::kSize>& t = NormalTable::get().z;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const std::uint64_t w = rng.next_u64();
    out[i] = t[w >> 48];
    out[i + 1] = t[(w >> 32) & 0xffff];
    out[i + 2] = t[(w >> 16) & 0xffff];
    out[i + 3] = t[w & 0xffff];
  }
  if (i < n) {
    const std::uint64_t w = rng.next_u64();
    for (int shift = 48; i < n; ++i, shift -= 16) out[i] = t[(w >> shift) & 0xffff];
  }
}

// Undistorted normalised point x with distort_normalised(d, x) == xd, by Newton's method from xd
// (monotone convergence for barrel and pincushion alike). False where the lens maps nothing to
// xd (beyond the fold of a strong barrel) or the solution is on the folded-back branch.
bool undistort_normalised(const LensDistortion& d, const Vec2& xd, Vec2& out) {
  double x = xd.x(), y = xd.y();
  auto step = [&](double& ex, double& ey, double& j00, double& j01, double& j11) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double dradial = d.k1 + r2 * (2.0 * d.k2 + 3.0 * r2 * d.k3);  // d radial / d r2
    ex = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x) - xd.x();
    ey = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y - xd.y();
    j00 = radial + 2.0 * x * x * dradial + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
    j01 = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;  // symmetric Jacobian
    j11 = radial + 2.0 * y * y * dradial + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
  };
  double ex = 0, ey = 0, j00 = 0, j01 = 0, j11 = 0;
  for (int it = 0; it < 50; ++it) {
    step(ex, ey, j00, j01, j11);
    const double det = j00 * j11 - j01 * j01;
    if (!(det > 0.0)) return false;
    const double dx = (j11 * ex - j01 * ey) / det;
    const double dy = (j00 * ey - j01 * ex) / det;
    x -= dx;
    y -= dy;
    if (!(x * x + y * y < 1e4)) return false;
    if (dx * dx + dy * dy < 1e-28) break;
  }
  step(ex, ey, j00, j01, j11);
  if (!(std::hypot(ex, ey) < 1e-10) || !(j00 * j11 - j01 * j01 > 0.0)) return false;
  out = {x, y};
  return true;
}

// One output pixel of the lens remap: the top-left of its four source pixels (-1: it sees
// nothing the renderer drew, so it is black) and the fractions towards the right and lower ones.
struct RemapTap {
  int src = -1;
  float fx = 0.f, fy = 0.f;
};

// The lens: RGBA bytes to RGB floats through bilinear taps, straight from the rendered bytes (no
// float copy of the picture first).
void remap_bilinear(const std::uint8_t* rgba, const std::vector<RemapTap>& taps, int step_x,
                    int step_y, float* rgb) {
  const std::size_t dx = 4 * static_cast<std::size_t>(step_x);
  const std::size_t dy = 4 * static_cast<std::size_t>(step_y);
  const RemapTap* __restrict tap = taps.data();
  const std::size_t n = taps.size();
  for (std::size_t p = 0; p < n; ++p) {
    const RemapTap t = tap[p];
    float* o = rgb + 3 * p;
    if (t.src < 0) {
      o[0] = o[1] = o[2] = 0.f;
      continue;
    }
    const std::uint8_t* a = rgba + 4 * static_cast<std::size_t>(t.src);
    const std::uint8_t* c = a + dy;
#if defined(__SSE2__)
    // The four channels of a pixel at once (the same operations, lane by lane).
    const __m128i zero = _mm_setzero_si128();
    const auto load = [&](const std::uint8_t* px) {
      std::int32_t bits = 0;
      std::memcpy(&bits, px, 4);
      const __m128i b8 = _mm_cvtsi32_si128(bits);
      return _mm_cvtepi32_ps(_mm_unpacklo_epi16(_mm_unpacklo_epi8(b8, zero), zero));
    };
    const __m128 fx = _mm_set1_ps(t.fx), fy = _mm_set1_ps(t.fy);
    const __m128 pa = load(a), pb = load(a + dx), pc = load(c), pd = load(c + dx);
    const __m128 top = _mm_add_ps(pa, _mm_mul_ps(fx, _mm_sub_ps(pb, pa)));
    const __m128 bottom = _mm_add_ps(pc, _mm_mul_ps(fx, _mm_sub_ps(pd, pc)));
    alignas(16) float v[4];
    _mm_store_ps(v, _mm_add_ps(top, _mm_mul_ps(fy, _mm_sub_ps(bottom, top))));
    o[0] = v[0];
    o[1] = v[1];
    o[2] = v[2];
#else
    for (std::size_t ch = 0; ch < 3; ++ch) {
      const float top = float(a[ch]) + t.fx * (float(a[ch + dx]) - float(a[ch]));
      const float bottom = float(c[ch]) + t.fx * (float(c[ch + dx]) - float(c[ch]));
      o[ch] = top + t.fy * (bottom - top);
    }
#endif
  }
}

#if defined(__x86_64__)
// remap_bilinear's operations for one pixel with AVX2, where b is a's right-hand neighbour: one
// 8-byte load fetches a and b (c and d), and the top and bottom rows' horizontal steps share one
// 8-lane operation. The same operations per value as the SSE path, so the same bits.
__attribute__((target("avx2"))) void remap_bilinear_avx2(const std::uint8_t* rgba,
                                                         const std::vector<RemapTap>& taps,
                                                         int step_y, float* rgb) {
  const std::size_t dy = 4 * static_cast<std::size_t>(step_y);
  // Locals, so that the float stores cannot alias the taps' vector.
  const RemapTap* __restrict tap = taps.data();
  const std::size_t n = taps.size();
  for (std::size_t p = 0; p < n; ++p) {
    const RemapTap t = tap[p];
    float* o = rgb + 3 * p;
    if (t.src < 0) {
      o[0] = o[1] = o[2] = 0.f;
      continue;
    }
    const std::uint8_t* a = rgba + 4 * static_cast<std::size_t>(t.src);
    const __m128i ab = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(a));
    const __m128i cd = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(a + dy));
    const __m128i acbd = _mm_unpacklo_epi32(ab, cd);
    const __m256 ac = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(acbd));
    const __m256 bd = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_srli_si128(acbd, 8)));
    const __m256 h = _mm256_add_ps(ac, _mm256_mul_ps(_mm256_set1_ps(t.fx), _mm256_sub_ps(bd, ac)));
    const __m128 top = _mm256_castps256_ps128(h), bottom = _mm256_extractf128_ps(h, 1);
    const __m128 v = _mm_add_ps(top, _mm_mul_ps(_mm_set1_ps(t.fy), _mm_sub_ps(bottom, top)));
    _mm_storel_pi(reinterpret_cast<__m64*>(o), v);
    _mm_store_ss(o + 2, _mm_movehl_ps(v, v));
  }
}

bool has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}
#endif

constexpr int kGammaSteps = 64;  // gamma table resolution: 1/64 DN of linear signal

// The signal after the optics, over the w x h x 3 floats: gain (vignetting x exposure x gain x
// white balance, per value), shot + read noise (one Gaussian, as their variances add), clip to
// [0, 255]; then either in place, or rounded into bytes. Flat loops the compiler vectorises.
struct PointArgs {
  float* signal;
  std::size_t count;
  const float* gain;   // per value, or null: unity
  const float* noise;  // standard normals per value, or null: no noise
  float read_sigma, read_var, shot_k;
  float scale;          // auto exposure's 2^ev on top of the gain (1 without it)
  std::uint8_t* bytes;  // the rounded values, or null: the floats stay in `signal`
};

template <bool kGain, bool kNoise, bool kShot, bool kBytes>
[[gnu::always_inline]] inline void point_stage(const PointArgs& a) {
  float* __restrict s = a.signal;
  const float* __restrict g = a.gain;
  const float* __restrict z = a.noise;
  std::uint8_t* __restrict b = a.bytes;
  // Locals, so that the byte stores cannot alias them.
  const std::size_t n = a.count;
  const float scale = a.scale, read_var = a.read_var, read_sigma = a.read_sigma, k = a.shot_k;
  for (std::size_t j = 0; j < n; ++j) {
    float v = s[j];
    if constexpr (kGain) v = v * g[j] * scale;
    // Shot and read noise as one Gaussian, their variances added: sigma^2 = read^2 + k signal.
    if constexpr (kShot)
      v += std::sqrt(read_var + k * std::max(v, 0.f)) * z[j];
    else if constexpr (kNoise)
      v += read_sigma * z[j];
    s[j] = std::min(std::max(v, 0.f), 255.f);
  }
  // A second pass: fused into the first, the compiler turns the clip into branches.
  if constexpr (kBytes)
    for (std::size_t j = 0; j < n; ++j)
      // To nearest, ties to even, as cv::saturate_cast<uchar>(float) rounds: adding 1.5 x 2^23
      // leaves the rounded value in the low mantissa bits.
      b[j] = static_cast<std::uint8_t>(std::bit_cast<std::uint32_t>(s[j] + 0x1.8p23f));
}

template <int... M>
[[gnu::always_inline]] inline void point_stage_by_mask(const PointArgs& a, int mask,
                                                       std::integer_sequence<int, M...>) {
  ((mask == M ? point_stage<(M & 1) != 0, (M & 2) != 0, (M & 4) != 0, (M & 8) != 0>(a) : void()),
   ...);
}

// One clone per instruction set: the floats are the same bits either way (no FMA is enabled, and
// sqrt is exactly rounded), AVX2 just does eight at a time. mask: gain | noise << 1 | shot << 2 |
// bytes << 3.
[[gnu::target_clones("avx2", "default")]] void run_point_stage(const PointArgs& a, int mask) {
  point_stage_by_mask(a, mask, std::make_integer_sequence<int, 16>{});
}

}  // namespace

struct CameraModel::Impl {
  CameraEffects fx;
  Intrinsics k;
  int w = 0, h = 0;
  bool identity = true;

  bool remap_on = false;
  std::vector<RemapTap> remap_taps;        // per output pixel
  int remap_step_x = 1, remap_step_y = 0;  // from a tap's source pixel to its right and lower ones
  bool chroma_on = false;
  std::array<cv::Mat, 3> chroma_map1, chroma_map2;  // per channel; empty: scale 1
  bool defocus_on = false;
  bool bayer_on = false;
  int demosaic_code = 0;              // cv::COLOR_Bayer..2RGB[_VNG|_EA]
  std::array<std::uint8_t, 4> cfa{};  // channel of the photosite (u % 2) + 2 (v % 2)
  bool ae_on = false;
  int meter_u0 = 0, meter_u1 = 0, meter_v0 = 0, meter_v1 = 0;  // window [u0, u1) x [v0, v1)
  bool gain_on = false;         // vignetting, exposure, gain or white balance
  std::vector<float> gain_map;  // per value (w x h x 3): vignetting x 2^ev x gain x wb[c]
  bool noise_on = false, shot_on = false;
  float read_sigma = 0.f, read_var = 0.f, shot_k = 0.f;
  bool gamma_on = false;
  std::vector<std::uint8_t> gamma_lut;  // index: round(clipped linear signal x kGammaSteps)
  bool salt_pepper_on = false;
  bool salt_pepper_all = false;             // probability 1
  std::uint64_t salt_pepper_threshold = 0;  // next_u64() below this hits the pixel

  // Scratch (see the thread-safety note in the header).
  mutable cv::Mat rgb8, fa, fb, motion_kx, mosaic8;
  mutable std::array<cv::Mat, 3> planes;
  mutable std::vector<float> mosaic;
  mutable std::vector<float> noise;
  mutable std::optional<GaussianBlur3> defocus;  // defocus_sigma_px > 0
  mutable std::optional<JpegArtifacts> jpeg;     // quality > 0

  // Auto exposure: this frame's gain 2^ev from `st`, which then holds the next frame's offset.
  float auto_exposure(CameraState& st, double frame_period_s) const;
  // The sensor stage on a Bayer mosaic of `fa`, demosaiced back into `fa` (8-bit values).
  void sensor_bayer(RngStream& rng, float scale) const;
};

float CameraModel::Impl::auto_exposure(CameraState& st, double frame_period_s) const {
  const AutoExposure& ae = fx.auto_exposure;
  // The metered mean at offset 0: the noise-free signal after the optics and the fixed gains.
  const float* f = fa.ptr<float>();
  double sum = 0.0;
  for (int v = meter_v0; v < meter_v1; ++v)
    for (int u = meter_u0; u < meter_u1; ++u) {
      const std::size_t j = 3 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(w) +
                                 static_cast<std::size_t>(u));
      for (std::size_t c = 0; c < 3; ++c) sum += double(f[j + c]) * double(gain_map[j + c]);
    }
  const double mean0 = sum / (3.0 * double(meter_u1 - meter_u0) * double(meter_v1 - meter_v0));
  const auto settled = [&](double mean_at_0) {
    return mean_at_0 > 0.0
               ? std::clamp(std::log2(ae.target_mean_dn / mean_at_0), ae.min_ev, ae.max_ev)
               : ae.max_ev;
  };
  if (!st.metered) {
    st.metered = true;
    st.auto_exposure_ev = settled(mean0);
  }
  const double ev = st.auto_exposure_ev;
  // The next frame's offset: towards the settled one at the limited speeds.
  const double step =
      std::clamp(settled(mean0) - ev, -ae.down_ev_s * frame_period_s, ae.up_ev_s * frame_period_s);
  st.auto_exposure_ev = std::clamp(ev + step, ae.min_ev, ae.max_ev);
  return static_cast<float>(std::exp2(ev));
}

void CameraModel::Impl::sensor_bayer(RngStream& rng, float scale) const {
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  mosaic.resize(n);
  const float* f = fa.ptr<float>();
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i =
          static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u);
      const std::size_t j = 3 * i + cfa[static_cast<std::size_t>((u & 1) + 2 * (v & 1))];
      mosaic[i] = gain_on ? f[j] * gain_map[j] * scale : f[j];
    }
  if (noise_on) {
    noise.resize(n);
    fill_normals(rng, noise.data(), n);
  }
  mosaic8.create(h, w, CV_8UC1);
  std::uint8_t* out = mosaic8.ptr<std::uint8_t>();
  for (std::size_t i = 0; i < n; ++i) {
    float s = mosaic[i];
    if (noise_on) s += std::sqrt(read_var + shot_k * std::max(s, 0.f)) * noise[i];
    out[i] = cv::saturate_cast<std::uint8_t>(std::min(std::max(s, 0.f), 255.f));
  }
  cv::demosaicing(mosaic8, rgb8, demosaic_code);
  rgb8.convertTo(fa, CV_32F);
}

CameraModel::CameraModel(const CameraEffects& effects, const Intrinsics& k, int width_px,
                         int height_px)
    : impl_(std::make_unique<Impl>()) {
  if (width_px <= 0 || height_px <= 0)
    throw std::invalid_argument("vision: camera model needs a positive image size");
  if (!(k.fx_px > 0.0) || !(k.fy_px > 0.0))
    throw std::invalid_argument("vision: camera model needs positive focal lengths");
  Impl& m = *impl_;
  m.fx = effects;
  m.k = k;
  m.w = width_px;
  m.h = height_px;
  m.identity = !effects.any_pixel_operator();
  const std::size_t n = static_cast<std::size_t>(m.w) * static_cast<std::size_t>(m.h);

  if (effects.distortion.any()) {
    m.remap_on = true;
    // For each output (distorted) pixel centre, the undistorted source position in the pinhole
    // picture, in remap coordinates (pixel centres at integers: ours - 0.5), as bilinear taps.
    m.remap_taps.assign(n, RemapTap{});  // src -1: black
    m.remap_step_x = m.w > 1 ? 1 : 0;
    m.remap_step_y = m.h > 1 ? m.w : 0;
    for (int v = 0; v < m.h; ++v) {
      for (int u = 0; u < m.w; ++u) {
        RemapTap& tap = m.remap_taps[static_cast<std::size_t>(v) * static_cast<std::size_t>(m.w) +
                                     static_cast<std::size_t>(u)];
        const Vec2 xd((u + 0.5 - k.cx_px) / k.fx_px, (v + 0.5 - k.cy_px) / k.fy_px);
        Vec2 x;
        if (!undistort_normalised(effects.distortion, xd, x)) continue;
        double sx = k.cx_px + k.fx_px * x.x() - 0.5;
        double sy = k.cy_px + k.fy_px * x.y() - 0.5;
        // Inside the rendered frame's footprint ([-0.5, w - 0.5] in these coordinates) the edge
        // pixel is used as is; beyond it the renderer saw nothing, so the pixel is black.
        if (sx < -0.5 || sx > m.w - 0.5 || sy < -0.5 || sy > m.h - 0.5) continue;
        sx = std::clamp(sx, 0.0, m.w - 1.0);
        sy = std::clamp(sy, 0.0, m.h - 1.0);
        // The top-left of the four source pixels, kept one short of the last column and row
        // so that its neighbours exist (the fraction is 1 there).
        const int x0 = std::min(static_cast<int>(sx), std::max(m.w - 2, 0));
        const int y0 = std::min(static_cast<int>(sy), std::max(m.h - 2, 0));
        tap.src = y0 * m.w + x0;
        tap.fx = static_cast<float>(sx - x0);
        tap.fy = static_cast<float>(sy - y0);
      }
    }
  }

  for (int c = 0; c < 3; ++c) {
    const double scale = effects.chromatic_scale[c];
    if (scale == 1.0) continue;
    if (!(scale > 0.0))
      throw std::invalid_argument("vision: chromatic aberration scales must be positive");
    m.chroma_on = true;
    // Channel c's picture is the scene scaled by `scale` about the principal point: the output
    // pixel centre p samples the input at pp + (p - pp) / scale (OpenCV remap coordinates).
    cv::Mat map_x(m.h, m.w, CV_32FC1), map_y(m.h, m.w, CV_32FC1);
    for (int v = 0; v < m.h; ++v)
      for (int u = 0; u < m.w; ++u) {
        map_x.at<float>(v, u) = static_cast<float>(k.cx_px + (u + 0.5 - k.cx_px) / scale - 0.5);
        map_y.at<float>(v, u) = static_cast<float>(k.cy_px + (v + 0.5 - k.cy_px) / scale - 0.5);
      }
    const auto cu = static_cast<std::size_t>(c);
    cv::convertMaps(map_x, map_y, m.chroma_map1[cu], m.chroma_map2[cu], CV_16SC2, false);
  }

  m.defocus_on = effects.defocus_sigma_px > 0.0;
  if (m.defocus_on) m.defocus.emplace(effects.defocus_sigma_px);

  if (effects.bayer != BayerPattern::none) {
    m.bayer_on = true;
    // OpenCV names a pattern by the second row's second and third photosites: an RGGB sensor is
    // its BayerBG.
    // Codes per demosaic method (bilinear, VNG, edge-aware).
    std::array<int, 3> codes{};
    switch (effects.bayer) {
      case BayerPattern::rggb:
        m.cfa = {0, 1, 1, 2};
        codes = {cv::COLOR_BayerBG2RGB, cv::COLOR_BayerBG2RGB_VNG, cv::COLOR_BayerBG2RGB_EA};
        break;
      case BayerPattern::bggr:
        m.cfa = {2, 1, 1, 0};
        codes = {cv::COLOR_BayerRG2RGB, cv::COLOR_BayerRG2RGB_VNG, cv::COLOR_BayerRG2RGB_EA};
        break;
      case BayerPattern::grbg:
        m.cfa = {1, 0, 2, 1};
        codes = {cv::COLOR_BayerGB2RGB, cv::COLOR_BayerGB2RGB_VNG, cv::COLOR_BayerGB2RGB_EA};
        break;
      case BayerPattern::gbrg:
        m.cfa = {1, 2, 0, 1};
        codes = {cv::COLOR_BayerGR2RGB, cv::COLOR_BayerGR2RGB_VNG, cv::COLOR_BayerGR2RGB_EA};
        break;
      case BayerPattern::none:
        break;
    }
    m.demosaic_code = codes[static_cast<std::size_t>(effects.demosaic)];
  }

  if (effects.auto_exposure.enabled) {
    const AutoExposure& ae = effects.auto_exposure;
    if (!(ae.metering_fraction > 0.0 && ae.metering_fraction <= 1.0) ||
        !(ae.target_mean_dn > 0.0) || !(ae.up_ev_s >= 0.0) || !(ae.down_ev_s >= 0.0) ||
        !(ae.min_ev <= ae.max_ev))
      throw std::invalid_argument("vision: bad auto exposure settings");
    m.ae_on = true;
    const auto window = [](int size, double frac, int& lo, int& hi) {
      const int span = std::clamp(static_cast<int>(std::lround(size * frac)), 1, size);
      lo = (size - span) / 2;
      hi = lo + span;
    };
    window(m.w, ae.metering_fraction, m.meter_u0, m.meter_u1);
    window(m.h, ae.metering_fraction, m.meter_v0, m.meter_v1);
  }

  std::array<double, 3> gain{};
  for (int c = 0; c < 3; ++c)
    gain[static_cast<std::size_t>(c)] =
        std::exp2(effects.exposure_ev) * effects.gain * effects.white_balance[c];
  m.gain_on = effects.auto_exposure.enabled || effects.vignetting != 0.0 ||
              std::any_of(gain.begin(), gain.end(), [](double g) { return g != 1.0; });
  if (m.gain_on) {
    m.gain_map.resize(3 * n);
    double r2_corner = 0.0;  // the farthest image corner from the principal point
    for (const double cu : {0.0, double(m.w)})
      for (const double cv : {0.0, double(m.h)})
        r2_corner =
            std::max(r2_corner, (cu - k.cx_px) * (cu - k.cx_px) + (cv - k.cy_px) * (cv - k.cy_px));
    std::size_t j = 0;
    for (int v = 0; v < m.h; ++v)
      for (int u = 0; u < m.w; ++u) {
        const double du = u + 0.5 - k.cx_px, dv = v + 0.5 - k.cy_px;
        const double vig =
            std::max(1.0 - effects.vignetting * (du * du + dv * dv) / r2_corner, 0.0);
        for (const double g : gain) m.gain_map[j++] = static_cast<float>(vig * g);
      }
  }

  m.shot_on = effects.shot_noise_dn_per_dn > 0.0;
  m.noise_on = m.shot_on || effects.read_noise_dn > 0.0;
  m.read_sigma = static_cast<float>(std::max(effects.read_noise_dn, 0.0));
  m.read_var = m.read_sigma * m.read_sigma;
  m.shot_k = static_cast<float>(std::max(effects.shot_noise_dn_per_dn, 0.0));

  if (effects.gamma != 1.0 && effects.gamma > 0.0) {
    m.gamma_on = true;
    std::vector<std::uint8_t>& lut = m.gamma_lut;
    lut.resize(255 * kGammaSteps + 1);
    for (std::size_t i = 0; i < lut.size(); ++i) {
      const double s = static_cast<double>(i) / (255.0 * kGammaSteps);
      lut[i] = static_cast<std::uint8_t>(std::lround(255.0 * std::pow(s, 1.0 / effects.gamma)));
    }
  }

  if (effects.salt_pepper_prob > 0.0) {
    m.salt_pepper_on = true;
    m.salt_pepper_all = effects.salt_pepper_prob >= 1.0;
    if (!m.salt_pepper_all)
      m.salt_pepper_threshold = static_cast<std::uint64_t>(effects.salt_pepper_prob * 0x1.0p64);
  }
  if (effects.jpeg_quality > 0) m.jpeg.emplace(std::min(effects.jpeg_quality, 100));
}

CameraModel::~CameraModel() = default;
CameraModel::CameraModel(CameraModel&&) noexcept = default;
CameraModel& CameraModel::operator=(CameraModel&&) noexcept = default;

bool CameraModel::is_identity() const { return impl_->identity; }
int CameraModel::width_px() const { return impl_->w; }
int CameraModel::height_px() const { return impl_->h; }

void CameraModel::apply(ImageRgba& image, double yaw_rate_rad_s, RngStream& rng) const {
  CameraState state;
  apply(image, yaw_rate_rad_s, rng, state, 0.0);
}

void CameraModel::apply(ImageRgba& image, double yaw_rate_rad_s, RngStream& rng, CameraState& state,
                        double frame_period_s) const {
  const Impl& m = *impl_;
  if (m.identity) return;
  if (image.width != m.w || image.height != m.h ||
      image.pixels.size() != static_cast<std::size_t>(m.w) * static_cast<std::size_t>(m.h) * 4u) {
    std::string msg = "vision: camera model for ";
    msg += std::to_string(m.w) + "x" + std::to_string(m.h) + " got a " +
           std::to_string(image.width) + "x" + std::to_string(image.height) + " image";
    throw std::invalid_argument(msg);
  }
  const std::size_t n = static_cast<std::size_t>(m.w) * static_cast<std::size_t>(m.h);
  std::uint8_t* bytes = image.pixels.data();

  // Motion blur length; under one pixel the box kernel below is a single tap, so it is skipped.
  const double blur_px = std::fabs(yaw_rate_rad_s) * m.fx.exposure_time_s * m.k.fx_px;
  const bool motion_on = m.fx.exposure_time_s > 0.0 && std::isfinite(blur_px) && blur_px > 1.0;

  const bool optics = m.remap_on || m.chroma_on || m.defocus_on || motion_on;
  cv::Mat rgba(m.h, m.w, CV_8UC4, bytes);
  if (optics || m.gain_on || m.noise_on || m.gamma_on || m.bayer_on) {
    if (m.remap_on) {
      m.fa.create(m.h, m.w, CV_32FC3);
#if defined(__x86_64__)
      if (m.remap_step_x == 1 && has_avx2())
        remap_bilinear_avx2(bytes, m.remap_taps, m.remap_step_y, m.fa.ptr<float>());
      else
#endif
        remap_bilinear(bytes, m.remap_taps, m.remap_step_x, m.remap_step_y, m.fa.ptr<float>());
    } else {
      // RGBA bytes to RGB floats (OpenCV's SIMD kernels).
      cv::cvtColor(rgba, m.rgb8, cv::COLOR_RGBA2RGB);
      m.rgb8.convertTo(m.fa, CV_32F);
    }
    if (m.chroma_on) {
      cv::split(m.fa, m.planes.data());
      for (std::size_t c = 0; c < 3; ++c) {
        if (m.chroma_map1[c].empty()) continue;
        cv::remap(m.planes[c], m.fb, m.chroma_map1[c], m.chroma_map2[c], cv::INTER_LINEAR,
                  cv::BORDER_REPLICATE);
        std::swap(m.planes[c], m.fb);
      }
      cv::merge(m.planes.data(), 3, m.fa);
    }
    if (m.defocus_on) {
      m.fb.create(m.h, m.w, CV_32FC3);
      m.defocus->apply(m.fa.ptr<float>(), m.fb.ptr<float>(), m.w, m.h);
      std::swap(m.fa, m.fb);
    }
    if (motion_on) {
      // A centred box of blur_px, each tap weighted by its pixel's overlap with the box, so
      // fractional lengths give fractional end taps.
      const double half = blur_px / 2.0;
      const int taps = static_cast<int>(std::ceil(half + 0.5)) - 1;  // each side
      m.motion_kx.create(1, 2 * taps + 1, CV_32F);
      for (int j = -taps; j <= taps; ++j) {
        const double overlap = std::min(j + 0.5, half) - std::max(j - 0.5, -half);
        m.motion_kx.at<float>(0, j + taps) = static_cast<float>(std::max(overlap, 0.0) / blur_px);
      }
      const cv::Mat ky(1, 1, CV_32F, cv::Scalar(1.0));
      cv::sepFilter2D(m.fa, m.fb, CV_32F, m.motion_kx, ky, cv::Point(-1, -1), 0.0,
                      cv::BORDER_REPLICATE);
      std::swap(m.fa, m.fb);
    }

    float ae_scale = 1.f;
    if (m.ae_on) ae_scale = m.auto_exposure(state, frame_period_s);
    if (m.bayer_on) {
      m.sensor_bayer(rng, ae_scale);
    } else {
      const std::size_t count = 3 * n;
      if (m.noise_on) {
        m.noise.resize(count);
        fill_normals(rng, m.noise.data(), count);
      }
      // Without gamma the values are rounded into bytes in the same pass.
      if (!m.gamma_on) m.rgb8.create(m.h, m.w, CV_8UC3);
      const PointArgs args{m.fa.ptr<float>(),
                           count,
                           m.gain_on ? m.gain_map.data() : nullptr,
                           m.noise_on ? m.noise.data() : nullptr,
                           m.read_sigma,
                           m.read_var,
                           m.shot_k,
                           ae_scale,
                           m.gamma_on ? nullptr : m.rgb8.ptr<std::uint8_t>()};
      run_point_stage(args, int(m.gain_on) | int(m.noise_on) << 1 |
                                int(m.noise_on && m.shot_on) << 2 | int(!m.gamma_on) << 3);
    }

    // Round once (to nearest) into the RGBA bytes; alpha becomes 255. (A demosaiced picture is
    // 8-bit already; its values index the gamma table exactly.)
    if (m.gamma_on) {
      const float* f = m.fa.ptr<float>();
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t c = 0; c < 3; ++c)
          bytes[4 * i + c] =
              m.gamma_lut[static_cast<std::size_t>(f[3 * i + c] * float(kGammaSteps) + 0.5f)];
        bytes[4 * i + 3] = 255;
      }
    } else {
      cv::cvtColor(m.rgb8, rgba, cv::COLOR_RGB2RGBA);  // writes into image.pixels
    }
  }

  if (m.salt_pepper_on) {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint8_t* px = bytes + 4 * i;
      px[3] = 255;
      const bool hit = rng.next_u64() < m.salt_pepper_threshold || m.salt_pepper_all;
      if (!hit) continue;
      const std::uint8_t v = (rng.next_u64() >> 63) ? 255 : 0;  // half salt, half pepper
      px[0] = px[1] = px[2] = v;
    }
  }

  if (m.jpeg) m.jpeg->apply(bytes, m.w, m.h);  // alpha 255
}

FrameDelayLine::FrameDelayLine(int latency_frames, double drop_prob)
    : latency_frames_(latency_frames), drop_prob_(drop_prob) {
  if (latency_frames < 0) throw std::invalid_argument("vision: latency_frames must be >= 0");
  if (!(drop_prob >= 0.0 && drop_prob <= 1.0))
    throw std::invalid_argument("vision: frame drop probability must be in [0, 1]");
  if (latency_frames > 0) {
    slots_.resize(static_cast<std::size_t>(latency_frames) + 1);
    arrived_.assign(slots_.size(), false);
  }
}

const ImageRgba* FrameDelayLine::push(const ImageRgba& frame, RngStream& rng) {
  const bool dropped = drop_prob_ > 0.0 && rng.uniform01() < drop_prob_;
  const long long t = tick_++;
  if (latency_frames_ == 0) return dropped ? nullptr : &frame;
  const auto size = static_cast<long long>(slots_.size());
  const auto in = static_cast<std::size_t>(t % size);
  if (!dropped) slots_[in] = frame;  // copy-assignment reuses the slot's buffer
  arrived_[in] = !dropped;
  if (t < latency_frames_) return nullptr;
  const auto out = static_cast<std::size_t>((t - latency_frames_) % size);
  return arrived_[out] ? &slots_[out] : nullptr;
}

}  // namespace formsim::vision
