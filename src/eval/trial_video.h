#pragma once
// The trial's video: per control tick one frame of the overhead view (centred on the live
// robots) beside a tile per camera view with the blobs that drive its controller and a label of
// what the controller believes (conductor, or whom it follows).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "eval/robot_runtime.h"
#include "model/world.h"
#include "render/renderer.h"
#include "sim/physics_world.h"
#include "video/video_writer.h"

namespace formsim::eval {

struct VideoLayout {
  int overhead_px = 480;  // the overhead view is square, this many pixels
  double overhead_width_m = 6.0;
};

class TrialVideo {
 public:
  // An H.264 MP4 at `path`, at the controller's rate (simulation time).
  TrialVideo(const std::filesystem::path& path, const model::World& world, int n_robots,
             const VideoLayout& layout);
  // One frame: the scene now, and a tile per live robot with its latest delivered frame.
  void write(render::Renderer& renderer, const sim::PhysicsWorld& physics,
             const std::vector<RobotRuntime>& robots, double conductor_travel_m,
             const std::string& formation);
  void close();

 private:
  VideoLayout layout_;
  std::unique_ptr<video::VideoWriter> writer_;
  ImageRgba overhead_, frame_;
};

}  // namespace formsim::eval
