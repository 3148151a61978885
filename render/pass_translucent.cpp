// The last passes of a frame: translucent draws far to near (blending on, depth writes
// off, set by render()), then the HUD: contact markers on top of everything.
#include <algorithm>

#include "render/renderer_impl.h"

namespace scs::render {

void Renderer::Impl::translucent_pass(FramePass& f) {
  const Locations& L = f.lit->loc;
  f.lit->program->bind();
  std::stable_sort(f.blended.begin(), f.blended.end(),
                   [](const PosedDraw& a, const PosedDraw& b) { return a.depth > b.depth; });
  for (const PosedDraw& b : f.blended) draw_lit(L, b.mesh, b.X_WG, b.rgba);
}

// Contacts on top of everything: they are usually inside two touching surfaces.
void Renderer::Impl::hud_pass(const FramePass& f) {
  if (!f.aids.contact_points || f.frame.contact_points_W.empty()) return;
  const Locations& L = f.lit->loc;
  gl->glDisable(GL_DEPTH_TEST);
  gl->glUniform1f(L.lit, 0.0f);
  for (const Eigen::Vector3d& p_WC : f.frame.contact_points_W) {
    draw_lit(L, sphere.get(),
             scaled(Eigen::Isometry3d(Eigen::Translation3d(p_WC)),
                    Eigen::Vector3d::Constant(kContactRadiusPerM * f.camera.distance_m)),
             kContactRgba);
  }
  gl->glEnable(GL_DEPTH_TEST);
}

}  // namespace scs::render
