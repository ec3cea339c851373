#pragma once
// Seeded random streams. No global RNG exists in formsim: every consumer owns a stream derived
// from (master seed, trial, robot, purpose) with a stable hash, and maps bits to numbers with the
// code below rather than std::*_distribution (whose algorithms are implementation-defined).
#include <bit>
#include <cstdint>
#include <string_view>

namespace formsim {

// FNV-1a 64-bit: stable across platforms and runs.
std::uint64_t stable_hash(std::string_view s);
// Mixes b into a (SplitMix64 finaliser over a ^ rotated b).
std::uint64_t hash_combine(std::uint64_t a, std::uint64_t b);

// xoshiro256** seeded by SplitMix64.
class RngStream {
 public:
  explicit RngStream(std::uint64_t seed);
  static RngStream for_purpose(std::uint64_t master_seed, std::uint64_t trial, int robot_id,
                               std::string_view purpose);

  // Inline: the camera model draws one word per two noise values, 28 800 for a 160 x 120 frame.
  std::uint64_t next_u64() {
    const std::uint64_t result = std::rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = std::rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform01();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  // Standard normal (Box–Muller, one value per call).
  double gaussian();
  bool bernoulli(double p) { return uniform01() < p; }

 private:
  std::uint64_t s_[4];
};

}  // namespace formsim
