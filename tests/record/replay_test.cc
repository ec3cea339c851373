// A real closed-loop trial (worlds/follow-n2.yaml, rendered cameras, a late-comer added by an
// event) recorded through the trial's tap, then replayed open loop: the built-in controllers
// give the same Commands and Telemetry bit for bit; other parameters, or a controller that
// decides otherwise, show up as differences at the tick and field where they start.
#include <gtest/gtest.h>

#include "app/record_replay.h"
#include "control/fredslund_mataric.h"
#include "eval/test_world.h"
#include "eval/trial.h"
#include "eval/trial_params.h"
#include "record/replay.h"
#include "support/scratch_dir.h"

namespace formsim::record {
namespace {

const std::vector<std::string> kOverrides = {
    "duration.max_sim_s=8", "events.0.at_time_s=3",
    "events.0.add={id: 3, pose: {x: -3, y: 0.5, yaw_deg: 0}}"};

struct Recorded {
  model::World world;
  Recording recording;
  std::uint64_t controller_steps = 0;  // what the trial's controllers were asked
};

Recorded record_trial() {
  Recorded r;
  r.world = testing::load_project_world("worlds/follow-n2.yaml", kOverrides);
  const auto path = formsim::testing::scratch("replay") / "rec.fsrec";
  RecordingWriter writer(path, {"follow-n2.yaml", "", kOverrides, 1});
  eval::TrialConfig cfg;
  cfg.tap = app::recording_tap(writer);
  eval::Trial trial(r.world, cfg, testing::gl_context());
  while (!trial.done()) {
    trial.tick();
    for (const auto& rt : trial.robots()) r.controller_steps += rt.alive ? 1 : 0;
  }
  trial.finish();  // 8 s is too short to form with the late-comer: the trial "fails", as scored
  writer.finish();
  r.recording = read_recording(path);
  return r;
}

const Recorded& recorded() {
  static const Recorded r = record_trial();
  return r;
}

ControllerFactory builtin(const model::World& world, const control::ControllerParams& params) {
  return [&world, &params](int id, double t_s) -> std::unique_ptr<Controller> {
    return std::make_unique<control::FredslundMataric>(params, id, world.formation.initial, t_s);
  };
}

TEST(Replay, TheRecordingHoldsEveryControlTick) {
  const Recorded& r = recorded();
  EXPECT_EQ(r.recording.ticks, 80u);  // 8 s at 10 Hz
  EXPECT_EQ(r.recording.steps, r.controller_steps);
  // Robots 1 and 2 at the start, robot 3 when the event added it.
  std::vector<std::pair<int, double>> added;
  for (const auto& e : r.recording.entries)
    if (!e.is_tick) added.emplace_back(e.added.id, e.added.t_s);
  ASSERT_EQ(added.size(), 3u);
  EXPECT_EQ(added[2].first, 3);
  EXPECT_NEAR(added[2].second, 3.0, 1e-9);
  // The camera frames are in it (rendered pixels, not empty).
  int frames = 0;
  for (const auto& e : r.recording.entries)
    if (e.is_tick)
      for (const auto& s : e.tick.robots) frames += s.observation.image.empty() ? 0 : 1;
  EXPECT_GT(frames, 150);
}

TEST(Replay, TheSameControllersGiveTheSameBits) {
  const Recorded& r = recorded();
  const control::ControllerParams params = eval::controller_params_for(r.world);
  const ReplayResult res = replay(r.recording, builtin(r.world, params));
  EXPECT_EQ(res.steps, r.recording.steps);
  EXPECT_EQ(res.external_steps, 0u);
  EXPECT_TRUE(res.same()) << (res.first.empty() ? "" : res.first[0].field);
}

TEST(Replay, OtherParametersDifferWhereTheyStart) {
  const Recorded& r = recorded();
  control::ControllerParams params = eval::controller_params_for(r.world);
  params.d_desired_m += 0.3;
  const ReplayResult res = replay(r.recording, builtin(r.world, params));
  EXPECT_GT(res.command_differences, 0u);
  ASSERT_FALSE(res.first.empty());
  EXPECT_EQ(res.first[0].field.rfind("command.", 0), 0u) << res.first[0].field;
  EXPECT_NE(res.first[0].recorded, res.first[0].replayed);
}

// A controller that stands still: every step where the built-in moved differs.
class Still final : public Controller {
 public:
  Command step(const Observation&, Telemetry&) override { return {}; }
};

TEST(Replay, AnotherControllerIsComparedStepByStep) {
  const Recorded& r = recorded();
  const ReplayResult res = replay(r.recording, [](int, double) -> std::unique_ptr<Controller> {
    return std::make_unique<Still>();
  });
  EXPECT_GT(res.command_differences, r.recording.steps / 2);
  EXPECT_LE(res.first.size(), 20u);
}

class Throws final : public Controller {
 public:
  Command step(const Observation&, Telemetry&) override { throw std::runtime_error("boom"); }
};

TEST(Replay, AControllerThatThrowsIsNamed) {
  const Recorded& r = recorded();
  try {
    replay(r.recording,
           [](int, double) -> std::unique_ptr<Controller> { return std::make_unique<Throws>(); });
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the controller of robot 1 failed at t = "),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("boom"), std::string::npos);
  }
}

}  // namespace
}  // namespace formsim::record
