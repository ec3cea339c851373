// PhysicsWorld against real Bullet: drive kinematics, resting contact, laser, sonar, collisions
// and contact reports, PTZ, encoders, drop-outs and late-comers, and determinism, with the Pioneer
// 2-DX defaults of model::RobotModel.
#include "sim/physics_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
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

// A physics variant drives as the default model does: an arc and a turn in place end within 2 cm
// and 0.05 rad of the default's (which they do not equal, so the variant is live). Calls
// after_drive(variant world) after each.
template <class AfterDrive>
void expect_drives_as_the_default(const model::World& variant, const AfterDrive& after_drive) {
  for (const auto& [v_m_s, w_rad_s] : {std::pair{0.3, 0.3}, std::pair{0.0, 0.5}}) {
    PhysicsWorld a(make_world(), {{1, {0, 0, 0}}});
    PhysicsWorld b(variant, {{1, {0, 0, 0}}});
    a.set_drive(0, v_m_s, w_rad_s);
    b.set_drive(0, v_m_s, w_rad_s);
    run(a, 4.0);
    run(b, 4.0);
    const Pose2 pa = a.robot_pose_W(0), pb = b.robot_pose_W(0);
    EXPECT_LT((pa.position() - pb.position()).norm(), 0.02) << v_m_s;
    EXPECT_NEAR(wrap_angle_rad(pa.yaw_rad - pb.yaw_rad), 0.0, 0.05) << v_m_s;
    EXPECT_FALSE(pa.x_m == pb.x_m && pa.y_m == pb.y_m && pa.yaw_rad == pb.yaw_rad) << v_m_s;
    after_drive(b);
  }
}

// physics.trim_roller_contacts changes the rolling a little, not how the robot drives.
TEST(PhysicsWorld, TrimmedRollerContactsDriveAsTheUntrimmed) {
  model::World trimmed = make_world();
  trimmed.physics.trim_roller_contacts = true;
  expect_drives_as_the_default(trimmed, [](PhysicsWorld&) {});
}

