#include "render/renderer.h"

#include <QOpenGLBuffer>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <thread>

#include "core/geometry/primitives.h"
#include "render/shaders.h"
#include "render/view_quality.h"

namespace scs::render {

namespace {

// One submesh in GPU buffers.
struct GpuMesh {
  QOpenGLVertexArrayObject vao;
  QOpenGLBuffer vbo{QOpenGLBuffer::VertexBuffer};
  QOpenGLBuffer ibo{QOpenGLBuffer::IndexBuffer};
  GLsizei index_count = 0;
  GLuint vertex_count = 0;
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.7f, 1.0f};
  bool has_color = false;
  Eigen::AlignedBox3f bounds;    // of the vertices, in the mesh frame
  const SubMesh* cpu = nullptr;  // the uploaded data, kept for batching
};

// All submeshes of one mesh file at one level of detail.
struct GpuModel {
  std::shared_ptr<const MeshAsset> asset;  // owns the SubMeshes the parts point to
  std::vector<std::unique_ptr<GpuMesh>> parts;
  SimplifyStats lod;
};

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

// Per-vertex-coloured, world-space triangles of many parts: one draw call for all of
// them. Software rasterisers pay tens of microseconds per draw call; transforming a
// few thousand vertices on the CPU is cheaper.
struct ColorVertex {
  float p[3];
  float n[3];
  float c[4];
};

struct Batch {
  QOpenGLVertexArrayObject vao;
  QOpenGLBuffer vbo{QOpenGLBuffer::VertexBuffer};
  QOpenGLBuffer ibo{QOpenGLBuffer::IndexBuffer};
  GLsizei index_count = 0;
  std::vector<ColorVertex> vertices;
  std::vector<std::uint32_t> indices;
  Eigen::AlignedBox3f bounds;

  void clear() {
    vertices.clear();
    indices.clear();
    bounds.setEmpty();
  }
  void append(const SubMesh& sub, const Eigen::Matrix4f& X_WG, const Eigen::Vector4f& rgba);
  void upload(QOpenGLExtraFunctions* gl);
};

// Shadow casters of a frame: world-space positions, with the index range and box of
// each caster part, so each receiver draws only the casters over it in one call.
struct CasterSet {
  struct Part {
    std::uint32_t first = 0, count = 0;            // index range in `indices`
    std::uint32_t min_vertex = 0, max_vertex = 0;  // the vertices those indices use
    Eigen::AlignedBox3f box;
    bool is_static = false;
  };
  std::vector<float> positions;  // xyz
  std::vector<std::uint32_t> indices;
  std::vector<Part> parts;
  std::uint32_t static_count = 0;     // indices of static parts come first
  std::uint32_t static_vertices = 0;  // and their vertices

  void clear() {
    positions.clear();
    indices.clear();
    parts.clear();
    static_count = 0;
  }
  void append(const SubMesh& sub, const Eigen::Matrix4f& X_WG, bool is_static) {
    Part part;
    part.first = static_cast<std::uint32_t>(indices.size());
    part.is_static = is_static;
    part.box.setEmpty();
    const auto base = static_cast<std::uint32_t>(positions.size() / 3);
    for (const MeshVertex& v : sub.vertices) {
      const Eigen::Vector3f p_W = (X_WG * Eigen::Vector4f(v.p[0], v.p[1], v.p[2], 1.0f)).head<3>();
      positions.insert(positions.end(), {p_W.x(), p_W.y(), p_W.z()});
      part.box.extend(p_W);
    }
    part.min_vertex = base;
    part.max_vertex =
        base + static_cast<std::uint32_t>(std::max<std::size_t>(sub.vertices.size(), 1)) - 1;
    // Planar shadows cull by winding: mirrored parts must keep counter-clockwise fronts.
    const bool mirrored = X_WG.block<3, 3>(0, 0).determinant() < 0.0f;
    for (std::size_t t = 0; t + 2 < sub.indices.size(); t += 3) {
      indices.push_back(base + sub.indices[t]);
      indices.push_back(base + sub.indices[mirrored ? t + 2 : t + 1]);
      indices.push_back(base + sub.indices[mirrored ? t + 1 : t + 2]);
    }
    part.count = static_cast<std::uint32_t>(indices.size()) - part.first;
    parts.push_back(part);
  }
};

// A horizontal top face that receives planar shadows.
struct Receiver {
  std::size_t item = 0;                                // index into Impl::objects
  Eigen::Matrix4f X_RW = Eigen::Matrix4f::Identity();  // world -> face frame R
  Eigen::Vector2f half = Eigen::Vector2f::Zero();      // half extents in R
  float z = 0.0f;                                      // face height in W
  Eigen::AlignedBox2f xy;                              // face footprint in W
  int id = 0;
};

const Eigen::Vector4f kDefaultGrey(0.70f, 0.70f, 0.72f, 1.0f);
const Eigen::Vector4f kMissingMesh(0.90f, 0.20f, 0.80f, 1.0f);
const Eigen::Vector4f kCollisionRgba(1.00f, 0.55f, 0.10f, 0.35f);
const Eigen::Vector4f kGhostRgba(0.25f, 0.60f, 1.00f, 0.35f);
const Eigen::Vector4f kWorkspaceRgba(0.30f, 0.70f, 0.45f, 0.10f);
const Eigen::Vector4f kContactRgba(0.95f, 0.10f, 0.10f, 1.0f);
// Contact markers grow with the viewing distance so they stay a few pixels wide.
constexpr double kContactRadiusPerM = 0.006;
constexpr double kFrameAxisLengthM = 0.08;
constexpr double kFrameAxisRadiusM = 0.0035;
constexpr float kGridRadiusM = 4.0f;
// Planar shadows: darkening of a fully shadowed pixel, split over two passes whose
// light directions differ by about +-0.9 degrees (a penumbra growing with height).
constexpr float kPlanarShadowDarkening = 0.42f;
constexpr float kPlanarJitter = 0.015f;
constexpr int kMaxReceivers = 63;  // 6 stencil bits of id, 2 bits for the passes
// Shadows are drawn from coarse proxies of the meshes: a software rasteriser pays per
// triangle, and a silhouette on the table needs far fewer than the lit surface.
constexpr std::size_t kSoftwareShadowTriangles = 300;
constexpr std::size_t kShadowTriangles = 2000;

Eigen::Matrix4f scaled(const Eigen::Isometry3d& X, const Eigen::Vector3d& scale) {
  Eigen::Matrix4d M = X.matrix();
  M.block<3, 3>(0, 0) = M.block<3, 3>(0, 0) * scale.asDiagonal();
  return M.cast<float>();
}

// The geometry's pose and size as a matrix applied to the unit primitive.
Eigen::Matrix4f primitive_transform(const Geometry& g) {
  switch (g.type) {
    case Geometry::Type::kBox:
      return scaled(g.X_LG, g.box_size_m);
    case Geometry::Type::kCylinder:
      return scaled(g.X_LG, Eigen::Vector3d(g.radius_m, g.radius_m, g.length_m));
    case Geometry::Type::kSphere:
      return scaled(g.X_LG, Eigen::Vector3d::Constant(g.radius_m));
    case Geometry::Type::kMesh:
      return scaled(g.X_LG, g.mesh_scale);
  }
  return Eigen::Matrix4f::Identity();
}

// The unit cone of OverlayShape::kCone: apex at the origin, rim of radius 1 at z = 1,
// smooth sides (the normal of a ring vertex points away from the axis and the rim), an
// apex vertex per segment so each facet gets its own normal there. `cap`: a disc closes
// the rim (arrow heads).
SubMesh make_unit_cone(int segments, bool cap) {
  SubMesh m;
  const float two_pi = 2.0f * std::numbers::pi_v<float>;
  const float k = std::sqrt(0.5f);
  auto vertex = [&](const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
    m.vertices.push_back(MeshVertex{{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}});
  };
  for (int i = 0; i < segments; ++i) {
    const float t0 = two_pi * static_cast<float>(i) / static_cast<float>(segments);
    const float t1 = two_pi * static_cast<float>(i + 1) / static_cast<float>(segments);
    const float tm = 0.5f * (t0 + t1);
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    vertex(Eigen::Vector3f::Zero(), k * Eigen::Vector3f(std::cos(tm), std::sin(tm), -1.0f));
    vertex(Eigen::Vector3f(std::cos(t0), std::sin(t0), 1.0f),
           k * Eigen::Vector3f(std::cos(t0), std::sin(t0), -1.0f));
    vertex(Eigen::Vector3f(std::cos(t1), std::sin(t1), 1.0f),
           k * Eigen::Vector3f(std::cos(t1), std::sin(t1), -1.0f));
    // Counter-clockwise seen from outside (from below the rim, away from the axis).
    for (std::uint32_t v : {0u, 2u, 1u}) m.indices.push_back(base + v);
  }
  if (cap) {
    const Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
    const auto centre = static_cast<std::uint32_t>(m.vertices.size());
    vertex(Eigen::Vector3f(0.0f, 0.0f, 1.0f), n);
    for (int i = 0; i <= segments; ++i) {
      const float t = two_pi * static_cast<float>(i) / static_cast<float>(segments);
      vertex(Eigen::Vector3f(std::cos(t), std::sin(t), 1.0f), n);
    }
    for (int i = 0; i < segments; ++i) {
      const auto a = centre + 1 + static_cast<std::uint32_t>(i);
      for (std::uint32_t v : {centre, a, a + 1}) m.indices.push_back(v);
    }
  }
  return m;
}

Eigen::Matrix3f normal_matrix(const Eigen::Matrix4f& M) {
  const Eigen::Matrix3f A = M.block<3, 3>(0, 0);
  const float det = A.determinant();
  if (std::abs(det) < 1e-18f) return Eigen::Matrix3f::Identity();
  return A.inverse().transpose();
}

Eigen::Matrix4f ortho(float l, float r, float b, float t, float n, float f) {
  Eigen::Matrix4f P = Eigen::Matrix4f::Identity();
  P(0, 0) = 2.0f / (r - l);
  P(1, 1) = 2.0f / (t - b);
  P(2, 2) = -2.0f / (f - n);
  P(0, 3) = -(r + l) / (r - l);
  P(1, 3) = -(t + b) / (t - b);
  P(2, 3) = -(f + n) / (f - n);
  return P;
}

Eigen::Matrix4f look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                        const Eigen::Vector3f& up_hint) {
  const Eigen::Vector3f f = (target - eye).normalized();
  Eigen::Vector3f s = f.cross(up_hint);
  if (s.squaredNorm() < 1e-8f) s = f.cross(Eigen::Vector3f::UnitY());
  s.normalize();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f V = Eigen::Matrix4f::Identity();
  V.block<1, 3>(0, 0) = s.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V.block<3, 1>(0, 3) = -V.block<3, 3>(0, 0) * eye;
  return V;
}

