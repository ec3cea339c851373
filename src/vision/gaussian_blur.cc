#include "vision/gaussian_blur.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <utility>

namespace formsim::vision {
namespace {

using f8 = float __attribute__((vector_size(32)));  // AVX2 in its clone, two SSE halves otherwise
// The same, at any float's address: loads and stores through it are single unaligned moves (a
// memcpy of a vector went through the stack, and its two halves' reload stalled on the store).
using f8_unaligned = float __attribute__((vector_size(32), aligned(4)));

[[gnu::always_inline]] inline void load8(const float* p, f8& v) {
  v = *reinterpret_cast<const f8_unaligned*>(p);
}
[[gnu::always_inline]] inline void store8(float* p, const f8& v) {
  *reinterpret_cast<f8_unaligned*>(p) = v;
}

// out[j] = k0 c[j] + sum over t = 1..radius of k[t] (a_t[j] + b_t[j]): blocks of 32 values summed
// in registers over all taps, then the rest eight and one at a time, every value in the same
// order (so the same bits either way). tap(t) gives a_t and b_t.
template <int kVectors, class Taps>
[[gnu::always_inline]] inline void blur_block(const float* c, const float* k, int radius,
                                              std::size_t j, float* out, const Taps& tap) {
  f8 acc[kVectors];
  for (int v = 0; v < kVectors; ++v) {
    load8(c + j + 8 * v, acc[v]);
    acc[v] *= k[0];
  }
  for (int t = 1; t <= radius; ++t) {
    const auto [pa, pb] = tap(t);
    const float kt = k[t];
    for (int v = 0; v < kVectors; ++v) {
      f8 a, b;
      load8(pa + j + 8 * v, a);
      load8(pb + j + 8 * v, b);
      acc[v] += kt * (a + b);
    }
  }
  for (int v = 0; v < kVectors; ++v) store8(out + j + 8 * v, acc[v]);
}

template <class Taps>
[[gnu::always_inline]] inline void blur_line(const float* __restrict c, const float* __restrict k,
                                             int radius, std::size_t n, float* __restrict out,
                                             const Taps& tap) {
  std::size_t j = 0;
  for (; j + 32 <= n; j += 32) blur_block<4>(c, k, radius, j, out, tap);
  for (; j + 8 <= n; j += 8) blur_block<1>(c, k, radius, j, out, tap);
  for (; j < n; ++j) {
    float acc = k[0] * c[j];
    for (int t = 1; t <= radius; ++t) {
      const auto [pa, pb] = tap(t);
      acc += k[t] * (pa[j] + pb[j]);
    }
    out[j] = acc;
  }
}

// The horizontal pass of one row: src must hold 3 radius values before src[0] and after
// src[n - 1].
[[gnu::target_clones("avx2", "default")]] void blur_row(const float* src, const float* k,
                                                        int radius, std::size_t n, float* out) {
  blur_line(src, k, radius, n, out, [src](int t) { return std::pair{src - 3 * t, src + 3 * t}; });
}

// The vertical pass for one output row y: rows[r] is input row clamp(y - radius + r).
[[gnu::target_clones("avx2", "default")]] void blur_column(const float* const* rows, const float* k,
                                                           int radius, std::size_t n, float* out) {
  blur_line(rows[radius], k, radius, n, out, [rows, radius](int t) {
    return std::pair{rows[radius - t], rows[radius + t]};
  });
}

}  // namespace

GaussianBlur3::GaussianBlur3(double sigma_px) {
  if (!(sigma_px > 0.0) || !std::isfinite(sigma_px))
    throw std::invalid_argument("vision: Gaussian blur needs a positive sigma");
  // cv::GaussianBlur's kernel size for a float image, and its kernel.
  const int size = static_cast<int>(std::lround(sigma_px * 4.0 * 2.0 + 1.0)) | 1;
  const cv::Mat k = cv::getGaussianKernel(size, sigma_px, CV_32F);
  const int radius = size / 2;
  taps_.resize(static_cast<std::size_t>(radius) + 1);
  for (int t = 0; t <= radius; ++t) taps_[static_cast<std::size_t>(t)] = k.at<float>(radius + t);
}

void GaussianBlur3::apply(const float* in, float* out, int width_px, int height_px) {
  if (width_px <= 0 || height_px <= 0)
    throw std::invalid_argument("vision: Gaussian blur needs a non-empty image");
  const int r = radius_px();
  const auto w = static_cast<std::size_t>(width_px), h = static_cast<std::size_t>(height_px);
  const std::size_t n = 3 * w, pad = 3 * static_cast<std::size_t>(r);
  row_.resize(n + 2 * pad);
  mid_.resize(n * h);
  for (std::size_t y = 0; y < h; ++y) {
    const float* src = in + y * n;
    for (std::size_t i = 0; i < pad; i += 3) {
      std::copy(src, src + 3, row_.begin() + static_cast<std::ptrdiff_t>(i));
      std::copy(src + n - 3, src + n, row_.begin() + static_cast<std::ptrdiff_t>(pad + n + i));
    }
    std::copy(src, src + n, row_.begin() + static_cast<std::ptrdiff_t>(pad));
    blur_row(row_.data() + pad, taps_.data(), r, n, mid_.data() + y * n);
  }
  rows_.resize(2 * static_cast<std::size_t>(r) + 1);
  for (int y = 0; y < height_px; ++y) {
    for (int t = -r; t <= r; ++t)
      rows_[static_cast<std::size_t>(t + r)] =
          mid_.data() + static_cast<std::size_t>(std::clamp(y + t, 0, height_px - 1)) * n;
    blur_column(rows_.data(), taps_.data(), r, n, out + static_cast<std::size_t>(y) * n);
  }
}

}  // namespace formsim::vision
