#include "core/sct/manifold_cues.h"

#include <cmath>
#include <numbers>
#include <type_traits>
#include <variant>

namespace scs::sct {
namespace {

// A frame at p_W whose z axis is `z_W` (unit). Its x axis is horizontal where it can be,
// so a vertical plane's patch keeps level edges; else world x.
Eigen::Isometry3d frame_with_z(const Eigen::Vector3d& p_W, const Eigen::Vector3d& z_W) {
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z_W);
  x = x.norm() > 1e-9
          ? Eigen::Vector3d(x.normalized())
          : Eigen::Vector3d(Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(z_W) * z_W)
                .normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z_W.cross(x);
  X.linear().col(2) = z_W;
  X.translation() = p_W;
  return X;
}

// Apex at p_W, axis u_W, half-angle alpha, slant length L (see OverlayShape::kCone).
OverlayShape cone(const Eigen::Vector3d& p_W, const Eigen::Vector3d& u_W, double alpha, double L,
                  const Eigen::Vector4f& rgba) {
  OverlayShape c;
  c.kind = OverlayShape::Kind::kCone;
  c.X_WS = frame_with_z(p_W, u_W);
  c.size = Eigen::Vector3d(L * std::sin(alpha), L * std::sin(alpha), L * std::cos(alpha));
  c.rgba = rgba;
  return c;
}

OverlayShape shape(OverlayShape::Kind kind, const Eigen::Isometry3d& X_WS,
                   const Eigen::Vector3d& size) {
  OverlayShape s;
  s.kind = kind;
  s.X_WS = X_WS;
  s.size = size;
  s.rgba = kRegionCueRgba;
  return s;
}

}  // namespace

std::vector<OverlayShape> manifold_cues(const SctEngine& engine, int s, const Eigen::Isometry3d& H,
                                        const CueOptions& options) {
  std::vector<OverlayShape> out;
  const std::vector<State>& states = engine.templ().states;
  if (s < 0 || static_cast<std::size_t>(s) >= states.size()) return out;
  const State& st = states[static_cast<std::size_t>(s)];
  if (st.constraints.empty()) return out;
  const Eigen::Vector3d p_WC = engine.controlled_pose(s, H).translation();
  auto frame = [&](const std::string& name) {
    // Every constraint frame was resolved when the engine was created.
    return engine.frame_pose(name, H).value_or(Eigen::Isometry3d::Identity());
  };
  for (const ActiveConstraint& c : st.constraints) {
    std::visit(
        [&](const auto& k) {
          using T = std::decay_t<decltype(k)>;
          if constexpr (std::is_same_v<T, MaxTilt>) {
            // 180 degrees allows every direction: nothing to show.
            if (k.max_angle_rad >= std::numbers::pi - 1e-9) return;
            out.push_back(cone(p_WC, k.reference.normalized(), k.max_angle_rad,
                               options.tilt_cone_length_m, kTiltCueRgba));
          } else if constexpr (std::is_same_v<T, Cone>) {
            const Eigen::Isometry3d X_WF = frame(k.frame);
            out.push_back(cone(X_WF.translation(), (X_WF.linear() * k.axis).normalized(),
                               k.half_angle_rad, options.cone_length_m, kRegionCueRgba));
          } else if constexpr (std::is_same_v<T, Plane>) {
            // The boundary n . (p - p_F) = offset, where the controlled point meets it.
            const Eigen::Isometry3d X_WF = frame(k.frame);
            const Eigen::Vector3d n_W = (X_WF.linear() * k.normal).normalized();
            const double above = n_W.dot(p_WC - X_WF.translation()) - k.offset_m;
            out.push_back(shape(OverlayShape::Kind::kPatch, frame_with_z(p_WC - above * n_W, n_W),
                                Eigen::Vector3d(options.patch_size_m, options.patch_size_m, 0.0)));
          } else if constexpr (std::is_same_v<T, DistanceBounds>) {
            const Eigen::Isometry3d X_WF(Eigen::Translation3d(frame(k.frame).translation()));
            for (const double r : {k.max_m, k.min_m}) {
              if (r > 0.0 && r <= options.max_sphere_radius_m) {
                out.push_back(
                    shape(OverlayShape::Kind::kSphere, X_WF, Eigen::Vector3d::Constant(r)));
              }
            }
          } else if constexpr (std::is_same_v<T, Box>) {
            out.push_back(shape(OverlayShape::Kind::kBox,
                                frame(k.frame) * Eigen::Translation3d(0.5 * (k.min + k.max)),
                                k.max - k.min));
          } else if constexpr (std::is_same_v<T, Cylinder>) {
            out.push_back(shape(
                OverlayShape::Kind::kCylinder,
                frame(k.frame) * Eigen::Translation3d(0.0, 0.0, 0.5 * (k.z_min_m + k.z_max_m)),
                Eigen::Vector3d(k.radius_m, k.radius_m, k.z_max_m - k.z_min_m)));
          }
          // OrientationLock: no cue (see the header).
        },
        c.shape);
  }
  return out;
}

}  // namespace scs::sct
