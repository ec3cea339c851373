#pragma once
// A robot's rolling contacts after Bullet's narrowphase. Internal to src/sim (Bullet types appear
// here).
//
// The caster, by default a ball body on a ball joint under the chassis. With
// physics.lumped_caster it is instead the chassis body's second child shape (kCasterChild):
// the real ball swivels and rolls freely, so its contacts pass a normal force and little else,
// and after each narrowphase RollerContactDispatcher sets the friction of every contact point on
// that child to kLumpedCasterFriction, a caster's rolling resistance (with none, a braked robot
// crept 1 mm/s on its solver's residue). That spares a body, a three-row joint and the ball's
// rolled- past floor points: physics steps about 1.25x cheaper for six robots, 1.3x for 32
// (BM_PhysicsStep*Lumped in benchmarks/microbench.cc). What else changes: the ball's mass is
// the chassis body's, placed at the box's centre of mass (its own moment of inertia and its
// parallel-axis terms added to the box's principal moments; its products of inertia and the
// shift of the centre of mass, 3.5 mm on the Pioneer, left out), and the ball no longer spins.
// docs/world-format.md says what it does to the paper battery.
//
// The rollers' floor points: a persistent manifold keeps up to four, and on a round body
// rolling over the floor it keeps the points it rolled past: each lifts off the floor only
// quadratically with the angle rolled (an 8.25 cm wheel rolls about 6 cm before a point rises
// past Bullet's 2 cm breaking threshold), so a wheel or caster ball carried 3.6 points on
// average in a six-robot circle, three solver rows each, most of them nearly idle while the
// robot drives on. With physics.trim_roller_contacts, RollerContactDispatcher keeps after each
// narrowphase a caster ball's deepest point (a sphere touches a plane at one point; the real
// caster swivels freely) and a wheel's deepest point with the one farthest from it in the
// wheel's frame (a single point lets the wheel pivot about it freely: turning in place then
// drifted 6 cm in 4 s in tests/sim/physics_world_test.cc). The kept points keep their
// warm-started impulses. Off by default: the rolling changes slightly, and docs/world-format.md
// says what that costs.
#include <btBulletDynamicsCommon.h>

namespace formsim::sim {

// What a collision object is to the dispatcher, in its third user index (Bullet's default, -1,
// is "not a roller").
enum RollerKind : int {
  kNotARoller = -1,
  kRollerWheel = 1,
  kRollerCaster = 2,   // a caster ball body on its joint
  kCasterCarrier = 3,  // a chassis whose compound child kCasterChild is the caster ball
};

// The child index of the caster ball in a kCasterCarrier's compound shape.
inline constexpr int kCasterChild = 1;
// The friction coefficient of the caster's contacts, in every direction: a hard caster's rolling
// resistance on a smooth floor is about 0.01-0.05; the upper end, for the Pioneer's rubber-tyred
// swivel caster.
inline constexpr btScalar kLumpedCasterFriction = 0.05f;

class RollerContactDispatcher : public btCollisionDispatcher {
 public:
  using btCollisionDispatcher::btCollisionDispatcher;
  // The one body whose manifolds with rollers are trimmed (none until set: no trimming).
  void set_floor(const btCollisionObject* floor) { floor_ = floor; }
  // Whether kCasterCarrier bodies exist (physics.lumped_caster), whose caster points get
  // kLumpedCasterFriction; without them and without a floor the pass does nothing.
  void set_lumped_casters(bool on) { lumped_casters_ = on; }

  void dispatchAllCollisionPairs(btOverlappingPairCache* pairs, const btDispatcherInfo& info,
                                 btDispatcher* dispatcher) override;

 private:
  const btCollisionObject* floor_ = nullptr;
  bool lumped_casters_ = false;
};

// Keeps the points a roller of this kind keeps (see above); roller_is_body0 says which side of
// the manifold's points is the roller's. Exposed for tests.
void trim_roller_manifold(btPersistentManifold& manifold, RollerKind kind, bool roller_is_body0);

// Sets the friction of the points on a kCasterCarrier's caster child to kLumpedCasterFriction (see
// above). Exposed for tests.
void set_caster_friction(btPersistentManifold& manifold);

}  // namespace formsim::sim