// physics.lumped_caster: the robot rests level on its wheels and the caster shape, drives as with
// the jointed ball, and braked it stays put.
TEST(PhysicsWorld, LumpedCasterDrivesAsTheJointedBall) {
  model::World lumped = make_world();
  lumped.physics.lumped_caster = true;
  {
    PhysicsWorld pw(lumped, {{1, {2.0, 1.0, 0.3}}});
    run(pw, 2.0);
    const Isometry3 X = pw.X_W_B(0);
    EXPECT_NEAR(X.translation().z(), 0.0, 0.005);
    EXPECT_LT(std::abs(pitch_rad(X)), deg_to_rad(1.0));
    EXPECT_LT(std::abs(roll_rad(X)), deg_to_rad(1.0));
    EXPECT_LT(pw.robot_velocity_W_m_s(0).norm(), 1e-3);
  }
  expect_drives_as_the_default(lumped, [](PhysicsWorld& pw) {
    // Braked (inert), it creeps under a millimetre a second (2 mm in 2 s).
    pw.make_inert(0);
    run(pw, 1.0);
    const Pose2 stopped = pw.robot_pose_W(0);
    run(pw, 2.0);
    EXPECT_LT((pw.robot_pose_W(0).position() - stopped.position()).norm(), 2e-3);
  });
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
  EXPECT_NEAR(pw.pan_rate_rad_s(0), w.camera.ptz.pan_speed_max_rad_s, 1e-9);
  run(pw, 1.5);
  EXPECT_NEAR(rad_to_deg(pw.pan_rad(0)), 90.0, 1e-9);
  EXPECT_EQ(pw.pan_rate_rad_s(0), 0.0);

  pw.set_pan_target(0, deg_to_rad(150.0));
  run(pw, 1.0);
  EXPECT_NEAR(pw.pan_rad(0), w.camera.ptz.pan_max_rad, 1e-9);
  pw.set_pan_target(0, deg_to_rad(-150.0));
  run(pw, 4.0);
  EXPECT_NEAR(pw.pan_rad(0), -w.camera.ptz.pan_max_rad, 1e-9);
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

// ---- Sonar ----------------------------------------------------------------------------------

// The Pioneer 2-DX front ring.
model::World make_sonar_world() {
  model::World w = make_world();
  const double z = 0.18;
  w.robot.sonars.clear();
  const struct {
    double x, y, deg;
  } ring[] = {{0.08, -0.19, -90}, {0.14, -0.15, -50}, {0.17, -0.09, -30}, {0.18, -0.03, -10},
              {0.18, 0.03, 10},   {0.17, 0.09, 30},   {0.14, 0.15, 50},   {0.08, 0.19, 90}};
  for (const auto& t : ring) w.robot.sonars.push_back({{t.x, t.y, z}, deg_to_rad(t.deg)});
  return w;
}

TEST(PhysicsWorldSonar, ReadsAWallAhead) {
  model::World w = make_sonar_world();
  const double face_x = 1.0, thick = 0.2;
  w.obstacles.push_back(box(face_x + 0.5 * thick, 0.0, 0.0, {thick, 8.0, 1.0}));
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  std::vector<double> r;
  for (int pass = 0; pass < 2; ++pass) {  // at the start pose and after settling
    pw.sonar_scan(0, r);
    ASSERT_EQ(r.size(), 8u);
    const double front = (face_x - 0.18) / std::cos(deg_to_rad(10.0));
    EXPECT_NEAR(r[3], front, 0.01);
    EXPECT_NEAR(r[4], front, 0.01);
    EXPECT_NEAR(r[2], (face_x - 0.17) / std::cos(deg_to_rad(30.0)), 0.01);
    EXPECT_NEAR(r[5], (face_x - 0.17) / std::cos(deg_to_rad(30.0)), 0.01);
    EXPECT_NEAR(r[1], (face_x - 0.14) / std::cos(deg_to_rad(50.0)), 0.01);
    EXPECT_EQ(r[0], w.robot.sonar_range_max_m);  // -90: parallel to the wall
    EXPECT_EQ(r[7], w.robot.sonar_range_max_m);
    run(pw, 1.0);
  }
}

TEST(PhysicsWorldSonar, BeamsTurnWithTheRobot) {
  model::World w = make_sonar_world();
  const double face_x = 2.0, thick = 0.2;
  w.obstacles.push_back(box(face_x + 0.5 * thick, 0.0, 0.0, {thick, 8.0, 1.0}));
  const double yaw = deg_to_rad(10.0);
  PhysicsWorld pw(w, {{1, {0.3, -0.4, yaw}}});
  std::vector<double> r;
  pw.sonar_scan(0, r);
  // The -10 degree transducer now points along +x.
  const Vec3 p = pw.X_W_B(0) * w.robot.sonars[3].position_B_m;
  EXPECT_NEAR(r[3], face_x - p.x(), 0.01);
  const Vec3 q = pw.X_W_B(0) * w.robot.sonars[4].position_B_m;  // +10: 20 degrees off +x
  EXPECT_NEAR(r[4], (face_x - q.x()) / std::cos(2.0 * yaw), 0.01);
}

TEST(PhysicsWorldSonar, CloseWallReadsTheMinimum) {
  model::World w = make_sonar_world();
  const double face_x = 0.18 + 0.05, thick = 0.2;
  w.obstacles.push_back(box(face_x + 0.5 * thick, 0.0, 0.0, {thick, 8.0, 1.0}));
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  run(pw, 0.5);
  std::vector<double> r;
  pw.sonar_scan(0, r);
  ASSERT_EQ(r.size(), 8u);
  for (std::size_t i = 1; i <= 6; ++i) EXPECT_EQ(r[i], w.robot.sonar_range_min_m) << i;
  EXPECT_EQ(r[0], w.robot.sonar_range_max_m);
  EXPECT_EQ(r[7], w.robot.sonar_range_max_m);
}

// The front transducers sit on the chassis face: pressed against a wall they must read the
// minimum, not miss the wall their beams start in.
TEST(PhysicsWorldSonar, PressedAgainstAWallReadsTheMinimum) {
  model::World w = make_sonar_world();
  const double face_x = 0.18 + 0.3;
  w.obstacles.push_back(box(face_x + 0.1, 0.0, 0.0, {0.2, 4.0, 0.5}));
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  pw.set_drive(0, 0.5, 0.0);
  int pressed_steps = 0;
  std::vector<double> r;
  for (int i = 0, n = steps_for(pw, 3.0); i < n; ++i) {
    pw.step();
    if (pw.contacts().empty()) continue;
    ++pressed_steps;
    pw.sonar_scan(0, r);
    for (std::size_t k = 1; k <= 6; ++k) ASSERT_EQ(r[k], w.robot.sonar_range_min_m) << k;
  }
  EXPECT_GT(pressed_steps, steps_for(pw, 1.0));
}

TEST(PhysicsWorldSonar, EmptyWorldReadsMaxAndNotItself) {
  const model::World w = make_sonar_world();
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  run(pw, 0.5);
  std::vector<double> r;
  pw.sonar_scan(0, r);
  ASSERT_EQ(r.size(), 8u);
  for (double v : r) EXPECT_EQ(v, w.robot.sonar_range_max_m);
}

TEST(PhysicsWorldSonar, NoRingGivesNoRanges) {
  PhysicsWorld pw(make_world(), {{1, {0, 0, 0}}});
  std::vector<double> r{1.0, 2.0};
  pw.sonar_scan(0, r);
  EXPECT_TRUE(r.empty());
}

TEST(PhysicsWorldSonar, SeesAnotherRobotToTheSide) {
  const model::World w = make_sonar_world();
  // Robot 2 one metre to the left, broadside: the +90 transducer at y = 0.19 reads the gap to
  // robot 2's right flank at y = 1 - 0.19.
  PhysicsWorld pw(w, {{1, {0, 0, 0}}, {2, {0.04, 1.0, 0}}});
  std::vector<double> r;
  pw.sonar_scan(0, r);
  EXPECT_NEAR(r[7], 1.0 - 2 * 0.19, 0.01);
  EXPECT_EQ(r[0], w.robot.sonar_range_max_m);
}

// ---- Contacts -------------------------------------------------------------------------------

bool has_contact(const PhysicsWorld& pw, PhysicsWorld::Contact::Kind kind, int a, int b) {
  for (const auto& c : pw.contacts())
    if (c.kind == kind && c.a == a && c.b == b) return true;
  return false;
}

using Kind = PhysicsWorld::Contact::Kind;

TEST(PhysicsWorldContacts, RobotsDrivenIntoEachOther) {
  const model::World w = make_world();
  PhysicsWorld pw(w, {{1, {0, 0, 0}}, {2, {1.5, 0, kPi}}});
  pw.set_drive(0, 0.5, 0.0);
  pw.set_drive(1, 0.5, 0.0);
  EXPECT_TRUE(pw.contacts().empty());
  int steps_touching = 0;
  for (int i = 0, n = steps_for(pw, 4.0); i < n; ++i) {
    pw.step();
    for (const auto& c : pw.contacts()) {
      EXPECT_EQ(c.kind, Kind::robot_robot);
      EXPECT_EQ(c.a, 0);
      EXPECT_EQ(c.b, 1);
    }
    if (has_contact(pw, Kind::robot_robot, 0, 1)) ++steps_touching;
  }
  // Still pushing against each other at the end.
  EXPECT_TRUE(has_contact(pw, Kind::robot_robot, 0, 1));
  EXPECT_EQ(pw.contacts().size(), 1u);
  EXPECT_EQ(pw.robot_robot_contact_count(), 1);  // one collision, not one per step
  EXPECT_GT(steps_touching, steps_for(pw, 1.0));
  EXPECT_EQ(pw.robot_obstacle_contact_count(), 0);
}

TEST(PhysicsWorldContacts, RobotDrivenIntoAWall) {
  model::World w = make_world();
  w.obstacles.push_back(box(0.0, 3.0, 0.0, {0.5, 0.5, 0.5}));  // index 0: out of the way
  w.obstacles.push_back(box(1.6, 0.0, 0.0, {0.2, 4.0, 0.5}));  // index 1: the wall
  PhysicsWorld pw(w, {{1, {0, 0, 0}}});
  pw.set_drive(0, 0.5, 0.0);
  run(pw, 6.0);
  EXPECT_EQ(pw.robot_obstacle_contact_count(), 1);
  EXPECT_EQ(pw.robot_robot_contact_count(), 0);
  ASSERT_EQ(pw.contacts().size(), 1u);
  EXPECT_EQ(pw.contacts()[0].kind, Kind::robot_obstacle);
  EXPECT_EQ(pw.contacts()[0].a, 0);
  EXPECT_EQ(pw.contacts()[0].b, 1);
}

// A lasting push rests at a few micrometres either side of zero distance: the contact must hold
// without flicker (one onset) for gentle bumps as well as hard ones.
TEST(PhysicsWorldContacts, OneOnsetPerCollisionAtAnySpeed) {
  for (const double v : {0.02, 0.1, 0.5, 1.6}) {
    model::World w = make_world();
    const double face_x = 0.18 + 1.0 * v;  // reached after ~1 s
    w.obstacles.push_back(box(face_x + 0.1, 0.0, 0.0, {0.2, 4.0, 0.5}));
    PhysicsWorld pw(w, {{1, {0, 0, 0}}});
    pw.set_drive(0, v, 0.0);
    int first = -1, last = -1;
    for (int i = 0, n = steps_for(pw, 5.0); i < n; ++i) {
      pw.step();
      if (!pw.contacts().empty()) {
        if (first < 0) first = i;
        last = i;
      }
    }
    // At top speed the chassis rebounds off the wall (~0.7 mm for ~70 ms) and hits it again.
    EXPECT_GE(pw.robot_obstacle_contact_count(), 1) << "v " << v;
    EXPECT_LE(pw.robot_obstacle_contact_count(), v > 1.0 ? 2 : 1) << "v " << v;
    ASSERT_GE(first, 0) << "v " << v;
    EXPECT_EQ(last, steps_for(pw, 5.0) - 1) << "v " << v;  // held to the end
    EXPECT_GT(last - first, steps_for(pw, 1.0)) << "v " << v;
  }
}

TEST(PhysicsWorldContacts, ContactsAreSortedAndCounted) {
  model::World w = make_world();
  w.obstacles.push_back(box(1.6, 0.0, 0.0, {0.2, 4.0, 0.5}));   // wall in front of 0 and 1
  w.obstacles.push_back(box(1.6, -3.0, 0.0, {0.2, 1.0, 0.5}));  // wall in front of 2
  // Robots 1 and 2 start side by side and are driven into the walls; robot 0 drives into 1.
  PhysicsWorld pw(w, {{1, {-1.0, 0, 0}}, {2, {0.5, 0, 0}}, {3, {0.5, -3.0, 0}}});
  for (int r = 0; r < 3; ++r) pw.set_drive(r, 0.4, 0.0);
  run(pw, 6.0);
  const auto& c = pw.contacts();
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].kind, Kind::robot_robot);
  EXPECT_EQ(c[0].a, 0);
  EXPECT_EQ(c[0].b, 1);
  EXPECT_EQ(c[1].kind, Kind::robot_obstacle);
  EXPECT_EQ(c[1].a, 1);
  EXPECT_EQ(c[1].b, 0);
  EXPECT_EQ(c[2].kind, Kind::robot_obstacle);
  EXPECT_EQ(c[2].a, 2);
  EXPECT_EQ(c[2].b, 1);
  EXPECT_GE(pw.robot_robot_contact_count(), 1);
  EXPECT_GE(pw.robot_obstacle_contact_count(), 2);
}

