// The public API of Renderer; render() runs the passes declared in renderer_impl.h.
#include "render/renderer.h"

#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>

#include "render/renderer_impl.h"
#include "render/shaders.h"
#include "render/view_quality.h"

namespace scs::render {

const char* to_string(ShadowMode mode) {
  switch (mode) {
    case ShadowMode::kAuto:
      return "auto";
    case ShadowMode::kOff:
      return "off";
    case ShadowMode::kPlanar:
      return "planar";
    case ShadowMode::kShadowMap:
      return "shadow-map";
  }
  return "?";
}

std::optional<ShadowMode> shadow_mode_from_name(const std::string& name) {
  for (ShadowMode m :
       {ShadowMode::kAuto, ShadowMode::kOff, ShadowMode::kPlanar, ShadowMode::kShadowMap}) {
    if (name == to_string(m)) return m;
  }
  return std::nullopt;
}

bool is_software_renderer() {
  QOpenGLContext* ctx = QOpenGLContext::currentContext();
  if (ctx == nullptr) return false;
  const auto* r = reinterpret_cast<const char*>(ctx->functions()->glGetString(GL_RENDERER));
  return is_software_renderer_name(r != nullptr ? r : "");
}

void Renderer::Impl::release() {
  if (context != nullptr && QOpenGLContext::currentContext() == context && gl != nullptr) {
    for (GLuint* t : {&shadow_tex, &static_tex}) {
      if (*t != 0) gl->glDeleteTextures(1, t);
    }
    for (GLuint* f : {&shadow_fbo, &static_fbo}) {
      if (*f != 0) gl->glDeleteFramebuffers(1, f);
    }
  }
  shadow_tex = shadow_fbo = static_tex = static_fbo = 0;
  static_valid = false;
  visuals.clear();
  collisions.clear();
  visual_casters.clear();
  objects.clear();
  object_casters.clear();
  gpu_models.clear();
  if (context != nullptr && QOpenGLContext::currentContext() == context && gl != nullptr) {
    if (caster_vao != 0) gl->glDeleteVertexArrays(1, &caster_vao);
    for (GLuint* b : {&caster_vbo, &caster_ibo}) {
      if (*b != 0) gl->glDeleteBuffers(1, b);
    }
  }
  caster_vao = caster_vbo = caster_ibo = 0;
  box.reset();
  cylinder.reset();
  sphere.reset();
  quad.reset();
  cylinder_coarse.reset();
  sphere_coarse.reset();
  cone.reset();
  cone_capped.reset();
  dynamic_batch.reset();
  static_batch.reset();
  static_batch_valid = false;
  for (Program* p : {&lit, &lit_sm, &lit_grid, &lit_sm_grid, &depth, &grid, &grid_sm, &planar}) {
    p->program.reset();
  }
  ready = false;
  context = nullptr;
}

int Renderer::Impl::stencil_bits(unsigned int fbo) {
  GLint bits = 0;
  gl->glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  if (fbo == 0) {
    gl->glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_STENCIL,
                                              GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE, &bits);
  } else {
    GLint type = GL_NONE;
    gl->glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_STENCIL_ATTACHMENT,
                                              GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, &type);
    if (type != GL_NONE) {
      gl->glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_STENCIL_ATTACHMENT,
                                                GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE, &bits);
    }
  }
  while (gl->glGetError() != GL_NO_ERROR) {
  }
  return bits;
}

void Renderer::Impl::draw(GpuMesh* mesh) {
  mesh->vao.bind();
  // The index range given, so the driver need not scan the indices for it.
  gl->glDrawRangeElements(GL_TRIANGLES, 0, mesh->vertex_count - 1, mesh->index_count,
                          GL_UNSIGNED_INT, nullptr);
  ++stats.draw_calls;
  stats.triangles_drawn += static_cast<std::size_t>(mesh->index_count) / 3;
}

void Renderer::Impl::draw_lit(const Locations& L, GpuMesh* mesh, const Eigen::Matrix4f& X_WG,
                              const Eigen::Vector4f& rgba) {
  const Eigen::Matrix3f N = normal_matrix(X_WG);
  gl->glUniformMatrix4fv(L.model, 1, GL_FALSE, X_WG.data());
  gl->glUniformMatrix3fv(L.normal_matrix, 1, GL_FALSE, N.data());
  gl->glUniform4fv(L.color, 1, rgba.data());
  // A mirroring transform turns counter-clockwise fronts clockwise (gl_FrontFacing).
  const bool mirrored = X_WG.block<3, 3>(0, 0).determinant() < 0.0f;
  if (mirrored) gl->glFrontFace(GL_CW);
  draw(mesh);
  if (mirrored) gl->glFrontFace(GL_CCW);
}

