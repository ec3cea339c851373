#pragma once
// The floor contacts of a robot's rollers, trimmed after Bullet's narrowphase. Internal to
// src/sim (Bullet types appear here).
//
// A persistent manifold keeps up to four points, and on a round body rolling over the floor it
// keeps the points it rolled past: each lifts off the floor only quadratically with the angle
// rolled (an 8.25 cm wheel rolls about 6 cm before a point rises past Bullet's 2 cm breaking
// threshold), so a wheel or caster carried 3.6 points on average in a six-robot circle, three
// solver rows each, most of them nearly idle while the robot drives on. With
// physics.trim_roller_contacts, RollerContactDispatcher keeps after each narrowphase a caster's
// deepest point (a sphere touches a plane at one point; the real caster swivels freely) and a
// wheel's deepest point with the one farthest from it in the wheel's frame (a single point lets
// the wheel pivot about it freely: turning in place then drifted 6 cm in 4 s in
// tests/sim/physics_world_test.cc). The kept points keep their warm-started impulses. Off by
// default: the rolling changes slightly, and docs/world-format.md says what that costs.
#include <btBulletDynamicsCommon.h>

namespace formsim::sim {

// What a collision object is to the trim, in its third user index (Bullet's default, -1, is
// "not a roller").
enum RollerKind : int { kNotARoller = -1, kRollerWheel = 1, kRollerCaster = 2 };

class RollerContactDispatcher : public btCollisionDispatcher {
 public:
  using btCollisionDispatcher::btCollisionDispatcher;
  // The one body whose manifolds with rollers are trimmed (none until set: no trimming).
  void set_floor(const btCollisionObject* floor) { floor_ = floor; }

  void dispatchAllCollisionPairs(btOverlappingPairCache* pairs, const btDispatcherInfo& info,
                                 btDispatcher* dispatcher) override;

 private:
  const btCollisionObject* floor_ = nullptr;
};

// Keeps the points a roller of this kind keeps (see above); roller_is_body0 says which side of
// the manifold's points is the roller's. Exposed for tests.
void trim_roller_manifold(btPersistentManifold& manifold, RollerKind kind, bool roller_is_body0);

}  // namespace formsim::sim