TEST(PhysicsWorldContacts, NoneWhenRestingOrDrivingApart) {
  const model::World w = make_world();
  {
    PhysicsWorld pw(w, {{1, {0, 0, 0}}});
    for (int i = 0, n = steps_for(pw, 5.0); i < n; ++i) {
      pw.step();
      ASSERT_TRUE(pw.contacts().empty()) << "step " << i;
    }
    EXPECT_EQ(pw.robot_robot_contact_count(), 0);
    EXPECT_EQ(pw.robot_obstacle_contact_count(), 0);
  }
  {
    PhysicsWorld pw(w, {{1, {-1, 0, 0}}, {2, {-1, 1.0, 0}}});
    pw.set_drive(0, 0.4, 0.0);
    pw.set_drive(1, 0.4, 0.0);
    for (int i = 0, n = steps_for(pw, 5.0); i < n; ++i) {
      pw.step();
      ASSERT_TRUE(pw.contacts().empty()) << "step " << i;
    }
    EXPECT_EQ(pw.robot_robot_contact_count(), 0);
    EXPECT_EQ(pw.robot_obstacle_contact_count(), 0);
  }
}

// ---- Drop-outs and late-comers --------------------------------------------------------------

TEST(PhysicsWorldEvents, RemovedRobotIsGone) {
  const model::World w = make_sonar_world();
  PhysicsWorld pw(w, {{1, {0, 0, 0}}, {2, {1.0, 0, 0.2}}});
  run(pw, 0.5);
  std::vector<double> r;
  pw.laser_scan(0, r);
  ASSERT_LT(r[90], 1.0);  // robot 1 is in the way
  const Pose2 p1 = pw.robot_pose_W(1);
  const Isometry3 X1 = pw.X_W_B(1);
  const Isometry3 C1 = pw.X_W_C(1);
  const WheelOdometry o1 = pw.wheel_odometry(1);
  const double pan1 = pw.pan_rad(1);

  pw.remove_robot(1);
  EXPECT_FALSE(pw.robot_in_world(1));
  EXPECT_TRUE(pw.robot_in_world(0));
  EXPECT_EQ(pw.robot_count(), 2);
  pw.remove_robot(1);  // idempotent
  pw.laser_scan(0, r);
  EXPECT_EQ(r[90], w.laser.range_m);
  pw.sonar_scan(0, r);
  for (double v : r) EXPECT_EQ(v, w.robot.sonar_range_max_m);

  // Commands to the removed robot are no-ops; its scans read max.
  pw.set_drive(1, 0.5, 0.5);
  pw.set_pan_target(1, 1.0);
  pw.laser_scan(1, r);
  ASSERT_EQ(r.size(), 181u);
  for (double v : r) EXPECT_EQ(v, w.laser.range_m);
  pw.sonar_scan(1, r);
  ASSERT_EQ(r.size(), 8u);
  for (double v : r) EXPECT_EQ(v, w.robot.sonar_range_max_m);

  // Robot 0 drives through robot 1's former place without touching anything.
  pw.set_drive(0, 0.5, 0.0);
  for (int i = 0, n = steps_for(pw, 4.0); i < n; ++i) {
    pw.step();
    ASSERT_TRUE(pw.contacts().empty());
  }
  EXPECT_GT(pw.robot_pose_W(0).x_m, 1.5);
  EXPECT_LT(std::abs(pw.robot_pose_W(0).y_m), 0.05);
  EXPECT_EQ(pw.robot_robot_contact_count(), 0);
  EXPECT_TRUE(pw.state_finite());

  // Robot 1's readings are frozen.
  const Pose2 q1 = pw.robot_pose_W(1);
  EXPECT_EQ(q1.x_m, p1.x_m);
  EXPECT_EQ(q1.y_m, p1.y_m);
  EXPECT_EQ(q1.yaw_rad, p1.yaw_rad);
  EXPECT_TRUE(pw.X_W_B(1).matrix() == X1.matrix());
  EXPECT_TRUE(pw.X_W_C(1).matrix() == C1.matrix());
  EXPECT_EQ(pw.wheel_odometry(1).left_angle_rad, o1.left_angle_rad);
  EXPECT_EQ(pw.wheel_odometry(1).right_angle_rad, o1.right_angle_rad);
  EXPECT_EQ(pw.pan_rad(1), pan1);
  EXPECT_EQ(pw.pan_rate_rad_s(1), 0.0);
  EXPECT_EQ(pw.robot_velocity_W_m_s(1).norm(), 0.0);
}