void Renderer::Impl::draw_model_only(const Locations& L, GpuMesh* mesh,
                                     const Eigen::Matrix4f& X_WG) {
  gl->glUniformMatrix4fv(L.model, 1, GL_FALSE, X_WG.data());
  draw(mesh);
}

void Renderer::Impl::draw_caster_range(std::uint32_t first, std::uint32_t count,
                                       std::uint32_t min_vertex, std::uint32_t max_vertex) {
  if (count == 0) return;
  gl->glDrawRangeElements(
      GL_TRIANGLES, min_vertex, max_vertex, static_cast<GLsizei>(count), GL_UNSIGNED_INT,
      reinterpret_cast<const void*>(static_cast<std::uintptr_t>(first) * sizeof(std::uint32_t)));
  ++stats.draw_calls;
  stats.triangles_drawn += count / 3;
}

Renderer::Renderer(RenderOptions options) : Renderer(std::move(options), MeshCache::shared()) {}

Renderer::Renderer(RenderOptions options, std::shared_ptr<MeshCache> cache)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->cache = cache ? std::move(cache) : MeshCache::shared();
  impl_->scene_bounds.setEmpty();
}

Renderer::~Renderer() = default;

Expected<void> Renderer::initialize() {
  Impl& d = *impl_;
  QOpenGLContext* ctx = QOpenGLContext::currentContext();
  if (ctx == nullptr) {
    return render_error("Renderer::initialize: no current OpenGL context");
  }
  const QSurfaceFormat f = ctx->format();
  if (ctx->isOpenGLES() || f.majorVersion() < 3 ||
      (f.majorVersion() == 3 && f.minorVersion() < 3)) {
    return render_error("Renderer needs OpenGL 3.3 core, the context has " +
                        std::to_string(f.majorVersion()) + "." + std::to_string(f.minorVersion()) +
                        (ctx->isOpenGLES() ? " ES" : ""));
  }
  d.release();
  d.context = ctx;
  d.gl = ctx->extraFunctions();
  d.software = is_software_renderer();
  const std::string sm = "#define SHADOW_MAP 1\n";
  const std::string with_grid = "#define GRID 1\n";
  const std::string lit_fs = shaders::kGridFunction + std::string(shaders::kLitFragment);
  const std::string lit_sm_fs =
      shaders::kShadowFunction + std::string(shaders::kGridFunction) + shaders::kLitFragment;
  const std::string grid_fs = shaders::kGridFunction + std::string(shaders::kGridFragment);
  const std::string grid_sm_fs =
      shaders::kShadowFunction + std::string(shaders::kGridFunction) + shaders::kGridFragment;
  const std::string sm_grid = sm + with_grid;
  const std::string depth_fs = shaders::kDepthFragment;
  const std::string planar_fs = shaders::kPlanarFragment;
  // Every program of the passes: one compile error names its program and stops.
  const struct {
    Program* program;
    std::string defines;
    const char* vertex;
    std::string fragment;
    const char* name;
  } programs[] = {
      {&d.lit, "", shaders::kLitVertex, lit_fs, "lit"},
      {&d.lit_sm, sm, shaders::kLitVertex, lit_sm_fs, "lit (shadow map)"},
      {&d.lit_grid, with_grid, shaders::kLitVertex, lit_fs, "lit (grid)"},
      {&d.lit_sm_grid, sm_grid, shaders::kLitVertex, lit_sm_fs, "lit (shadow map, grid)"},
      {&d.depth, "", shaders::kDepthVertex, depth_fs, "depth"},
      {&d.grid, "", shaders::kGridVertex, grid_fs, "grid"},
      {&d.grid_sm, sm, shaders::kGridVertex, grid_sm_fs, "grid (shadow map)"},
      {&d.planar, "", shaders::kPlanarVertex, planar_fs, "planar shadow"},
  };
  for (const auto& p : programs) {
    if (auto built = build_program(p.program, p.defines, p.vertex, p.fragment, p.name); !built) {
      d.release();
      return built.error();
    }
  }
  d.box = d.upload(d.box_cpu);
  d.cylinder = d.upload(d.cylinder_cpu);
  d.sphere = d.upload(d.sphere_cpu);
  d.quad = d.upload(d.quad_cpu);
  d.cylinder_coarse = d.upload(d.cylinder_coarse_cpu);
  d.sphere_coarse = d.upload(d.sphere_coarse_cpu);
  d.cone = d.upload(d.cone_cpu);
  d.cone_capped = d.upload(d.cone_capped_cpu);
  d.dynamic_batch = std::make_unique<Batch>();
  d.static_batch = std::make_unique<Batch>();
  d.gl->glGenVertexArrays(1, &d.caster_vao);
  d.gl->glGenBuffers(1, &d.caster_vbo);
  d.gl->glGenBuffers(1, &d.caster_ibo);
  d.gl->glBindVertexArray(d.caster_vao);
  d.gl->glBindBuffer(GL_ARRAY_BUFFER, d.caster_vbo);
  d.gl->glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, d.caster_ibo);
  d.gl->glEnableVertexAttribArray(0);
  d.gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  d.gl->glBindVertexArray(0);
  d.gl->glBindBuffer(GL_ARRAY_BUFFER, 0);
  d.ready = true;
  return {};
}

