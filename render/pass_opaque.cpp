// The frame's clear and its opaque geometry, near to far so the depth test rejects
// hidden fragments before they are shaded (fill rate is what a software rasteriser runs
// out of): robot and movable objects, static objects, the receivers by distance, the
// floor last.
#include <algorithm>
#include <limits>

#include "render/renderer_impl.h"

namespace scs::render {

// Binds a lit program and sets what is the same for every draw of the frame.
const Locations& Renderer::Impl::use_lit(const FramePass& f, Program& program) {
  const Locations& P = program.loc;
  program.program->bind();
  gl->glUniformMatrix4fv(P.view_proj, 1, GL_FALSE, f.view_proj.data());
  gl->glUniform3fv(P.key, 1, f.key_W.data());
  gl->glUniform3fv(P.fill, 1, f.fill_W.data());
  gl->glUniform3fv(P.half, 1, f.half_W.data());
  gl->glUniform1f(P.lit, 1.0f);
  gl->glUniform3fv(P.grid_centre, 1, f.grid_centre_W.data());
  if (f.shadow_map) {
    gl->glActiveTexture(GL_TEXTURE0);
    gl->glBindTexture(GL_TEXTURE_2D, shadow_tex);
    gl->glUniformMatrix4fv(P.light_view_proj, 1, GL_FALSE, f.light_view_proj.data());
    gl->glUniform1i(P.shadow_map, 0);
    gl->glUniform1f(P.shadow_strength, 0.75f);
    gl->glUniform2f(P.shadow_texel, f.spread_uv, f.spread_uv);
  }
  return P;
}

// Clears the target framebuffer and binds the frame's lit program; with planar shadows
// every opaque draw writes its receiver id (0: none) into the stencil.
void Renderer::Impl::begin_main_pass(FramePass& f) {
  gl->glBindFramebuffer(GL_FRAMEBUFFER, f.fbo);
  gl->glViewport(0, 0, f.width_px, f.height_px);
  const Eigen::Vector4f& bg = options.background_rgba;
  gl->glClearColor(bg.x(), bg.y(), bg.z(), 1.0f);
  gl->glStencilMask(0xFF);
  gl->glClearStencil(0);
  gl->glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | (f.planar ? GL_STENCIL_BUFFER_BIT : 0));

  f.lit = f.shadow_map ? &lit_sm : &lit;
  use_lit(f, *f.lit);
  gl->glVertexAttrib4f(2, 1.0f, 1.0f, 1.0f, 1.0f);  // colour of meshes without a colour array
  if (f.planar) {
    gl->glEnable(GL_STENCIL_TEST);
    gl->glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    gl->glStencilFunc(GL_ALWAYS, 0, 0xFF);
  }
}

void Renderer::Impl::draw_batch(const Locations& L, Batch& batch) {
  if (batch.index_count == 0) return;
  const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();
  const Eigen::Vector4f white = Eigen::Vector4f::Ones();
  gl->glUniformMatrix4fv(L.model, 1, GL_FALSE, identity.data());
  const Eigen::Matrix3f I3 = Eigen::Matrix3f::Identity();
  gl->glUniformMatrix3fv(L.normal_matrix, 1, GL_FALSE, I3.data());
  gl->glUniform4fv(L.color, 1, white.data());
  batch.vao.bind();
  gl->glDrawRangeElements(GL_TRIANGLES, 0, static_cast<GLuint>(batch.vertices.size() - 1),
                          batch.index_count, GL_UNSIGNED_INT, nullptr);
  ++stats.draw_calls;
  stats.triangles_drawn += static_cast<std::size_t>(batch.index_count) / 3;
}

void Renderer::Impl::opaque_pass(FramePass& f) {
  const Locations& L = f.lit->loc;
  draw_batch(L, *dynamic_batch);
  draw_batch(L, *static_batch);
  auto single_depth = [&](const Single& s) {
    return objects[s.item].floor ? std::numeric_limits<float>::max()
                                 : -(f.view * s.X_WG.col(3)).z();
  };
  std::stable_sort(f.singles.begin(), f.singles.end(), [&](const Single& a, const Single& b) {
    return single_depth(a) < single_depth(b);
  });
  Program& floor_lit = f.shadow_map ? lit_sm_grid : lit_grid;
  bool floor_program = false;  // the floor (last) gets the grid
  for (const Single& s : f.singles) {
    const DrawItem& item = objects[s.item];
    if (f.planar) gl->glStencilFunc(GL_ALWAYS, s.stencil, 0xFF);
    if (item.floor && !floor_program) {
      use_lit(f, floor_lit);
      floor_program = true;
    }
    draw_lit(floor_program ? floor_lit.loc : L, item.mesh, s.X_WG, item.rgba);
  }
  if (floor_program) use_lit(f, *f.lit);
  if (f.planar) gl->glStencilFunc(GL_ALWAYS, 0, 0xFF);
}

}  // namespace scs::render
