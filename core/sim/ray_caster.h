#pragma once
// The ray caster behind Simulation::ray_cast (private to core/sim: it sees Bullet).
//
// Each ray goes against the colliders' current transforms, not the broadphase: its boxes
// are only refreshed by step() (before the first step the arm's are still at the origin),
// and updating them here would change the next step's pair order. The bounding boxes are
// computed once per batch; per ray the colliders whose box it enters are tried nearest
// first until a hit is nearer than the next box.
//
// Colliders made of primitives (boxes, spheres, cylinders, or compounds of them: the
// scene's objects and most robot links) are hit analytically and exactly. Bullet's convex
// ray test (GJK-based, btCollisionWorld::rayTestSingle) costs about 2 us a ray, too much
// for a wrist camera's twelve thousand rays at 30 Hz on the simulation thread; it is left
// for convex hulls (mesh collision geometry).
#include <vector>

#include "core/sim/simulation.h"

class btCollisionObject;

namespace scs::sim_detail {

// A collider a batch may hit, and what a hit on it reports.
struct RayTarget {
  const btCollisionObject* object = nullptr;
  int link = -1;          // RayHit::link for a robot body
  int object_index = -1;  // RayHit::object for a scene object
};

// Casts every ray against the targets (closest hit). `hits` is resized to rays.size(). A ray
// that starts inside a solid does not hit it (as Bullet's convex ray test).
void cast_rays(const std::vector<RayTarget>& targets, const std::vector<Ray>& rays,
               std::vector<RayHit>* hits);

}  // namespace scs::sim_detail
