// PtzUnit: the plain slew of the defaults (bit for bit the old PhysicsWorld PTZ), speed and
// acceleration limits, hard limits, velocity mode, command latency, encoder quantisation and
// gear backlash, with the EVI-D30 figures of model::CameraSpec (pan +-100 deg, 80 deg/s).
#include "sim/ptz_unit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace formsim::sim {
namespace {

constexpr double kDt = 1.0 / 240.0;

model::CameraSpec camera() { return model::CameraSpec{}; }

PanCommand position(double pan_rad) { return {PtzMode::position, pan_rad}; }
PanCommand velocity(double rate_rad_s) { return {PtzMode::velocity, rate_rad_s}; }

// Steps the unit from step k on; t = k * dt as PhysicsWorld stamps it.
struct Clock {
  long long k = 0;
  double t() const { return static_cast<double>(k) * kDt; }
  void step(PtzUnit& u) {
    u.step(t(), kDt);
    ++k;
  }
};

TEST(PtzUnit, DefaultsAreTheOldSlewToTheBit) {
  const model::CameraSpec cam = camera();
  PtzUnit u(cam);
  // The PhysicsWorld PTZ before PtzUnit: target clamped when set, then per step after physics.
  double pan = 0.0, target = 0.0, rate = 0.0;
  Clock c;
  for (int i = 0; i < 4000; ++i) {
    if (i % 7 == 0) {
      // Smooth tracking mixed with jumps beyond the limits.
      const double want = i % 700 == 0 ? (i % 1400 == 0 ? 3.0 : -2.5) : 1.2 * std::sin(0.01 * i);
      u.command(position(want), c.t());
      target = std::clamp(want, -cam.ptz.pan_max_rad, cam.ptz.pan_max_rad);
    }
    c.step(u);
    const double max_step = cam.ptz.pan_speed_max_rad_s * kDt;
    const double d = std::clamp(target - pan, -max_step, max_step);
    pan += d;
    rate = d / kDt;
    ASSERT_EQ(u.pan_rad(), pan) << i;
    ASSERT_EQ(u.pan_rate_rad_s(), rate) << i;
    ASSERT_EQ(u.encoder_rad(), pan) << i;
    ASSERT_EQ(u.motor_rad(), pan) << i;
  }
}

TEST(PtzUnit, PositionStepWithoutAccelLimit) {
  const model::CameraSpec cam = camera();
  PtzUnit u(cam);
  const double target = 1.3;
  u.command(position(target), 0.0);
  Clock c;
  int arrived = -1;
  double last = u.pan_rad();
  for (int i = 1; i <= 1000; ++i) {
    c.step(u);
    EXPECT_LE(std::abs(u.pan_rate_rad_s()), cam.ptz.pan_speed_max_rad_s + 1e-12);
    EXPECT_LE(std::abs(u.pan_rad() - last), cam.ptz.pan_speed_max_rad_s * kDt + 1e-12);
    EXPECT_LE(u.pan_rad(), target);
    last = u.pan_rad();
    if (arrived < 0 && u.pan_rad() == target) arrived = i;
  }
  const double expected_steps = target / (cam.ptz.pan_speed_max_rad_s * kDt);
  ASSERT_GT(arrived, 0);
  EXPECT_LE(std::abs(arrived - expected_steps), 1.0) << arrived << " vs " << expected_steps;
  EXPECT_EQ(u.pan_rate_rad_s(), 0.0);
}

struct Trace {
  std::vector<double> pan, rate;
};

Trace run_position_step(PtzUnit& u, double target, int steps) {
  Trace tr;
  u.command(position(target), 0.0);
  Clock c;
  for (int i = 0; i < steps; ++i) {
    c.step(u);
    tr.pan.push_back(u.pan_rad());
    tr.rate.push_back(u.pan_rate_rad_s());
  }
  return tr;
}

int first_arrival(const Trace& tr, double target) {
  for (std::size_t i = 0; i < tr.pan.size(); ++i)
    if (std::abs(tr.pan[i] - target) < 1e-12) return static_cast<int>(i);
  return -1;
}

void expect_accel_limited(const Trace& tr, double accel_rad_s2, double speed_rad_s) {
  double prev = 0.0;
  for (std::size_t i = 0; i < tr.rate.size(); ++i) {
    ASSERT_LE(std::abs(tr.rate[i] - prev), accel_rad_s2 * kDt * (1.0 + 1e-9)) << i;
    ASSERT_LE(std::abs(tr.rate[i]), speed_rad_s + 1e-12) << i;
    prev = tr.rate[i];
  }
}

TEST(PtzUnit, PositionStepWithAccelLimitRampsAndDoesNotOvershoot) {
  model::CameraSpec cam = camera();
  cam.ptz.accel_max_rad_s2 = 2.0;
  const double a = cam.ptz.accel_max_rad_s2, v = cam.ptz.pan_speed_max_rad_s;
  PtzUnit u(cam);
  const double target = 1.0;
  const Trace tr = run_position_step(u, target, 1200);

  // The rate ramps at exactly the acceleration limit until it reaches top speed.
  for (int i = 0; i < 20; ++i)
    EXPECT_NEAR(tr.rate[static_cast<std::size_t>(i)], (i + 1) * a * kDt, 1e-12);
  EXPECT_NEAR(*std::max_element(tr.rate.begin(), tr.rate.end()), v, 1e-12);
  expect_accel_limited(tr, a, v);

  // Trapezoid (a v^2 / a = 0.97 rad ramp fits in 1 rad): t = d / v + v / a.
  const int arrived = first_arrival(tr, target);
  ASSERT_GT(arrived, 0);
  const double t_expected = target / v + v / a;
  EXPECT_NEAR((arrived + 1) * kDt, t_expected, 3 * kDt);
  double beyond = 0.0, after = 0.0;
  for (std::size_t i = 0; i < tr.pan.size(); ++i) {
    beyond = std::max(beyond, tr.pan[i] - target);
    if (static_cast<int>(i) >= arrived) after = std::max(after, std::abs(tr.pan[i] - target));
    if (i > 0) {
      EXPECT_GE(tr.pan[i], tr.pan[i - 1]);  // monotone: no back-and-forth
    }
  }
  EXPECT_LT(beyond, 1e-9);
  EXPECT_LT(after, 1e-9);
  EXPECT_EQ(tr.rate.back(), 0.0);
}

TEST(PtzUnit, TriangularProfileBelowTopSpeedBothWays) {
  model::CameraSpec cam = camera();
  cam.ptz.accel_max_rad_s2 = 0.5;
  const double a = cam.ptz.accel_max_rad_s2;
  for (const double target : {1.0, -1.0, 0.001}) {
    PtzUnit u(cam);
    const Trace tr = run_position_step(u, target, 2400);
    expect_accel_limited(tr, a, cam.ptz.pan_speed_max_rad_s);
    const int arrived = first_arrival(tr, target);
    ASSERT_GT(arrived, 0) << target;
    // Never reaches top speed: t = 2 sqrt(d / a).
    EXPECT_NEAR((arrived + 1) * kDt, 2.0 * std::sqrt(std::abs(target) / a), 3 * kDt) << target;
    for (std::size_t i = 0; i < tr.pan.size(); ++i) {
      EXPECT_LT(std::abs(tr.pan[i]), std::abs(target) + 1e-9);
      EXPECT_GE(tr.pan[i] * target, -1e-15);  // never the wrong way
      if (static_cast<int>(i) >= arrived) {
        EXPECT_LT(std::abs(tr.pan[i] - target), 1e-9);
      }
    }
  }
}

TEST(PtzUnit, RetargetingWhileMovingKeepsTheAccelLimitAndSettles) {
  model::CameraSpec cam = camera();
  cam.ptz.accel_max_rad_s2 = 3.0;
  PtzUnit u(cam);
  u.command(position(1.5), 0.0);
  Clock c;
  std::vector<double> rates;
  for (int i = 0; i < 1500; ++i) {
    if (i == 240) u.command(position(0.4), c.t());  // behind the head: it must brake and return
    if (i == 700) u.command(position(-0.3), c.t());
    c.step(u);
    rates.push_back(u.pan_rate_rad_s());
  }
  for (std::size_t i = 1; i < rates.size(); ++i)
    EXPECT_LE(std::abs(rates[i] - rates[i - 1]), 3.0 * kDt * (1.0 + 1e-9)) << i;
  EXPECT_NEAR(u.pan_rad(), -0.3, 1e-9);
  EXPECT_EQ(u.pan_rate_rad_s(), 0.0);
}

TEST(PtzUnit, PositionTargetsAreClampedToTheLimits) {
  for (const double accel : {0.0, 4.0}) {
    model::CameraSpec cam = camera();
    cam.ptz.accel_max_rad_s2 = accel;
    PtzUnit u(cam);
    Trace tr = run_position_step(u, 5.0, 1200);
    EXPECT_EQ(tr.pan.back(), cam.ptz.pan_max_rad);
    for (const double p : tr.pan) EXPECT_LE(p, cam.ptz.pan_max_rad);
    PtzUnit w(cam, -9.0);  // the initial pan is clamped too
    EXPECT_EQ(w.pan_rad(), -cam.ptz.pan_max_rad);
  }
}

TEST(PtzUnit, VelocityModeTracksTheRateAndStopsAtTheLimit) {
  const model::CameraSpec cam = camera();
  PtzUnit u(cam);
  u.command(velocity(0.5), 0.0);
  Clock c;
  for (int i = 0; i < 100; ++i) {
    c.step(u);
    EXPECT_NEAR(u.pan_rate_rad_s(), 0.5, 1e-12);
  }
  EXPECT_NEAR(u.pan_rad(), 100 * 0.5 * kDt, 1e-12);
  for (int i = 0; i < 2000; ++i) {
    c.step(u);
    EXPECT_LE(u.pan_rad(), cam.ptz.pan_max_rad);
  }
  EXPECT_EQ(u.pan_rad(), cam.ptz.pan_max_rad);
  EXPECT_EQ(u.pan_rate_rad_s(), 0.0);

  // Faster than the head can go: clamped to the top speed; down to the other limit.
  u.command(velocity(-10.0), c.t());
  c.step(u);
  EXPECT_NEAR(u.pan_rate_rad_s(), -cam.ptz.pan_speed_max_rad_s, 1e-12);
  for (int i = 0; i < 2000; ++i) c.step(u);
  EXPECT_EQ(u.pan_rad(), -cam.ptz.pan_max_rad);
  EXPECT_EQ(u.pan_rate_rad_s(), 0.0);
  u.command(velocity(0.0), c.t());
  c.step(u);
  EXPECT_EQ(u.pan_rate_rad_s(), 0.0);
}

TEST(PtzUnit, VelocityModeWithAccelLimitRampsAndBrakesForTheLimit) {
  model::CameraSpec cam = camera();
  cam.ptz.accel_max_rad_s2 = 1.5;
  const double a = cam.ptz.accel_max_rad_s2;
  PtzUnit u(cam);
  u.command(velocity(1.0), 0.0);
  Clock c;
  Trace tr;
  for (int i = 0; i < 1200; ++i) {
    c.step(u);
    tr.pan.push_back(u.pan_rad());
    tr.rate.push_back(u.pan_rate_rad_s());
  }
  for (int i = 0; i < 20; ++i)
    EXPECT_NEAR(tr.rate[static_cast<std::size_t>(i)], (i + 1) * a * kDt, 1e-12);
  EXPECT_NEAR(tr.rate[300], 1.0, 1e-12);  // ramp done after 1/1.5 s = 160 steps
  expect_accel_limited(tr, a, cam.ptz.pan_speed_max_rad_s);
  for (const double p : tr.pan) EXPECT_LE(p, cam.ptz.pan_max_rad + 1e-12);
  EXPECT_NEAR(tr.pan.back(), cam.ptz.pan_max_rad, 1e-9);
  EXPECT_EQ(tr.rate.back(), 0.0);
}

TEST(PtzUnit, CommandLatency) {
  model::CameraSpec cam = camera();
  cam.ptz.command_latency_s = 0.1;  // 24 steps
  PtzUnit u(cam);
  Clock c;
  for (int i = 0; i < 37; ++i) c.step(u);
  const double sent_s = c.t();
  u.command(position(0.5), sent_s);
  while (c.t() < sent_s + 0.1 - 1e-6) {  // every step that starts before t + latency
    c.step(u);
    EXPECT_EQ(u.pan_rad(), 0.0) << c.k;
    EXPECT_EQ(u.pan_rate_rad_s(), 0.0);
  }
  EXPECT_EQ(c.k, 37 + 24);
  c.step(u);  // the step that starts at t + latency moves
  EXPECT_GT(u.pan_rad(), 0.0);

  // While a newer command is in flight the old one still drives; of two due together, the one
  // sent last wins.
  for (int i = 0; i < 240; ++i) c.step(u);
  ASSERT_NEAR(u.pan_rad(), 0.5, 1e-12);
  u.command(position(-0.5), c.t());
  u.command(position(0.2), c.t());
  for (int i = 0; i < 24; ++i) {
    c.step(u);
    EXPECT_EQ(u.pan_rad(), 0.5);
  }
  for (int i = 0; i < 240; ++i) {
    c.step(u);
    EXPECT_GE(u.pan_rad(), 0.2);
  }
  EXPECT_NEAR(u.pan_rad(), 0.2, 1e-12);
}

TEST(PtzUnit, EncoderQuantisation) {
  model::CameraSpec cam = camera();
  cam.ptz.encoder_resolution_rad = 0.0123;
  const double res = cam.ptz.encoder_resolution_rad;
  PtzUnit u(cam, -1.0);
  u.command(velocity(0.3), 0.0);
  Clock c;
  std::vector<double> seen;
  for (int i = 0; i < 2400; ++i) {
    c.step(u);
    const double e = u.encoder_rad();
    const double k = e / res;
    ASSERT_NEAR(k, std::round(k), 1e-9) << i;
    ASSERT_LE(std::abs(e - u.motor_rad()), 0.5 * res + 1e-12) << i;
    EXPECT_EQ(u.pan_rad(), u.motor_rad());  // no backlash: head = motor
    if (seen.empty() || seen.back() != e) seen.push_back(e);
  }
  // 3 rad swept: every code passed, one at a time.
  EXPECT_GT(seen.size(), 200u);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_NEAR(seen[i] - seen[i - 1], res, 1e-12);
}

TEST(PtzUnit, BacklashMotorCrossesThePlayOnReversal) {
  model::CameraSpec cam = camera();
  cam.ptz.backlash_rad = 0.04;
  const double b = cam.ptz.backlash_rad;
  PtzUnit u(cam);
  Clock c;
  // From the centre of the play: the motor moves b/2 before the head follows.
  u.command(velocity(0.3), 0.0);
  while (u.motor_rad() < 0.5 * b - 1e-12) {
    c.step(u);
    if (u.motor_rad() <= 0.5 * b) {
      EXPECT_EQ(u.pan_rad(), 0.0);
    }
  }
  for (int i = 0; i < 120; ++i) {
    c.step(u);
    EXPECT_NEAR(u.encoder_rad() - u.pan_rad(), 0.5 * b, 1e-12);  // head lags by b/2
    EXPECT_NEAR(u.pan_rate_rad_s(), 0.3, 1e-9);
  }
  // Reverse: the head stays put until the motor has crossed the whole play.
  const double head_at_reversal = u.pan_rad();
  const double motor_at_reversal = u.motor_rad();
  const double before = u.encoder_rad() - u.pan_rad();
  u.command(velocity(-0.3), c.t());
  int still = 0;
  while (u.motor_rad() > motor_at_reversal - b + 1e-12) {
    c.step(u);
    EXPECT_NEAR(u.pan_rad(), head_at_reversal, 1e-12);
    ++still;
  }
  EXPECT_NEAR(still, b / (0.3 * kDt), 1.0);
  for (int i = 0; i < 120; ++i) {
    c.step(u);
    EXPECT_LT(u.pan_rad(), head_at_reversal);
    EXPECT_NEAR(u.pan_rate_rad_s(), -0.3, 1e-9);
  }
  const double after = u.encoder_rad() - u.pan_rad();
  EXPECT_NEAR(after, -0.5 * b, 1e-12);
  EXPECT_NEAR(before - after, b, 1e-12);

  // Position mode servoes the motor (the encoder) onto the target; the head stops b/2 short, on
  // the side it came from.
  u.command(position(0.5), c.t());
  for (int i = 0; i < 480; ++i) c.step(u);
  EXPECT_NEAR(u.encoder_rad(), 0.5, 1e-12);
  EXPECT_NEAR(u.pan_rad(), 0.5 - 0.5 * b, 1e-12);
  u.command(position(-0.5), c.t());
  for (int i = 0; i < 480; ++i) c.step(u);
  EXPECT_NEAR(u.encoder_rad(), -0.5, 1e-12);
  EXPECT_NEAR(u.pan_rad(), -0.5 + 0.5 * b, 1e-12);
}

TEST(PtzUnit, HaltStopsAtOnceAndDropsPendingCommands) {
  model::CameraSpec cam = camera();
  cam.ptz.accel_max_rad_s2 = 2.0;
  cam.ptz.command_latency_s = 0.05;
  PtzUnit u(cam);
  u.command(velocity(1.0), 0.0);
  Clock c;
  for (int i = 0; i < 240; ++i) c.step(u);
  ASSERT_GT(u.pan_rate_rad_s(), 0.5);
  u.command(position(-1.0), c.t());
  u.halt();
  EXPECT_EQ(u.pan_rate_rad_s(), 0.0);
  const double held = u.pan_rad();
  for (int i = 0; i < 240; ++i) c.step(u);
  EXPECT_EQ(u.pan_rad(), held);
  EXPECT_EQ(u.pan_rate_rad_s(), 0.0);
}

}  // namespace
}  // namespace formsim::sim
