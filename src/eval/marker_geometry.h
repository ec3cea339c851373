#pragma once
// The robots' colour markers as the oracle and the ground truth see them. The markers are visual
// only in the physics world (no collision shape), so occlusion by another robot's marker is
// tested here rather than by a physics ray.
#include <vector>

#include "core/math.h"
#include "model/world.h"
#include "sim/physics_world.h"
#include "vision/oracle.h"

namespace formsim::eval {

// True when the segment from -> to passes through the vertical cylinder m (its side or caps).
bool segment_hits_marker(const Vec3& from, const Vec3& to, const vision::MarkerCylinder& m);

// The marker cylinder of every robot now in the physics world (ids[i] is robot i's id), scaled by
// the world's marker appearance.
std::vector<vision::MarkerCylinder> markers_in_world(const model::World& world,
                                                     const sim::PhysicsWorld& physics,
                                                     const std::vector<int>& ids);

}  // namespace formsim::eval