// World-frame box of the local box `local` under M.
Eigen::AlignedBox3f transformed_box(const Eigen::Matrix4f& M, const Eigen::AlignedBox3f& local) {
  Eigen::AlignedBox3f box;
  box.setEmpty();
  if (local.isEmpty()) return box;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3f corner = local.corner(static_cast<Eigen::AlignedBox3f::CornerType>(c));
    box.extend((M * corner.homogeneous()).head<3>());
  }
  return box;
}

// The upward face of a box drawn with M (unit box -> world), if one of its faces is
// horizontal (within 5 degrees) and large enough to show a shadow.
std::optional<Receiver> top_face(const Eigen::Matrix4f& M) {
  const float cos_tilt = std::cos(5.0f * std::numbers::pi_v<float> / 180.0f);
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3f axis = M.block<3, 1>(0, a);
    const float len = axis.norm();
    if (len <= 0.0f || std::abs(axis.z()) < cos_tilt * len) continue;
    const Eigen::Vector3f du = M.block<3, 1>(0, (a + 1) % 3), dv = M.block<3, 1>(0, (a + 2) % 3);
    Receiver r;
    r.half = Eigen::Vector2f(0.5f * du.norm(), 0.5f * dv.norm());
    if (4.0f * r.half.x() * r.half.y() < 0.01f) return std::nullopt;  // a cube: too small
    const Eigen::Vector3f c_W = M.block<3, 1>(0, 3) + (axis.z() > 0.0f ? 0.5f : -0.5f) * axis;
    Eigen::Matrix4f X_WR = Eigen::Matrix4f::Identity();
    X_WR.block<3, 1>(0, 0) = du.normalized();
    X_WR.block<3, 1>(0, 1) = dv.normalized();
    X_WR.block<3, 1>(0, 2) = du.normalized().cross(dv.normalized());
    X_WR.block<3, 1>(0, 3) = c_W;
    r.X_RW = X_WR.inverse();
    r.z = c_W.z();
    for (float su : {-0.5f, 0.5f}) {
      for (float sv : {-0.5f, 0.5f}) r.xy.extend((c_W + su * du + sv * dv).head<2>());
    }
    return r;
  }
  return std::nullopt;
}

// True if a receiver face between `box` (entirely above it) and `r` catches the whole
// shadow of `box`.
bool shadowed_by_higher_face(const Eigen::AlignedBox3f& box, const Receiver& r,
                             const std::vector<Receiver>& receivers,
                             const Eigen::Vector3f& light_W) {
  for (const Receiver& h : receivers) {
    if (h.z <= r.z + 1e-3f || box.min().z() < h.z - 1e-3f) continue;
    bool inside = true;
    for (int corner = 0; corner < 8 && inside; ++corner) {
      const Eigen::Vector3f p = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(corner));
      const Eigen::Vector3f q_W = p - light_W * ((p.z() - h.z) / light_W.z());
      const Eigen::Vector4f q_R = h.X_RW * q_W.homogeneous();
      inside = std::abs(q_R.x()) <= h.half.x() && std::abs(q_R.y()) <= h.half.y();
    }
    if (inside) return true;
  }
  return false;
}

Eigen::Matrix4f pose_matrix(const std::vector<Eigen::Isometry3d>& poses, int i) {
  if (i < 0 || static_cast<std::size_t>(i) >= poses.size()) return Eigen::Matrix4f::Identity();
  return poses[static_cast<std::size_t>(i)].matrix().cast<float>();
}

void Batch::append(const SubMesh& sub, const Eigen::Matrix4f& X_WG, const Eigen::Vector4f& rgba) {
  const Eigen::Matrix3f N = normal_matrix(X_WG);
  // Mirrored parts keep counter-clockwise fronts (gl_FrontFacing) by reversing triangles.
  const bool mirrored = X_WG.block<3, 3>(0, 0).determinant() < 0.0f;
  const auto base = static_cast<std::uint32_t>(vertices.size());
  for (const MeshVertex& v : sub.vertices) {
    const Eigen::Vector3f p_W = (X_WG * Eigen::Vector4f(v.p[0], v.p[1], v.p[2], 1.0f)).head<3>();
    const Eigen::Vector3f n_W = N * Eigen::Vector3f(v.n[0], v.n[1], v.n[2]);
    vertices.push_back(ColorVertex{{p_W.x(), p_W.y(), p_W.z()},
                                   {n_W.x(), n_W.y(), n_W.z()},
                                   {rgba.x(), rgba.y(), rgba.z(), rgba.w()}});
    bounds.extend(p_W);
  }
  for (std::size_t t = 0; t + 2 < sub.indices.size(); t += 3) {
    indices.push_back(base + sub.indices[t]);
    indices.push_back(base + sub.indices[mirrored ? t + 2 : t + 1]);
    indices.push_back(base + sub.indices[mirrored ? t + 1 : t + 2]);
  }
}

void Batch::upload(QOpenGLExtraFunctions* gl) {
  if (!vao.isCreated()) {
    vao.create();
    vao.bind();
    vbo.create();
    vbo.setUsagePattern(QOpenGLBuffer::StreamDraw);
    vbo.bind();
    ibo.create();
    ibo.setUsagePattern(QOpenGLBuffer::StreamDraw);
    ibo.bind();
    gl->glEnableVertexAttribArray(0);
    gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ColorVertex), nullptr);
    gl->glEnableVertexAttribArray(1);
    gl->glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(ColorVertex),
                              reinterpret_cast<const void*>(offsetof(ColorVertex, n)));
    gl->glEnableVertexAttribArray(2);
    gl->glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(ColorVertex),
                              reinterpret_cast<const void*>(offsetof(ColorVertex, c)));
  } else {
    vao.bind();
    vbo.bind();
  }
  vbo.allocate(vertices.data(), static_cast<int>(vertices.size() * sizeof(ColorVertex)));
  ibo.bind();
  ibo.allocate(indices.data(), static_cast<int>(indices.size() * sizeof(std::uint32_t)));
  vao.release();
  vbo.release();
  index_count = static_cast<GLsizei>(indices.size());
}

