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

void RollerContactDispatcher::dispatchAllCollisionPairs(btOverlappingPairCache* pairs,
                                                        const btDispatcherInfo& info,
                                                        btDispatcher* dispatcher) {
  btCollisionDispatcher::dispatchAllCollisionPairs(pairs, info, dispatcher);
  if (!floor_) return;  // trimming off
  for (int i = 0; i < getNumManifolds(); ++i) {
    btPersistentManifold* m = getManifoldByIndexInternal(i);
    if (m->getNumContacts() < 2) continue;
    const btCollisionObject* roller = m->getBody0();
    if (m->getBody1() != floor_) {
      if (roller != floor_) continue;
      roller = m->getBody1();
    }
    const int kind = roller->getUserIndex3();
    if (kind != kRollerWheel && kind != kRollerCaster) continue;
    trim_roller_manifold(*m, static_cast<RollerKind>(kind), roller == m->getBody0());
  }
}

}  // namespace formsim::sim
