#pragma once
// The trial's video, one frame per control tick, that explains itself. The overhead view frames
// every live robot (eval/video_layout.h) and draws each robot's trail in its marker's colour,
// each follower's link to its friend in the true chain (green in place, red out, by the errors
// links.csv records), the conductor's look-ahead box (red when it sees an obstacle), a scale bar,
// and captions: time, travel and formation, Definition 1's verdict (or which criterion fails and
// by how much, from formation.csv's margins), and the run's events for a few seconds after each.
// A tile per camera view shows the blobs that drive its controller, the true centroid of the
// friend's marker, and what the controller believes (conductor, or whom it follows; whether its
// look-ahead sees something).
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "control/controller.h"
#include "core/image.h"
#include "eval/robot_runtime.h"
#include "eval/video_layout.h"
#include "formation/chain.h"
#include "io/trial_record.h"
#include "model/world.h"
#include "render/renderer.h"
#include "sim/physics_world.h"
#include "video/video_writer.h"

namespace formsim::eval {

// What the scoring recorded of this tick, for the captions and links.
struct VideoTick {
  double conductor_travel_m = 0.0;
  const std::string& formation;
  const io::FormationRow* formation_row = nullptr;  // this tick's Definition 1; null: none
  std::span<const io::LinkRow> links;               // this tick's links.csv rows
  const std::vector<io::EventRecord>& events;       // the run's events so far
};

class TrialVideo {
 public:
  // An H.264 MP4 at `path`, at the controller's rate (simulation time). `params` gives the
  // look-ahead box's shape.
  TrialVideo(const std::filesystem::path& path, const model::World& world,
             const control::ControllerParams& params, int n_robots, const VideoLayout& layout);
  // One frame: the scene now, and a tile per live robot with its latest delivered frame.
  void write(render::Renderer& renderer, const sim::PhysicsWorld& physics,
             const std::vector<RobotRuntime>& robots, const VideoTick& tick);
  void close();

 private:
  void draw_overhead(const sim::PhysicsWorld& physics, const std::vector<RobotRuntime>& robots,
                     const VideoTick& tick);
  void draw_tiles(const std::vector<RobotRuntime>& robots);
  void draw_captions(double t_s, const VideoTick& tick, int x_px, int y_px);

  const model::World& world_;
  control::ControllerParams params_;
  FrameLayout frame_layout_;
  OverheadFraming framing_;
  double dt_s_;
  struct TrailPoint {
    double t_s;
    Vec2 p_W;
  };
  std::map<int, std::deque<TrailPoint>> trails_;  // by robot id, oldest first
  std::unique_ptr<video::VideoWriter> writer_;
  ImageRgba overhead_, frame_, tile_;
};

}  // namespace formsim::eval
