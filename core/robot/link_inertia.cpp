#include "core/robot/link_inertia.h"

#include <LinearMath/btConvexHullComputer.h>

#include <cmath>
#include <numbers>

#include "core/geometry/mesh_asset.h"

namespace scs {
namespace {

// One solid: mass, centre of mass and inertia about it, in the shape's frame G.
struct Solid {
  double mass_kg = 0.0;
  Eigen::Vector3d p_GC = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_C = Eigen::Matrix3d::Zero();
};

Solid box(const Eigen::Vector3d& size_m, double density) {
  Solid s;
  s.mass_kg = density * size_m.prod();
  const Eigen::Vector3d sq = size_m.cwiseProduct(size_m);
  s.I_C.diagonal() << sq.y() + sq.z(), sq.x() + sq.z(), sq.x() + sq.y();
  s.I_C *= s.mass_kg / 12.0;
  return s;
}

Solid cylinder(double r, double h, double density) {  // axis z, as URDF's
  Solid s;
  s.mass_kg = density * std::numbers::pi * r * r * h;
  const double lateral = s.mass_kg * (3.0 * r * r + h * h) / 12.0;
  s.I_C.diagonal() << lateral, lateral, 0.5 * s.mass_kg * r * r;
  return s;
}

Solid sphere(double r, double density) {
  Solid s;
  s.mass_kg = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  s.I_C = Eigen::Matrix3d::Identity() * (0.4 * s.mass_kg * r * r);
  return s;
}

// A closed convex polyhedron split into tetrahedra (o, a, b, c) from an interior point o:
// V = det[a b c] / 6 and the second moment about o, V/20 (aa' + bb' + cc' + ss'), s = a+b+c.
Solid hull(const btConvexHullComputer& h, double density) {
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (int i = 0; i < h.vertices.size(); ++i)
    o += Eigen::Vector3d(h.vertices[i].x(), h.vertices[i].y(), h.vertices[i].z());
  o /= static_cast<double>(h.vertices.size());
  auto vertex = [&](int i) -> Eigen::Vector3d {  // a value, not an Eigen expression
    return Eigen::Vector3d(h.vertices[i].x(), h.vertices[i].y(), h.vertices[i].z()) - o;
  };
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int f = 0; f < h.faces.size(); ++f) {
    const btConvexHullComputer::Edge* start = &h.edges[h.faces[f]];
    const Eigen::Vector3d a = vertex(start->getSourceVertex());
    for (const btConvexHullComputer::Edge* e = start->getNextEdgeOfFace();
         e->getTargetVertex() != start->getSourceVertex(); e = e->getNextEdgeOfFace()) {
      const Eigen::Vector3d b = vertex(e->getSourceVertex());
      const Eigen::Vector3d c = vertex(e->getTargetVertex());
      const double v = a.dot(b.cross(c)) / 6.0;
      const Eigen::Vector3d s = a + b + c;
      volume += v;
      first += v * s / 4.0;
      second += v / 20.0 *
                (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
  }
  Solid out;
  if (!(std::abs(volume) > 1e-15)) return out;
  if (volume < 0.0) {  // faces wound the other way
    volume = -volume;
    first = -first;
    second = -second;
  }
  out.mass_kg = density * volume;
  const Eigen::Vector3d c = first / volume;  // about o
  const Eigen::Matrix3d I_o = density * (second.trace() * Eigen::Matrix3d::Identity() - second);
  out.I_C = I_o - out.mass_kg * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  out.p_GC = o + c;
  return out;
}

Solid mesh(const Geometry& g, double density) {
  Expected<std::shared_ptr<const MeshAsset>> asset = MeshCache::shared()->get(g.mesh_path);
  if (!asset.ok()) return {};
  std::vector<double> coords;
  Eigen::AlignedBox3d bounds;
  for (const SubMesh& sub : asset.value()->submeshes) {
    for (const MeshVertex& v : sub.vertices) {
      const Eigen::Vector3d p = Eigen::Vector3d(v.p[0], v.p[1], v.p[2]).cwiseProduct(g.mesh_scale);
      coords.insert(coords.end(), {p.x(), p.y(), p.z()});
      bounds.extend(p);
    }
  }
  if (coords.size() >= 12) {
    btConvexHullComputer h;
    h.compute(coords.data(), 3 * sizeof(double), static_cast<int>(coords.size() / 3), 0.0, 0.0);
    if (Solid s = hull(h, density); s.mass_kg > 0.0) return s;
  }
  if (bounds.isEmpty()) return {};
  Solid s = box(bounds.sizes(), density);  // a flat hull: the bounding box, possibly flat too
  s.p_GC = bounds.center();
  return s;
}

Solid solid_of(const Geometry& g, double density) {
  switch (g.type) {
    case Geometry::Type::kBox:
      return box(g.box_size_m.cwiseAbs(), density);
    case Geometry::Type::kCylinder:
      return cylinder(std::abs(g.radius_m), std::abs(g.length_m), density);
    case Geometry::Type::kSphere:
      return sphere(std::abs(g.radius_m), density);
    case Geometry::Type::kMesh:
      return mesh(g, density);
  }
  return {};
}

}  // namespace

const char* to_string(Geometry::Type type) {
  switch (type) {
    case Geometry::Type::kBox:
      return "box";
    case Geometry::Type::kCylinder:
      return "cylinder";
    case Geometry::Type::kSphere:
      return "sphere";
    case Geometry::Type::kMesh:
      return "mesh";
  }
  return "unknown";
}

Expected<Inertial> inertial_from_shapes(const std::vector<Geometry>& shapes, double density_kg_m3) {
  // Each solid in the link frame, then combined about the common centre of mass
  // (parallel-axis theorem).
  std::vector<Solid> in_L;
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const Geometry& g : shapes) {
    Solid s = solid_of(g, density_kg_m3);
    if (!(s.mass_kg > 0.0) || !std::isfinite(s.mass_kg)) continue;
    const Eigen::Matrix3d R = g.X_LG.linear();
    s.p_GC = g.X_LG * s.p_GC;
    s.I_C = R * s.I_C * R.transpose();
    mass += s.mass_kg;
    moment += s.mass_kg * s.p_GC;
    in_L.push_back(s);
  }
  if (!(mass > 0.0)) {
    Diagnostic d;
    d.message = "no shape with a positive volume";
    return d;
  }
  Inertial out;
  out.mass_kg = mass;
  const Eigen::Vector3d p_LC = moment / mass;
  out.X_LC.translation() = p_LC;
  for (const Solid& s : in_L) {
    const Eigen::Vector3d d = s.p_GC - p_LC;
    out.I_C +=
        s.I_C + s.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return out;
}

}  // namespace scs
