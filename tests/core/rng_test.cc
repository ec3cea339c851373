#include "core/rng.h"

#include <gtest/gtest.h>

#include <cmath>

namespace formsim {
namespace {

TEST(Rng, SameSeedSameStream) {
  RngStream a = RngStream::for_purpose(7, 1, 3, "camera");
  RngStream b = RngStream::for_purpose(7, 1, 3, "camera");
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next_u64(), b.next_u64());
}

TEST(Rng, StreamsDifferByPurposeAndRobot) {
  EXPECT_NE(RngStream::for_purpose(7, 1, 3, "camera").next_u64(),
            RngStream::for_purpose(7, 1, 3, "laser").next_u64());
  EXPECT_NE(RngStream::for_purpose(7, 1, 3, "camera").next_u64(),
            RngStream::for_purpose(7, 1, 4, "camera").next_u64());
}

TEST(Rng, StableHashIsFnv1a) {
  // Reference values of 64-bit FNV-1a.
  EXPECT_EQ(stable_hash(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(stable_hash("a"), 0xaf63dc4c8601ec8cull);
}

TEST(Rng, GaussianMoments) {
  RngStream r(42);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double g = r.gaussian();
    sum += g;
    sum2 += g * g;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
}

TEST(Rng, Uniform01InRange) {
  RngStream r(1);
  for (int i = 0; i < 10000; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace formsim
