#pragma once
// The statistics of the reports: the mean, sample standard deviation and Student-t interval of
// a metric over runs (one Estimate for the battery's "mean (std)" and the sweep's
// "mean [lo, hi]"), the Wilson interval of a success rate, and the special functions under them.
#include <optional>
#include <vector>

#include "core/normal_quantile.h"

namespace formsim::batch {

using formsim::normal_quantile;  // core/normal_quantile.h
// The CDF of Student's t with df > 0 degrees of freedom (by the regularised incomplete beta).
double student_t_cdf(double t, double df);
// Its inverse, p in (0, 1): student_t_quantile(0.975, 4) = 2.776.
double student_t_quantile(double p, double df);

struct Interval {
  double lo = 0, hi = 0;
};

// Wilson score interval of a proportion, successes of n (n >= 1), two-sided at `confidence`.
Interval wilson_interval(int successes, int n, double confidence = 0.95);

// The mean (n >= 1), the sample standard deviation (n - 1 in the denominator) and a two-sided
// Student-t interval of the mean with n - 1 degrees of freedom (std, lo and hi for n >= 2).
struct Estimate {
  int n = 0;
  std::optional<double> mean, std, lo, hi;
};
Estimate estimate(const std::vector<double>& values, double confidence = 0.95);

}  // namespace formsim::batch
