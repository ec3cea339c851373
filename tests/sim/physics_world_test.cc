// PhysicsWorld against real Bullet: drive kinematics, resting contact, laser, collisions, PTZ,
// encoders and determinism, with the Pioneer 2-DX defaults of model::RobotModel.
#include "sim/physics_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace formsim::sim {
namespace {

model::World make_world() {
  model::World w;  // defaults: 240 Hz, Pioneer 2-DX, 40 x 12 m floor, LMS200 181 beams / 8 m
  w.name = "sim-test";
  return w;
}

model::Obstacle box(double x, double y, double yaw_rad, const Vec3& size_m) {
  model::Obstacle o;
  o.shape = model::ObstacleShape::box;
  o.box_size_m = size_m;
  o.pose_W = {x, y, yaw_rad};
  return o;
}

int steps_for(const PhysicsWorld& pw, double seconds) {
  return static_cast<int>(std::lround(seconds / pw.step_s()));
}

void run(PhysicsWorld& pw, double seconds) {
  for (int i = 0, n = steps_for(pw, seconds); i < n; ++i) pw.step();
}

// Runs and accumulates robot 0's yaw change without wrapping.
double run_tracking_yaw(PhysicsWorld& pw, double seconds) {
  double total = 0.0, last = pw.robot_pose_W(0).yaw_rad;
  for (int i = 0, n = steps_for(pw, seconds); i < n; ++i) {
    pw.step();
    const double yaw = pw.robot_pose_W(0).yaw_rad;
    total += wrap_angle_rad(yaw - last);
    last = yaw;
  }
  return total;
}

double pitch_rad(const Isometry3& X) { return std::asin(-X.linear()(2, 0)); }
double roll_rad(const Isometry3& X) { return std::atan2(X.linear()(2, 1), X.linear()(2, 2)); }

TEST(PhysicsWorld, BasicsAndFixedStep) {
  PhysicsWorld pw(make_world(), {{1, {0, 0, 0}}, {2, {1, 0, 0}}});
  EXPECT_EQ(pw.robot_count(), 2);
  EXPECT_DOUBLE_EQ(pw.step_s(), 1.0 / 240.0);
  EXPECT_EQ(pw.time_s(), 0.0);
  run(pw, 1.0);
  EXPECT_NEAR(pw.time_s(), 1.0, 1e-12);
  EXPECT_TRUE(pw.state_finite());
  EXPECT_THROW(pw.robot_pose_W(2), std::out_of_range);
}

TEST(PhysicsWorld, StartPoseIsReportedExactly) {
  const Pose2 start{1.5, -2.0, 0.7};
  PhysicsWorld pw(make_world(), {{1, start}});
  const Pose2 p = pw.robot_pose_W(0);
  EXPECT_NEAR(p.x_m, start.x_m, 1e-6);
  EXPECT_NEAR(p.y_m, start.y_m, 1e-6);
  EXPECT_NEAR(p.yaw_rad, start.yaw_rad, 1e-6);
  EXPECT_NEAR(pw.X_W_B(0).translation().z(), 0.0, 1e-6);
}

TEST(PhysicsWorld, RestsOnTheFloor) {
  PhysicsWorld pw(make_world(), {{1, {2.0, 1.0, 0.3}}});
  run(pw, 2.0);
  const Isometry3 X = pw.X_W_B(0);
  EXPECT_NEAR(X.translation().z(), 0.0, 0.005);
  EXPECT_LT(std::abs(pitch_rad(X)), deg_to_rad(1.0));
  EXPECT_LT(std::abs(roll_rad(X)), deg_to_rad(1.0));
  const Pose2 p = pw.robot_pose_W(0);
  EXPECT_NEAR(p.x_m, 2.0, 0.005);
  EXPECT_NEAR(p.y_m, 1.0, 0.005);
  EXPECT_NEAR(p.yaw_rad, 0.3, deg_to_rad(0.5));
  EXPECT_LT(pw.robot_velocity_W_m_s(0).norm(), 1e-3);
}

TEST(PhysicsWorld, DrivesStraight) {
  PhysicsWorld pw(make_world(), {{1, {0, 0, 0}}});
  pw.set_drive(0, 0.3, 0.0);
  const double dyaw = run_tracking_yaw(pw, 10.0);
  const Pose2 p = pw.robot_pose_W(0);
  EXPECT_NEAR(std::hypot(p.x_m, p.y_m), 3.0, 0.05 * 3.0);
  EXPECT_LT(std::abs(p.y_m), 0.05);
  EXPECT_LT(std::abs(dyaw), deg_to_rad(2.0));
  EXPECT_NEAR(pw.robot_velocity_W_m_s(0).x(), 0.3, 0.03);
  EXPECT_TRUE(pw.state_finite());
}

TEST(PhysicsWorld, DrivesStraightAlongItsHeading) {
  const double yaw0 = deg_to_rad(135.0);
  PhysicsWorld pw(make_world(), {{1, {1.0, -1.0, yaw0}}});
  const double v = 0.5, T = 4.0;
  pw.set_drive(0, v, 0.0);
  run(pw, T);
  const Pose2 p = pw.robot_pose_W(0);
  const Vec2 d = p.position() - Vec2(1.0, -1.0);
  const double expected = v * T - v * v / (2.0 * pw.drive_accel_limit_m_s2());  // speed ramp
  EXPECT_NEAR(d.norm(), expected, 0.03 * expected);
  EXPECT_NEAR(std::atan2(d.y(), d.x()), yaw0, deg_to_rad(2.0));
}

TEST(PhysicsWorld, DrivesBackwards) {
  PhysicsWorld pw(make_world(), {{1, {0, 0, 0}}});
  pw.set_drive(0, -0.3, 0.0);
  run(pw, 5.0);
  const Pose2 p = pw.robot_pose_W(0);
  EXPECT_NEAR(p.x_m, -1.5, 0.075);
  EXPECT_LT(std::abs(p.y_m), 0.05);
}

TEST(PhysicsWorld, SpeedIsClampedToTopSpeed) {
  const model::World w = make_world();
  PhysicsWorld pw(w, {{1, {-15, 0, 0}}});
  pw.set_drive(0, 10.0, 0.0);
  run(pw, 3.0);
  EXPECT_NEAR(pw.robot_velocity_W_m_s(0).norm(), w.robot.max_speed_m_s, 0.1);
}

TEST(PhysicsWorld, RotatesInPlace) {
  PhysicsWorld pw(make_world(), {{1, {0, 0, 0}}});
  pw.set_drive(0, 0.0, 0.5);
  const double dyaw = run_tracking_yaw(pw, 4.0);
  EXPECT_NEAR(dyaw, 2.0, 0.2);
  EXPECT_LT(pw.robot_pose_W(0).position().norm(), 0.03);
}

TEST(PhysicsWorld, RotatesClockwise) {
  PhysicsWorld pw(make_world(), {{1, {0, 0, 0}}});
  pw.set_drive(0, 0.0, -1.0);
  const double dyaw = run_tracking_yaw(pw, 2.0);
  EXPECT_NEAR(dyaw, -2.0, 0.2);
}

TEST(PhysicsWorld, DrivesAnArc) {
  PhysicsWorld pw(make_world(), {{1, {0, 0, 0}}});
  pw.set_drive(0, 0.3, 0.3);  // radius v / w = 1 m, centre (0, 1) for a start at the origin
  run(pw, 5.0);
  const Pose2 p = pw.robot_pose_W(0);
  EXPECT_NEAR((p.position() - Vec2(0.0, 1.0)).norm(), 1.0, 0.05);
  EXPECT_GT(p.y_m, 0.5);  // turned left, about 1.5 rad round the circle
  EXPECT_NEAR(p.yaw_rad, 1.5, 0.15);
}

TEST(PhysicsWorld, OdometryCountsWheelTurns) {
  const model::World w = make_world();
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  pw.set_drive(0, 0.3, 0.0);
  while (pw.robot_pose_W(0).x_m < 1.0) pw.step();
  pw.set_drive(0, 0.0, 0.0);
  run(pw, 0.5);
  const double d = pw.robot_pose_W(0).position().norm();
  EXPECT_NEAR(d, 1.0, 0.05);  // it coasts a few cm down the speed ramp
  const WheelOdometry o = pw.wheel_odometry(0);
  const double expected = d / w.robot.wheel_radius_m;  // ~12.1 rad: unwrapping is exercised
  EXPECT_NEAR(o.left_angle_rad, expected, 0.02 * expected);
  EXPECT_NEAR(o.right_angle_rad, expected, 0.02 * expected);
  EXPECT_NEAR(o.left_angle_rad, 1.0 / w.robot.wheel_radius_m, 0.05 / w.robot.wheel_radius_m);
  EXPECT_NEAR(o.right_angle_rad, 1.0 / w.robot.wheel_radius_m, 0.05 / w.robot.wheel_radius_m);
}

TEST(PhysicsWorld, OdometryWhenTurning) {
  const model::World w = make_world();
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  pw.set_drive(0, 0.0, 1.0);
  run(pw, 2.0);
  const WheelOdometry o = pw.wheel_odometry(0);
  const double expected = 2.0 * 0.5 * w.robot.track_m / w.robot.wheel_radius_m;
  EXPECT_NEAR(o.right_angle_rad, expected, 0.05 * expected);
  EXPECT_NEAR(o.left_angle_rad, -expected, 0.05 * expected);
}

TEST(PhysicsWorld, PanSlewsAtMaxSpeedAndIsClamped) {
  const model::World w = make_world();
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  EXPECT_EQ(pw.pan_rad(0), 0.0);
  pw.set_pan_target(0, deg_to_rad(90.0));
  run(pw, 0.5);
  EXPECT_NEAR(rad_to_deg(pw.pan_rad(0)), 40.0, 1.0);
  EXPECT_NEAR(pw.pan_rate_rad_s(0), w.camera.pan_speed_max_rad_s, 1e-9);
  run(pw, 1.5);
  EXPECT_NEAR(rad_to_deg(pw.pan_rad(0)), 90.0, 1e-9);
  EXPECT_EQ(pw.pan_rate_rad_s(0), 0.0);

  pw.set_pan_target(0, deg_to_rad(150.0));
  run(pw, 1.0);
  EXPECT_NEAR(pw.pan_rad(0), w.camera.pan_max_rad, 1e-9);
  pw.set_pan_target(0, deg_to_rad(-150.0));
  run(pw, 4.0);
  EXPECT_NEAR(pw.pan_rad(0), -w.camera.pan_max_rad, 1e-9);
}

TEST(PhysicsWorld, CameraFrameFollowsMountAndPan) {
  const model::World w = make_world();
  const Pose2 start{1.0, 2.0, 0.5};
  PhysicsWorld pw(w, {{1, start}});
  pw.set_pan_target(0, deg_to_rad(30.0));
  run(pw, 1.0);
  const Isometry3 X_W_B = pw.X_W_B(0);
  const Isometry3 X_W_C = pw.X_W_C(0);
  EXPECT_TRUE(X_W_C.translation().isApprox(X_W_B * w.robot.camera_mount_B_m, 1e-9));
  const Vec3 x_C = X_W_C.linear().col(0);
  const double yaw = pw.robot_pose_W(0).yaw_rad;
  EXPECT_NEAR(std::atan2(x_C.y(), x_C.x()), yaw + deg_to_rad(30.0), 1e-3);
  EXPECT_NEAR(X_W_C.linear().col(2).z(), 1.0, 1e-3);  // z up
}

// The laser mount of a robot at the origin facing +x sits at x = laser_mount_B_m.x().
TEST(PhysicsWorld, LaserReadsWallDistances) {
  model::World w = make_world();
  const double mount_x = w.robot.laser_mount_B_m.x();
  const double thick = 0.2;
  w.obstacles.push_back(box(mount_x + 2.0 + 0.5 * thick, 0.0, 0.0, {thick, 8.0, 1.0}));
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  std::vector<double> r;
  for (int pass = 0; pass < 2; ++pass) {  // at the start pose and after settling
    pw.laser_scan(0, r);
    ASSERT_EQ(r.size(), 181u);
    EXPECT_NEAR(r[90], 2.0, 0.01);
    EXPECT_NEAR(r[45], 2.0 / std::cos(kPi / 4), 0.01);   // -45 degrees (right)
    EXPECT_NEAR(r[135], 2.0 / std::cos(kPi / 4), 0.01);  // +45 degrees (left)
    EXPECT_NEAR(r[0], w.laser.range_m, 1e-9);            // -90: parallel to the wall
    EXPECT_NEAR(r[180], w.laser.range_m, 1e-9);          // +90
    run(pw, 1.0);
  }
}

TEST(PhysicsWorld, LaserBeamsAreOrderedRightToLeft) {
  model::World w = make_world();
  // A box only on the robot's left (+y): only beams with positive angles see it.
  w.obstacles.push_back(box(0.0, 1.5, 0.0, {1.0, 0.2, 1.0}));
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  std::vector<double> r;
  pw.laser_scan(0, r);
  EXPECT_LT(r[180], w.laser.range_m);
  EXPECT_EQ(r[0], w.laser.range_m);
  EXPECT_NEAR(r[180], 1.5 - 0.1, 0.01);  // +90 degrees, from the mount at y = 0
}

TEST(PhysicsWorld, LaserSeesNothingInAnEmptyWorldAndNotItself) {
  const model::World w = make_world();
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  run(pw, 0.5);
  std::vector<double> r;
  pw.laser_scan(0, r);
  ASSERT_EQ(r.size(), static_cast<std::size_t>(w.laser.beams));
  for (double v : r) EXPECT_EQ(v, w.laser.range_m);
}

TEST(PhysicsWorld, LaserHitsAnotherRobotsChassis) {
  const model::World w = make_world();
  const auto& m = w.robot;
  // Robot 1 one metre ahead, facing away: the beam hits its rear face; facing back: its front.
  for (const double yaw2 : {0.0, kPi}) {
    PhysicsWorld pw(w, {{1, {0, 0, 0}}, {2, {1.0, 0, yaw2}}});
    std::vector<double> r;
    pw.laser_scan(0, r);
    const double face_x = yaw2 == 0.0 ? 1.0 + m.chassis_center_B_m.x() - 0.5 * m.chassis_size_m.x()
                                      : 1.0 - m.chassis_center_B_m.x() - 0.5 * m.chassis_size_m.x();
    EXPECT_NEAR(r[90], face_x - m.laser_mount_B_m.x(), 0.01) << "yaw2 " << yaw2;
    // And robot 1 sees robot 0 behind it only when facing it.
    std::vector<double> r2;
    pw.laser_scan(1, r2);
    if (yaw2 == kPi) {
      EXPECT_NEAR(
          r2[90],
          1.0 - m.laser_mount_B_m.x() - (0.5 * m.chassis_size_m.x() + m.chassis_center_B_m.x()),
          0.01);
    } else {
      EXPECT_EQ(r2[90], w.laser.range_m);
    }
  }
}

TEST(PhysicsWorld, LaserSeesCylinderObstacle) {
  model::World w = make_world();
  model::Obstacle c;
  c.shape = model::ObstacleShape::cylinder;
  c.cylinder_radius_m = 0.125;
  c.cylinder_height_m = 0.5;
  c.pose_W = {w.robot.laser_mount_B_m.x() + 3.0, 0.0, 0.0};
  w.obstacles.push_back(c);
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  std::vector<double> r;
  pw.laser_scan(0, r);
  EXPECT_NEAR(r[90], 3.0 - 0.125, 0.01);
}

TEST(PhysicsWorld, LaserSeesMeshObstacle) {
  model::World w = make_world();
  model::Obstacle o;
  o.shape = model::ObstacleShape::mesh;
  // A vertical 2 x 1 m quad facing -x at x = 0 of the obstacle frame.
  model::MeshPart part;
  part.positions_m = {{0, -1, 0}, {0, 1, 0}, {0, 1, 1}, {0, -1, 1}};
  part.normals = {{-1, 0, 0}, {-1, 0, 0}, {-1, 0, 0}, {-1, 0, 0}};
  part.indices = {0, 1, 2, 0, 2, 3};
  o.mesh.parts.push_back(part);
  o.pose_W = {w.robot.laser_mount_B_m.x() + 2.5, 0.0, 0.0};
  w.obstacles.push_back(o);
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  std::vector<double> r;
  pw.laser_scan(0, r);
  EXPECT_NEAR(r[90], 2.5, 0.01);
}

TEST(PhysicsWorld, RobotStopsAtAWall) {
  model::World w = make_world();
  const auto& m = w.robot;
  const double wall_face_x = 1.5;
  w.obstacles.push_back(box(wall_face_x + 0.1, 0.0, 0.0, {0.2, 4.0, 0.5}));
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  pw.set_drive(0, 0.5, 0.0);
  const double front_B = m.chassis_center_B_m.x() + 0.5 * m.chassis_size_m.x();
  double max_front = -1e9;
  for (int i = 0, n = steps_for(pw, 8.0); i < n; ++i) {
    pw.step();
    max_front = std::max(max_front, pw.robot_pose_W(0).x_m + front_B);
  }
  EXPECT_LT(max_front, wall_face_x + 0.01);
  EXPECT_GT(pw.robot_pose_W(0).x_m + front_B, wall_face_x - 0.03);  // it did reach the wall
  EXPECT_LT(pw.robot_velocity_W_m_s(0).norm(), 0.02);
  EXPECT_TRUE(pw.state_finite());
}

TEST(PhysicsWorld, RobotsCollideHeadOn) {
  const model::World w = make_world();
  const auto& m = w.robot;
  // Two robots 1.5 m apart drive into each other.
  PhysicsWorld pw(w, {{1, {0, 0, 0}}, {2, {1.5, 0, kPi}}});
  pw.set_drive(0, 0.5, 0.0);
  pw.set_drive(1, 0.5, 0.0);
  const double touch = 2.0 * (m.chassis_center_B_m.x() + 0.5 * m.chassis_size_m.x());
  double min_sep = 1e9;
  for (int i = 0, n = steps_for(pw, 5.0); i < n; ++i) {
    pw.step();
    min_sep =
        std::min(min_sep, (pw.robot_pose_W(1).position() - pw.robot_pose_W(0).position()).norm());
  }
  EXPECT_GT(min_sep, touch - 0.01);  // front faces meet, never interpenetrate
  EXPECT_LT(min_sep, touch + 0.02);
  EXPECT_TRUE(pw.state_finite());
}

TEST(PhysicsWorld, RobotPushesAStandingRobot) {
  const model::World w = make_world();
  PhysicsWorld pw(w, {{1, {0, 0, 0}}, {2, {1.0, 0, 0}}});
  pw.set_drive(0, 0.4, 0.0);
  run(pw, 4.0);
  // Robot 1's motors hold its wheels, but it is dynamic: it gets shoved forward.
  EXPECT_GT(pw.robot_pose_W(1).x_m, 1.05);
  EXPECT_TRUE(pw.state_finite());
}

TEST(PhysicsWorld, BrakingDoesNotPitchTheChassis) {
  const model::World w = make_world();
  PhysicsWorld pw(w, {{1, {-15, 0, 0}}});
  EXPECT_GT(pw.drive_accel_limit_m_s2(), 0.5);
  pw.set_drive(0, w.robot.max_speed_m_s, 0.0);
  run(pw, 3.0);
  pw.set_drive(0, 0.0, 0.0);
  double max_pitch = 0.0;
  for (int i = 0, n = steps_for(pw, 2.0); i < n; ++i) {
    pw.step();
    max_pitch = std::max(max_pitch, std::abs(pitch_rad(pw.X_W_B(0))));
  }
  EXPECT_LT(max_pitch, deg_to_rad(1.0));
  EXPECT_LT(pw.robot_velocity_W_m_s(0).norm(), 1e-2);
}

struct Snapshot {
  std::vector<Pose2> poses;
  std::vector<Isometry3> X;
  std::vector<WheelOdometry> odo;
  std::vector<double> scan;
};

Snapshot run_scenario() {
  model::World w = make_world();
  w.obstacles.push_back(box(3.0, 0.5, 0.3, {0.5, 0.5, 0.5}));
  w.obstacles.push_back(box(-2.0, -1.0, 0.0, {0.2, 3.0, 0.5}));
  // Robots 1 and 2 converge and collide; robot 0 drives past the box.
  PhysicsWorld pw(w, {{1, {0, 0, 0}}, {2, {-1.0, 2.0, 0.0}}, {3, {1.0, 2.3, kPi}}});
  Snapshot s;
  for (int i = 0; i < 2000; ++i) {
    if (i % 24 == 0) {  // 10 Hz control with changing commands, some into contact
      const double t = i * pw.step_s();
      pw.set_drive(0, 0.4, 0.3 * std::sin(t));
      pw.set_drive(1, 0.6, 0.1);
      pw.set_drive(2, 0.5, -0.2 * std::cos(0.7 * t));
      pw.set_pan_target(0, std::sin(t));
    }
    pw.step();
  }
  for (int r = 0; r < pw.robot_count(); ++r) {
    s.poses.push_back(pw.robot_pose_W(r));
    s.X.push_back(pw.X_W_B(r));
    s.odo.push_back(pw.wheel_odometry(r));
  }
  pw.laser_scan(0, s.scan);
  EXPECT_TRUE(pw.state_finite());
  return s;
}

TEST(PhysicsWorld, IsDeterministic) {
  const Snapshot a = run_scenario();
  const Snapshot b = run_scenario();
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    EXPECT_EQ(a.poses[i].x_m, b.poses[i].x_m);
    EXPECT_EQ(a.poses[i].y_m, b.poses[i].y_m);
    EXPECT_EQ(a.poses[i].yaw_rad, b.poses[i].yaw_rad);
    EXPECT_TRUE(a.X[i].matrix() == b.X[i].matrix());
    EXPECT_EQ(a.odo[i].left_angle_rad, b.odo[i].left_angle_rad);
    EXPECT_EQ(a.odo[i].right_angle_rad, b.odo[i].right_angle_rad);
  }
  EXPECT_EQ(a.scan, b.scan);
  // The robots did move (the scenario is not trivially static).
  EXPECT_GT(a.poses[0].position().norm(), 1.0);
}

}  // namespace
}  // namespace formsim::sim
