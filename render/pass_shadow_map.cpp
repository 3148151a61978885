// The key light's shadow map (ShadowMode::kShadowMap): the static objects' depth,
// cached, copied into the map, then the robot's and the movable objects' depth on top.
#include <algorithm>

#include "render/renderer_impl.h"

namespace scs::render {

// An orthographic frustum around everything that can cast a shadow (the objects and
// the sphere the robot can reach) down to the ground. It only changes with the scene,
// the robot or its base, so the static objects' depth stays cached.
void Renderer::Impl::light_frustum(FramePass& f) const {
  Eigen::AlignedBox3d bounds = scene_bounds;
  if (n_links > 0) {
    const double r = reach_m + 0.15;
    bounds.extend(f.p_WS + Eigen::Vector3d::Constant(r));
    bounds.extend(f.p_WS - Eigen::Vector3d::Constant(r));
    bounds.extend(f.p_WB);
  }
  if (bounds.isEmpty()) bounds.extend(Eigen::Vector3d::Zero());
  bounds.extend(Eigen::Vector3d(bounds.center().x(), bounds.center().y(), ground_z));
  const Eigen::Vector3f centre = bounds.center().cast<float>();
  const float radius = std::max(0.5f, 0.5f * static_cast<float>(bounds.diagonal().norm()));
  f.light_view_proj = ortho(-radius, radius, -radius, radius, 0.01f, 4.0f * radius) *
                      look_at(centre + 2.0f * radius * f.key_W, centre, Eigen::Vector3f::UnitX());
  // PCF spread: about 4 mm on the ground, at least 1.5 texels.
  const float texel_uv = 1.0f / static_cast<float>(std::clamp(options.shadow_map_size, 256, 8192));
  f.spread_uv = std::max(1.5f * texel_uv, 0.004f / (2.0f * radius));
}

void Renderer::Impl::ensure_shadow_map() {
  const int size = std::clamp(options.shadow_map_size, 256, 8192);
  if (shadow_tex != 0 && shadow_size == size) return;
  auto make = [&](GLuint* tex, GLuint* fbo, bool compare) {
    if (*tex == 0) gl->glGenTextures(1, tex);
    if (*fbo == 0) gl->glGenFramebuffers(1, fbo);
    gl->glBindTexture(GL_TEXTURE_2D, *tex);
    gl->glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, size, size, 0, GL_DEPTH_COMPONENT,
                     GL_UNSIGNED_INT, nullptr);
    // Linear filtering of a compare texture = bilinear PCF for free.
    const GLint filter = compare ? GL_LINEAR : GL_NEAREST;
    gl->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    gl->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    gl->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    if (compare) {
      gl->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
      gl->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    }
    gl->glBindFramebuffer(GL_FRAMEBUFFER, *fbo);
    gl->glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, *tex, 0);
    const GLenum none = GL_NONE;
    gl->glDrawBuffers(1, &none);
    gl->glReadBuffer(GL_NONE);
  };
  make(&shadow_tex, &shadow_fbo, true);
  make(&static_tex, &static_fbo, false);
  gl->glBindTexture(GL_TEXTURE_2D, 0);
  shadow_size = size;
  static_valid = false;
}

void Renderer::Impl::shadow_map_pass(FramePass& f) {
  light_frustum(f);
  ensure_shadow_map();
  gl->glViewport(0, 0, shadow_size, shadow_size);
  gl->glEnable(GL_POLYGON_OFFSET_FILL);  // slope-scaled bias against acne
  gl->glPolygonOffset(2.0f, 4.0f);
  depth.program->bind();
  const Locations& D = depth.loc;
  const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();
  gl->glUniformMatrix4fv(D.light_view_proj, 1, GL_FALSE, f.light_view_proj.data());
  gl->glUniformMatrix4fv(D.model, 1, GL_FALSE, identity.data());
  gl->glBindVertexArray(caster_vao);
  gl->glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, caster_ibo);
  gl->glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(casters.indices.size() * sizeof(std::uint32_t)),
                   casters.indices.data(), GL_STREAM_DRAW);
  if (!static_valid || f.static_moved || f.light_view_proj != static_light_view_proj) {
    gl->glBindFramebuffer(GL_FRAMEBUFFER, static_fbo);
    gl->glClear(GL_DEPTH_BUFFER_BIT);
    draw_caster_range(0, casters.static_count, 0, casters.static_vertices - 1);
    static_valid = true;
    static_light_view_proj = f.light_view_proj;
  }
  gl->glBindFramebuffer(GL_READ_FRAMEBUFFER, static_fbo);
  gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, shadow_fbo);
  gl->glBlitFramebuffer(0, 0, shadow_size, shadow_size, 0, 0, shadow_size, shadow_size,
                        GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  gl->glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
  draw_caster_range(casters.static_count,
                    static_cast<std::uint32_t>(casters.indices.size()) - casters.static_count,
                    casters.static_vertices,
                    static_cast<std::uint32_t>(casters.positions.size() / 3) - 1);
  gl->glDisable(GL_POLYGON_OFFSET_FILL);
}

}  // namespace scs::render
