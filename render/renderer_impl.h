#pragma once
// The state behind Renderer (its pimpl) and what the passes of one Renderer::render()
// share (internal to render/). Where each part lives:
//   renderer.cpp                 the public API, initialize(), render() calling the passes
//   renderer_load.cpp            set_robot, set_scene: meshes into draw items
//   pass_draw_lists.cpp          the frame's batches, single draws, receivers, casters
//   pass_shadow_map.cpp          the key light's depth (ShadowMode::kShadowMap)
//   pass_opaque.cpp              the frame's clear and its opaque geometry
//   pass_visual_aids.cpp         link frames, target ghost, collision geometry, workspace,
//                                overlay cues
//   pass_planar_shadows.cpp      the ground grid and the planar shadows (kPlanar)
//   pass_translucent.cpp         translucent draws far to near, then the contacts on top
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry/primitives.h"
#include "render/gl_program.h"
#include "render/gpu_mesh.h"
#include "render/planar_receivers.h"
#include "render/render_math.h"
#include "render/renderer.h"

namespace scs::render {

inline const Eigen::Vector4f kDefaultGrey(0.70f, 0.70f, 0.72f, 1.0f);
inline const Eigen::Vector4f kMissingMesh(0.90f, 0.20f, 0.80f, 1.0f);
inline const Eigen::Vector4f kCollisionRgba(1.00f, 0.55f, 0.10f, 0.35f);
inline const Eigen::Vector4f kGhostRgba(0.25f, 0.60f, 1.00f, 0.35f);
inline const Eigen::Vector4f kWorkspaceRgba(0.30f, 0.70f, 0.45f, 0.10f);
inline const Eigen::Vector4f kContactRgba(0.95f, 0.10f, 0.10f, 1.0f);
// Contact markers grow with the viewing distance so they stay a few pixels wide.
inline constexpr double kContactRadiusPerM = 0.006;
inline constexpr double kFrameAxisLengthM = 0.08;
inline constexpr double kFrameAxisRadiusM = 0.0035;
inline constexpr float kGridRadiusM = 4.0f;
// Planar shadows: darkening of a fully shadowed pixel, split over two passes whose
// light directions differ by about +-0.9 degrees (a penumbra growing with height).
inline constexpr float kPlanarShadowDarkening = 0.42f;
inline constexpr float kPlanarJitter = 0.015f;
inline constexpr int kMaxReceivers = 63;  // 6 stencil bits of id, 2 bits for the passes
// Shadows are drawn from coarse proxies of the meshes: a software rasteriser pays per
// triangle, and a silhouette on the table needs far fewer than the lit surface.
inline constexpr std::size_t kSoftwareShadowTriangles = 300;
inline constexpr std::size_t kShadowTriangles = 2000;

// Something drawn every frame: a mesh fixed in a robot link or scene object frame F.
struct DrawItem {
  GpuMesh* mesh = nullptr;
  int frame = 0;                                       // link or object index
  Eigen::Matrix4f X_FG = Eigen::Matrix4f::Identity();  // geometry in F, scale included
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.7f, 1.0f};
  bool floor = false;      // scene floor: receives shadows and the grid, casts nothing
  bool is_static = false;  // part of a static scene object: in the cached shadow map
  std::size_t source = 0;  // shadow casters: the index of the item they stand for
};

// A posed translucent draw, sorted far to near.
struct PosedDraw {
  GpuMesh* mesh = nullptr;
  Eigen::Matrix4f X_WG;
  Eigen::Vector4f rgba;
  float depth = 0.0f;  // distance along the view axis
};

// An opaque scene part drawn on its own: a box with a horizontal top face (a receiver
// of planar shadows, `stencil` its id) or the floor.
struct Single {
  std::size_t item;  // index into Renderer::Impl::objects
  Eigen::Matrix4f X_WG;
  int stencil = 0;
};

// One Renderer::render() call: its inputs, and what each pass leaves for the next.
struct FramePass {
  FramePass(const FrameState& state, const Camera& view_camera, const VisualAids& visual_aids,
            int width, int height, unsigned int target_fbo)
      : frame(state),
        camera(view_camera),
        aids(visual_aids),
        width_px(width),
        height_px(height),
        fbo(target_fbo) {}

  const FrameState& frame;
  const Camera& camera;
  const VisualAids& aids;
  int width_px = 0, height_px = 0;
  unsigned int fbo = 0;