TEST(PhysicsWorldEvents, RemovalEndsAContact) {
  PhysicsWorld pw(make_world(), {{1, {0, 0, 0}}, {2, {1.5, 0, kPi}}});
  pw.set_drive(0, 0.5, 0.0);
  pw.set_drive(1, 0.5, 0.0);
  run(pw, 4.0);
  ASSERT_TRUE(has_contact(pw, Kind::robot_robot, 0, 1));
  const int count = pw.robot_robot_contact_count();
  pw.remove_robot(0);
  EXPECT_TRUE(pw.contacts().empty());
  run(pw, 2.0);
  EXPECT_TRUE(pw.contacts().empty());
  EXPECT_EQ(pw.robot_robot_contact_count(), count);
  EXPECT_LT(pw.robot_pose_W(1).x_m, 0.5);  // robot 1 drove on through
  EXPECT_TRUE(pw.state_finite());
}

TEST(PhysicsWorldEvents, InertRobotIsAnObstacle) {
  const model::World w = make_world();
  const auto& m = w.robot;
  // Robot 1 drives off, is made inert, and is then commanded (or, in the twin run, not).
  struct Result {
    Pose2 stopped, later;
    double pan_stopped = 0.0, pan_later = 0.0;
    std::vector<double> scan;
    int rr = 0;
    bool touching = false, finite = false;
  };
  const auto scenario = [&](bool command) {
    PhysicsWorld pw(w, {{1, {0, 0, 0}}, {2, {1.5, 0, 0}}});
    pw.set_drive(1, 0.3, 0.0);
    pw.set_pan_target(1, 0.5);
    run(pw, 0.5);
    pw.make_inert(1);
    pw.make_inert(1);  // idempotent
    EXPECT_TRUE(pw.robot_in_world(1));
    run(pw, 1.0);  // it brakes to a stop
    Result res;
    res.stopped = pw.robot_pose_W(1);
    res.pan_stopped = pw.pan_rad(1);
    if (command) {
      pw.set_drive(1, 0.5, 1.0);
      pw.set_pan_target(1, -1.0);
    }
    run(pw, 2.0);
    res.later = pw.robot_pose_W(1);
    res.pan_later = pw.pan_rad(1);
    pw.laser_scan(0, res.scan);
    pw.set_drive(0, 0.4, 0.0);  // robot 0 pushes into it
    run(pw, 5.0);
    res.rr = pw.robot_robot_contact_count();
    res.touching = has_contact(pw, Kind::robot_robot, 0, 1);
    res.finite = pw.state_finite();
    return res;
  };
  const Result a = scenario(true), b = scenario(false);

  // Commands are ignored: bit-identical to the run without them, and it stays put (braked wheels
  // creep well under a millimetre a second).
  EXPECT_EQ(a.later.x_m, b.later.x_m);
  EXPECT_EQ(a.later.y_m, b.later.y_m);
  EXPECT_EQ(a.later.yaw_rad, b.later.yaw_rad);
  EXPECT_NEAR(a.later.x_m, a.stopped.x_m, 2e-3);
  EXPECT_NEAR(a.later.y_m, a.stopped.y_m, 2e-3);
  EXPECT_NEAR(a.later.yaw_rad, a.stopped.yaw_rad, 2e-3);
  EXPECT_EQ(a.pan_later, a.pan_stopped);
  EXPECT_GT(a.pan_stopped, 0.3);  // it had panned before dying, and stopped there

  // Robot 0's laser hits its rear face.
  const double rear_x = a.later.x_m + m.chassis_center_B_m.x() - 0.5 * m.chassis_size_m.x();
  EXPECT_NEAR(a.scan[90], rear_x - m.laser_mount_B_m.x(), 0.01);

  // Pushing it records a contact.
  EXPECT_GE(a.rr, 1);
  EXPECT_TRUE(a.touching);
  EXPECT_TRUE(a.finite);
}

