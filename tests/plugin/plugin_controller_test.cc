// PluginController: a formsim::Observation through the C ABI to a real plugin and back.
#include "plugin/plugin_controller.h"

#include <gtest/gtest.h>

#include <string>

#include "formsim/error.h"
#include "plugin/error_of.h"
#include "plugin/active_call.h"

namespace formsim::plugin {
namespace {

std::shared_ptr<const PluginLibrary> library() {
  static const auto lib = PluginLibrary::open(TEST_PLUGIN, {true, true});
  return lib;
}

std::string prefix(int id) {
  return "controller plugin " + library()->path().string() + " (robot " + std::to_string(id) +
         "): ";
}

Observation observation() {
  Observation o;
  o.t_s = 1.25;
  o.robot_id = 3;
  o.camera_fresh = true;
  o.blobs = {{2, 10.5, 20.0, 30.0, 1, 2, 3, 4}, {4, 77.0, 1.0, 5.0, 0, 0, 1, 1}};
  o.pan_rad = 0.3;
  o.laser_ranges_m = {1.0, 2.0, 4.0};
  o.sonar_ranges_m = {0.5};
  o.odometry = {1.0, 2.0, 0.25};
  o.inbox.heartbeats = {{1}, {2}, {4}};
  o.inbox.conductor = {{1, "column"}};
  return o;
}

TEST(PluginController, ConvertsObservationAndCommand) {
  PluginController c(library(), 3, {});
  Telemetry tel;
  const Command cmd = c.step(observation(), tel);
  EXPECT_EQ(cmd.tspeed_m_s, 1.25);                        // t_s
  EXPECT_EQ(cmd.rspeed_rad_s, 77.0);                      // the last blob's cx
  EXPECT_EQ(cmd.pan_target_rad, 0.3);                     // pan encoder
  EXPECT_FALSE(cmd.pan_rate_rad_s);                       // no speed order: position mode
  EXPECT_EQ(cmd.watch_ids, (std::vector<int>{1, 2, 4}));  // the heartbeats
  EXPECT_TRUE(cmd.outbox.heartbeat);                      // camera_fresh
  ASSERT_TRUE(cmd.outbox.conductor);
  EXPECT_EQ(cmd.outbox.conductor->from_id, 3);
  EXPECT_EQ(cmd.outbox.conductor->formation, "column");  // the last conductor message
  EXPECT_TRUE(tel.conductor);
  EXPECT_EQ(tel.friend_id, 4);                     // the last laser range
  EXPECT_DOUBLE_EQ(tel.camangle_rad, 0.5 + 0.25);  // sonar[0] + odometry yaw
  EXPECT_EQ(tel.watch_ids, cmd.watch_ids);
}

TEST(PluginController, OrdersAndImageReachThePlugin) {
  PluginController c(library(), 3, {});
  Observation o = observation();
  o.orders.switch_to = "diamond";
  o.orders.conductor_speed_m_s = 0.2;
  const std::uint8_t pixels[8] = {7, 0, 0, 255, 9, 0, 0, 255};
  o.image.rgba = pixels;
  o.image.width_px = 2;
  o.image.height_px = 1;
  o.image.stride_bytes = 8;
  Telemetry tel;
  const Command cmd = c.step(o, tel);
  EXPECT_EQ(cmd.outbox.conductor->formation, "diamond");
  ASSERT_TRUE(cmd.pan_rate_rad_s);
  EXPECT_EQ(*cmd.pan_rate_rad_s, 0.2);
  EXPECT_DOUBLE_EQ(tel.camangle_rad, 0.75 + 7 + 2);  // + rgba[0] + width
}

TEST(PluginController, EmptyObservation) {
  PluginController c(library(), 1, {});
  Telemetry tel;
  const Command cmd = c.step(Observation{}, tel);
  EXPECT_EQ(cmd.rspeed_rad_s, -1.0);  // no blobs
  EXPECT_TRUE(cmd.watch_ids.empty());
  EXPECT_EQ(tel.friend_id, -1);  // no laser
  EXPECT_FALSE(tel.conductor);   // observation's robot_id 0, not 1
}

TEST(PluginController, InitialTelemetryComesFromTheOptionalFunction) {
  const PluginController asks(library(), 3, {{"initial_watch", "2"}});
  const Telemetry t = asks.initial_telemetry();
  EXPECT_EQ(t.watch_ids, (std::vector<int>{2}));
  EXPECT_EQ(t.friend_id, 2);
  EXPECT_FALSE(t.conductor);
  const PluginController silent(library(), 3, {});  // the function leaves the defaults
  EXPECT_TRUE(silent.initial_telemetry().watch_ids.empty());
  EXPECT_EQ(silent.initial_telemetry().friend_id, -1);
}

TEST(PluginController, ParamsArriveInOrder) {
  PluginController c(library(), 2, {{"b", "1"}, {"a", "two"}});
  Telemetry tel;
  const Command cmd = c.step(Observation{}, tel);
  EXPECT_EQ(cmd.outbox.conductor->formation, "b=1;a=two");
}

TEST(PluginController, StepsManyTicksWithTheSameScratch) {
  PluginController c(library(), 3, {});
  const Observation o = observation();
  for (int i = 0; i < 1000; ++i) {
    Telemetry tel;
    EXPECT_EQ(c.step(o, tel).watch_ids.size(), 3u);
  }
}

TEST(PluginController, CreateReturningNullThrowsItsMessage) {
  EXPECT_EQ(error_of([] {
              PluginController c(library(), 2, {{"fail_create", "no gains given"}});
            }),
            prefix(2) + "no gains given");
}

TEST(PluginController, StepErrorThrowsItsMessage) {
  PluginController c(library(), 5, {{"fail_step", "lost my marbles"}});
  Telemetry tel;
  EXPECT_EQ(error_of([&] { c.step(Observation{}, tel); }), prefix(5) + "lost my marbles");
}

TEST(PluginController, StepErrorWithoutMessageSaysTheCode) {
  PluginController c(library(), 5, {{"fail_step_quiet", "1"}});
  Telemetry tel;
  EXPECT_EQ(error_of([&] { c.step(Observation{}, tel); }),
            prefix(5) + "formsim_controller_step returned 5");
}

TEST(PluginController, UnterminatedFormationIsAnError) {
  PluginController c(library(), 2, {{"unterminated", "1"}});
  Telemetry tel;
  EXPECT_EQ(error_of([&] { c.step(Observation{}, tel); }),
            prefix(2) +
                "formsim_controller_step wrote a conductor_formation without its terminating NUL "
                "(at most 63 characters)");
}

TEST(PluginController, WatchCountIsClampedToTheArray) {
  Telemetry tel;
  PluginController many(library(), 2, {{"watch", "100"}});
  EXPECT_EQ(many.step(Observation{}, tel).watch_ids.size(), std::size_t{FORMSIM_MAX_WATCH_IDS});
  PluginController negative(library(), 2, {{"watch", "-4"}});
  EXPECT_TRUE(negative.step(Observation{}, tel).watch_ids.empty());
}

TEST(PluginController, ALabelNamesItInErrors) {
  EXPECT_EQ(error_of([] {
              PluginController c(library(), 2, {{"fail_create", "boom"}}, "python controller x.py");
            }),
            "python controller x.py: boom");
}

TEST(PluginController, NoPluginCallIsActiveOutsideOne) {
  PluginController c(library(), 3, {});
  Telemetry tel;
  c.step(observation(), tel);
  EXPECT_EQ(active_plugin_call(), nullptr);
}

}  // namespace
}  // namespace formsim::plugin