void Renderer::render(const FrameState& frame, const Camera& camera, const VisualAids& aids,
                      int width_px, int height_px, unsigned int fbo) {
  Impl& d = *impl_;
  d.stats.triangles_drawn = 0;
  d.stats.draw_calls = 0;
  if (!d.ready || width_px <= 0 || height_px <= 0) return;
  QOpenGLExtraFunctions& gl = *d.gl;
  FramePass f(frame, camera, aids, width_px, height_px, fbo);
  d.begin_frame(f);
  d.build_draw_lists(f);
  if (f.shadow_map || f.planar) d.build_casters(f);

  gl.glDisable(GL_BLEND);
  gl.glDisable(GL_STENCIL_TEST);
  gl.glDisable(GL_CULL_FACE);
  gl.glEnable(GL_DEPTH_TEST);
  gl.glDepthFunc(GL_LEQUAL);
  gl.glDepthMask(GL_TRUE);
  gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  if (f.shadow_map) d.shadow_map_pass(f);

  d.begin_main_pass(f);
  d.opaque_pass(f);
  d.visual_aids_pass(f);

  gl.glEnable(GL_BLEND);
  // Colour blends; destination alpha stays 1 so read-back images are opaque.
  gl.glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  gl.glDepthMask(GL_FALSE);
  if (!d.has_floor) d.grid_plane_pass(f);
  if (f.planar && !f.receivers.empty()) d.planar_shadow_pass(f);
  gl.glDisable(GL_STENCIL_TEST);
  d.translucent_pass(f);
  gl.glDepthMask(GL_TRUE);
  gl.glDisable(GL_BLEND);
  d.hud_pass(f);

  gl.glBindVertexArray(0);
  gl.glBindTexture(GL_TEXTURE_2D, 0);
  f.lit->program->release();
}

// The shadow mode as drawn, the grid's place, the lights and the camera of this frame.
void Renderer::Impl::begin_frame(FramePass& f) {
  f.mode = shadow_mode();
  if (f.mode == ShadowMode::kPlanar && stencil_bits(f.fbo) < 8) f.mode = ShadowMode::kOff;
  stats.shadows = f.mode;
  f.shadow_map = f.mode == ShadowMode::kShadowMap;
  f.planar = f.mode == ShadowMode::kPlanar;

  f.p_WS = pose_matrix(f.frame.X_WL, shoulder_link).block<3, 1>(0, 3).cast<double>();
  f.p_WB = f.frame.X_WL.empty() ? Eigen::Vector3d::Zero()
                                : Eigen::Vector3d(f.frame.X_WL[0].translation());
  f.grid_centre_W = Eigen::Vector3f(static_cast<float>(f.p_WB.x()), static_cast<float>(f.p_WB.y()),
                                    static_cast<float>(ground_z));

  f.view = f.camera.view();
  f.view_proj = f.camera.projection(static_cast<double>(f.width_px) / f.height_px) * f.view;
  f.eye_W = f.camera.eye_W().cast<float>();
  const Eigen::Vector3f to_viewer_W = (f.eye_W - f.camera.focus_W.cast<float>()).normalized();
  f.half_W = (f.key_W + to_viewer_W).normalized();
}

RenderStats Renderer::stats() const {
  const Impl& d = *impl_;
  RenderStats s = d.stats;
  std::map<std::string, SimplifyStats> all = d.robot_meshes;
  all.insert(d.scene_meshes.begin(), d.scene_meshes.end());
  s.meshes_loaded = all.size();
  s.source_triangles = s.simplified_triangles = s.meshes_simplified = 0;
  for (const auto& [path, lod] : all) {
    s.source_triangles += lod.source_triangles;
    s.simplified_triangles += lod.result_triangles;
    s.meshes_simplified += lod.result_triangles < lod.source_triangles ? 1 : 0;
  }
  return s;
}

const RenderOptions& Renderer::options() const { return impl_->options; }

void Renderer::set_options(const RenderOptions& options) {
  impl_->options = options;
  impl_->static_valid = false;
  impl_->static_batch_valid = false;
}

Eigen::AlignedBox3d Renderer::bounds(const FrameState& frame) const {
  const Impl& d = *impl_;
  Eigen::AlignedBox3d box = d.scene_bounds;
  for (std::size_t l = 0; l < frame.X_WL.size() && l < d.n_links; ++l) {
    box.extend(frame.X_WL[l].translation());
  }
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  return box;
}

}  // namespace scs::render
