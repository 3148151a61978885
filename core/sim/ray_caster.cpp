#include "core/sim/ray_caster.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace scs::sim_detail {
namespace {

btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d to_eigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

// A box, sphere or cylinder at its pose in W, with the dimensions of its outer surface
// (Bullet's margin included, as the contacts see it).
struct Primitive {
  enum class Kind { kBox, kSphere, kCylinder };
  Kind kind = Kind::kBox;
  btMatrix3x3 R_WP;
  btVector3 p_WP;
  btVector3 half;       // box: half extents
  double radius = 0.0;  // sphere, cylinder
  int axis = 2;         // cylinder: its axis (0 x, 1 y, 2 z) in P
};

// A target with its world bounding box as of this call; [begin, end) its primitives, or
// begin < 0 for one that goes to Bullet's narrow phase.
struct Candidate {
  const RayTarget* target = nullptr;
  btVector3 lo, hi;
  int begin = -1, end = -1;
};

constexpr double kMiss = -1.0;

// Slab test in the box frame: the entry fraction (and the entered face's outward normal
// in W) of the segment from + t d, t in [0, 1]; kMiss if it misses or starts inside.
double enters_box(const btVector3& p, const btVector3& v, const Primitive& b, btVector3* n_P) {
  double t0 = -std::numeric_limits<double>::infinity(), t1 = 1.0;
  int axis = -1;
  double sign = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (v[k] == 0.0) {
      if (p[k] < -b.half[k] || p[k] > b.half[k]) return kMiss;
      continue;
    }
    const double inv = 1.0 / v[k];
    double ta = (-b.half[k] - p[k]) * inv, tb = (b.half[k] - p[k]) * inv;
    double face = -1.0;  // entering through the -k face
    if (ta > tb) {
      std::swap(ta, tb);
      face = 1.0;
    }
    if (ta > t0) {
      t0 = ta;
      axis = k;
      sign = face;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return kMiss;
  }
  if (axis < 0 || t0 < 0.0) return kMiss;  // inside (or behind the start)
  *n_P = btVector3(0, 0, 0);
  (*n_P)[axis] = sign;
  return t0;
}

// |p + t v| = r: the smaller root in [0, 1]; kMiss from inside.
double enters_sphere(const btVector3& p, const btVector3& v, const Primitive& s, btVector3* n_P) {
  const double a = v.dot(v), b = p.dot(v), c = p.dot(p) - s.radius * s.radius;
  if (c <= 0.0 || a == 0.0) return kMiss;
  const double disc = b * b - a * c;
  if (disc < 0.0) return kMiss;
  const double t = (-b - std::sqrt(disc)) / a;
  if (t < 0.0 || t > 1.0) return kMiss;
  *n_P = (p + v * t) / s.radius;
  return t;
}

// The segment's interval inside the infinite cylinder intersected with the slab between
// the caps; the entry is on the side or on a cap.
double enters_cylinder(const btVector3& p, const btVector3& v, const Primitive& c, btVector3* n_P) {
  const int a = c.axis, i = (a + 1) % 3, j = (a + 2) % 3;
  const double h = c.half[a];
  const double A = v[i] * v[i] + v[j] * v[j];
  const double B = p[i] * v[i] + p[j] * v[j];
  const double C = p[i] * p[i] + p[j] * p[j] - c.radius * c.radius;
  if (C <= 0.0 && std::abs(p[a]) <= h) return kMiss;  // starts inside
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double side0 = -kInf, side1 = kInf;
  if (A == 0.0) {
    if (C > 0.0) return kMiss;  // parallel to the axis, outside
  } else {
    const double disc = B * B - A * C;
    if (disc < 0.0) return kMiss;
    const double root = std::sqrt(disc);
    side0 = (-B - root) / A;
    side1 = (-B + root) / A;
  }
  double cap0 = -kInf, cap1 = kInf;
  if (v[a] == 0.0) {
    if (std::abs(p[a]) > h) return kMiss;
  } else {
    cap0 = (-h - p[a]) / v[a];
    cap1 = (h - p[a]) / v[a];
    if (cap0 > cap1) std::swap(cap0, cap1);
  }
  const double t0 = std::max(side0, cap0), t1 = std::min(side1, cap1);
  if (t0 > t1 || t0 < 0.0 || t0 > 1.0) return kMiss;
  *n_P = btVector3(0, 0, 0);
  if (cap0 >= side0) {
    (*n_P)[a] = v[a] > 0.0 ? -1.0 : 1.0;
  } else {
    const btVector3 q = p + v * t0;
    (*n_P)[i] = q[i] / c.radius;
    (*n_P)[j] = q[j] / c.radius;
  }
  return t0;
}

double enters(const btVector3& from, const btVector3& d, const Primitive& prim, btVector3* n_W) {
  const btVector3 p = (from - prim.p_WP) * prim.R_WP;  // R^T (from - c)
  const btVector3 v = d * prim.R_WP;
  btVector3 n_P;
  double t = kMiss;
  switch (prim.kind) {
    case Primitive::Kind::kBox:
      t = enters_box(p, v, prim, &n_P);
      break;
    case Primitive::Kind::kSphere:
      t = enters_sphere(p, v, prim, &n_P);
      break;
    case Primitive::Kind::kCylinder:
      t = enters_cylinder(p, v, prim, &n_P);
      break;
  }
  if (t >= 0.0) *n_W = prim.R_WP * n_P;
  return t;
}

// Where the segment from + t d, t in [0, t_max], enters the axis-aligned box; kMiss if
// it misses it.
double enters_aabb(const btVector3& from, const btVector3& d, const btVector3& lo,
                   const btVector3& hi) {
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (from[k] < lo[k] || from[k] > hi[k]) return kMiss;
      continue;
    }
    const double inv = 1.0 / d[k];
    double ta = (lo[k] - from[k]) * inv, tb = (hi[k] - from[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kMiss;
  }
  return t0;
}

// The shape as a primitive at X_WP; false for any other shape.
bool as_primitive(const btCollisionShape* shape, const btTransform& X_WP, Primitive* out) {
  out->R_WP = X_WP.getBasis();
  out->p_WP = X_WP.getOrigin();
  switch (shape->getShapeType()) {
    case BOX_SHAPE_PROXYTYPE:
      out->kind = Primitive::Kind::kBox;
      out->half = static_cast<const btBoxShape*>(shape)->getHalfExtentsWithMargin();
      return true;
    case SPHERE_SHAPE_PROXYTYPE:
      out->kind = Primitive::Kind::kSphere;
      out->radius = static_cast<const btSphereShape*>(shape)->getRadius();
      return true;
    case CYLINDER_SHAPE_PROXYTYPE: {
      const auto* cyl = static_cast<const btCylinderShape*>(shape);
      out->kind = Primitive::Kind::kCylinder;
      out->axis = cyl->getUpAxis();
      out->half = cyl->getHalfExtentsWithMargin();
      out->radius = out->half[out->axis == 0 ? 1 : 0];
      return true;
    }
    default:
      return false;
  }
}

// The target's primitives appended to `prims` ([begin, end) in the candidate), or none
// (begin < 0) when any part of it is not a primitive.
Candidate make_candidate(const RayTarget& target, std::vector<Primitive>* prims) {
  Candidate c;
  c.target = &target;
  const btCollisionObject* o = target.object;
  const btCollisionShape* shape = o->getCollisionShape();
  shape->getAabb(o->getWorldTransform(), c.lo, c.hi);
  const auto first = static_cast<int>(prims->size());
  bool all = true;
  Primitive p;
  if (shape->isCompound()) {
    const auto* compound = static_cast<const btCompoundShape*>(shape);
    all = compound->getNumChildShapes() > 0;
    for (int k = 0; k < compound->getNumChildShapes() && all; ++k) {
      all = as_primitive(compound->getChildShape(k),
                         o->getWorldTransform() * compound->getChildTransform(k), &p);
      if (all) prims->push_back(p);
    }
  } else {
    all = as_primitive(shape, o->getWorldTransform(), &p);
    if (all) prims->push_back(p);
  }
  if (all) {
    c.begin = first;
    c.end = static_cast<int>(prims->size());
  } else {
    prims->resize(static_cast<std::size_t>(first));
  }
  return c;
}

}  // namespace

