#include "sim/ptz_unit.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace formsim::sim {
namespace {

// Step start times are k * dt and due times t + latency; both round independently, so a command
// due "at" a step start may land a few ulp after it.
constexpr double kDueTolerance_s = 1e-9;

// The braking profile needs exactly accel*dt per step; rounding makes it a few ulp more now and
// then, which would leave the head a hair above the profile (and overshooting by ~1e-13 rad).
// A desired speed within a relative 1e-10 of accel*dt beyond reach is taken as reachable.
constexpr double kAccelSlack = 1e-10;

// The speed after one step toward v_des from v0 under an acceleration limit of dv per step.
double ramp(double v_des, double v0, double dv) {
  const double v = std::clamp(v_des, v0 - dv, v0 + dv);
  return std::abs(v - v_des) <= kAccelSlack * dv ? v_des : v;
}

}  // namespace

PtzUnit::PtzUnit(const model::CameraSpec& camera, double initial_pan_rad)
    : pan_max_rad_(std::max(0.0, camera.ptz.pan_max_rad)),
      speed_max_rad_s_(std::max(0.0, camera.ptz.pan_speed_max_rad_s)),
      spec_(camera.ptz) {
  motor_rad_ = head_rad_ = std::clamp(initial_pan_rad, -pan_max_rad_, pan_max_rad_);
  active_ = {PtzMode::position, motor_rad_};
}

void PtzUnit::command(const PanCommand& c, double t_s) {
  PanCommand k = c;
  if (k.mode == PtzMode::position)
    k.value = std::clamp(k.value, -pan_max_rad_, pan_max_rad_);
  else
    k.value = std::clamp(k.value, -speed_max_rad_s_, speed_max_rad_s_);
  const double due_s = t_s + std::max(0.0, spec_.command_latency_s);
  // After every command due at the same time or earlier: equal due times keep sending order.
  const auto at = std::upper_bound(pending_.begin(), pending_.end(), due_s,
                                   [](double d, const Pending& p) { return d < p.due_s; });
  pending_.insert(at, Pending{due_s, k});
}

void PtzUnit::apply_due(double t_s) {
  std::size_t n = 0;
  while (n < pending_.size() && pending_[n].due_s <= t_s + kDueTolerance_s) ++n;
  if (n == 0) return;
  active_ = pending_[n - 1].command;
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
}

double PtzUnit::stopping_speed_rad_s(double distance_rad, double dt_s) const {
  // Moving at s * a * dt this step and then at (s - 1), (s - 2), ... times a * dt until the
  // speed would turn negative covers D(s) = sum_{j=0..n} (s - j) units of a * dt^2, n = floor(s):
  // D(s) = (n + 1) * (n / 2 + f), f = s - n. Solving D(s) = E for s (D is increasing) gives
  // s = n / 2 + E / (n + 1) with n(n + 1)/2 <= E < (n + 1)(n + 2)/2. Holding D(s) = E every step
  // needs exactly a * dt of braking per step (D(s) - s = D(s - 1)), and the last step (s < 1)
  // lands on the distance exactly.
  const double a = spec_.accel_max_rad_s2;
  const double unit_rad = a * dt_s * dt_s;
  const double e = std::max(0.0, distance_rad) / unit_rad;
  if (e < 1.0) return e * a * dt_s;  // n = 0: s = E
  double n = std::floor(0.5 * (std::sqrt(8.0 * e + 1.0) - 1.0));
  while ((n + 1.0) * (n + 2.0) * 0.5 <= e) n += 1.0;
  while (n > 0.0 && n * (n + 1.0) * 0.5 > e) n -= 1.0;
  const double s = 0.5 * n + e / (n + 1.0);
  return s * a * dt_s;
}

void PtzUnit::step(double t_s, double dt_s) {
  apply_due(t_s);
  if (!(dt_s > 0.0)) return;
  const double x0 = motor_rad_;
  const double v0 = motor_rate_rad_s_;
  const double a = spec_.accel_max_rad_s2;
  double x = x0;
  double v = 0.0;  // the motor's speed over this step

  if (active_.mode == PtzMode::position) {
    const double target = active_.value;
    if (!(a > 0.0)) {
      // The plain slew, arithmetic unchanged from the original PhysicsWorld PTZ.
      const double max_step = speed_max_rad_s_ * dt_s;
      const double d = std::clamp(target - x0, -max_step, max_step);
      x = x0 + d;
      v = d / dt_s;
    } else {
      const double e = target - x0;
      const double stop = stopping_speed_rad_s(std::abs(e), dt_s);
      const double v_des = std::copysign(std::min(speed_max_rad_s_, stop), e);
      v = ramp(v_des, v0, a * dt_s);
      // The final approach step (inside one a*dt^2 of the target, at the stopping speed) lands on
      // the target itself rather than a rounding error away.
      const bool arrives = v == v_des && stop <= speed_max_rad_s_ && std::abs(e) < a * dt_s * dt_s;
      x = arrives ? target : x0 + v * dt_s;
    }
  } else {
    const double rate = active_.value;
    if (!(a > 0.0)) {
      v = rate;
      x = x0 + v * dt_s;
    } else {
      // Brake in time for the hard limit ahead, as position mode brakes for its target.
      const double limit = std::copysign(pan_max_rad_, rate);
      const double room = std::abs(limit - x0);
      const double stop = stopping_speed_rad_s(room, dt_s);
      const double v_des = std::copysign(std::min(std::abs(rate), stop), rate);
      v = ramp(v_des, v0, a * dt_s);
      const bool arrives =
          v == v_des && v != 0.0 && stop <= std::abs(rate) && room < a * dt_s * dt_s;
      x = arrives ? limit : x0 + v * dt_s;
    }
  }

  double rate_rad_s = v;
  if (x > pan_max_rad_ || x < -pan_max_rad_) {  // hard stop
    x = std::clamp(x, -pan_max_rad_, pan_max_rad_);
    rate_rad_s = (x - x0) / dt_s;
    v = 0.0;
  }
  motor_rad_ = x;
  motor_rate_rad_s_ = v;

  const double half_play = 0.5 * std::max(0.0, spec_.backlash_rad);
  if (half_play > 0.0) {
    const double h0 = head_rad_;
    head_rad_ = std::clamp(head_rad_, x - half_play, x + half_play);
    head_rate_rad_s_ = (head_rad_ - h0) / dt_s;
  } else {
    head_rad_ = x;
    head_rate_rad_s_ = rate_rad_s;
  }
}

void PtzUnit::halt() {
  pending_.clear();
  active_ = {PtzMode::position, motor_rad_};
  motor_rate_rad_s_ = 0.0;
  head_rate_rad_s_ = 0.0;
}

double PtzUnit::encoder_rad() const {
  const double res = spec_.encoder_resolution_rad;
  if (!(res > 0.0)) return motor_rad_;
  return res * std::round(motor_rad_ / res);
}

}  // namespace formsim::sim
