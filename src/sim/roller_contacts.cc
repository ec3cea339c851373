#include "sim/roller_contacts.h"

namespace formsim::sim {

void trim_roller_manifold(btPersistentManifold& m, RollerKind kind, bool roller_is_body0) {
  const int n = m.getNumContacts();
  if (n < 2) return;
  int deepest = 0;
  for (int k = 1; k < n; ++k)
    if (m.getContactPoint(k).getDistance() < m.getContactPoint(deepest).getDistance()) deepest = k;
  int partner = -1;  // a wheel's second point: the farthest from the deepest, on the wheel
  if (kind == kRollerWheel) {
    const auto on_roller = [&](int k) -> const btVector3& {
      const btManifoldPoint& p = m.getContactPoint(k);
      return roller_is_body0 ? p.m_localPointA : p.m_localPointB;
    };
    const btVector3 a = on_roller(deepest);
    btScalar farthest = -1;
    for (int k = 0; k < n; ++k) {
      const btScalar d2 = (on_roller(k) - a).length2();
      if (k != deepest && d2 > farthest) {
        farthest = d2;
        partner = k;
      }
    }
  }
  // removeContactPoint moves the last point into the freed slot: walk down from the end and
  // follow the two kept points when they move.
  for (int k = n - 1; k >= 0; --k) {
    if (k == deepest || k == partner) continue;
    m.removeContactPoint(k);
    const int last = m.getNumContacts();  // the slot the moved point came from
    if (deepest == last) deepest = k;
    if (partner == last) partner = k;
  }
}

void set_caster_friction(btPersistentManifold& m) {
  const bool on0 = m.getBody0()->getUserIndex3() == kCasterCarrier;
  const bool on1 = m.getBody1()->getUserIndex3() == kCasterCarrier;
  for (int k = 0; k < m.getNumContacts(); ++k) {
    btManifoldPoint& p = m.getContactPoint(k);
    // m_index0 and m_index1 are the child shapes of body 0 and body 1 (Bullet's compound
    // algorithm sets them; -1 for a shape that is not a compound).
    if ((on0 && p.m_index0 == kCasterChild) || (on1 && p.m_index1 == kCasterChild)) {
      p.m_combinedFriction = kLumpedCasterFriction;  // in place of body x body
      p.m_combinedRollingFriction = 0;
      p.m_combinedSpinningFriction = 0;
    }
  }
}

void RollerContactDispatcher::dispatchAllCollisionPairs(btOverlappingPairCache* pairs,
                                                        const btDispatcherInfo& info,
                                                        btDispatcher* dispatcher) {
  btCollisionDispatcher::dispatchAllCollisionPairs(pairs, info, dispatcher);
  if (!floor_ && !lumped_casters_) return;
  for (int i = 0; i < getNumManifolds(); ++i) {
    btPersistentManifold* m = getManifoldByIndexInternal(i);
    if (m->getNumContacts() == 0) continue;
    const btCollisionObject* b0 = m->getBody0();
    const btCollisionObject* b1 = m->getBody1();
    if (lumped_casters_ &&
        (b0->getUserIndex3() == kCasterCarrier || b1->getUserIndex3() == kCasterCarrier))
      set_caster_friction(*m);
    if (!floor_ || m->getNumContacts() < 2) continue;  // trimming off, or nothing to trim
    const btCollisionObject* roller = b1 == floor_ ? b0 : b0 == floor_ ? b1 : nullptr;
    if (!roller) continue;
    const int kind = roller->getUserIndex3();
    if (kind == kRollerWheel || kind == kRollerCaster)
      trim_roller_manifold(*m, static_cast<RollerKind>(kind), roller == b0);
  }
}

}  // namespace formsim::sim