// Uniform locations of one program, looked up once (-1 where a variant lacks one).
struct Locations {
  int model = -1, normal_matrix = -1, view_proj = -1, light_view_proj = -1, color = -1, key = -1,
      fill = -1, half = -1, lit = -1, grid_centre = -1, shadow_map = -1, shadow_strength = -1,
      shadow_texel = -1, centre = -1, radius = -1, line_rgb = -1, keep = -1, light = -1,
      plane_z = -1, X_RW = -1, half_extents = -1, alpha = -1;

  void look_up(QOpenGLShaderProgram& p) {
    model = p.uniformLocation("u_model");
    normal_matrix = p.uniformLocation("u_normal_matrix");
    view_proj = p.uniformLocation("u_view_proj");
    light_view_proj = p.uniformLocation("u_light_view_proj");
    color = p.uniformLocation("u_color");
    key = p.uniformLocation("u_key_W");
    fill = p.uniformLocation("u_fill_W");
    half = p.uniformLocation("u_half_W");
    lit = p.uniformLocation("u_lit");
    grid_centre = p.uniformLocation("u_grid_centre_W");
    shadow_map = p.uniformLocation("u_shadow_map");
    shadow_strength = p.uniformLocation("u_shadow_strength");
    shadow_texel = p.uniformLocation("u_shadow_texel");
    centre = p.uniformLocation("u_centre_W");
    radius = p.uniformLocation("u_radius");
    line_rgb = p.uniformLocation("u_line_rgb");
    keep = p.uniformLocation("u_keep");
    light = p.uniformLocation("u_light_W");
    plane_z = p.uniformLocation("u_plane_z");
    X_RW = p.uniformLocation("u_X_RW");
    half_extents = p.uniformLocation("u_half");
    alpha = p.uniformLocation("u_alpha");
  }
};

struct Program {
  std::unique_ptr<QOpenGLShaderProgram> program;
  Locations loc;
};

