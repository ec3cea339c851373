#include "vision/jpeg_artifacts.h"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstring>

#include "formsim/error.h"

namespace formsim::vision {
namespace {

// Eight 32-bit lanes (GCC vector extensions: AVX2 where the clone below has it, SSE otherwise).
// All arithmetic is integer, so every instruction set gives the same bytes.
using v8 = std::int32_t __attribute__((vector_size(32)));
using v8u = std::uint32_t __attribute__((vector_size(32)));
using v32b = std::uint8_t __attribute__((vector_size(32)));

// src[0, 8) zero-extended into the eight lanes: each half's four bytes broadcast, then shifted
// into place (convertvector from eight bytes goes lane by lane).
[[gnu::always_inline]] inline void load_bytes(const std::uint8_t* src, v8& out) {
  std::uint32_t lo = 0, hi = 0;
  std::memcpy(&lo, src, 4);
  std::memcpy(&hi, src + 4, 4);
  const v8u words = {lo, lo, lo, lo, hi, hi, hi, hi};
  const v8u shift = {0, 8, 16, 24, 0, 8, 16, 24};
  out = (v8)((words >> shift) & 0xffu);
}

// The islow DCT's rotations in 13-bit fixed point (the Loeffler-Ligtenberg-Moschytz factors
// libjpeg uses); its first pass keeps 2 more bits than the samples, the second drops them.
constexpr int k0_298 = 2446, k0_390 = 3196, k0_541 = 4433, k0_765 = 6270, k0_899 = 7373;
constexpr int k1_175 = 9633, k1_501 = 12299, k1_847 = 15137, k1_961 = 16069, k2_053 = 16819;
constexpr int k2_562 = 20995, k3_072 = 25172;

// libjpeg's 16-bit colour-conversion factors, FIX(x) = round(x 2^16).
constexpr std::int32_t fix16(double x) { return static_cast<std::int32_t>(x * 65536.0 + 0.5); }
constexpr std::int32_t kHalf16 = 1 << 15;

// The low and high interleaves of a and b by 32- and 64-bit units within each 128-bit half, and
// the low and high halves paired (AVX2's unpack and permute instructions).
[[gnu::always_inline]] inline void interleave32(const v8& a, const v8& b, v8& lo, v8& hi) {
  lo = __builtin_shufflevector(a, b, 0, 8, 1, 9, 4, 12, 5, 13);
  hi = __builtin_shufflevector(a, b, 2, 10, 3, 11, 6, 14, 7, 15);
}
[[gnu::always_inline]] inline void interleave64(const v8& a, const v8& b, v8& lo, v8& hi) {
  lo = __builtin_shufflevector(a, b, 0, 1, 8, 9, 4, 5, 12, 13);
  hi = __builtin_shufflevector(a, b, 2, 3, 10, 11, 6, 7, 14, 15);
}
[[gnu::always_inline]] inline void pair_halves(const v8& a, const v8& b, v8& lo, v8& hi) {
  lo = __builtin_shufflevector(a, b, 0, 1, 2, 3, 8, 9, 10, 11);
  hi = __builtin_shufflevector(a, b, 4, 5, 6, 7, 12, 13, 14, 15);
}

// Rows of an 8 x 8 block become its columns.
[[gnu::always_inline]] inline void transpose(v8 (&m)[8]) {
  v8 t[8], u[8];
  for (std::size_t i = 0; i < 8; i += 2) interleave32(m[i], m[i + 1], t[i], t[i + 1]);
  interleave64(t[0], t[2], u[0], u[1]);
  interleave64(t[1], t[3], u[2], u[3]);
  interleave64(t[4], t[6], u[4], u[5]);
  interleave64(t[5], t[7], u[6], u[7]);
  for (std::size_t i = 0; i < 4; ++i) pair_halves(u[i], u[i + 4], m[i], m[i + 4]);
}

// The forward DCT of eight lines at once, d[k] holding sample k of each (lane = line). The first
// pass (rows) scales up by 2 bits, the second (columns) rounds them off.
template <bool kFirstPass>
[[gnu::always_inline]] inline void fdct_1d(v8 (&d)[8]) {
  constexpr int s = kFirstPass ? 11 : 15;  // 13 -+ 2 bits
  constexpr int r = 1 << (s - 1);
  const v8 t0 = d[0] + d[7], t7 = d[0] - d[7], t1 = d[1] + d[6], t6 = d[1] - d[6];
  const v8 t2 = d[2] + d[5], t5 = d[2] - d[5], t3 = d[3] + d[4], t4 = d[3] - d[4];
  const v8 t10 = t0 + t3, t13 = t0 - t3, t11 = t1 + t2, t12 = t1 - t2;
  if constexpr (kFirstPass) {
    d[0] = (t10 + t11) << 2;
    d[4] = (t10 - t11) << 2;
  } else {
    d[0] = (t10 + t11 + 2) >> 2;
    d[4] = (t10 - t11 + 2) >> 2;
  }
  const v8 z1 = (t12 + t13) * k0_541;
  d[2] = (z1 + t13 * k0_765 + r) >> s;
  d[6] = (z1 - t12 * k1_847 + r) >> s;
  const v8 z5 = (t4 + t6 + t5 + t7) * k1_175;
  const v8 a1 = (t4 + t7) * -k0_899, a2 = (t5 + t6) * -k2_562;
  const v8 a3 = (t4 + t6) * -k1_961 + z5, a4 = (t5 + t7) * -k0_390 + z5;
  d[7] = (t4 * k0_298 + a1 + a3 + r) >> s;
  d[5] = (t5 * k2_053 + a2 + a4 + r) >> s;
  d[3] = (t6 * k3_072 + a2 + a3 + r) >> s;
  d[1] = (t7 * k1_501 + a1 + a4 + r) >> s;
}

// The inverse DCT of eight lines at once. The first pass (columns) keeps 2 extra bits; the
// second (rows) leaves the sample times 2^18 (the rounding folded into the DC term).
template <bool kFirstPass>
[[gnu::always_inline]] inline void idct_1d(v8 (&d)[8]) {
  const v8 z1 = (d[2] + d[6]) * k0_541;
  const v8 e2 = z1 - d[6] * k1_847, e3 = z1 + d[2] * k0_765;
  const v8 dc = kFirstPass ? d[0] : d[0] + 16;
  const v8 e0 = (dc + d[4]) << 13, e1 = (dc - d[4]) << 13;
  const v8 t10 = e0 + e3, t13 = e0 - e3, t11 = e1 + e2, t12 = e1 - e2;
  const v8 b0 = d[7], b1 = d[5], b2 = d[3], b3 = d[1];
  const v8 z5 = (b0 + b2 + b1 + b3) * k1_175;
  const v8 a1 = (b0 + b3) * -k0_899, a2 = (b1 + b2) * -k2_562;
  const v8 a3 = (b0 + b2) * -k1_961 + z5, a4 = (b1 + b3) * -k0_390 + z5;
  const v8 o0 = b0 * k0_298 + a1 + a3, o1 = b1 * k2_053 + a2 + a4;
  const v8 o2 = b2 * k3_072 + a2 + a3, o3 = b3 * k1_501 + a1 + a4;
  constexpr int s = kFirstPass ? 11 : 18;
  constexpr int r = kFirstPass ? 1 << 10 : 0;
  d[0] = (t10 + o3 + r) >> s;
  d[7] = (t10 - o3 + r) >> s;
  d[1] = (t11 + o2 + r) >> s;
  d[6] = (t11 - o2 + r) >> s;
  d[2] = (t12 + o1 + r) >> s;
  d[5] = (t12 - o1 + r) >> s;
  d[3] = (t13 + o0 + r) >> s;
  d[4] = (t13 - o0 + r) >> s;
}

// One 8 x 8 block of a plane (rows `stride` bytes apart) through the DCT, quantisation, the
// inverse DCT and libjpeg's output range limit, in place.
[[gnu::always_inline]] inline void round_trip_block(std::uint8_t* p, std::size_t stride,
                                                    const JpegArtifacts::Quantiser& q) {
  v8 d[8];
  for (std::size_t y = 0; y < 8; ++y) {
    load_bytes(p + y * stride, d[y]);
    d[y] -= 128;
  }
  transpose(d);  // d[x]: one lane per row
  fdct_1d<true>(d);
  transpose(d);  // d[y]: one lane per horizontal frequency
  fdct_1d<false>(d);
  for (std::size_t k = 0; k < 8; ++k) {  // d[k][u]: coefficient (k, u) in natural order
    v8u corr, recip, shift;
    v8 step;
    std::memcpy(&corr, q.corr + 8 * k, sizeof corr);
    std::memcpy(&recip, q.recip + 8 * k, sizeof recip);
    std::memcpy(&shift, q.shift + 8 * k, sizeof shift);
    std::memcpy(&step, q.q + 8 * k, sizeof step);
    const v8 neg = d[k] < 0;
    const v8u mag = (v8u)((d[k] ^ neg) - neg);
    const v8u level = ((mag + corr) * recip) >> shift;
    d[k] = (((v8)level ^ neg) - neg) * step;
  }
  idct_1d<true>(d);  // columns
  transpose(d);
  idct_1d<false>(d);  // rows: d[x], one lane per row
  // The sample plus 128, saturated (libjpeg-turbo's SIMD packs; its C range-limit table gives
  // the same for every value a quantised block can produce).
  for (v8& v : d) {
    v += 128;
    v = v < 0 ? 0 : (v > 255 ? 255 : v);
  }
  // Lane y of lo (hi) holds bytes 0-3 (4-7) of row y, so no transpose back: interleaved, each
  // 64-bit half is a row.
  const v8 lo = d[0] | d[1] << 8 | d[2] << 16 | d[3] << 24;
  const v8 hi = d[4] | d[5] << 8 | d[6] << 16 | d[7] << 24;
  v8 rows[2];
  interleave32(lo, hi, rows[0], rows[1]);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(rows);
  constexpr std::size_t kRowOfSlot[8] = {0, 1, 4, 5, 2, 3, 6, 7};
  for (std::size_t k = 0; k < 8; ++k) std::memcpy(p + kRowOfSlot[k] * stride, bytes + 8 * k, 8);
}

struct Frame {
  std::uint8_t* rgba;
  int w, h;
  int w16, h16;  // the 16 x 16 MCU grid's size
  std::uint8_t *y, *cb, *cr;
  std::uint8_t *row_cb, *row_cr;  // two full-resolution rows each
  std::int32_t* colsum;           // chroma column sums, with a guard column on each side
  std::int32_t *up_cb, *up_cr;    // one upsampled chroma row each
};

// The low byte of each lane, to dst[0, 8).
[[gnu::always_inline]] inline void store_bytes(std::uint8_t* dst, const v8& v) {
  // A byte shuffle of the whole vector (convertvector to 8 bytes goes lane by lane).
  const v32b b = (v32b)v;
  const v32b low =
      __builtin_shufflevector(b, b, 0, 4, 8, 12, 16, 20, 24, 28, 0, 4, 8, 12, 16, 20, 24, 28, 0, 4,
                              8, 12, 16, 20, 24, 28, 0, 4, 8, 12, 16, 20, 24, 28);
  std::memcpy(dst, &low, 8);
}

// One RGBA row to Y, Cb and Cr (jccolor.c's arithmetic), replicated to w16 columns; eight pixels
// at a time, the same integer operations per pixel as the scalar tail.
[[gnu::always_inline]] inline void to_ycc(const std::uint8_t* __restrict src, int w, int w16,
                                          std::uint8_t* __restrict y, std::uint8_t* __restrict cb,
                                          std::uint8_t* __restrict cr) {
  constexpr std::int32_t ry = fix16(0.29900), gy = fix16(0.58700), by = fix16(0.11400);
  constexpr std::int32_t rcb = fix16(0.16874), gcb = fix16(0.33126), half = fix16(0.5);
  constexpr std::int32_t gcr = fix16(0.41869), bcr = fix16(0.08131);
  constexpr std::int32_t offset = (128 << 16) + kHalf16 - 1;
  int x = 0;
  for (; x + 8 <= w; x += 8) {
    v8 px;  // one pixel per lane, little-endian RGBA
    std::memcpy(&px, src + 4 * x, sizeof px);
    const v8 r = px & 0xff, g = (px >> 8) & 0xff, b = (px >> 16) & 0xff;
    store_bytes(y + x, (ry * r + gy * g + by * b + kHalf16) >> 16);
    store_bytes(cb + x, (-rcb * r - gcb * g + half * b + offset) >> 16);
    store_bytes(cr + x, (half * r - gcr * g - bcr * b + offset) >> 16);
  }
  for (; x < w; ++x) {
    const std::int32_t r = src[4 * x], g = src[4 * x + 1], b = src[4 * x + 2];
    y[x] = static_cast<std::uint8_t>((ry * r + gy * g + by * b + kHalf16) >> 16);
    cb[x] = static_cast<std::uint8_t>((-rcb * r - gcb * g + half * b + offset) >> 16);
    cr[x] = static_cast<std::uint8_t>((half * r - gcr * g - bcr * b + offset) >> 16);
  }
  std::fill(y + w, y + w16, y[w - 1]);
  std::fill(cb + w, cb + w16, cb[w - 1]);
  std::fill(cr + w, cr + w16, cr[w - 1]);
}

// Two full-resolution chroma rows to one (jcsample.c's h2v2: a 2 x 2 mean, its rounding bias
// alternating 1, 2).
[[gnu::always_inline]] inline void downsample(const std::uint8_t* __restrict a,
                                              const std::uint8_t* __restrict b, int out_w,
                                              std::uint8_t* __restrict out) {
  for (int j = 0; j < out_w; ++j)
    out[j] = static_cast<std::uint8_t>(
        (a[2 * j] + a[2 * j + 1] + b[2 * j] + b[2 * j + 1] + 1 + (j & 1)) >> 2);
}

// One output row of chroma from its nearer and farther rows (jdsample.c's h2v2 fancy
// upsampling: 3/4 and 1/4 vertically, then horizontally, the end columns replicated); the
// horizontal step eight samples (sixteen outputs) at a time.
[[gnu::always_inline]] inline void upsample_row(const std::uint8_t* __restrict near,
                                                const std::uint8_t* __restrict far, int n,
                                                std::int32_t* __restrict colsum,
                                                std::int32_t* __restrict out) {
  for (int j = 0; j < n; ++j) colsum[j + 1] = 3 * near[j] + far[j];
  colsum[0] = colsum[1];
  colsum[n + 1] = colsum[n];
  const std::int32_t* cs = colsum + 1;
  int j = 0;
  for (; j + 8 <= n; j += 8) {  // reads cs[j - 1, j + 9): within the guard columns
    v8 left, mid, right;
    std::memcpy(&left, cs + j - 1, sizeof left);
    std::memcpy(&mid, cs + j, sizeof mid);
    std::memcpy(&right, cs + j + 1, sizeof right);
    const v8 even = (3 * mid + left + 8) >> 4, odd = (3 * mid + right + 7) >> 4;
    const v8 lo = __builtin_shufflevector(even, odd, 0, 8, 1, 9, 2, 10, 3, 11);
    const v8 hi = __builtin_shufflevector(even, odd, 4, 12, 5, 13, 6, 14, 7, 15);
    std::memcpy(out + 2 * j, &lo, sizeof lo);
    std::memcpy(out + 2 * j + 8, &hi, sizeof hi);
  }
  for (; j < n; ++j) {
    out[2 * j] = (3 * cs[j] + cs[j - 1] + 8) >> 4;
    out[2 * j + 1] = (3 * cs[j] + cs[j + 1] + 7) >> 4;
  }
}

// One row back to RGBA (jdcolor.c's arithmetic); alpha 255. Eight pixels at a time, the same
// integer operations per pixel as the scalar tail.
[[gnu::always_inline]] inline void to_rgba(const std::uint8_t* __restrict y,
                                           const std::int32_t* __restrict cb,
                                           const std::int32_t* __restrict cr, int w,
                                           std::uint8_t* __restrict out) {
  constexpr std::int32_t crr = fix16(1.40200), cbb = fix16(1.77200);
  constexpr std::int32_t crg = fix16(0.71414), cbg = fix16(0.34414);
  const auto clamp = [](std::int32_t v) {
    return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
  };
  const auto clamp_lanes = [](v8& v) { v = v < 0 ? 0 : (v > 255 ? 255 : v); };
  int x = 0;
  for (; x + 8 <= w; x += 8) {
    v8 l, b, r;
    load_bytes(y + x, l);
    std::memcpy(&b, cb + x, sizeof b);
    std::memcpy(&r, cr + x, sizeof r);
    b -= 128;
    r -= 128;
    v8 red = l + ((crr * r + kHalf16) >> 16);
    v8 green = l + ((-cbg * b + kHalf16 - crg * r) >> 16);
    v8 blue = l + ((cbb * b + kHalf16) >> 16);
    clamp_lanes(red);
    clamp_lanes(green);
    clamp_lanes(blue);
    const v8u px = (v8u)red | (v8u)green << 8 | (v8u)blue << 16 | 0xff000000u;
    std::memcpy(out + 4 * x, &px, sizeof px);
  }
  for (; x < w; ++x) {
    const std::int32_t b = cb[x] - 128, r = cr[x] - 128, l = y[x];
    out[4 * x] = clamp(l + ((crr * r + kHalf16) >> 16));
    out[4 * x + 1] = clamp(l + ((-cbg * b + kHalf16 - crg * r) >> 16));
    out[4 * x + 2] = clamp(l + ((cbb * b + kHalf16) >> 16));
    out[4 * x + 3] = 255;
  }
}

[[gnu::target_clones("avx2", "default")]] void round_trip(const Frame& f,
                                                          const JpegArtifacts::Quantiser& luma,
                                                          const JpegArtifacts::Quantiser& chroma) {
  const int w = f.w, h = f.h, w16 = f.w16, h16 = f.h16;
  const int cw = w16 / 2, ch = h16 / 2;                    // chroma planes (whole blocks)
  const int cw_real = (w + 1) / 2, ch_real = (h + 1) / 2;  // chroma samples of the picture
  const auto row = [](std::uint8_t* plane, int stride, int r) {
    return plane + static_cast<std::size_t>(stride) * static_cast<std::size_t>(r);
  };
  const std::size_t rgba_row = 4 * static_cast<std::size_t>(w);

  // Encoder: colour conversion, the bottom rows replicated, chroma downsampled.
  for (int i = 0; i < ch_real; ++i) {
    const int y0 = 2 * i, y1 = 2 * i + 1;
    to_ycc(f.rgba + rgba_row * y0, w, w16, row(f.y, w16, y0), f.row_cb, f.row_cr);
    const std::uint8_t* cb1 = f.row_cb;
    const std::uint8_t* cr1 = f.row_cr;
    if (y1 < h) {
      to_ycc(f.rgba + rgba_row * y1, w, w16, row(f.y, w16, y1), f.row_cb + w16, f.row_cr + w16);
      cb1 = f.row_cb + w16;
      cr1 = f.row_cr + w16;
    }
    downsample(f.row_cb, cb1, cw, row(f.cb, cw, i));
    downsample(f.row_cr, cr1, cw, row(f.cr, cw, i));
  }
  for (int y = h; y < h16; ++y) std::memcpy(row(f.y, w16, y), row(f.y, w16, h - 1), w16);
  for (int i = ch_real; i < ch; ++i) {
    std::memcpy(row(f.cb, cw, i), row(f.cb, cw, ch_real - 1), cw);
    std::memcpy(row(f.cr, cw, i), row(f.cr, cw, ch_real - 1), cw);
  }

  // Every block that holds a picture sample (the rest are the encoder's padding, which no
  // decoded pixel depends on).
  for (int by = 0; by < (h + 7) / 8; ++by)
    for (int bx = 0; bx < (w + 7) / 8; ++bx)
      round_trip_block(row(f.y, w16, 8 * by) + 8 * bx, w16, luma);
  for (int by = 0; by < ch / 8; ++by)
    for (int bx = 0; bx < cw / 8; ++bx) {
      round_trip_block(row(f.cb, cw, 8 * by) + 8 * bx, cw, chroma);
      round_trip_block(row(f.cr, cw, 8 * by) + 8 * bx, cw, chroma);
    }

  // Decoder: fancy (triangle) upsampling, edges replicated, and conversion back to RGB.
  for (int y = 0; y < h; ++y) {
    const int i = y / 2;
    const int far = (y & 1) ? std::min(i + 1, ch_real - 1) : std::max(i - 1, 0);
    upsample_row(row(f.cb, cw, i), row(f.cb, cw, far), cw_real, f.colsum, f.up_cb);
    upsample_row(row(f.cr, cw, i), row(f.cr, cw, far), cw_real, f.colsum, f.up_cr);
    to_rgba(row(f.y, w16, y), f.up_cb, f.up_cr, w, f.rgba + rgba_row * y);
  }
}

JpegArtifacts::Quantiser make_quantiser(const std::array<std::uint16_t, 64>& table) {
  JpegArtifacts::Quantiser q{};
  for (std::size_t i = 0; i < 64; ++i) {
    // libjpeg-turbo's reciprocal division by the islow DCT's divisor, 8 x the table entry.
    const std::uint32_t d = std::uint32_t{table[i]} << 3;
    int r = 16 + static_cast<int>(std::bit_width(d)) - 1;
    std::uint32_t fq = (std::uint32_t{1} << r) / d;
    const std::uint32_t fr = (std::uint32_t{1} << r) % d;
    std::uint32_t c = d / 2;
    if (fr == 0) {  // a power of two: the reciprocal would need 17 bits
      fq >>= 1;
      --r;
    } else if (fr <= d / 2) {
      ++c;
    } else {
      ++fq;
    }
    q.q[i] = table[i];
    q.recip[i] = fq;
    q.corr[i] = c;
    q.shift[i] = static_cast<std::uint32_t>(r);
  }
  return q;
}

}  // namespace

JpegArtifacts::JpegArtifacts(int quality) : quality_(quality) {
  const JpegQuantTables tables = jpeg_quant_tables(quality);  // checks the quality
  luma_ = make_quantiser(tables[0]);
  chroma_ = make_quantiser(tables[1]);
}

void JpegArtifacts::apply(std::uint8_t* rgba, int width_px, int height_px) {
  if (width_px <= 0 || height_px <= 0) throw Error("vision: JPEG needs a non-empty frame");
  if (width_px > 65500 || height_px > 65500)
    throw Error("vision: JPEG frames are at most 65500 pixels a side");
  if (width_px <= 4) {
    narrow_.apply(rgba, width_px, height_px, quality_);
    return;
  }
  Frame f{};
  f.rgba = rgba;
  f.w = width_px;
  f.h = height_px;
  f.w16 = (width_px + 15) / 16 * 16;
  f.h16 = (height_px + 15) / 16 * 16;
  const auto plane = static_cast<std::size_t>(f.w16) * static_cast<std::size_t>(f.h16);
  y_.resize(plane);
  cb_.resize(plane / 4);
  cr_.resize(plane / 4);
  row_cb_.resize(2 * static_cast<std::size_t>(f.w16));
  row_cr_.resize(2 * static_cast<std::size_t>(f.w16));
  colsum_.resize(static_cast<std::size_t>(f.w16) / 2 + 2);
  up_cb_.resize(static_cast<std::size_t>(f.w16));
  up_cr_.resize(static_cast<std::size_t>(f.w16));
  f.y = y_.data();
  f.cb = cb_.data();
  f.cr = cr_.data();
  f.row_cb = row_cb_.data();
  f.row_cr = row_cr_.data();
  f.colsum = colsum_.data();
  f.up_cb = up_cb_.data();
  f.up_cr = up_cr_.data();
  round_trip(f, luma_, chroma_);
}

}  // namespace formsim::vision
