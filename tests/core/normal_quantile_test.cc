#include "core/normal_quantile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {

using formsim::normal_quantile;

TEST(NormalQuantile, MatchesPublishedValues) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(normal_quantile(0.001), -3.090232306167813, 1e-10);
  EXPECT_NEAR(normal_quantile(0.99), 2.326347874040841, 1e-10);
  // The camera's noise table reaches this far (2^-17).
  EXPECT_NEAR(normal_quantile(1.0 - 0.5 / 65536.0), 4.324919040826, 1e-9);
}

TEST(NormalQuantile, InvertsTheCdfEverywhere) {
  for (double p = 1e-12; p < 1.0; p = p < 0.5 ? p * 3.0 : 1.0 - (1.0 - p) / 3.0) {
    const double x = normal_quantile(p);
    EXPECT_NEAR(0.5 * std::erfc(-x / std::sqrt(2.0)), p, 1e-12 * std::max(p, 1e-3)) << p;
    // Symmetric, where 1 - p still holds p's digits (the camera's table mirrors its lower half).
    if (p >= 1e-4 && p <= 1.0 - 1e-4) {
      EXPECT_NEAR(normal_quantile(1.0 - p), -x, 1e-9 * std::fabs(x) + 1e-12) << p;
    }
    if (1.0 - p < 1e-12) break;
  }
  EXPECT_THROW(normal_quantile(0.0), std::domain_error);
  EXPECT_THROW(normal_quantile(1.0), std::domain_error);
  EXPECT_THROW(normal_quantile(std::nan("")), std::domain_error);
}

}  // namespace
