#include "core/rng.h"

#include <bit>
#include <cmath>

#include "core/math.h"

namespace formsim {
namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t stable_hash(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::uint64_t hash_combine(std::uint64_t a, std::uint64_t b) {
  std::uint64_t x = a ^ std::rotl(b, 23) ^ 0x2545F4914F6CDD1Dull;
  return splitmix64(x);
}

RngStream::RngStream(std::uint64_t seed) {
  for (auto& s : s_) s = splitmix64(seed);
}

RngStream RngStream::for_purpose(std::uint64_t master_seed, std::uint64_t trial, int robot_id,
                                 std::string_view purpose) {
  std::uint64_t h = hash_combine(master_seed, trial);
  h = hash_combine(h, static_cast<std::uint64_t>(static_cast<std::int64_t>(robot_id)));
  h = hash_combine(h, stable_hash(purpose));
  return RngStream(h);
}

double RngStream::uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double RngStream::gaussian() {
  double u1 = uniform01();
  while (u1 <= 0.0) u1 = uniform01();
  const double u2 = uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

}  // namespace formsim
