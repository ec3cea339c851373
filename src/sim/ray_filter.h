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
// RayFilter keeps that answer for every ray that comes within kClear_m of a shape, and changes
// how the objects to ask are found: it reads each object's broadphase leaf box once per scan,
// keeps for a laser fan only the beams that can reach each box (an angular window in the scan
// plane), tests the ray against the box as the broadphase walk does (grown by a hair, so it never
// asks fewer objects), skips the floor plane for a ray that stays clear on one side of it (its
// triangle test returns at once then), and runs Bullet's own rayTestSingle on the rest, except a
// box, sphere or cylinder that the ray passes more than kClear_m clear of (an exact test on the
// shape's full extents, margin included). That spares most convex casts, which were most of a
// scan (a beam crosses the boxes of robots' wheels and caster balls far more often than the
// shapes).
//
// What it changes: Bullet's convex cast stops once the ray is within 1 cm of the shape
// (btSubsimplexConvexCast's tolerance, a squared distance of 1e-4 m^2), so grazing rays report
// hits up to 1 cm outside a shape; kClear_m keeps all of those. Beyond it, the cast also gives
// up after 32 iterations and reports the point it reached as a hit (one 0.3 m from a box in
// tests/sim/ray_filter_test.cc): those far hits, 53 of 79 026 hits in that test, are removed.
#include <btBulletDynamicsCommon.h>

#include <array>
#include <vector>

#include "core/math.h"

namespace formsim::sim {

// A ray that passes farther than this from a box, sphere or cylinder misses it (see above): the
// subsimplex cast's 1 cm tolerance plus float rounding, so that every hit Bullet computes in
// earnest is still computed by Bullet.
inline constexpr double kClear_m = 0.011;

// A robot's own parts, which its rays pass through: the chassis, the wheels, the caster ball
// (null when it is a child shape of the chassis).
using RobotBodies = std::array<const btCollisionObject*, 4>;

// One convex solid of a target in its own frame O, for the exact miss test (unscaled boxes,
// spheres, cylinders, their full extents).
struct RaySolid {
  enum class Kind { box, sphere, cylinder } kind = Kind::box;
  const btCollisionShape* shape = nullptr;  // a compound's child: the child and its world pose
  btTransform T_W_S = btTransform::getIdentity();
  Mat3 R_W_O = Mat3::Identity();
  Vec3 p_W_O = Vec3::Zero();
  Vec3 half_m = Vec3::Zero();  // box: half extents; sphere: x radius; cylinder: x radius, y half
  int axis = 2;                // cylinder: its axis in O
};

struct RayTarget {
  const btCollisionObject* object = nullptr;
  bool plane = false;  // a btStaticPlaneShape: n . x = offset
  // The shape as solids: one for a box, sphere or cylinder, one per child for a compound of
  // those (a robot's chassis and caster); none for other shapes, which only Bullet tests.
  static constexpr int kMaxSolids = 2;
  std::array<RaySolid, kMaxSolids> solids{};
  int solid_count = 0;
  bool compound = false;  // the solids are a compound's children
  Vec3 plane_normal_W = Vec3::UnitZ();
  double plane_offset_m = 0.0;
  Vec3 box_min_W, box_max_W;  // the broadphase leaf's box (contains the proxy's AABB)
  Vec3 centre_W;              // and a sphere around it
  double radius_m = 0.0;
};

class RayFilter {
 public:
  // Reads every collision object of the world except `ignore` (a robot's own parts).
  void collect(const btCollisionWorld& world, const RobotBodies& ignore);

  const std::vector<RayTarget>& targets() const { return targets_; }

  // Bullet's closest hit fraction of the segment from -> to over the targets whose index is in
  // `subset` (all targets if null); false on a miss. Equal to what btCollisionWorld::rayTest with
  // a ClosestRayResultCallback ignoring the collected-out objects gives.
  bool cast(const btVector3& from, const btVector3& to, const std::vector<int>* subset,
            btScalar& fraction) const;
  // The exact closest hit fraction of the same segment over the same targets: the boxes, spheres
  // and cylinders (their full extents, margin included) and planes by their geometry in double
  // precision, other shapes (meshes) by Bullet's rayTestSingle. Unlike cast(), no 1 cm reach of
  // the convex cast: a grazing ray that misses the shape misses, and a ray into a cylinder or a
  // sphere ends on its surface, not up to 1 cm before it.
  bool cast_exact(const btVector3& from, const btVector3& to, const std::vector<int>* subset,
                  double& fraction) const;

  // Laser fan: the indices of the targets that beam i of n (angle -fov/2 + fov * i / (n - 1) in
  // the scan plane of origin_W, rotation R_W_L, range length_m) may hit. Conservative.
  void fan_windows(const Vec3& origin_W, const Mat3& R_W_L, double fov_rad, int n, double length_m);
  // The targets whose fan window holds beam i (after fan_windows).
  const std::vector<int>& beam_targets(int i);

  // The targets that a ray starting within origin_radius_m of origin_W and length_m long can
  // reach (their sphere, and planes): the ones worth asking for a ring of sonars. Shares its
  // scratch with beam_targets: valid until the next call of either.
  const std::vector<int>& within_reach(const Vec3& origin_W, double origin_radius_m,
                                       double length_m);

  // rayTestSingle calls made by cast() since construction (for the roofline report), and the
  // objects whose box a ray crossed but whose shape it passed clear of, left unasked.
  long long tests_asked() const { return tests_asked_; }
  long long tests_spared() const { return tests_spared_; }
  // ... and those left unasked because a hit before their box was found first.
  long long tests_cut() const { return tests_cut_; }

 private:
  std::vector<RayTarget> targets_;
  struct Window {
    int target;
    int lo[2], hi[2];  // up to two index ranges (the fan may wrap), inclusive; lo > hi: empty
  };
  std::vector<Window> windows_;
  std::vector<int> beam_;  // scratch for beam_targets
  mutable long long tests_asked_ = 0;
  mutable long long tests_spared_ = 0;
  mutable long long tests_cut_ = 0;
  struct Candidate {
    double entry_m;  // where the ray enters the object's box grown by kEntrySlack_m
    const RayTarget* target;
  };
  mutable std::vector<Candidate> candidates_;  // scratch for cast()
};

}  // namespace formsim::sim
