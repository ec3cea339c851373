#pragma once
// Laser and sonar rays without Bullet's broadphase walk and without a convex cast per object the
// ray's box touches. Internal to src/sim (Bullet types appear here).
//
// Bullet's closest-hit ray test (btCollisionWorld::rayTest) walks the broadphase tree and runs
// rayTestSingle on every object whose broadphase leaf box the ray crosses: a subsimplex convex
// cast (GJK) on boxes, cylinders and spheres, a triangle test on the floor plane (whose box is
// infinite, so every ray pays for it). Its answer is the smallest hit fraction over those objects,
// and each object's fraction depends neither on the others nor on their order.
//
// RayFilter keeps that answer bit for bit and changes only how the objects to ask are found: it
// reads each object's broadphase leaf box once per scan, keeps for a laser fan only the beams
// that can reach each box (an angular window in the scan plane), tests the ray against the box
// as the broadphase walk does (grown by a hair, so it never asks fewer objects), skips the floor
// plane for a ray that stays clear on one side of it (its triangle test returns at once then),
// and runs Bullet's own rayTestSingle on the rest. It cannot skip an object whose box the ray
// crosses, even one the ray passes well clear of: the subsimplex cast gives up after 32
// iterations and then reports the point it reached as a hit (tests/sim/ray_filter_test.cc found
// such a phantom hit 0.3 m from a box), and the old ranges include those. The geometry stays
// Bullet's: the targets are read from the collision world each scan.
#include <btBulletDynamicsCommon.h>

#include <array>
#include <vector>

#include "core/math.h"

namespace formsim::sim {

struct RayTarget {
  const btCollisionObject* object = nullptr;
  bool plane = false;  // a btStaticPlaneShape: n . x = offset
  Vec3 plane_normal_W = Vec3::UnitZ();
  double plane_offset_m = 0.0;
  Vec3 box_min_W, box_max_W;  // the broadphase leaf's box (contains the proxy's AABB)
  Vec3 centre_W;              // and a sphere around it
  double radius_m = 0.0;
};

class RayFilter {
 public:
  // Reads every collision object of the world except `ignore` (a robot's own parts).
  void collect(const btCollisionWorld& world,
               const std::array<const btCollisionObject*, 4>& ignore);

  const std::vector<RayTarget>& targets() const { return targets_; }

  // Bullet's closest hit fraction of the segment from -> to over the targets whose index is in
  // `subset` (all targets if null); false on a miss. Equal to what btCollisionWorld::rayTest with
  // a ClosestRayResultCallback ignoring the collected-out objects gives.
  bool cast(const btVector3& from, const btVector3& to, const std::vector<int>* subset,
            btScalar& fraction) const;

  // Laser fan: the indices of the targets that beam i of n (angle -fov/2 + fov * i / (n - 1) in
  // the scan plane of origin_W, rotation R_W_L, range length_m) may hit. Conservative.
  void fan_windows(const Vec3& origin_W, const Mat3& R_W_L, double fov_rad, int n, double length_m);
  // The targets whose fan window holds beam i (after fan_windows).
  const std::vector<int>& beam_targets(int i);

  // rayTestSingle calls made by cast() since construction (for the roofline report).
  long long tests_asked() const { return tests_asked_; }

 private:
  std::vector<RayTarget> targets_;
  struct Window {
    int target;
    int lo[2], hi[2];  // up to two index ranges (the fan may wrap), inclusive; lo > hi: empty
  };
  std::vector<Window> windows_;
  std::vector<int> beam_;  // scratch for beam_targets
  mutable long long tests_asked_ = 0;
};

}  // namespace formsim::sim