void cast_rays(const std::vector<RayTarget>& targets, const std::vector<Ray>& rays,
               std::vector<RayHit>* hits) {
  hits->resize(rays.size());
  std::vector<Primitive> prims;
  std::vector<Candidate> candidates;
  candidates.reserve(targets.size());
  for (const RayTarget& t : targets) candidates.push_back(make_candidate(t, &prims));

  std::vector<std::pair<double, const Candidate*>> order;  // (AABB entry, candidate)
  order.reserve(candidates.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Ray& ray = rays[i];
    RayHit& h = (*hits)[i];
    h = RayHit{};
    const btVector3 from = to_bt(ray.p_WA);
    const btVector3 to = to_bt(ray.p_WB);
    const btVector3 d = to - from;
    btCollisionWorld::ClosestRayResultCallback cb(from, to);
    // Nearest box first; once a hit is nearer than the next box, the rest cannot win.
    order.clear();
    for (const Candidate& c : candidates) {
      const double t = enters_aabb(from, d, c.lo, c.hi);
      if (t >= 0.0) order.emplace_back(t, &c);
    }
    std::sort(order.begin(), order.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    const RayTarget* hit_target = nullptr;
    for (const auto& [t, c] : order) {
      if (t > cb.m_closestHitFraction) break;
      if (c->begin >= 0) {
        for (int k = c->begin; k < c->end; ++k) {
          btVector3 n_W;
          const double tk = enters(from, d, prims[static_cast<std::size_t>(k)], &n_W);
          if (tk >= 0.0 && tk < cb.m_closestHitFraction) {
            cb.m_closestHitFraction = tk;
            cb.m_hitNormalWorld = n_W;
            cb.m_hitPointWorld = from + d * tk;
            hit_target = c->target;
          }
        }
        continue;
      }
      // rayTestSingle takes a non-const object but only reads it (and hands it to cb).
      auto* o = const_cast<btCollisionObject*>(c->target->object);
      const btScalar before = cb.m_closestHitFraction;
      btTransform from_T = btTransform::getIdentity(), to_T = btTransform::getIdentity();
      from_T.setOrigin(from);
      to_T.setOrigin(to);
      btCollisionWorld::rayTestSingle(from_T, to_T, o, o->getCollisionShape(),
                                      o->getWorldTransform(), cb);
      if (cb.m_closestHitFraction < before) hit_target = c->target;
    }
    const double length = (ray.p_WB - ray.p_WA).norm();
    if (hit_target == nullptr) {
      h.distance_m = length;
      h.p_W = ray.p_WB;
      continue;
    }
    h.hit = true;
    h.fraction = cb.m_closestHitFraction;
    h.distance_m = h.fraction * length;
    h.p_W = to_eigen(cb.m_hitPointWorld);
    h.n_W = to_eigen(cb.m_hitNormalWorld).normalized();
    h.link = hit_target->link;
    h.object = hit_target->object_index;
  }
}

}  // namespace scs::sim_detail
