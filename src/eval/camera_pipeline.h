#pragma once
// The robots' cameras, on the camera's own schedule: render every live robot's view, corrupt it
// with the camera model (pixel effects, then drops and latency), find the watched markers in the
// delivered pixels, run the geometric oracle for the same targets, score the follower's view of
// its friend against ground truth (one io::PerceptionRow per follower and frame), and hand the
// world's perception (vision or oracle) to the controllers as RobotRuntime::blobs, with the
// delivered frame as RobotRuntime::camera_frame. A robot's detector is its own (RobotRuntime::
// detector) or the built-in blob detector.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "core/image.h"
#include "eval/faults.h"
#include "eval/sensor.h"
#include "model/world.h"
#include "render/renderer.h"
#include "vision/blob_detector.h"
#include "vision/camera_model.h"
#include "vision/oracle.h"

namespace formsim::eval {

// What the renderer draws of the robots now (robot index order).
render::SceneState scene_state(const sim::PhysicsWorld& physics,
                               const std::vector<RobotRuntime>& robots);
// `now` (scene_state's, robot index order) `ago_s` earlier: each body and pan head moved back at
// its current velocities, the motion within the last moments, for the rolling shutter's rows.
render::SceneState scene_state_ago(const render::SceneState& now, const sim::PhysicsWorld& physics,
                                   double ago_s);

// The cameras of the robots `view_robot` (physics indices) through the world's rolling shutter
// (camera.effects.rolling_shutter, on): row r of H is exposed readout x (H - 1 - r) / (H - 1)
// before now (bottom_to_top: readout x r / (H - 1)), so the last row read is now's. Each of the K
// bands is rendered whole at its middle row's time, from the scene moved back to then
// (scene_state_ago), and keeps its own rows. K renders per frame; `band_views` and
// `band_images` are scratch.
void render_rolling_shutter(render::Renderer& renderer, const model::World& world,
                            const sim::PhysicsWorld& physics, const render::SceneState& now,
                            const std::vector<int>& view_robot,
                            std::vector<render::CameraView>& band_views,
                            std::vector<ImageRgba>& band_images, std::vector<ImageRgba>& out);

class CameraPipeline final : public Sensor {
 public:
  // The renderer must outlive the pipeline.
  CameraPipeline(const model::World& world, std::uint64_t seed, double step_hz,
                 render::Renderer& renderer);
  void add_robot(const sim::PhysicsWorld& physics, int index) override;
  // The trial's faults (camera_blackout, frozen_frame); must outlive the pipeline.
  void set_faults(const Faults* faults) { faults_ = faults; }

 private:
  void apply_faults(const SensorContext& c);
  void publish(ImageRgba& frame, RobotRuntime& r);
  void update(const SensorContext& c) override;
  void apply_camera_model(const SensorContext& c);
  void oracle_and_score(const SensorContext& c);

  const model::World& world_;
  std::uint64_t seed_;
  render::Renderer& renderer_;
  vision::BlobDetector detector_;
  std::optional<vision::CameraModel> camera_model_;  // absent: the ideal camera
  Intrinsics intrinsics_;
  struct PerRobot {
    vision::FrameDelayLine delay_line;
    // The friend's ground truth at the last latency_frames + 1 frames.
    std::deque<std::optional<vision::MarkerTruth>> capture_truths;
    double last_yaw_rad = 0.0;  // body yaw at the previous frame (for the camera's motion)
    std::vector<Blob> last_oracle_blobs;  // what a frozen camera's oracle keeps reporting
    vision::CameraState camera_state;     // auto exposure
  };
  std::vector<PerRobot> per_robot_;  // per robot index
  std::vector<render::CameraView> views_;
  std::vector<int> view_robot_;
  std::vector<ImageRgba> images_;  // per view: rendered, corrupted; then swapped with the robot's
  std::vector<render::CameraView> band_views_;  // rolling shutter scratch
  std::vector<ImageRgba> band_images_;
  std::vector<bool> frame_delivered_;  // per view, this frame
  const Faults* faults_ = nullptr;
};

}  // namespace formsim::eval