  // The shadows as drawn: kAuto resolved, kPlanar off without a stencil buffer.
  ShadowMode mode = ShadowMode::kOff;
  bool shadow_map = false, planar = false;
  Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();           // the shoulder: centre of the workspace
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();           // the robot's base
  Eigen::Vector3f grid_centre_W = Eigen::Vector3f::Zero();  // under the base, on the ground
  // Key light from above, slightly front-left, so shadows fall behind the objects.
  Eigen::Vector3f key_W = Eigen::Vector3f(0.30f, 0.40f, 1.0f).normalized();
  Eigen::Vector3f fill_W = Eigen::Vector3f(-0.55f, -0.65f, 0.35f).normalized();
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity(), view_proj = Eigen::Matrix4f::Identity();
  Eigen::Vector3f eye_W = Eigen::Vector3f::Zero();
  Eigen::Vector3f half_W = Eigen::Vector3f::Zero();  // Blinn-Phong half vector of the key

  // Draw lists: the opaque parts drawn one by one, the faces receiving planar shadows,
  // and whether the static objects moved (their batch and cached depth rebuilt).
  std::vector<Single> singles;
  std::vector<Receiver> receivers;
  bool static_moved = false;

  // Shadow map: the light's frustum and the PCF spread in shadow-map uv.
  Eigen::Matrix4f light_view_proj = Eigen::Matrix4f::Identity();
  float spread_uv = 0.0f;

  // The lit program of the frame (lit or lit_sm), bound by begin_main_pass.
  Program* lit = nullptr;
  // Translucent draws, blended after everything opaque.
  std::vector<PosedDraw> blended;

  // World pose of a robot (link frame) or scene (object frame) draw item.
  [[nodiscard]] Eigen::Matrix4f X_W(const DrawItem& item, bool robot) const {
    return Eigen::Matrix4f(pose_matrix(robot ? frame.X_WL : frame.X_WO, item.frame) * item.X_FG);
  }
  void blend_later(GpuMesh* mesh, const Eigen::Matrix4f& X_WG, const Eigen::Vector4f& rgba) {
    PosedDraw p;
    p.mesh = mesh;
    p.X_WG = X_WG;
    p.rgba = rgba;
    p.depth = -(view * X_WG.col(3)).z();
    blended.push_back(p);
  }
};

struct Renderer::Impl {
  RenderOptions options;
  std::shared_ptr<MeshCache> cache;
  QOpenGLContext* context = nullptr;
  QOpenGLExtraFunctions* gl = nullptr;
  bool ready = false;
  bool software = false;

  Program lit, lit_sm, lit_grid, lit_sm_grid, depth, grid, grid_sm, planar;
  SubMesh box_cpu = make_unit_box(), cylinder_cpu = make_unit_cylinder(),
          sphere_cpu = make_unit_sphere(), quad_cpu = make_unit_quad();
  // Shadow-caster versions of the round primitives: a silhouette needs few facets.
  SubMesh cylinder_coarse_cpu = make_unit_cylinder(12), sphere_coarse_cpu = make_unit_sphere(10, 6);
  // Overlay cues (OverlayShape::kCone) and arrow heads.
  SubMesh cone_cpu = make_unit_cone(32, false), cone_capped_cpu = make_unit_cone(24, true);
  std::unique_ptr<GpuMesh> box, cylinder, sphere, quad, cylinder_coarse, sphere_coarse, cone,
      cone_capped;
  // Per frame: the robot and the movable objects; rebuilt when static poses change:
  // the static objects. Casters: positions of everything that casts a shadow.
  std::unique_ptr<Batch> dynamic_batch, static_batch;
  bool static_batch_valid = false;
  std::vector<Eigen::Isometry3d> static_batch_poses;  // X_WO it was built with
  CasterSet casters;
  GLuint caster_vao = 0, caster_vbo = 0, caster_ibo = 0;
  std::vector<std::uint32_t> receiver_indices;  // per receiver: its casters' indices
  std::map<std::string, std::unique_ptr<GpuModel>> gpu_models;  // key: path|budget

  // Robot. Casters: what the shadows are drawn from (coarser meshes).
  std::vector<DrawItem> visuals, collisions, visual_casters;
  // Collision geometry is uploaded the first time it is shown: its meshes are often
  // separate files nobody looks at, and startup time matters.
  std::vector<std::pair<int, Geometry>> collision_geometry;
  bool collisions_loaded = false;
  std::vector<bool> ghost_link;
  int shoulder_link = 0;  // child of the first movable joint: centre of the workspace
  double reach_m = 0.0;   // from the shoulder, along the longest chain
  std::size_t n_links = 0;
  std::map<std::string, SimplifyStats> robot_meshes, scene_meshes, collision_meshes;