TEST(PhysicsWorldEvents, LateComerDrives) {
  PhysicsWorld pw(make_world(), {{1, {0, 0, 0}}});
  run(pw, 1.0);
  const Pose2 start{-1.0, 2.0, 0.0};
  const int idx = pw.add_robot({7, start});
  EXPECT_EQ(idx, 1);
  EXPECT_EQ(pw.robot_count(), 2);
  EXPECT_TRUE(pw.robot_in_world(1));
  EXPECT_NEAR(pw.robot_pose_W(1).x_m, start.x_m, 1e-6);
  pw.set_drive(1, 0.3, 0.0);
  run(pw, 5.0);
  const Pose2 p = pw.robot_pose_W(1);
  EXPECT_NEAR((p.position() - start.position()).norm(), 1.5, 0.05 * 1.5);
  EXPECT_LT(std::abs(p.y_m - start.y_m), 0.05);
  EXPECT_TRUE(pw.contacts().empty());
  EXPECT_TRUE(pw.state_finite());
  std::vector<double> r;
  pw.laser_scan(0, r);  // robot 0 sees nothing: the late-comer is beside and behind it
  EXPECT_EQ(r.size(), 181u);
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

// Events: a late-comer at 1 s that drives into robot 0, robot 1 removed at 2 s, robot 2 made
// inert at 3 s and pushed.
struct EventSnapshot {
  Snapshot s;
  std::vector<PhysicsWorld::Contact> contacts;
  int rr = 0, ro = 0;
};

EventSnapshot run_event_scenario() {
  model::World w = make_sonar_world();
  w.obstacles.push_back(box(3.0, 0.5, 0.3, {0.5, 0.5, 0.5}));
  PhysicsWorld pw(w, {{1, {0, 0, 0}}, {2, {1.0, 0.1, 0.0}}, {3, {2.2, -0.5, kPi / 2}}});
  EventSnapshot e;
  int added = -1;
  for (int i = 0; i < 2400; ++i) {
    if (i == 240) added = pw.add_robot({9, {0.5, -1.5, kPi / 2}});
    if (i == 480) pw.remove_robot(1);
    if (i == 720) pw.make_inert(2);
    if (i % 24 == 0) {
      const double t = i * pw.step_s();
      pw.set_drive(0, 0.5, 0.2 * std::sin(t));
      pw.set_drive(1, 0.2, 0.0);
      pw.set_drive(2, 0.3, 0.3);
      if (added >= 0) pw.set_drive(added, 0.6, 0.1 * std::cos(t));
      pw.set_pan_target(0, std::sin(t));
    }
    pw.step();
  }
  for (int r = 0; r < pw.robot_count(); ++r) {
    e.s.poses.push_back(pw.robot_pose_W(r));
    e.s.X.push_back(pw.X_W_B(r));
    e.s.odo.push_back(pw.wheel_odometry(r));
  }
  pw.laser_scan(0, e.s.scan);
  std::vector<double> sonar;
  pw.sonar_scan(0, sonar);
  e.s.scan.insert(e.s.scan.end(), sonar.begin(), sonar.end());
  e.contacts = pw.contacts();
  e.rr = pw.robot_robot_contact_count();
  e.ro = pw.robot_obstacle_contact_count();
  EXPECT_TRUE(pw.state_finite());
  return e;
}

TEST(PhysicsWorld, IsDeterministicWithEvents) {
  const EventSnapshot a = run_event_scenario();
  const EventSnapshot b = run_event_scenario();
  ASSERT_EQ(a.s.poses.size(), 4u);
  ASSERT_EQ(b.s.poses.size(), 4u);
  for (std::size_t i = 0; i < a.s.poses.size(); ++i) {
    EXPECT_EQ(a.s.poses[i].x_m, b.s.poses[i].x_m) << i;
    EXPECT_EQ(a.s.poses[i].y_m, b.s.poses[i].y_m) << i;
    EXPECT_EQ(a.s.poses[i].yaw_rad, b.s.poses[i].yaw_rad) << i;
    EXPECT_TRUE(a.s.X[i].matrix() == b.s.X[i].matrix()) << i;
    EXPECT_EQ(a.s.odo[i].left_angle_rad, b.s.odo[i].left_angle_rad) << i;
    EXPECT_EQ(a.s.odo[i].right_angle_rad, b.s.odo[i].right_angle_rad) << i;
  }
  EXPECT_EQ(a.s.scan, b.s.scan);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t i = 0; i < a.contacts.size(); ++i) {
    EXPECT_EQ(a.contacts[i].kind, b.contacts[i].kind);
    EXPECT_EQ(a.contacts[i].a, b.contacts[i].a);
    EXPECT_EQ(a.contacts[i].b, b.contacts[i].b);
  }
  EXPECT_EQ(a.rr, b.rr);
  EXPECT_EQ(a.ro, b.ro);
  // The scenario is not trivial: something collided and the late-comer moved.
  EXPECT_GE(a.rr + a.ro, 1);
  EXPECT_GT((a.s.poses[3].position() - Vec2(0.5, -1.5)).norm(), 1.0);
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

// ---- PTZ options and line of sight ----------------------------------------------------------

namespace formsim::sim {
namespace {

TEST(PhysicsWorldPtz, CommandsReachThePtzUnit) {
  model::World w = make_world();
  w.camera.ptz.command_latency_s = 0.1;  // 24 steps at 240 Hz
  w.camera.ptz.encoder_resolution_rad = deg_to_rad(0.5);
  w.camera.ptz.backlash_rad = deg_to_rad(2.0);
  PhysicsWorld pw(w, {{1, {0, 0, 0}}, {2, {2, 0, 0}}});
  run(pw, 0.25);
  pw.set_pan_command(0, {PtzMode::velocity, 0.5});
  pw.set_pan_target(1, 0.5);
  for (int i = 0; i < 24; ++i) {
    pw.step();
    ASSERT_EQ(pw.pan_rad(0), 0.0);
    ASSERT_EQ(pw.pan_rad(1), 0.0);
  }
  run(pw, 1.0);
  // Velocity mode: 0.5 rad/s for 1 s, the first degree of motor travel taken up by the play.
  EXPECT_NEAR(pw.pan_rate_rad_s(0), 0.5, 1e-9);
  EXPECT_NEAR(pw.pan_rad(0), 0.5 - 0.5 * w.camera.ptz.backlash_rad, 1e-9);
  const double res = w.camera.ptz.encoder_resolution_rad;
  const double codes = pw.pan_encoder_rad(0) / res;
  EXPECT_NEAR(codes, std::round(codes), 1e-9);
  EXPECT_NEAR(pw.pan_encoder_rad(0), 0.5, 0.5 * res + 1e-9);
  // Position mode: the encoder settles on the target, the head half the play short of it.
  EXPECT_NEAR(pw.pan_encoder_rad(1), 0.5, 0.5 * res + 1e-9);
  EXPECT_NEAR(pw.pan_rad(1), 0.5 - 0.5 * w.camera.ptz.backlash_rad, 1e-9);
  // The camera sees the head.
  const Vec3 x_C = pw.X_W_C(1).linear().col(0);
  EXPECT_NEAR(std::atan2(x_C.y(), x_C.x()), pw.robot_pose_W(1).yaw_rad + pw.pan_rad(1), 1e-6);

  // Inert: velocity commands are ignored too, and the head stops where it is.
  pw.make_inert(0);
  const double held = pw.pan_rad(0);
  pw.set_pan_command(0, {PtzMode::velocity, -0.5});
  run(pw, 1.0);
  EXPECT_EQ(pw.pan_rad(0), held);
  EXPECT_EQ(pw.pan_rate_rad_s(0), 0.0);
}

TEST(PhysicsWorldPtz, DefaultEncoderIsTheHead) {
  PhysicsWorld pw(make_world(), {{1, {0, 0, 0}}});
  pw.set_pan_target(0, 0.7);
  for (int i = 0; i < 300; ++i) {
    pw.step();
    ASSERT_EQ(pw.pan_encoder_rad(0), pw.pan_rad(0));
  }
  EXPECT_EQ(pw.pan_rad(0), 0.7);
}

TEST(PhysicsWorldLineOfSight, BoxObstacleBlocks) {
  model::World w = make_world();
  w.obstacles.push_back(box(2.0, 0.0, 0.0, {0.2, 1.0, 1.0}));
  PhysicsWorld pw(w, {});
  EXPECT_TRUE(pw.segment_blocked({1.0, 0.0, 0.5}, {3.0, 0.0, 0.5}, {}));
  EXPECT_TRUE(pw.segment_blocked({3.0, 0.2, 0.3}, {1.0, -0.3, 0.6}, {}));   // either way
  EXPECT_FALSE(pw.segment_blocked({1.0, 0.7, 0.5}, {3.0, 0.7, 0.5}, {}));   // beside it
  EXPECT_FALSE(pw.segment_blocked({1.0, 0.0, 1.1}, {3.0, 0.0, 1.1}, {}));   // over it
  EXPECT_FALSE(pw.segment_blocked({1.0, 0.0, 0.5}, {1.85, 0.0, 0.5}, {}));  // ends short of it
  EXPECT_TRUE(pw.segment_blocked({1.0, 0.0, 0.5}, {1.95, 0.0, 0.5}, {}));   // ends inside it
  EXPECT_TRUE(pw.segment_blocked({1.0, 0.0, 0.5}, {2.0, 0.0, -0.5}, {}));   // into the floor
  // A segment that starts inside a body does not hit it (only surfaces entered count).
  EXPECT_FALSE(pw.segment_blocked({2.0, 0.0, 0.5}, {3.0, 0.0, 0.5}, {}));
  EXPECT_FALSE(pw.segment_blocked({2.0, 0.0, 0.5}, {2.0, 0.0, 0.1}, {}));
  // Ignoring robots does not ignore obstacles.
  EXPECT_TRUE(pw.segment_blocked({1.0, 0.0, 0.5}, {3.0, 0.0, 0.5}, {0, 1, 2}));
}

TEST(PhysicsWorldLineOfSight, IgnoredRobotsAndAThirdRobot) {
  model::World w = make_world();
  // The Pioneer mesh's marker (models/pioneer2dx: a cylinder r = 5 cm, z 0.38 .. 0.50 m).
  w.robot.marker_center_B_m = {-0.04, 0.0, 0.44};
  const auto& m = w.robot;
  // A at the origin looks along +x at B 3 m ahead; C stands 1.5 m ahead, off to the side.
  PhysicsWorld pw(w, {{1, {0, 0, 0}}, {2, {3.0, 0, kPi / 2}}, {3, {1.5, 1.5, 0}}});
  run(pw, 0.5);  // settle on the floor
  const Vec3 camera_A = pw.X_W_C(0).translation();
  const Vec3 body_B = pw.X_W_B(1) * m.chassis_center_B_m;  // inside B's chassis box
  const Vec3 marker_B = pw.X_W_B(1) * m.marker_center_B_m;
  const Vec3 front_A = pw.X_W_B(0) * Vec3(0.1, 0.0, 0.15);  // inside A's chassis, body height

  // Into B's own body: blocked by B unless B is ignored.
  EXPECT_TRUE(pw.segment_blocked(camera_A, body_B, {0}));
  EXPECT_FALSE(pw.segment_blocked(camera_A, body_B, {0, 1}));
  EXPECT_FALSE(pw.segment_blocked(camera_A, body_B, {1, 0}));
  EXPECT_FALSE(pw.segment_blocked(front_A, body_B, {0, 1}));
  EXPECT_FALSE(pw.segment_blocked(front_A, body_B, {1}));  // starts inside A: A does not count
  // The marker sits above every chassis: nothing in the way.
  EXPECT_FALSE(pw.segment_blocked(camera_A, marker_B, {0, 1}));
  // A's own chassis blocks a body-height segment that starts outside it and crosses it ...
  EXPECT_TRUE(pw.segment_blocked(Vec3(-1.0, 0.0, 0.15), body_B, {1}));
  EXPECT_FALSE(pw.segment_blocked(Vec3(-1.0, 0.0, 0.15), body_B, {0, 1}));

  // C off the line of sight blocks nothing; a late-comer C' placed on it does.
  EXPECT_FALSE(pw.segment_blocked(front_A, body_B, {0, 1}));
  pw.remove_robot(2);
  const int c = pw.add_robot({4, {1.5, 0.0, kPi / 2}});
  run(pw, 0.5);
  ASSERT_LT(std::abs(pw.robot_pose_W(c).y_m), 0.05);
  EXPECT_TRUE(pw.segment_blocked(front_A, body_B, {0, 1}));      // C's chassis at body height
  EXPECT_FALSE(pw.segment_blocked(front_A, body_B, {0, 1, c}));  // unless C is ignored too
  // The marker/mast/PTZ head are not collision geometry, and the line from A's camera (0.36 m)
  // to B's marker passes over C's chassis (top at 0.22 m): not blocked.
  EXPECT_FALSE(pw.segment_blocked(camera_A, marker_B, {0, 1}));
  // An inert robot still blocks; a removed one does not.
  pw.make_inert(c);
  EXPECT_TRUE(pw.segment_blocked(front_A, body_B, {0, 1}));
  pw.remove_robot(c);
  EXPECT_FALSE(pw.segment_blocked(front_A, body_B, {0, 1}));
}

}  // namespace
}  // namespace formsim::sim
