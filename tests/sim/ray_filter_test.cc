// The filtered laser and sonar query (sim/ray_filter.h) against Bullet's own rayTest over the
// whole world, on random scenes: every range must be the same double, bit for bit, except the
// rare far hits of Bullet's that the exact miss test removes (ray_filter_solid_test checks
// those one shape at a time). The scenes
// mix boxes, cylinders and a triangle mesh with robots at random poses, close to each other and
// to the obstacles, scanned before the first step and while driving (the chassis pitches and
// rolls, so the scan plane tilts and some beams reach the floor), with several laser fans.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "sim/physics_world.h"

namespace formsim::sim {
namespace {

model::World base_world() {
  model::World w;
  w.name = "ray-filter-test";
  // A 16-transducer ring around the chassis, at two heights (one below the wheel tops).
  w.robot.sonars.clear();
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * kPi * k / 16.0;
    w.robot.sonars.push_back({{0.19 * std::cos(a), 0.17 * std::sin(a), k % 2 ? 0.18 : 0.12}, a});
  }
  return w;
}

model::Obstacle random_obstacle(RngStream& rng, double x, double y) {
  model::Obstacle o;
  o.pose_W = {x, y, rng.uniform(-kPi, kPi)};
  const double u = rng.uniform01();
  if (u < 0.45) {
    o.shape = model::ObstacleShape::box;
    o.box_size_m = {rng.uniform(0.05, 2.0), rng.uniform(0.05, 2.0), rng.uniform(0.05, 0.6)};
  } else if (u < 0.85) {
    o.shape = model::ObstacleShape::cylinder;
    o.cylinder_radius_m = rng.uniform(0.03, 0.6);
    o.cylinder_height_m = rng.uniform(0.1, 0.6);
  } else {
    // A tetrahedron-topped prism as a triangle mesh (Bullet's BVH mesh ray test).
    o.shape = model::ObstacleShape::mesh;
    model::MeshPart p;
    const float s = static_cast<float>(rng.uniform(0.1, 0.6));
    const float h = static_cast<float>(rng.uniform(0.15, 0.5));
    p.positions_m = {{-s, -s, 0}, {s, -s, 0}, {0, s, 0}, {0, 0, h}};
    p.indices = {0, 1, 3, 1, 2, 3, 2, 0, 3, 0, 2, 1};
    o.mesh.parts.push_back(p);
  }
  return o;
}

struct Scene {
  model::World world;
  std::vector<RobotInit> robots;
};

// Robots on a jittered grid of `spacing_m` (close enough to touch now and then), obstacles in
// some of the gaps and along the edges.
Scene random_scene(std::uint64_t seed, int n_robots, double spacing_m) {
  RngStream rng(hash_combine(0x7a11, seed));
  Scene s{base_world(), {}};
  const int side = static_cast<int>(std::ceil(std::sqrt(n_robots)));
  for (int i = 0; i < n_robots; ++i) {
    const double x = (i % side) * spacing_m + rng.uniform(-0.1, 0.1);
    const double y = (i / side) * spacing_m + rng.uniform(-0.1, 0.1);
    s.robots.push_back({i + 1, {x, y, rng.uniform(-kPi, kPi)}});
  }
  const int n_obstacles = 3 + static_cast<int>(rng.uniform(0.0, 8.0));
  for (int k = 0; k < n_obstacles; ++k) {
    // Between grid cells (clear of the robots' starting spots) or out beyond the grid.
    const double gx = std::floor(rng.uniform(-1.0, side + 1.0)) + 0.5;
    const double gy = std::floor(rng.uniform(-1.0, side + 1.0)) + 0.5;
    auto o = random_obstacle(rng, gx * spacing_m, gy * spacing_m);
    // Keep it from overlapping a robot's start (the robot would be thrown out of it).
    if (o.shape == model::ObstacleShape::box)
      o.box_size_m.head<2>() = o.box_size_m.head<2>().cwiseMin(spacing_m - 0.65);
    else if (o.shape == model::ObstacleShape::cylinder)
      o.cylinder_radius_m = std::min(o.cylinder_radius_m, 0.5 * spacing_m - 0.33);
    if (o.box_size_m.x() > 0.02 && o.cylinder_radius_m > 0.02) s.world.obstacles.push_back(o);
  }
  // A long wall along one side.
  model::Obstacle wall;
  wall.box_size_m = {0.2, side * spacing_m + 2.0, 0.5};
  wall.pose_W = {-0.5 * spacing_m - 0.1, 0.5 * (side - 1) * spacing_m, rng.uniform(-0.05, 0.05)};
  s.world.obstacles.push_back(wall);
  return s;
}

struct Tally {
  long rays = 0, hits = 0;
  long phantoms = 0;  // Bullet's hits that the exact miss test removed
};

void expect_same_scans(PhysicsWorld& pw, const model::World& w, Tally& tally, const char* what) {
  std::vector<double> fast, ref;
  for (int i = 0; i < pw.robot_count(); ++i) {
    if (!pw.robot_in_world(i)) continue;
    for (int kind = 0; kind < 2; ++kind) {
      pw.set_ray_query(PhysicsWorld::RayQuery::filtered);
      kind == 0 ? pw.laser_scan(i, fast) : pw.sonar_scan(i, fast);
      pw.set_ray_query(PhysicsWorld::RayQuery::bullet);
      kind == 0 ? pw.laser_scan(i, ref) : pw.sonar_scan(i, ref);
      ASSERT_EQ(fast.size(), ref.size());
      for (std::size_t b = 0; b < ref.size(); ++b) {
        // Bit for bit: the same double, not merely close; or a hit of Bullet's removed, never
        // one added or moved (the exact miss test only skips objects).
        if (fast[b] != ref[b]) {
          ASSERT_GT(fast[b], ref[b]) << what << ": robot " << i << (kind == 0 ? " laser" : " sonar")
                                     << " beam " << b << " at t = " << pw.time_s();
          ++tally.phantoms;
        }
        ++tally.rays;
        if (ref[b] < (kind == 0 ? w.laser.range_m : w.robot.sonar_range_max_m)) ++tally.hits;
      }
    }
  }
}

void drive_randomly(PhysicsWorld& pw, RngStream& rng) {
  for (int i = 0; i < pw.robot_count(); ++i)
    pw.set_drive(i, rng.uniform(-0.8, 0.8), rng.uniform(-1.5, 1.5));
}

TEST(RayFilter, SameRangesAsBulletOnRandomScenes) {
  Tally tally;
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    Scene s = random_scene(seed, 2 + static_cast<int>(seed % 7),
                           0.75 + 0.1 * static_cast<double>(seed % 5));
    // Several fans: the default, a dense wrap-around one, a coarse one, a single beam.
    const int fan = static_cast<int>(seed % 4);
    s.world.laser.beams = std::array{181, 361, 17, 1}[fan];
    s.world.laser.fov_rad = std::array{kPi, 2.0 * kPi, 1.5 * kPi, 0.3}[fan];
    s.world.laser.range_m = std::array{8.0, 30.0, 4.0, 8.0}[fan];
    PhysicsWorld pw(s.world, s.robots);
    expect_same_scans(pw, s.world, tally,
                      "before the first step");  // the static boxes are still tight
    RngStream rng(hash_combine(0xd21e, seed));
    for (int k = 0; k < 6; ++k) {
      drive_randomly(pw, rng);
      for (int j = 0; j < 60; ++j) pw.step();
      ASSERT_TRUE(pw.state_finite());
      expect_same_scans(pw, s.world, tally, "driving");
      if (HasFatalFailure()) return;
    }
  }
  // The scenes must exercise hits, not only misses.
  EXPECT_GT(tally.rays, 50000);
  EXPECT_GT(tally.hits, tally.rays / 10) << tally.hits << " of " << tally.rays;
  // Bullet's far hits (its convex cast stopping short of convergence) are rare: 53 of 79026.
  EXPECT_LT(tally.phantoms, tally.hits / 500) << tally.phantoms << " of " << tally.hits;
  std::printf("%ld rays, %ld hits, %ld of Bullet's far hits removed\n", tally.rays, tally.hits,
              tally.phantoms);
}