  // Scene.
  std::vector<DrawItem> objects, object_casters;
  std::vector<bool> object_static;  // per scene object
  double ground_z = 0.0;
  bool has_floor = false;            // a floor object carries the grid; else its own plane
  Eigen::AlignedBox3d scene_bounds;  // of the objects except floors

  // Shadow map (kShadowMap). The static objects' depth is rendered once into
  // static_tex and copied into the map each frame before the robot and the movable
  // objects are drawn: tables and shelves never move and cover most texels.
  GLuint shadow_fbo = 0, shadow_tex = 0, static_fbo = 0, static_tex = 0;
  int shadow_size = 0;
  bool static_valid = false;
  Eigen::Matrix4f static_light_view_proj = Eigen::Matrix4f::Zero();

  RenderStats stats;

  ~Impl() { release(); }
  // Deletes the GL objects (when the context is current) and forgets what was loaded.
  void release();

  [[nodiscard]] std::unique_ptr<GpuMesh> upload(const SubMesh& sub) { return upload_mesh(gl, sub); }
  [[nodiscard]] std::size_t budget() const {
    return options.full_detail ? 0 : options.max_triangles_per_mesh;
  }
  [[nodiscard]] ShadowMode shadow_mode() const {
    if (options.shadows != ShadowMode::kAuto) return options.shadows;
    return software ? ShadowMode::kPlanar : ShadowMode::kShadowMap;
  }
  [[nodiscard]] std::size_t shadow_budget() const {
    const std::size_t proxy = software ? kSoftwareShadowTriangles : kShadowTriangles;
    return budget() == 0 ? proxy : std::min(proxy, budget());
  }

  // Loading (renderer_load.cpp).
  Expected<GpuModel*> gpu_model(const std::string& path, std::size_t max_triangles);
  void preload(const std::vector<std::string>& paths);
  void add_geometry(const Geometry& g, int frame, const Eigen::Vector4f* rgba_override,
                    const Eigen::Vector4f& fallback, std::vector<DrawItem>* out,
                    std::vector<DrawItem>* shadow_out, std::map<std::string, SimplifyStats>* meshes,
                    std::vector<std::string>* warnings);
  [[nodiscard]] Eigen::AlignedBox3f world_box(const GpuMesh* mesh,
                                              const Eigen::Matrix4f& X_WG) const;

  // Draw calls (renderer.cpp), counted in `stats`.
  [[nodiscard]] int stencil_bits(unsigned int fbo);
  void draw(GpuMesh* mesh);
  void draw_lit(const Locations& L, GpuMesh* mesh, const Eigen::Matrix4f& X_WG,
                const Eigen::Vector4f& rgba);
  void draw_model_only(const Locations& L, GpuMesh* mesh, const Eigen::Matrix4f& X_WG);
  // Indices [first, first + count) of the caster buffer, which use the vertices
  // [min_vertex, max_vertex] (a software vertex stage may shade every vertex in it).
  void draw_caster_range(std::uint32_t first, std::uint32_t count, std::uint32_t min_vertex,
                         std::uint32_t max_vertex);

  // The passes of render(), in order.
  void begin_frame(FramePass& f);
  void build_draw_lists(FramePass& f);                             // pass_draw_lists.cpp
  void build_casters(const FramePass& f);                          // pass_draw_lists.cpp
  void ensure_shadow_map();                                        // pass_shadow_map.cpp
  void light_frustum(FramePass& f) const;                          // pass_shadow_map.cpp
  void shadow_map_pass(FramePass& f);                              // pass_shadow_map.cpp
  const Locations& use_lit(const FramePass& f, Program& program);  // pass_opaque.cpp
  void begin_main_pass(FramePass& f);                              // pass_opaque.cpp
  void draw_batch(const Locations& L, Batch& batch);               // pass_opaque.cpp
  void opaque_pass(FramePass& f);                                  // pass_opaque.cpp
  void draw_axes(const Locations& L, const Eigen::Matrix4f& X_WF, double length,
                 double radius_m);                                    // pass_visual_aids.cpp
  void blend_overlay(FramePass& f, const OverlayShape& s);            // pass_visual_aids.cpp
  void visual_aids_pass(FramePass& f);                                // pass_visual_aids.cpp
  void grid_plane_pass(const FramePass& f);                           // pass_planar_shadows.cpp
  std::vector<CasterRange> planar_caster_ranges(const FramePass& f);  // pass_planar_shadows.cpp
  void planar_shadow_pass(const FramePass& f);                        // pass_planar_shadows.cpp
  void translucent_pass(FramePass& f);                                // pass_translucent.cpp
  void hud_pass(const FramePass& f);                                  // pass_translucent.cpp
};

}  // namespace scs::render
