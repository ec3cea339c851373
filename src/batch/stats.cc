#include "batch/stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace formsim::batch {
namespace {

// Continued fraction of the incomplete beta (modified Lentz; Numerical Recipes 6.4).
double beta_continued_fraction(double a, double b, double x) {
  constexpr int kMaxIterations = 500;
  constexpr double kEps = 1e-16;
  constexpr double kTiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const double md = m;
    const double m2 = 2.0 * md;
    double aa = md * (b - md) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + md) * (qab + md) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) break;
  }
  return h;
}

// The regularised incomplete beta I_x(a, b).
double regularized_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b;
}

// P(T > t) for t >= 0.
double t_upper_tail(double t, double df) {
  return 0.5 * regularized_beta(0.5 * df, 0.5, df / (df + t * t));
}

}  // namespace

double student_t_cdf(double t, double df) {
  if (!(df > 0)) throw std::domain_error("student_t_cdf: df must be > 0");
  const double tail = t_upper_tail(std::fabs(t), df);
  return t >= 0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double df) {
  if (!(p > 0.0 && p < 1.0)) throw std::domain_error("student_t_quantile: p must be in (0, 1)");
  if (!(df > 0)) throw std::domain_error("student_t_quantile: df must be > 0");
  if (p == 0.5) return 0.0;
  // Solve P(T > t) = q for t > 0 by bisection: the tail falls monotonically in t.
  const double q = p > 0.5 ? 1.0 - p : p;
  double lo = 0.0, hi = 1.0;
  while (t_upper_tail(hi, df) > q && hi < 1e300) {
    lo = hi;
    hi *= 2.0;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (t_upper_tail(mid, df) > q)
      lo = mid;
    else
      hi = mid;
  }
  const double t = 0.5 * (lo + hi);
  return p > 0.5 ? t : -t;
}

Interval wilson_interval(int successes, int n, double confidence) {
  if (n < 1 || successes < 0 || successes > n)
    throw std::domain_error("wilson_interval: need 0 <= successes <= n, n >= 1");
  const double z = normal_quantile(1.0 - 0.5 * (1.0 - confidence));
  const double nn = n;
  const double p = successes / nn;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom;
  Interval i;
  i.lo = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  i.hi = successes == n ? 1.0 : std::min(1.0, centre + half);
  return i;
}

Estimate estimate(const std::vector<double>& values, double confidence) {
  Estimate e;
  e.n = static_cast<int>(values.size());
  if (values.empty()) return e;
  double sum = 0;
  for (double v : values) sum += v;
  const double n = static_cast<double>(values.size());
  const double mean = sum / n;
  e.mean = mean;
  if (values.size() < 2) return e;
  double ss = 0;
  for (double v : values) ss += (v - mean) * (v - mean);
  const double sd = std::sqrt(ss / (n - 1.0));
  e.std = sd;
  const double half =
      student_t_quantile(1.0 - 0.5 * (1.0 - confidence), n - 1.0) * sd / std::sqrt(n);
  e.lo = mean - half;
  e.hi = mean + half;
  return e;
}

}  // namespace formsim::batch