bool build_program(Program* out, const std::string& defines, const std::string& vertex,
                   const std::string& fragment, const char* name, std::string* error) {
  out->program = std::make_unique<QOpenGLShaderProgram>();
  QOpenGLShaderProgram& p = *out->program;
  const std::string head = std::string(shaders::kVersion) + defines;
  if (!p.addShaderFromSourceCode(QOpenGLShader::Vertex, (head + vertex).c_str()) ||
      !p.addShaderFromSourceCode(QOpenGLShader::Fragment, (head + fragment).c_str())) {
    *error = std::string(name) + " shader: " + p.log().toStdString();
    return false;
  }
  p.bindAttributeLocation("a_position", 0);
  p.bindAttributeLocation("a_normal", 1);
  p.bindAttributeLocation("a_color", 2);
  if (!p.link()) {
    *error = std::string(name) + " shader link: " + p.log().toStdString();
    return false;
  }
  out->loc.look_up(p);
  return true;
}

}  // namespace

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

  void release() {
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

  std::unique_ptr<GpuMesh> upload(const SubMesh& sub) {
    auto m = std::make_unique<GpuMesh>();
    m->vao.create();
    m->vao.bind();
    m->vbo.create();
    m->vbo.bind();
    m->vbo.allocate(sub.vertices.data(),
                    static_cast<int>(sub.vertices.size() * sizeof(MeshVertex)));
    m->ibo.create();
    m->ibo.bind();  // the element buffer binding is part of the VAO
    m->ibo.allocate(sub.indices.data(),
                    static_cast<int>(sub.indices.size() * sizeof(std::uint32_t)));
    gl->glEnableVertexAttribArray(0);
    gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), nullptr);
    gl->glEnableVertexAttribArray(1);
    gl->glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                              reinterpret_cast<const void*>(offsetof(MeshVertex, n)));
    m->vao.release();
    m->vbo.release();
    m->index_count = static_cast<GLsizei>(sub.indices.size());
    m->vertex_count = static_cast<GLuint>(sub.vertices.size());
    m->rgba = sub.rgba;
    m->has_color = sub.has_color;
    m->cpu = &sub;
    m->bounds.setEmpty();
    for (const MeshVertex& v : sub.vertices)
      m->bounds.extend(Eigen::Vector3f(v.p[0], v.p[1], v.p[2]));
    return m;
  }

  [[nodiscard]] std::size_t budget() const {
    return options.full_detail ? 0 : options.max_triangles_per_mesh;
  }

  [[nodiscard]] ShadowMode shadow_mode() const {
    if (options.shadows != ShadowMode::kAuto) return options.shadows;
    return software ? ShadowMode::kPlanar : ShadowMode::kShadowMap;
  }

  [[nodiscard]] bool is_primitive(const GpuMesh* m) const {
    return m == box.get() || m == cylinder.get() || m == sphere.get();
  }

  [[nodiscard]] std::size_t shadow_budget() const {
    const std::size_t proxy = software ? kSoftwareShadowTriangles : kShadowTriangles;
    return budget() == 0 ? proxy : std::min(proxy, budget());
  }

  // The GPU model of a mesh file within `max_triangles` (0 = full), or an error message.
  GpuModel* gpu_model(const std::string& path, std::size_t max_triangles, std::string* error) {
    const std::string key = path + "|" + std::to_string(max_triangles);
    auto it = gpu_models.find(key);
    if (it != gpu_models.end()) return it->second.get();
    SimplifyStats lod;
    auto mesh = cache->get_lod(path, max_triangles, &lod);
    if (!mesh) {
      *error = mesh.error().str();
      return nullptr;
    }
    auto model = std::make_unique<GpuModel>();
    model->lod = lod;
    model->asset = mesh.value();
    for (const SubMesh& sub : model->asset->submeshes) model->parts.push_back(upload(sub));
    return gpu_models.emplace(key, std::move(model)).first->second.get();
  }

  // Reads and simplifies mesh files on worker threads (the cache is thread-safe), so
  // that add_geometry() below finds them ready: startup time is mostly mesh parsing.
  void preload(const std::vector<std::string>& paths) {
    std::vector<std::string> todo(paths);
    std::sort(todo.begin(), todo.end());
    todo.erase(std::unique(todo.begin(), todo.end()), todo.end());
    if (todo.size() < 2) return;
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t i = next++; i < todo.size(); i = next++) {
        (void)cache->get_lod(todo[i], budget());
        (void)cache->get_lod(todo[i], shadow_budget());
      }
    };
    const std::size_t n =
        std::min<std::size_t>(todo.size(), std::max(1u, std::thread::hardware_concurrency()));
    std::vector<std::thread> workers;
    for (std::size_t t = 1; t < n; ++t) workers.emplace_back(work);
    work();
    for (std::thread& w : workers) w.join();
  }

  // Draw items of one URDF/scene geometry. `rgba_override` wins when set (URDF
  // material colour, collision colour); else the mesh file's colour; else `fallback`.
  // With `casters`, also the items its shadow is drawn from.
  void add_geometry(const Geometry& g, int frame, const Eigen::Vector4f* rgba_override,
                    const Eigen::Vector4f& fallback, std::vector<DrawItem>* out,
                    std::vector<DrawItem>* shadow_out, std::map<std::string, SimplifyStats>* meshes,
                    std::vector<std::string>* warnings) {
    const Eigen::Matrix4f X_FG = primitive_transform(g);
    const std::size_t first = out->size();
    auto push = [&](std::vector<DrawItem>* list, GpuMesh* mesh, const Eigen::Matrix4f& X,
                    const Eigen::Vector4f& rgba) {
      DrawItem item;
      item.mesh = mesh;
      item.frame = frame;
      item.X_FG = X;
      item.rgba = rgba;
      item.source = list == out ? out->size() : first;
      list->push_back(item);
    };
    auto push_both = [&](GpuMesh* mesh, const Eigen::Matrix4f& X, const Eigen::Vector4f& rgba) {
      push(out, mesh, X, rgba);
      GpuMesh* coarse = mesh == cylinder.get() ? cylinder_coarse.get()
                        : mesh == sphere.get() ? sphere_coarse.get()
                                               : mesh;
      if (shadow_out != nullptr) push(shadow_out, coarse, X, rgba);
    };
    const Eigen::Vector4f base = rgba_override != nullptr ? *rgba_override : fallback;
    switch (g.type) {
      case Geometry::Type::kBox:
        push_both(box.get(), X_FG, base);
        return;
      case Geometry::Type::kCylinder:
        push_both(cylinder.get(), X_FG, base);
        return;
      case Geometry::Type::kSphere:
        push_both(sphere.get(), X_FG, base);
        return;
      case Geometry::Type::kMesh:
        break;
    }
    const std::string path = g.mesh_path.empty() ? g.mesh_uri : g.mesh_path;
    std::string error;
    GpuModel* model = gpu_model(path, budget(), &error);
    if (model == nullptr) {
      warnings->push_back(error);
      push_both(box.get(), scaled(g.X_LG, Eigen::Vector3d::Constant(0.05)), kMissingMesh);
      return;
    }
    (*meshes)[path] = model->lod;
    for (const auto& part : model->parts) {
      const Eigen::Vector4f rgba =
          rgba_override != nullptr ? *rgba_override : (part->has_color ? part->rgba : fallback);
      push(out, part.get(), X_FG, rgba);
    }
    if (shadow_out == nullptr) return;
    GpuModel* proxy = gpu_model(path, shadow_budget(), &error);
    if (proxy == nullptr) proxy = model;
    for (const auto& part : proxy->parts) push(shadow_out, part.get(), X_FG, base);
  }

  // World-frame box of a draw item's geometry under X_WG.
  [[nodiscard]] Eigen::AlignedBox3f world_box(const GpuMesh* mesh,
                                              const Eigen::Matrix4f& X_WG) const {
    if (mesh == box.get()) {
      return transformed_box(X_WG, Eigen::AlignedBox3f(Eigen::Vector3f::Constant(-0.5f),
                                                       Eigen::Vector3f::Constant(0.5f)));
    }
    if (mesh == cylinder.get() || mesh == sphere.get()) {
      return transformed_box(X_WG, Eigen::AlignedBox3f(Eigen::Vector3f::Constant(-1.0f),
                                                       Eigen::Vector3f::Constant(1.0f)));
    }
    return transformed_box(X_WG, mesh->bounds);
  }

  void ensure_shadow_map() {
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

  // Stencil bits of the framebuffer drawn into (0 if it has none).
  int stencil_bits(unsigned int fbo) {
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

  void draw(GpuMesh* mesh) {
    mesh->vao.bind();
    // The index range given, so the driver need not scan the indices for it.
    gl->glDrawRangeElements(GL_TRIANGLES, 0, mesh->vertex_count - 1, mesh->index_count,
                            GL_UNSIGNED_INT, nullptr);
    ++stats.draw_calls;
    stats.triangles_drawn += static_cast<std::size_t>(mesh->index_count) / 3;
  }

  void draw_lit(const Locations& L, GpuMesh* mesh, const Eigen::Matrix4f& X_WG,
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

  void draw_model_only(const Locations& L, GpuMesh* mesh, const Eigen::Matrix4f& X_WG) {
    gl->glUniformMatrix4fv(L.model, 1, GL_FALSE, X_WG.data());
    draw(mesh);
  }
};

Renderer::Renderer(RenderOptions options) : Renderer(std::move(options), MeshCache::shared()) {}

Renderer::Renderer(RenderOptions options, std::shared_ptr<MeshCache> cache)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->cache = cache ? std::move(cache) : MeshCache::shared();
  impl_->scene_bounds.setEmpty();
}

Renderer::~Renderer() = default;

bool Renderer::initialize(std::string* error) {
  std::string local;
  std::string& err = error != nullptr ? *error : local;
  Impl& d = *impl_;
  QOpenGLContext* ctx = QOpenGLContext::currentContext();
  if (ctx == nullptr) {
    err = "Renderer::initialize: no current OpenGL context";
    return false;
  }
  const QSurfaceFormat f = ctx->format();
  if (ctx->isOpenGLES() || f.majorVersion() < 3 ||
      (f.majorVersion() == 3 && f.minorVersion() < 3)) {
    err = "Renderer needs OpenGL 3.3 core, the context has " + std::to_string(f.majorVersion()) +
          "." + std::to_string(f.minorVersion()) + (ctx->isOpenGLES() ? " ES" : "");
    return false;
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
  if (!build_program(&d.lit, "", shaders::kLitVertex, lit_fs, "lit", &err) ||
      !build_program(&d.lit_sm, sm, shaders::kLitVertex, lit_sm_fs, "lit (shadow map)", &err) ||
      !build_program(&d.lit_grid, with_grid, shaders::kLitVertex, lit_fs, "lit (grid)", &err) ||
      !build_program(&d.lit_sm_grid, sm + with_grid, shaders::kLitVertex, lit_sm_fs,
                     "lit (shadow map, grid)", &err) ||
      !build_program(&d.depth, "", shaders::kDepthVertex, shaders::kDepthFragment, "depth", &err) ||
      !build_program(&d.grid, "", shaders::kGridVertex, grid_fs, "grid", &err) ||
      !build_program(&d.grid_sm, sm, shaders::kGridVertex, grid_sm_fs, "grid (shadow map)", &err) ||
      !build_program(&d.planar, "", shaders::kPlanarVertex, shaders::kPlanarFragment,
                     "planar shadow", &err)) {
    d.release();
    return false;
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
  return true;
}

std::vector<std::string> Renderer::set_robot(const RobotModel& model, int tcp_link) {
  Impl& d = *impl_;
  std::vector<std::string> warnings;
  d.visuals.clear();
  d.collisions.clear();
  d.collision_geometry.clear();
  d.collisions_loaded = false;
  d.visual_casters.clear();
  d.robot_meshes.clear();
  d.collision_meshes.clear();
  d.n_links = model.links.size();
  d.ghost_link.assign(model.links.size(), false);
  d.reach_m = 0.0;
  d.shoulder_link = 0;
  if (!d.ready) {
    warnings.push_back("Renderer::set_robot before initialize()");
    return warnings;
  }
  std::vector<std::string> mesh_paths;
  for (const Link& link : model.links) {
    for (const Geometry& g : link.visuals) {
      if (g.type == Geometry::Type::kMesh) mesh_paths.push_back(g.mesh_path);
    }
  }
  d.preload(mesh_paths);
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const Link& link = model.links[l];
    for (const Geometry& g : link.visuals) {
      const Eigen::Vector4f rgba = g.material.rgba.cast<float>();
      d.add_geometry(g, static_cast<int>(l), g.material.has_color ? &rgba : nullptr, kDefaultGrey,
                     &d.visuals, &d.visual_casters, &d.robot_meshes, &warnings);
    }
    for (const Geometry& g : link.collisions) {
      d.collision_geometry.emplace_back(static_cast<int>(l), g);
    }
  }
  auto parent_of = [&](int l) {
    const int j = model.links[static_cast<std::size_t>(l)].parent_joint;
    return j < 0 ? -1 : model.joints[static_cast<std::size_t>(j)].parent_link;
  };
  // Default TCP: the deepest link on every root-to-leaf path.
  if (tcp_link < 0 || static_cast<std::size_t>(tcp_link) >= model.links.size()) {
    std::vector<int> common;
    bool first = true;
    for (std::size_t l = 0; l < model.links.size(); ++l) {
      bool leaf = true;
      for (const Joint& j : model.joints) leaf = leaf && j.parent_link != static_cast<int>(l);
      if (!leaf) continue;
      std::vector<int> path;
      for (int k = static_cast<int>(l); k >= 0; k = parent_of(k)) path.push_back(k);
      std::reverse(path.begin(), path.end());  // root first
      if (first) {
        common = path;
        first = false;
      } else {
        std::size_t n = 0;
        while (n < common.size() && n < path.size() && common[n] == path[n]) ++n;
        common.resize(n);
      }
    }
    tcp_link = common.empty() ? 0 : common.back();
  }
  // Ghost: the rigid body of the TCP up to the last movable joint, and all below it.
  int ghost_root = tcp_link;
  while (ghost_root > 0) {
    const int j = model.links[static_cast<std::size_t>(ghost_root)].parent_joint;
    if (j < 0 || is_movable(model.joints[static_cast<std::size_t>(j)].type)) break;
    ghost_root = parent_of(ghost_root);
  }
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const int p = parent_of(static_cast<int>(l));
    d.ghost_link[l] =
        static_cast<int>(l) == ghost_root || (p >= 0 && d.ghost_link[static_cast<std::size_t>(p)]);
  }
  // Workspace: from the first movable joint, the longest chain of joint offsets.
  std::vector<double> chain(model.links.size(), 0.0);
  std::vector<bool> past_shoulder(model.links.size(), false);
  bool found_shoulder = false;
  for (std::size_t l = 1; l < model.links.size(); ++l) {
    const Joint& j = model.joints[static_cast<std::size_t>(model.links[l].parent_joint)];
    const auto p = static_cast<std::size_t>(j.parent_link);
    if (past_shoulder[p]) {
      chain[l] = chain[p] + j.X_PJ.translation().norm();
      past_shoulder[l] = true;
    } else if (is_movable(j.type) && !found_shoulder) {
      found_shoulder = true;
      d.shoulder_link = static_cast<int>(l);
      past_shoulder[l] = true;
    }
    d.reach_m = std::max(d.reach_m, chain[l]);
  }
  return warnings;
}

std::vector<std::string> Renderer::set_scene(const Scene& scene) {
  Impl& d = *impl_;
  std::vector<std::string> warnings;
  d.objects.clear();
  d.object_casters.clear();
  d.object_static.clear();
  for (const SceneObject& o : scene.objects) d.object_static.push_back(o.is_static());
  d.scene_meshes.clear();
  d.static_valid = false;
  d.static_batch_valid = false;
  d.has_floor = false;
  d.ground_z = 0.0;
  d.scene_bounds.setEmpty();
  if (!d.ready) {
    warnings.push_back("Renderer::set_scene before initialize()");
    return warnings;
  }
  std::vector<std::string> mesh_paths;
  for (const SceneObject& o : scene.objects) {
    for (const Geometry& g : o.parts) {
      if (g.type == Geometry::Type::kMesh) mesh_paths.push_back(g.mesh_path);
    }
  }
  d.preload(mesh_paths);
  std::optional<double> floor_top, lowest;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const Eigen::Vector4f object_rgba = o.rgba.cast<float>();
    const Eigen::Matrix4f X_WO = o.X_WO.matrix().cast<float>();
    for (const Geometry& g : o.parts) {
      const Eigen::Vector4f rgba = g.material.rgba.cast<float>();
      const std::size_t first = d.objects.size(), first_caster = d.object_casters.size();
      d.add_geometry(g, static_cast<int>(i), g.material.has_color ? &rgba : nullptr, object_rgba,
                     &d.objects, &d.object_casters, &d.scene_meshes, &warnings);
      for (std::size_t k = first_caster; k < d.object_casters.size(); ++k) {
        d.object_casters[k].is_static = o.is_static();
      }
      Eigen::AlignedBox3d box;
      box.setEmpty();
      for (std::size_t k = first; k < d.objects.size(); ++k) {
        DrawItem& item = d.objects[k];
        item.is_static = o.is_static();
        box.extend(d.world_box(item.mesh, X_WO * item.X_FG).cast<double>());
      }
      if (box.isEmpty()) continue;
      const Eigen::Vector3d size = box.sizes();
      // A large thin static slab is the floor: the grid lies on it, it casts nothing.
      const bool floor = o.is_static() && g.type == Geometry::Type::kBox &&
                         size.x() * size.y() >= 2.0 && size.z() < 0.5;
      if (floor) {
        for (std::size_t k = first; k < d.objects.size(); ++k) d.objects[k].floor = true;
        for (std::size_t k = first_caster; k < d.object_casters.size(); ++k) {
          d.object_casters[k].floor = true;
        }
        floor_top = floor_top ? std::min(*floor_top, box.max().z()) : box.max().z();
      } else {
        d.scene_bounds.extend(box);
      }
      lowest = lowest ? std::min(*lowest, box.min().z()) : box.min().z();
    }
  }
  if (floor_top) {
    d.has_floor = true;
    d.ground_z = *floor_top;
  } else if (lowest) {
    d.ground_z = std::min(0.0, *lowest);
  }
  return warnings;
}

