#pragma once
// The inverse of the standard normal CDF, for confidence intervals (batch) and the camera's
// noise table (vision).

namespace formsim {

// Phi^-1(p), p in (0, 1) (else std::domain_error), to double precision: Acklam's rational
// approximation (relative error 1.15e-9), then one Halley step on erfc.
double normal_quantile(double p);

}  // namespace formsim
