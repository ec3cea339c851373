#pragma once
// formsim's public C++ entry point: one trial of a world, stepped from outside.
//
//   formsim::Trial trial("worlds/follow-n2.yaml", {.seed = 1, .overrides = {"camera.rate_hz=5"}});
//   trial.set_controller(2, std::make_unique<MyController>());   // or send commands per step:
//   while (!trial.done()) {
//     const auto& obs = trial.observations();                    // this control tick's
//     trial.step({{2, my_policy(obs.at(2))}});                   // others: their controllers
//   }
//   std::cout << trial.summary_json();
//
// A control tick: the world's events fire, the sensors that are due update, the observations
// are taken, then every live robot gets a Command (from step()'s argument, else from its
// controller) and the physics runs one control period. A robot's controller is the built-in
// Fredslund-Mataric one unless the world file names a plugin for it or set_controller()
// replaced it. Single-threaded: a trial and its EGL context belong to the thread that made it.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "formsim/command.h"
#include "formsim/controller.h"
#include "formsim/detector.h"
#include "formsim/error.h"
#include "formsim/ground_truth.h"
#include "formsim/observation.h"

namespace formsim {

struct TrialOptions {
  std::uint64_t seed = 1;
  // "dotted.key=value" over the world file, as `formsim run --set` (docs/world-format.md).
  std::vector<std::string> overrides;
  std::optional<std::filesystem::path> video_path;  // an H.264 MP4 of the trial
  std::string egl = "auto";                         // "auto", "device" or "surfaceless"
};

class Trial {
 public:
  // Loads and checks the world; throws InputError with every problem found, Error when EGL
  // cannot start.
  explicit Trial(const std::filesystem::path& world_file, const TrialOptions& options = {});
  ~Trial();
  Trial(const Trial&) = delete;
  Trial& operator=(const Trial&) = delete;

  // The observations of every live robot at the current control tick (advancing to it first).
  const std::map<int, Observation>& observations();
  // Finishes the current control tick: robots named in `commands` take that Command, the others
  // ask their controller. Throws Error for a command to a robot that is not alive.
  void step(const std::map<int, Command>& commands = {});
  // Steps until done().
  void run();
  // The trial ended: the conductor travelled the world's distance, the time ran out, or it
  // failed (a numerical blow-up, a controller or detector error).
  bool done() const;
  bool failed() const;
  double time_s() const;
  std::vector<int> robot_ids() const;  // live robots, ascending

  // Replace a robot's controller or detector (before or between steps).
  void set_controller(int id, std::unique_ptr<Controller> controller);
  void set_detector(int id, std::unique_ptr<Detector> detector);
  // What the robot's controller reported at the last control tick.
  const Telemetry& telemetry(int id) const;

  GroundTruth ground_truth(int id) const;  // throws Error for an unknown id

  // The summary.json text. Ends the trial where it stands (no further steps; call it after
  // done() for the whole trial). Same world, seed and commands give the same bytes, apart from
  // the wall-clock fields.
  std::string summary_json();
  // Writes summary.json, trajectory.csv, formation.csv, links.csv, perception.csv and world.json
  // into `dir`, atomically, as `formsim run --out` does. Ends the trial as summary_json() does.
  void write_outputs(const std::filesystem::path& dir);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formsim
