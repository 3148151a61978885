// The visual aids of the View menu: link frames (opaque, drawn now), and the target
// ghost, collision geometry, workspace bounds and overlay cues (translucent, queued).
#include <algorithm>
#include <numbers>

#include "render/renderer_impl.h"

namespace scs::render {

// A frame's axes: x red, y green, z blue (flat colours, always readable).
void Renderer::Impl::draw_axes(const Locations& L, const Eigen::Matrix4f& X_WF, double length,
                               double radius_m) {
  gl->glUniform1f(L.lit, 0.0f);
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Isometry3d X_FA = Eigen::Isometry3d::Identity();  // cylinder z onto the axis
    if (axis == 0) {
      X_FA.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).matrix();
    } else if (axis == 1) {
      X_FA.linear() = Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitX()).matrix();
    }
    X_FA.translation()[axis] = 0.5 * length;
    Eigen::Vector4f rgba(0.10f, 0.10f, 0.10f, 1.0f);
    rgba[axis] = 0.90f;
    draw_lit(L, cylinder.get(), X_WF * scaled(X_FA, Eigen::Vector3d(radius_m, radius_m, length)),
             rgba);
  }
  gl->glUniform1f(L.lit, 1.0f);
}

// One overlay shape queued for blending, sorted by its middle (p_SM, in metres in S),
// not S's origin: a cone's is its apex.
void Renderer::Impl::blend_overlay(FramePass& f, const OverlayShape& s) {
  auto blend_shape = [&](GpuMesh* mesh, const Eigen::Isometry3d& X_WS, const Eigen::Vector3d& size,
                         const Eigen::Vector3d& p_SM, const Eigen::Vector4f& rgba) {
    f.blend_later(mesh, scaled(X_WS, size), rgba);
    f.blended.back().depth = -(f.view * (X_WS * p_SM).cast<float>().homogeneous()).z();
  };
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  switch (s.kind) {
    case OverlayShape::Kind::kCone:
      blend_shape(cone.get(), s.X_WS, s.size, Eigen::Vector3d(0, 0, 0.5 * s.size.z()), s.rgba);
      break;
    case OverlayShape::Kind::kPatch:  // the unit quad is [-1, 1]^2
      blend_shape(quad.get(), s.X_WS, Eigen::Vector3d(0.5 * s.size.x(), 0.5 * s.size.y(), 1.0),
                  origin, s.rgba);
      break;
    case OverlayShape::Kind::kSphere:
      blend_shape(sphere.get(), s.X_WS, s.size, origin, s.rgba);
      break;
    case OverlayShape::Kind::kBox:
      blend_shape(box.get(), s.X_WS, s.size, origin, s.rgba);
      break;
    case OverlayShape::Kind::kCylinder:
      blend_shape(cylinder.get(), s.X_WS, s.size, origin, s.rgba);
      break;
    case OverlayShape::Kind::kArrow: {
      const double length = s.size.z(), r = s.size.x();
      const double head = std::min(length / 3.0, 6.0 * r), shaft = length - head;
      blend_shape(cylinder.get(), s.X_WS * Eigen::Translation3d(0, 0, 0.5 * shaft),
                  Eigen::Vector3d(r, r, shaft), origin, s.rgba);
      // The cone turned over: apex at the tip, rim (capped) where the shaft ends.
      blend_shape(cone_capped.get(), s.X_WS * Eigen::Translation3d(0, 0, length),
                  Eigen::Vector3d(2.0 * r, 2.0 * r, -head), Eigen::Vector3d(0, 0, -0.5 * head),
                  s.rgba);
      break;
    }
  }
}

void Renderer::Impl::visual_aids_pass(FramePass& f) {
  const FrameState& frame = f.frame;
  const VisualAids& aids = f.aids;
  const Locations& L = f.lit->loc;
  if (aids.link_frames) {
    for (std::size_t l = 0; l < frame.X_WL.size() && l < n_links; ++l) {
      draw_axes(L, frame.X_WL[l].matrix().cast<float>(), kFrameAxisLengthM, kFrameAxisRadiusM);
    }
  }
  if (aids.target_ghost && frame.X_WT_target) {
    const Eigen::Isometry3d X_delta = *frame.X_WT_target * frame.X_WT.inverse();  // in W
    draw_axes(L, frame.X_WT_target->matrix().cast<float>(), 0.6 * kFrameAxisLengthM,
              0.8 * kFrameAxisRadiusM);
    // A ghost on top of the real hand only flickers: draw it once they separate.
    const bool apart =
        X_delta.translation().norm() > 1e-3 || Eigen::AngleAxisd(X_delta.linear()).angle() > 0.01;
    if (apart) {
      const Eigen::Matrix4f D = X_delta.matrix().cast<float>();
      for (const DrawItem& item : visuals) {
        if (static_cast<std::size_t>(item.frame) < ghost_link.size() &&
            ghost_link[static_cast<std::size_t>(item.frame)]) {
          f.blend_later(item.mesh, D * f.X_W(item, true), kGhostRgba);
        }
      }
    }
  }
  if (aids.collision_geometry) {
    if (!collisions_loaded) {
      std::vector<std::string> ignored;  // a broken collision mesh shows as a placeholder
      for (const auto& [link, g] : collision_geometry) {
        add_geometry(g, link, &kCollisionRgba, kCollisionRgba, &collisions, nullptr,
                     &collision_meshes, &ignored);
      }
      collisions_loaded = true;
    }
    for (const DrawItem& item : collisions) f.blend_later(item.mesh, f.X_W(item, true), item.rgba);
  }
  if (aids.workspace_bounds && reach_m > 0.0) {
    f.blend_later(
        sphere.get(),
        scaled(Eigen::Isometry3d(Eigen::Translation3d(f.p_WS)), Eigen::Vector3d::Constant(reach_m)),
        kWorkspaceRgba);
  }
  if (aids.manifold_cues) {
    for (const OverlayShape& s : frame.overlay) blend_overlay(f, s);
  }
  if (aids.automaton_ghost) {
    for (const OverlayShape& s : frame.automaton_arrows) blend_overlay(f, s);
  }
  if (aids.dof_arrows) {
    for (const OverlayShape& s : frame.dof_arrows) blend_overlay(f, s);
  }
}

}  // namespace scs::render
