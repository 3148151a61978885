// The first pass of a frame: the scene's parts sorted into what each later pass draws,
// and the shadow casters, all posed on the CPU and uploaded.
#include <optional>

#include "render/renderer_impl.h"

namespace scs::render {

// Translucent parts are blended last; boxes with a horizontal top face (receivers of
// planar shadows) and the floor are drawn one by one; the rest goes into the static
// batch (built once) or this frame's dynamic batch.
void Renderer::Impl::build_draw_lists(FramePass& f) {
  const FrameState& frame = f.frame;
  // Static objects do not move in a simulation; should a caller pose them elsewhere
  // anyway, their batch and cached shadow depth are rebuilt.
  f.static_moved = !static_batch_valid || frame.X_WO.size() != static_batch_poses.size();
  for (std::size_t i = 0; i < object_static.size() && !f.static_moved; ++i) {
    f.static_moved = object_static[i] && i < frame.X_WO.size() &&
                     !frame.X_WO[i].matrix().isApprox(static_batch_poses[i].matrix(), 1e-9);
  }
  if (f.static_moved) {
    static_batch->clear();
    static_batch_poses = frame.X_WO;
  }
  dynamic_batch->clear();
  for (const DrawItem& item : visuals) {
    if (item.mesh->cpu != nullptr)
      dynamic_batch->append(*item.mesh->cpu, f.X_W(item, true), item.rgba);
  }
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const DrawItem& item = objects[k];
    if (item.rgba.w() < 0.99f) {
      f.blend_later(item.mesh, f.X_W(item, false), item.rgba);
      continue;
    }
    if (item.mesh->cpu == nullptr) continue;
    const Eigen::Matrix4f X_WG = f.X_W(item, false);
    std::optional<Receiver> face;
    if (item.mesh == box.get()) face = top_face(X_WG);
    if (face || item.floor) {
      Single single{k, X_WG, 0};
      if (face && static_cast<int>(f.receivers.size()) < kMaxReceivers - 1) {
        face->item = k;
        face->id = static_cast<int>(f.receivers.size()) + 1;
        single.stencil = face->id << 2;
        f.receivers.push_back(*face);
      }
      f.singles.push_back(single);
    } else if (item.is_static) {
      if (f.static_moved) static_batch->append(*item.mesh->cpu, X_WG, item.rgba);
    } else {
      dynamic_batch->append(*item.mesh->cpu, X_WG, item.rgba);
    }
  }
  if (f.planar && !has_floor) {
    Receiver r;  // the grid plane
    r.item = objects.size();
    r.half = Eigen::Vector2f::Constant(kGridRadiusM);
    r.z = f.grid_centre_W.z();
    r.X_RW.block<3, 1>(0, 3) = -f.grid_centre_W;
    r.xy.extend(f.grid_centre_W.head<2>() - r.half);
    r.xy.extend(f.grid_centre_W.head<2>() + r.half);
    r.id = static_cast<int>(f.receivers.size()) + 1;
    f.receivers.push_back(r);
  }
  dynamic_batch->upload(gl);
  if (f.static_moved) {
    static_batch->upload(gl);
    static_batch_valid = true;
  }
}

// Shadow casters: coarse proxies of everything opaque except floors, static first.
// Their positions are uploaded here; each shadow pass uploads the indices it draws.
void Renderer::Impl::build_casters(const FramePass& f) {
  casters.clear();
  for (const DrawItem& item : object_casters) {
    if (item.is_static && !item.floor && item.rgba.w() >= 0.5f && item.mesh->cpu != nullptr) {
      casters.append(*item.mesh->cpu, f.X_W(item, false), true);
    }
  }
  casters.static_count = static_cast<std::uint32_t>(casters.indices.size());
  casters.static_vertices = static_cast<std::uint32_t>(casters.positions.size() / 3);
  for (const DrawItem& item : object_casters) {
    if (!item.is_static && !item.floor && item.rgba.w() >= 0.5f && item.mesh->cpu != nullptr) {
      casters.append(*item.mesh->cpu, f.X_W(item, false), false);
    }
  }
  for (const DrawItem& item : visual_casters) {
    if (item.mesh->cpu != nullptr) casters.append(*item.mesh->cpu, f.X_W(item, true), false);
  }
  gl->glBindVertexArray(caster_vao);
  gl->glBindBuffer(GL_ARRAY_BUFFER, caster_vbo);
  gl->glBufferData(GL_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(casters.positions.size() * sizeof(float)),
                   casters.positions.data(), GL_STREAM_DRAW);
  gl->glBindBuffer(GL_ARRAY_BUFFER, 0);
}

}  // namespace scs::render