// Hard brakes and fast turns pitch and roll the chassis; the laser's fan then reaches the floor
// (the floor plane's own triangle test) for some beams.
TEST(RayFilter, SameRangesWhenTheScanPlaneTilts) {
  Tally tally;
  Scene s = random_scene(99, 4, 1.2);
  PhysicsWorld pw(s.world, s.robots);
  for (int k = 0; k < 40; ++k) {
    for (int i = 0; i < pw.robot_count(); ++i) pw.set_drive(i, k % 2 ? 1.5 : -1.5, 0.0);
    for (int j = 0; j < 12; ++j) {
      pw.step();
      expect_same_scans(pw, s.world, tally, "braking");
      if (HasFatalFailure()) return;
    }
  }
  EXPECT_GT(tally.hits, 0);
}

// Drop-outs: a removed robot's bodies leave the world (and its scans read max range), an inert
// one stays an obstacle.
TEST(RayFilter, SameRangesAfterDropOuts) {
  Tally tally;
  Scene s = random_scene(7, 6, 0.9);
  PhysicsWorld pw(s.world, s.robots);
  RngStream rng(5);
  drive_randomly(pw, rng);
  for (int j = 0; j < 120; ++j) pw.step();
  pw.remove_robot(1);
  pw.make_inert(2);
  for (int j = 0; j < 60; ++j) pw.step();
  expect_same_scans(pw, s.world, tally, "after drop-outs");
  std::vector<double> r;
  pw.laser_scan(1, r);
  for (double v : r) EXPECT_EQ(v, s.world.laser.range_m);
}

