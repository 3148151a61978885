#include "core/adaptive_dof/dof_arrows.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace scs::adof {

namespace {

// A frame S at p_W whose +z points along dir_W (unit).
Eigen::Isometry3d frame_along(const Eigen::Vector3d& p_W, const Eigen::Vector3d& dir_W) {
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir_W).toRotationMatrix();
  X_WS.translation() = p_W;
  return X_WS;
}

OverlayShape arrow(const Eigen::Vector3d& p_W, const Eigen::Vector3d& dir_W, double length,
                   double radius, const Eigen::Vector4f& rgba) {
  OverlayShape s;
  s.kind = OverlayShape::Kind::kArrow;
  s.X_WS = frame_along(p_W, dir_W);
  s.size = Eigen::Vector3d(radius, radius, length);
  s.rgba = rgba;
  return s;
}

// Any unit vector orthogonal to a (unit).
Eigen::Vector3d orthogonal_to(const Eigen::Vector3d& a) {
  const Eigen::Vector3d t =
      std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return a.cross(t).normalized();
}

}  // namespace

std::vector<OverlayShape> dof_arrow_shapes(const Motion& dof_E, const Eigen::Isometry3d& X_WE,
                                           const Eigen::Vector4f& rgba,
                                           const DofArrowOptions& options) {
  std::vector<OverlayShape> shapes;
  if (!dof_E.allFinite() || dof_E.norm() < 1e-9) return shapes;
  const Motion d = dof_E.normalized();
  const Eigen::Matrix3d& R_WE = X_WE.linear();
  const Eigen::Vector3d p_WE = X_WE.translation();
  const double r = options.shaft_radius_m;

  const Eigen::Vector3d v_W = R_WE * translation_of(d);
  if (v_W.norm() >= options.min_part) {
    shapes.push_back(arrow(p_WE, v_W.normalized(), options.length_m * v_W.norm(), r, rgba));
  }

  const Eigen::Vector3d w_W = R_WE * rotation_of(d);
  if (w_W.norm() >= options.min_part) {
    // An arc of short cylinders in the plane normal to the axis a, from e1 towards e2 =
    // a x e1 (right-handed about a), ending in a cone head along the tangent.
    const Eigen::Vector3d a = w_W.normalized();
    const Eigen::Vector3d e1 = orthogonal_to(a), e2 = a.cross(e1);
    const double radius = options.arc_radius_m * std::max(0.5, w_W.norm());
    const int n = std::max(2, options.arc_segments);
    const double sweep = options.arc_sweep_deg * std::numbers::pi / 180.0;
    const auto point = [&](double t) {
      return p_WE + radius * (std::cos(t) * e1 + std::sin(t) * e2);
    };
    const double head_len = std::min(6.0 * r, 0.3 * radius);
    // Leave the head's length free at the end of the arc.
    const double arc_end = sweep - head_len / radius;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p0 = point(arc_end * i / n), p1 = point(arc_end * (i + 1) / n);
      const Eigen::Vector3d seg = p1 - p0;
      OverlayShape c;
      c.kind = OverlayShape::Kind::kCylinder;
      c.X_WS = frame_along(0.5 * (p0 + p1), seg.normalized());
      c.size = Eigen::Vector3d(r, r, seg.norm() + r);  // + r: no gaps at the joints
      c.rgba = rgba;
      shapes.push_back(c);
    }
    const Eigen::Vector3d tangent = (-std::sin(arc_end) * e1 + std::cos(arc_end) * e2).normalized();
    // kCone's apex is at S's origin opening along +z: put the apex ahead on the tangent and
    // open it back towards the arc.
    OverlayShape head;
    head.kind = OverlayShape::Kind::kCone;
    head.X_WS = frame_along(point(arc_end) + head_len * tangent, -tangent);
    head.size = Eigen::Vector3d(2.0 * r, 2.0 * r, head_len);
    head.rgba = rgba;
    shapes.push_back(head);
  }

  if (std::abs(d[kGripper]) >= options.min_part) {
    // Two short arrows closing on the TCP along E's y (the fingers' direction).
    const Eigen::Vector3d y_W = R_WE.col(1);
    const double reach = 0.5 * options.length_m;
    shapes.push_back(arrow(p_WE + reach * y_W, -y_W, 0.7 * reach, r, rgba));
    shapes.push_back(arrow(p_WE - reach * y_W, y_W, 0.7 * reach, r, rgba));
  }
  return shapes;
}

std::vector<OverlayShape> dof_arrows(std::span<const Motion> controlled_E,
                                     std::span<const Motion> suggested_E,
                                     const Eigen::Isometry3d& X_WE,
                                     const DofArrowOptions& options) {
  std::vector<OverlayShape> shapes;
  for (const Motion& d : controlled_E) {
    const std::vector<OverlayShape> s = dof_arrow_shapes(d, X_WE, kControlledDofRgba, options);
    shapes.insert(shapes.end(), s.begin(), s.end());
  }
  for (const Motion& d : suggested_E) {
    const std::vector<OverlayShape> s = dof_arrow_shapes(d, X_WE, kSuggestedDofRgba, options);
    shapes.insert(shapes.end(), s.begin(), s.end());
  }
  return shapes;
}

}  // namespace scs::adof