void Renderer::render(const FrameState& frame, const Camera& camera, const VisualAids& aids,
                      int width_px, int height_px, unsigned int fbo) {
  Impl& d = *impl_;
  d.stats.triangles_drawn = 0;
  d.stats.draw_calls = 0;
  if (!d.ready || width_px <= 0 || height_px <= 0) return;
  QOpenGLExtraFunctions& gl = *d.gl;

  ShadowMode mode = d.shadow_mode();
  if (mode == ShadowMode::kPlanar && d.stencil_bits(fbo) < 8) mode = ShadowMode::kOff;
  d.stats.shadows = mode;
  const bool shadow_map = mode == ShadowMode::kShadowMap;
  const bool planar = mode == ShadowMode::kPlanar;

  auto X_W = [&](const DrawItem& item, bool robot) {
    return Eigen::Matrix4f(pose_matrix(robot ? frame.X_WL : frame.X_WO, item.frame) * item.X_FG);
  };
  const Eigen::Vector3d p_WS =
      pose_matrix(frame.X_WL, d.shoulder_link).block<3, 1>(0, 3).cast<double>();
  const Eigen::Vector3d p_WB =
      frame.X_WL.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(frame.X_WL[0].translation());
  const Eigen::Vector3f grid_centre_W(static_cast<float>(p_WB.x()), static_cast<float>(p_WB.y()),
                                      static_cast<float>(d.ground_z));

  // Key light from above, slightly front-left, so shadows fall behind the objects.
  const Eigen::Vector3f key_W = Eigen::Vector3f(0.30f, 0.40f, 1.0f).normalized();
  const Eigen::Vector3f fill_W = Eigen::Vector3f(-0.55f, -0.65f, 0.35f).normalized();

  // Sort the scene's parts: translucent ones are blended last; boxes with a horizontal
  // top face (receivers of planar shadows) and the floor are drawn one by one; the
  // rest goes into the static batch (built once) or this frame's dynamic batch.
  struct Single {
    std::size_t item;
    Eigen::Matrix4f X_WG;
    int stencil = 0;
  };
  std::vector<Single> singles;
  std::vector<Receiver> receivers;
  // Static objects do not move in a simulation; should a caller pose them elsewhere
  // anyway, their batch and cached shadow depth are rebuilt.
  bool static_moved = !d.static_batch_valid || frame.X_WO.size() != d.static_batch_poses.size();
  for (std::size_t i = 0; i < d.object_static.size() && !static_moved; ++i) {
    static_moved = d.object_static[i] && i < frame.X_WO.size() &&
                   !frame.X_WO[i].matrix().isApprox(d.static_batch_poses[i].matrix(), 1e-9);
  }
  if (static_moved) {
    d.static_batch->clear();
    d.static_batch_poses = frame.X_WO;
  }
  d.dynamic_batch->clear();
  for (const DrawItem& item : d.visuals) {
    if (item.mesh->cpu != nullptr)
      d.dynamic_batch->append(*item.mesh->cpu, X_W(item, true), item.rgba);
  }
  for (std::size_t k = 0; k < d.objects.size(); ++k) {
    const DrawItem& item = d.objects[k];
    if (item.rgba.w() < 0.99f || item.mesh->cpu == nullptr) continue;
    const Eigen::Matrix4f X_WG = X_W(item, false);
    std::optional<Receiver> face;
    if (item.mesh == d.box.get()) face = top_face(X_WG);
    if (face || item.floor) {
      Single single{k, X_WG, 0};
      if (face && static_cast<int>(receivers.size()) < kMaxReceivers - 1) {
        face->item = k;
        face->id = static_cast<int>(receivers.size()) + 1;
        single.stencil = face->id << 2;
        receivers.push_back(*face);
      }
      singles.push_back(single);
    } else if (item.is_static) {
      if (static_moved) d.static_batch->append(*item.mesh->cpu, X_WG, item.rgba);
    } else {
      d.dynamic_batch->append(*item.mesh->cpu, X_WG, item.rgba);
    }
  }
  if (planar && !d.has_floor) {
    Receiver r;  // the grid plane
    r.item = d.objects.size();
    r.half = Eigen::Vector2f::Constant(kGridRadiusM);
    r.z = grid_centre_W.z();
    r.X_RW.block<3, 1>(0, 3) = -grid_centre_W;
    r.xy.extend(grid_centre_W.head<2>() - r.half);
    r.xy.extend(grid_centre_W.head<2>() + r.half);
    r.id = static_cast<int>(receivers.size()) + 1;
    receivers.push_back(r);
  }
  d.dynamic_batch->upload(d.gl);
  if (static_moved) {
    d.static_batch->upload(d.gl);
    d.static_batch_valid = true;
  }

  // Shadow casters: coarse proxies of everything opaque except floors, static first.
  if (shadow_map || planar) {
    d.casters.clear();
    for (const DrawItem& item : d.object_casters) {
      if (item.is_static && !item.floor && item.rgba.w() >= 0.5f && item.mesh->cpu != nullptr) {
        d.casters.append(*item.mesh->cpu, X_W(item, false), true);
      }
    }
    d.casters.static_count = static_cast<std::uint32_t>(d.casters.indices.size());
    d.casters.static_vertices = static_cast<std::uint32_t>(d.casters.positions.size() / 3);
    for (const DrawItem& item : d.object_casters) {
      if (!item.is_static && !item.floor && item.rgba.w() >= 0.5f && item.mesh->cpu != nullptr) {
        d.casters.append(*item.mesh->cpu, X_W(item, false), false);
      }
    }
    for (const DrawItem& item : d.visual_casters) {
      if (item.mesh->cpu != nullptr) d.casters.append(*item.mesh->cpu, X_W(item, true), false);
    }
    gl.glBindVertexArray(d.caster_vao);
    gl.glBindBuffer(GL_ARRAY_BUFFER, d.caster_vbo);
    gl.glBufferData(GL_ARRAY_BUFFER,
                    static_cast<GLsizeiptr>(d.casters.positions.size() * sizeof(float)),
                    d.casters.positions.data(), GL_STREAM_DRAW);
    gl.glBindBuffer(GL_ARRAY_BUFFER, 0);
  }
  // [min_vertex, max_vertex]: a software vertex stage may shade every vertex in it.
  auto draw_caster_range = [&](std::uint32_t first, std::uint32_t count, std::uint32_t min_vertex,
                               std::uint32_t max_vertex) {
    if (count == 0) return;
    gl.glDrawRangeElements(
        GL_TRIANGLES, min_vertex, max_vertex, static_cast<GLsizei>(count), GL_UNSIGNED_INT,
        reinterpret_cast<const void*>(static_cast<std::uintptr_t>(first) * sizeof(std::uint32_t)));
    ++d.stats.draw_calls;
    d.stats.triangles_drawn += count / 3;
  };

  gl.glDisable(GL_BLEND);
  gl.glDisable(GL_STENCIL_TEST);
  gl.glDisable(GL_CULL_FACE);
  gl.glEnable(GL_DEPTH_TEST);
  gl.glDepthFunc(GL_LEQUAL);
  gl.glDepthMask(GL_TRUE);
  gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);

  // Shadow map: an orthographic frustum around everything that can cast a shadow (the
  // objects and the sphere the robot can reach) down to the ground. It only changes with
  // the scene, the robot or its base, so the static objects' depth stays cached.
  Eigen::Matrix4f light_view_proj = Eigen::Matrix4f::Identity();
  float spread_uv = 0.0f;
  if (shadow_map) {
    Eigen::AlignedBox3d bounds = d.scene_bounds;
    if (d.n_links > 0) {
      const double r = d.reach_m + 0.15;
      bounds.extend(p_WS + Eigen::Vector3d::Constant(r));
      bounds.extend(p_WS - Eigen::Vector3d::Constant(r));
      bounds.extend(p_WB);
    }
    if (bounds.isEmpty()) bounds.extend(Eigen::Vector3d::Zero());
    bounds.extend(Eigen::Vector3d(bounds.center().x(), bounds.center().y(), d.ground_z));
    const Eigen::Vector3f centre = bounds.center().cast<float>();
    const float radius = std::max(0.5f, 0.5f * static_cast<float>(bounds.diagonal().norm()));
    light_view_proj = ortho(-radius, radius, -radius, radius, 0.01f, 4.0f * radius) *
                      look_at(centre + 2.0f * radius * key_W, centre, Eigen::Vector3f::UnitX());
    // PCF spread: about 4 mm on the ground, at least 1.5 texels.
    const float texel_uv =
        1.0f / static_cast<float>(std::clamp(d.options.shadow_map_size, 256, 8192));
    spread_uv = std::max(1.5f * texel_uv, 0.004f / (2.0f * radius));

    d.ensure_shadow_map();
    gl.glViewport(0, 0, d.shadow_size, d.shadow_size);
    gl.glEnable(GL_POLYGON_OFFSET_FILL);  // slope-scaled bias against acne
    gl.glPolygonOffset(2.0f, 4.0f);
    d.depth.program->bind();
    const Locations& D = d.depth.loc;
    const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();
    gl.glUniformMatrix4fv(D.light_view_proj, 1, GL_FALSE, light_view_proj.data());
    gl.glUniformMatrix4fv(D.model, 1, GL_FALSE, identity.data());
    gl.glBindVertexArray(d.caster_vao);
    gl.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, d.caster_ibo);
    gl.glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                    static_cast<GLsizeiptr>(d.casters.indices.size() * sizeof(std::uint32_t)),
                    d.casters.indices.data(), GL_STREAM_DRAW);
    if (!d.static_valid || static_moved || light_view_proj != d.static_light_view_proj) {
      gl.glBindFramebuffer(GL_FRAMEBUFFER, d.static_fbo);
      gl.glClear(GL_DEPTH_BUFFER_BIT);
      draw_caster_range(0, d.casters.static_count, 0, d.casters.static_vertices - 1);
      d.static_valid = true;
      d.static_light_view_proj = light_view_proj;
    }
    gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, d.static_fbo);
    gl.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, d.shadow_fbo);
    gl.glBlitFramebuffer(0, 0, d.shadow_size, d.shadow_size, 0, 0, d.shadow_size, d.shadow_size,
                         GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, d.shadow_fbo);
    draw_caster_range(d.casters.static_count,
                      static_cast<std::uint32_t>(d.casters.indices.size()) - d.casters.static_count,
                      d.casters.static_vertices,
                      static_cast<std::uint32_t>(d.casters.positions.size() / 3) - 1);
    gl.glDisable(GL_POLYGON_OFFSET_FILL);
  }

  gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  gl.glViewport(0, 0, width_px, height_px);
  const Eigen::Vector4f& bg = d.options.background_rgba;
  gl.glClearColor(bg.x(), bg.y(), bg.z(), 1.0f);
  gl.glStencilMask(0xFF);
  gl.glClearStencil(0);
  gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | (planar ? GL_STENCIL_BUFFER_BIT : 0));

  const Eigen::Matrix4f view = camera.view();
  const Eigen::Matrix4f view_proj =
      camera.projection(static_cast<double>(width_px) / height_px) * view;
  const Eigen::Vector3f eye_W = camera.eye_W().cast<float>();
  const Eigen::Vector3f to_viewer_W = (eye_W - camera.focus_W.cast<float>()).normalized();
  const Eigen::Vector3f half_W = (key_W + to_viewer_W).normalized();
  const Eigen::Vector4f white = Eigen::Vector4f::Ones();
  const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();

  // Binds a lit program and sets what is the same for every draw of the frame.
  auto use_lit = [&](Program& program) -> const Locations& {
    const Locations& P = program.loc;
    program.program->bind();
    gl.glUniformMatrix4fv(P.view_proj, 1, GL_FALSE, view_proj.data());
    gl.glUniform3fv(P.key, 1, key_W.data());
    gl.glUniform3fv(P.fill, 1, fill_W.data());
    gl.glUniform3fv(P.half, 1, half_W.data());
    gl.glUniform1f(P.lit, 1.0f);
    gl.glUniform3fv(P.grid_centre, 1, grid_centre_W.data());
    if (shadow_map) {
      gl.glActiveTexture(GL_TEXTURE0);
      gl.glBindTexture(GL_TEXTURE_2D, d.shadow_tex);
      gl.glUniformMatrix4fv(P.light_view_proj, 1, GL_FALSE, light_view_proj.data());
      gl.glUniform1i(P.shadow_map, 0);
      gl.glUniform1f(P.shadow_strength, 0.75f);
      gl.glUniform2f(P.shadow_texel, spread_uv, spread_uv);
    }
    return P;
  };
  Program& lit = shadow_map ? d.lit_sm : d.lit;
  const Locations& L = use_lit(lit);
  gl.glVertexAttrib4f(2, 1.0f, 1.0f, 1.0f, 1.0f);  // colour of meshes without a colour array
  if (planar) {
    gl.glEnable(GL_STENCIL_TEST);
    gl.glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    gl.glStencilFunc(GL_ALWAYS, 0, 0xFF);
  }

  // Opaque, near to far so the depth test rejects hidden fragments before they are
  // shaded (fill rate is what a software rasteriser runs out of): robot and movable
  // objects, static objects, the receivers by distance, the floor last.
  auto draw_batch = [&](Batch& batch) {
    if (batch.index_count == 0) return;
    gl.glUniformMatrix4fv(L.model, 1, GL_FALSE, identity.data());
    const Eigen::Matrix3f I3 = Eigen::Matrix3f::Identity();
    gl.glUniformMatrix3fv(L.normal_matrix, 1, GL_FALSE, I3.data());
    gl.glUniform4fv(L.color, 1, white.data());
    batch.vao.bind();
    gl.glDrawRangeElements(GL_TRIANGLES, 0, static_cast<GLuint>(batch.vertices.size() - 1),
                           batch.index_count, GL_UNSIGNED_INT, nullptr);
    ++d.stats.draw_calls;
    d.stats.triangles_drawn += static_cast<std::size_t>(batch.index_count) / 3;
  };
  draw_batch(*d.dynamic_batch);
  draw_batch(*d.static_batch);
  auto single_depth = [&](const Single& s) {
    return d.objects[s.item].floor ? std::numeric_limits<float>::max()
                                   : -(view * s.X_WG.col(3)).z();
  };
  std::stable_sort(singles.begin(), singles.end(), [&](const Single& a, const Single& b) {
    return single_depth(a) < single_depth(b);
  });
  bool floor_program = false;  // the floor (last) gets the grid
  for (const Single& s : singles) {
    const DrawItem& item = d.objects[s.item];
    if (planar) gl.glStencilFunc(GL_ALWAYS, s.stencil, 0xFF);
    if (item.floor && !floor_program) {
      use_lit(shadow_map ? d.lit_sm_grid : d.lit_grid);
      floor_program = true;
    }
    d.draw_lit(floor_program ? (shadow_map ? d.lit_sm_grid : d.lit_grid).loc : L, item.mesh, s.X_WG,
               item.rgba);
  }
  if (floor_program) use_lit(lit);
  if (planar) gl.glStencilFunc(GL_ALWAYS, 0, 0xFF);

  std::vector<PosedDraw> blended;
  auto blend_later = [&](GpuMesh* mesh, const Eigen::Matrix4f& X_WG, const Eigen::Vector4f& rgba) {
    PosedDraw p;
    p.mesh = mesh;
    p.X_WG = X_WG;
    p.rgba = rgba;
    p.depth = -(view * X_WG.col(3)).z();
    blended.push_back(p);
  };
  for (const DrawItem& item : d.objects) {
    if (item.rgba.w() < 0.99f) blend_later(item.mesh, X_W(item, false), item.rgba);
  }

  // Link frames: x red, y green, z blue (flat colours, always readable).
  auto draw_axes = [&](const Eigen::Matrix4f& X_WF, double length, double radius_m) {
    gl.glUniform1f(L.lit, 0.0f);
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
      d.draw_lit(L, d.cylinder.get(),
                 X_WF * scaled(X_FA, Eigen::Vector3d(radius_m, radius_m, length)), rgba);
    }
    gl.glUniform1f(L.lit, 1.0f);
  };
  if (aids.link_frames) {
    for (std::size_t l = 0; l < frame.X_WL.size() && l < d.n_links; ++l) {
      draw_axes(frame.X_WL[l].matrix().cast<float>(), kFrameAxisLengthM, kFrameAxisRadiusM);
    }
  }
  if (aids.target_ghost && frame.X_WT_target) {
    const Eigen::Isometry3d X_delta = *frame.X_WT_target * frame.X_WT.inverse();  // in W
    draw_axes(frame.X_WT_target->matrix().cast<float>(), 0.6 * kFrameAxisLengthM,
              0.8 * kFrameAxisRadiusM);
    // A ghost on top of the real hand only flickers: draw it once they separate.
    const bool apart =
        X_delta.translation().norm() > 1e-3 || Eigen::AngleAxisd(X_delta.linear()).angle() > 0.01;
    if (apart) {
      const Eigen::Matrix4f D = X_delta.matrix().cast<float>();
      for (const DrawItem& item : d.visuals) {
        if (static_cast<std::size_t>(item.frame) < d.ghost_link.size() &&
            d.ghost_link[static_cast<std::size_t>(item.frame)]) {
          blend_later(item.mesh, D * X_W(item, true), kGhostRgba);
        }
      }
    }
  }
  if (aids.collision_geometry) {
    if (!d.collisions_loaded) {
      std::vector<std::string> ignored;  // a broken collision mesh shows as a placeholder
      for (const auto& [link, g] : d.collision_geometry) {
        d.add_geometry(g, link, &kCollisionRgba, kCollisionRgba, &d.collisions, nullptr,
                       &d.collision_meshes, &ignored);
      }
      d.collisions_loaded = true;
    }
    for (const DrawItem& item : d.collisions) blend_later(item.mesh, X_W(item, true), item.rgba);
  }
  if (aids.workspace_bounds && d.reach_m > 0.0) {
    blend_later(
        d.sphere.get(),
        scaled(Eigen::Isometry3d(Eigen::Translation3d(p_WS)), Eigen::Vector3d::Constant(d.reach_m)),
        kWorkspaceRgba);
  }
  if (aids.manifold_cues || aids.automaton_ghost || aids.dof_arrows) {
    // Sorted by their middle (p_SM, in metres in S), not S's origin: a cone's is its apex.
    auto blend_shape = [&](GpuMesh* mesh, const Eigen::Isometry3d& X_WS,
                           const Eigen::Vector3d& size, const Eigen::Vector3d& p_SM,
                           const Eigen::Vector4f& rgba) {
      blend_later(mesh, scaled(X_WS, size), rgba);
      blended.back().depth = -(view * (X_WS * p_SM).cast<float>().homogeneous()).z();
    };
    const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    const auto blend_overlay = [&](const OverlayShape& s) {
      switch (s.kind) {
        case OverlayShape::Kind::kCone:
          blend_shape(d.cone.get(), s.X_WS, s.size, Eigen::Vector3d(0, 0, 0.5 * s.size.z()),
                      s.rgba);
          break;
        case OverlayShape::Kind::kPatch:  // the unit quad is [-1, 1]^2
          blend_shape(d.quad.get(), s.X_WS,
                      Eigen::Vector3d(0.5 * s.size.x(), 0.5 * s.size.y(), 1.0), origin, s.rgba);
          break;
        case OverlayShape::Kind::kSphere:
          blend_shape(d.sphere.get(), s.X_WS, s.size, origin, s.rgba);
          break;
        case OverlayShape::Kind::kBox:
          blend_shape(d.box.get(), s.X_WS, s.size, origin, s.rgba);
          break;
        case OverlayShape::Kind::kCylinder:
          blend_shape(d.cylinder.get(), s.X_WS, s.size, origin, s.rgba);
          break;
        case OverlayShape::Kind::kArrow: {
          const double length = s.size.z(), r = s.size.x();
          const double head = std::min(length / 3.0, 6.0 * r), shaft = length - head;
          blend_shape(d.cylinder.get(), s.X_WS * Eigen::Translation3d(0, 0, 0.5 * shaft),
                      Eigen::Vector3d(r, r, shaft), origin, s.rgba);
          // The cone turned over: apex at the tip, rim (capped) where the shaft ends.
          blend_shape(d.cone_capped.get(), s.X_WS * Eigen::Translation3d(0, 0, length),
                      Eigen::Vector3d(2.0 * r, 2.0 * r, -head), Eigen::Vector3d(0, 0, -0.5 * head),
                      s.rgba);
          break;
        }
      }
    };
    if (aids.manifold_cues) {
      for (const OverlayShape& s : frame.overlay) blend_overlay(s);
    }
    if (aids.automaton_ghost) {
      for (const OverlayShape& s : frame.automaton_arrows) blend_overlay(s);
    }
    if (aids.dof_arrows) {
      for (const OverlayShape& s : frame.dof_arrows) blend_overlay(s);
    }
  }

  gl.glEnable(GL_BLEND);
  // Colour blends; destination alpha stays 1 so read-back images are opaque.
  gl.glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  gl.glDepthMask(GL_FALSE);
  if (!d.has_floor) {
    // No floor object: the grid gets its own plane (which receives the shadow).
    Program& grid = shadow_map ? d.grid_sm : d.grid;
    const Locations& G = grid.loc;
    Eigen::Matrix4f X_WQ = Eigen::Matrix4f::Identity();
    X_WQ.block<3, 3>(0, 0) *= kGridRadiusM;
    X_WQ.block<3, 1>(0, 3) = grid_centre_W;
    grid.program->bind();
    gl.glUniformMatrix4fv(G.view_proj, 1, GL_FALSE, view_proj.data());
    gl.glUniform3fv(G.centre, 1, grid_centre_W.data());
    gl.glUniform1f(G.radius, kGridRadiusM);
    gl.glUniform3f(G.line_rgb, 0.30f, 0.32f, 0.35f);
    gl.glUniform1f(G.keep, planar ? 1.0f : 0.0f);
    if (shadow_map) {
      gl.glUniformMatrix4fv(G.light_view_proj, 1, GL_FALSE, light_view_proj.data());
      gl.glUniform1i(G.shadow_map, 0);
      gl.glUniform1f(G.shadow_strength, 1.0f);
      gl.glUniform2f(G.shadow_texel, spread_uv, spread_uv);
    }
    if (planar) gl.glStencilFunc(GL_ALWAYS, receivers.back().id << 2, 0xFF);
    d.draw_model_only(G, d.quad.get(), X_WQ);
  }

  if (planar && !receivers.empty()) {
    // Each receiver draws, in one call, the casters whose flattened box overlaps it and
    // whose light does not land on a face between them first (that spot is in that
    // face's shadow anyway). The two jittered passes widen the box a little.
    const Eigen::Vector3f side_W = key_W.cross(Eigen::Vector3f::UnitZ()).normalized();
    struct Range {
      std::uint32_t first = 0, count = 0, min_vertex = ~0u, max_vertex = 0;
    };
    std::vector<Range> ranges;  // per receiver
    d.receiver_indices.clear();
    for (const Receiver& r : receivers) {
      Range range;
      range.first = static_cast<std::uint32_t>(d.receiver_indices.size());
      if (eye_W.z() > r.z) {  // seen from below the face is hidden
        for (const CasterSet::Part& c : d.casters.parts) {
          if (c.box.max().z() <= r.z + 1e-3f) continue;
          Eigen::AlignedBox2f shadow_xy;
          for (int corner = 0; corner < 8; ++corner) {
            Eigen::Vector3f p = c.box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(corner));
            p.z() = std::max(p.z(), r.z);
            const float h = p.z() - r.z;
            shadow_xy.extend((p - key_W * (h / key_W.z())).head<2>());
            shadow_xy.extend(shadow_xy.min() - Eigen::Vector2f::Constant(kPlanarJitter * h));
            shadow_xy.extend(shadow_xy.max() + Eigen::Vector2f::Constant(kPlanarJitter * h));
          }
          if (!shadow_xy.intersects(r.xy)) continue;
          if (shadowed_by_higher_face(c.box, r, receivers, key_W)) continue;
          d.receiver_indices.insert(d.receiver_indices.end(), d.casters.indices.begin() + c.first,
                                    d.casters.indices.begin() + c.first + c.count);
          range.min_vertex = std::min(range.min_vertex, c.min_vertex);
          range.max_vertex = std::max(range.max_vertex, c.max_vertex);
        }
      }
      range.count = static_cast<std::uint32_t>(d.receiver_indices.size()) - range.first;
      ranges.push_back(range);
    }
    gl.glBindVertexArray(d.caster_vao);
    gl.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, d.caster_ibo);
    gl.glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                    static_cast<GLsizeiptr>(d.receiver_indices.size() * sizeof(std::uint32_t)),
                    d.receiver_indices.data(), GL_STREAM_DRAW);
    const Program& P = d.planar;
    P.program->bind();
    gl.glUniformMatrix4fv(P.loc.model, 1, GL_FALSE, identity.data());
    gl.glUniformMatrix4fv(P.loc.view_proj, 1, GL_FALSE, view_proj.data());
    // Each pass darkens a pixel at most once (its stencil bit), so both passes give a
    // full shadow and one of them the half shadow of the penumbra.
    gl.glUniform1f(P.loc.alpha, 1.0f - std::sqrt(1.0f - kPlanarShadowDarkening));
    gl.glEnable(GL_POLYGON_OFFSET_FILL);  // on the receiver's face, not behind it
    gl.glPolygonOffset(-1.0f, -4.0f);
    gl.glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
    for (int i = 0; i < 5; ++i) gl.glEnable(GL_CLIP_DISTANCE0 + static_cast<GLenum>(i));
    // Only the casters' light-facing triangles: flattened, they keep their winding seen
    // from above the face, and cover the same shadow as all of them for half the work.
    gl.glEnable(GL_CULL_FACE);
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::Vector3f light_W =
          (key_W + (pass == 0 ? kPlanarJitter : -kPlanarJitter) * side_W).normalized();
      gl.glUniform3fv(P.loc.light, 1, light_W.data());
      const unsigned bit = 1u << pass;
      gl.glStencilMask(bit);
      for (std::size_t i = 0; i < receivers.size(); ++i) {
        const Receiver& r = receivers[i];
        if (ranges[i].count == 0) continue;
        gl.glUniform1f(P.loc.plane_z, r.z);
        gl.glUniformMatrix4fv(P.loc.X_RW, 1, GL_FALSE, r.X_RW.data());
        gl.glUniform2fv(P.loc.half_extents, 1, r.half.data());
        gl.glStencilFunc(GL_EQUAL, r.id << 2, 0xFCu | bit);
        draw_caster_range(ranges[i].first, ranges[i].count, ranges[i].min_vertex,
                          ranges[i].max_vertex);
      }
    }
    gl.glDisable(GL_CULL_FACE);
    for (int i = 0; i < 5; ++i) gl.glDisable(GL_CLIP_DISTANCE0 + static_cast<GLenum>(i));
    gl.glStencilMask(0xFF);
    gl.glDisable(GL_POLYGON_OFFSET_FILL);
  }
  gl.glDisable(GL_STENCIL_TEST);

  // Translucent things, far to near.
  lit.program->bind();
  std::stable_sort(blended.begin(), blended.end(),
                   [](const PosedDraw& a, const PosedDraw& b) { return a.depth > b.depth; });
  for (const PosedDraw& b : blended) d.draw_lit(L, b.mesh, b.X_WG, b.rgba);
  gl.glDepthMask(GL_TRUE);
  gl.glDisable(GL_BLEND);

  // Contacts on top of everything: they are usually inside two touching surfaces.
  if (aids.contact_points && !frame.contact_points_W.empty()) {
    gl.glDisable(GL_DEPTH_TEST);
    gl.glUniform1f(L.lit, 0.0f);
    for (const Eigen::Vector3d& p_WC : frame.contact_points_W) {
      d.draw_lit(L, d.sphere.get(),
                 scaled(Eigen::Isometry3d(Eigen::Translation3d(p_WC)),
                        Eigen::Vector3d::Constant(kContactRadiusPerM * camera.distance_m)),
                 kContactRgba);
    }
    gl.glEnable(GL_DEPTH_TEST);
  }
  gl.glBindVertexArray(0);
  gl.glBindTexture(GL_TEXTURE_2D, 0);
  lit.program->release();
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