// physics.exact_rays against Bullet's rayTest on the same random scenes. Bullet's convex cast ends
// a ray once it is within 1 cm of a shape (its perpendicular distance), so its hits lie short of
// the surface, by more than 1 cm along a ray that meets the surface obliquely, and a grazing ray
// that passes within 1 cm of a corner stops there; the exact query's hits are on the surface. So
// the exact range is never shorter than Bullet's (but for float rounding), most are within 1 cm
// of it, and where only one of them hits, it is Bullet's, by a grazing ray (rare).
TEST(RayFilter, ExactRangesAgreeWithBulletsToItsTolerance) {
  long rays = 0, hits = 0, beyond_1cm = 0, beyond_5cm = 0, grazes = 0;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    Scene s = random_scene(seed, 2 + static_cast<int>(seed % 7),
                           0.75 + 0.1 * static_cast<double>(seed % 5));
    PhysicsWorld pw(s.world, s.robots);
    RngStream rng(hash_combine(0xe8ac, seed));
    for (int k = 0; k < 4; ++k) {
      drive_randomly(pw, rng);
      for (int j = 0; j < 60; ++j) pw.step();
      std::vector<double> exact, ref;
      for (int i = 0; i < pw.robot_count(); ++i) {
        for (int kind = 0; kind < 2; ++kind) {
          const double max_m = kind == 0 ? s.world.laser.range_m : s.world.robot.sonar_range_max_m;
          pw.set_ray_query(PhysicsWorld::RayQuery::exact);
          kind == 0 ? pw.laser_scan(i, exact) : pw.sonar_scan(i, exact);
          pw.set_ray_query(PhysicsWorld::RayQuery::bullet);
          kind == 0 ? pw.laser_scan(i, ref) : pw.sonar_scan(i, ref);
          ASSERT_EQ(exact.size(), ref.size());
          for (std::size_t b = 0; b < ref.size(); ++b) {
            ++rays;
            const bool hit_exact = exact[b] < max_m, hit_ref = ref[b] < max_m;
            if (hit_ref) ++hits;
            if (hit_exact && hit_ref) {
              ASSERT_GE(exact[b], ref[b] - 1e-4) << "seed " << seed << " robot " << i;
              beyond_1cm += exact[b] > ref[b] + 0.011;
              beyond_5cm += exact[b] > ref[b] + 0.05;
            } else if (hit_ref) {
              ++grazes;
            } else {
              ASSERT_FALSE(hit_exact) << "seed " << seed << " robot " << i << " beam " << b
                                      << ": a hit that Bullet's rayTest does not see";
            }
          }
        }
      }
    }
  }
  EXPECT_GT(hits, rays / 10);
  EXPECT_LT(beyond_1cm, hits / 10) << beyond_1cm << " of " << hits;
  // Measured: 811 of 25 050 hits over 1 cm farther, 316 over 5 cm (Bullet's ray stopped beside a
  // corner, the exact one went on to what lies behind), 324 grazes that the exact query misses.
  EXPECT_LT(beyond_5cm + grazes, hits / 20) << beyond_5cm << " + " << grazes << " of " << hits;
  std::printf("%ld rays, %ld hits: %ld over 1 cm farther, %ld over 5 cm, %ld Bullet's grazes\n",
              rays, hits, beyond_1cm, beyond_5cm, grazes);
}

// A cylinder 2 m ahead, its axis 0.2 m beside the beam: the exact laser ends on its surface,
// Bullet's short of it.
TEST(RayFilter, ExactRangeEndsOnARoundSurface) {
  model::World w = base_world();
  model::Obstacle o;
  o.shape = model::ObstacleShape::cylinder;
  o.cylinder_radius_m = 0.3;
  o.cylinder_height_m = 0.6;
  o.pose_W = {2.0, 0.2, 0.0};  // off the beam's line: it meets the surface obliquely
  w.obstacles.push_back(o);
  w.laser.beams = 1;
  w.laser.fov_rad = 0.0;
  PhysicsWorld pw(w, {{1, {0.0, 0.0, 0.0}}});
  const Isometry3 X = pw.X_W_B(0);
  const Vec3 mount_W = X * w.robot.laser_mount_B_m;
  const Vec3 ahead_W = X.linear() * Vec3::UnitX();
  // Where the beam meets the cylinder of radius 0.3 about (2, 0.2), in the plane of the beam.
  const Vec3 q = mount_W - Vec3(2.0, 0.2, 0.0);
  const double a = ahead_W.head<2>().squaredNorm(), bq = q.head<2>().dot(ahead_W.head<2>());
  const double c = q.head<2>().squaredNorm() - 0.3 * 0.3;
  const double expected_m = (-bq - std::sqrt(bq * bq - a * c)) / a;
  std::vector<double> r;
  pw.set_ray_query(PhysicsWorld::RayQuery::exact);
  pw.laser_scan(0, r);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0], expected_m, 1e-6);  // the ray's ends are floats
  pw.set_ray_query(PhysicsWorld::RayQuery::bullet);
  pw.laser_scan(0, r);
  // Bullet's convex cast stops short of the round surface (measured: 2.9 mm), within its 1 cm
  // tolerance (more along an oblique ray).
  EXPECT_LT(r[0], expected_m - 1e-3);
  EXPECT_GE(r[0], expected_m - 0.02);
}

}  // namespace
}  // namespace formsim::sim
