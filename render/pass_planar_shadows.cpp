// The ground grid's own plane (when no floor object carries it) and the planar shadows
// (ShadowMode::kPlanar): coarse caster proxies flattened onto each receiving face along
// the key light, clipped to the face (gl_ClipDistance), stencil-limited to it, two
// jittered passes for a soft edge.
#include <algorithm>
#include <cmath>

#include "render/renderer_impl.h"

namespace scs::render {

// No floor object: the grid gets its own plane (which receives the shadow, and with
// planar shadows writes the last receiver's id).
void Renderer::Impl::grid_plane_pass(const FramePass& f) {
  Program& plane = f.shadow_map ? grid_sm : grid;
  const Locations& G = plane.loc;
  Eigen::Matrix4f X_WQ = Eigen::Matrix4f::Identity();
  X_WQ.block<3, 3>(0, 0) *= kGridRadiusM;
  X_WQ.block<3, 1>(0, 3) = f.grid_centre_W;
  plane.program->bind();
  gl->glUniformMatrix4fv(G.view_proj, 1, GL_FALSE, f.view_proj.data());
  gl->glUniform3fv(G.centre, 1, f.grid_centre_W.data());
  gl->glUniform1f(G.radius, kGridRadiusM);
  gl->glUniform3f(G.line_rgb, 0.30f, 0.32f, 0.35f);
  gl->glUniform1f(G.keep, f.planar ? 1.0f : 0.0f);
  if (f.shadow_map) {
    gl->glUniformMatrix4fv(G.light_view_proj, 1, GL_FALSE, f.light_view_proj.data());
    gl->glUniform1i(G.shadow_map, 0);
    gl->glUniform1f(G.shadow_strength, 1.0f);
    gl->glUniform2f(G.shadow_texel, f.spread_uv, f.spread_uv);
  }
  if (f.planar) gl->glStencilFunc(GL_ALWAYS, f.receivers.back().id << 2, 0xFF);
  draw_model_only(G, quad.get(), X_WQ);
}

// Each receiver draws, in one call, the casters whose flattened box overlaps it and
// whose light does not land on a face between them first (that spot is in that face's
// shadow anyway). The two jittered passes widen the box a little. The indices go into
// receiver_indices, one range per receiver.
std::vector<CasterRange> Renderer::Impl::planar_caster_ranges(const FramePass& f) {
  std::vector<CasterRange> ranges;  // per receiver
  receiver_indices.clear();
  for (const Receiver& r : f.receivers) {
    CasterRange range;
    range.first = static_cast<std::uint32_t>(receiver_indices.size());
    if (f.eye_W.z() > r.z) {  // seen from below the face is hidden
      for (const CasterSet::Part& c : casters.parts) {
        if (c.box.max().z() <= r.z + 1e-3f) continue;
        Eigen::AlignedBox2f shadow_xy;
        for (int corner = 0; corner < 8; ++corner) {
          Eigen::Vector3f p = c.box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(corner));
          p.z() = std::max(p.z(), r.z);
          const float h = p.z() - r.z;
          shadow_xy.extend((p - f.key_W * (h / f.key_W.z())).head<2>());
          shadow_xy.extend(shadow_xy.min() - Eigen::Vector2f::Constant(kPlanarJitter * h));
          shadow_xy.extend(shadow_xy.max() + Eigen::Vector2f::Constant(kPlanarJitter * h));
        }
        if (!shadow_xy.intersects(r.xy)) continue;
        if (shadowed_by_higher_face(c.box, r, f.receivers, f.key_W)) continue;
        receiver_indices.insert(receiver_indices.end(), casters.indices.begin() + c.first,
                                casters.indices.begin() + c.first + c.count);
        range.min_vertex = std::min(range.min_vertex, c.min_vertex);
        range.max_vertex = std::max(range.max_vertex, c.max_vertex);
      }
    }
    range.count = static_cast<std::uint32_t>(receiver_indices.size()) - range.first;
    ranges.push_back(range);
  }
  return ranges;
}

void Renderer::Impl::planar_shadow_pass(const FramePass& f) {
  const std::vector<CasterRange> ranges = planar_caster_ranges(f);
  const Eigen::Vector3f side_W = f.key_W.cross(Eigen::Vector3f::UnitZ()).normalized();
  const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();
  gl->glBindVertexArray(caster_vao);
  gl->glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, caster_ibo);
  gl->glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(receiver_indices.size() * sizeof(std::uint32_t)),
                   receiver_indices.data(), GL_STREAM_DRAW);
  const Program& P = planar;
  P.program->bind();
  gl->glUniformMatrix4fv(P.loc.model, 1, GL_FALSE, identity.data());
  gl->glUniformMatrix4fv(P.loc.view_proj, 1, GL_FALSE, f.view_proj.data());
  // Each pass darkens a pixel at most once (its stencil bit), so both passes give a
  // full shadow and one of them the half shadow of the penumbra.
  gl->glUniform1f(P.loc.alpha, 1.0f - std::sqrt(1.0f - kPlanarShadowDarkening));
  gl->glEnable(GL_POLYGON_OFFSET_FILL);  // on the receiver's face, not behind it
  gl->glPolygonOffset(-1.0f, -4.0f);
  gl->glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
  for (int i = 0; i < 5; ++i) gl->glEnable(GL_CLIP_DISTANCE0 + static_cast<GLenum>(i));
  // Only the casters' light-facing triangles: flattened, they keep their winding seen
  // from above the face, and cover the same shadow as all of them for half the work.
  gl->glEnable(GL_CULL_FACE);
  for (int pass = 0; pass < 2; ++pass) {
    const Eigen::Vector3f light_W =
        (f.key_W + (pass == 0 ? kPlanarJitter : -kPlanarJitter) * side_W).normalized();
    gl->glUniform3fv(P.loc.light, 1, light_W.data());
    const unsigned bit = 1u << pass;
    gl->glStencilMask(bit);
    for (std::size_t i = 0; i < f.receivers.size(); ++i) {
      const Receiver& r = f.receivers[i];
      if (ranges[i].count == 0) continue;
      gl->glUniform1f(P.loc.plane_z, r.z);
      gl->glUniformMatrix4fv(P.loc.X_RW, 1, GL_FALSE, r.X_RW.data());
      gl->glUniform2fv(P.loc.half_extents, 1, r.half.data());
      gl->glStencilFunc(GL_EQUAL, r.id << 2, 0xFCu | bit);
      draw_caster_range(ranges[i].first, ranges[i].count, ranges[i].min_vertex,
                        ranges[i].max_vertex);
    }
  }
  gl->glDisable(GL_CULL_FACE);
  for (int i = 0; i < 5; ++i) gl->glDisable(GL_CLIP_DISTANCE0 + static_cast<GLenum>(i));
  gl->glStencilMask(0xFF);
  gl->glDisable(GL_POLYGON_OFFSET_FILL);
}

}  // namespace scs::render
