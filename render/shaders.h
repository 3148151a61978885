#pragma once
// GLSL 3.30 core sources of the renderer (internal to render/). Programs are built
// from "#version 330 core", optional #defines, then these bodies.
//
// Cost matters more than usual: on a software rasteriser (Mesa llvmpipe, what headless
// machines and CI have) every fragment-shader instruction and especially every texture
// fetch is paid per pixel, so the lit shader has no texture fetch unless SHADOW_MAP is
// defined (GPU path), and the viewer uses planar projected shadows there instead.

namespace scs::render::shaders {

inline constexpr const char* kVersion = "#version 330 core\n";

inline constexpr const char* kLitVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;  // batches; (1,1,1,1) for single meshes
uniform mat4 u_model;  // X_WG with the geometry's scale
uniform mat3 u_normal_matrix;
uniform mat4 u_view_proj;
out vec3 v_n_W;
flat out vec4 v_color;  // constant per part: flat costs no interpolation
#ifdef GRID
out vec3 v_p_W;
#endif
#ifdef SHADOW_MAP
uniform mat4 u_light_view_proj;
out vec4 v_p_light;
#endif
void main() {
  vec4 p_W = u_model * vec4(a_position, 1.0);
  v_n_W = u_normal_matrix * a_normal;
  v_color = a_color;
#ifdef GRID
  v_p_W = p_W.xyz;
#endif
#ifdef SHADOW_MAP
  v_p_light = u_light_view_proj * p_W;
#endif
  gl_Position = u_view_proj * p_W;
}
)";

// The key light's shadow: 4 rotated taps of a hardware-filtered (bilinear compare)
// shadow map, a soft 4x4-texel PCF edge.
inline constexpr const char* kShadowFunction = R"(
uniform sampler2DShadow u_shadow_map;
uniform float u_shadow_strength;
uniform vec2 u_shadow_texel;  // PCF radius in shadow-map uv
float shadow_factor(vec4 p_light_clip) {
  vec3 s = p_light_clip.xyz * 0.5 + 0.5;  // orthographic: w = 1
  if (s.x <= 0.0 || s.x >= 1.0 || s.y <= 0.0 || s.y >= 1.0 || s.z >= 1.0) return 1.0;
  float lit = texture(u_shadow_map, vec3(s.xy + vec2(-0.5, -1.5) * u_shadow_texel, s.z));
  lit += texture(u_shadow_map, vec3(s.xy + vec2(1.5, -0.5) * u_shadow_texel, s.z));
  lit += texture(u_shadow_map, vec3(s.xy + vec2(0.5, 1.5) * u_shadow_texel, s.z));
  lit += texture(u_shadow_map, vec3(s.xy + vec2(-1.5, 0.5) * u_shadow_texel, s.z));
  return mix(1.0, 0.25 * lit, u_shadow_strength);
}
)";

// The ground grid: 10 cm and 1 m lines, anti-aliased with screen-space derivatives,
// fading with distance from the robot.
inline constexpr const char* kGridFunction = R"(
float grid_line(vec2 p, float spacing) {
  vec2 c = p / spacing;
  vec2 d = abs(fract(c - 0.5) - 0.5) / max(fwidth(c), vec2(1e-6));
  return 1.0 - min(min(d.x, d.y), 1.0);
}
float grid_fade(vec3 p_W, vec3 centre_W, float radius) {
  return 1.0 - smoothstep(0.45 * radius, radius, length(p_W.xy - centre_W.xy));
}
float grid_alpha(vec3 p_W, vec3 centre_W, float radius) {
  return max(0.22 * grid_line(p_W.xy, 0.1), 0.55 * grid_line(p_W.xy, 1.0)) *
         grid_fade(p_W, centre_W, radius);
}
)";

// Blinn-Phong with a key light, a fill light and a sky/ground hemisphere ambient, the
// viewer at infinity for the highlight (the half vector is a uniform). Colours are
// treated as sRGB with gamma 2 (a square and a square root: pow() is slow in software).
// Only the floor's variant (GRID) interpolates the world position.
inline constexpr const char* kLitFragment = R"(
in vec3 v_n_W;
flat in vec4 v_color;
#ifdef GRID
in vec3 v_p_W;
uniform vec3 u_grid_centre_W;
#endif
#ifdef SHADOW_MAP
in vec4 v_p_light;
#endif
uniform vec4 u_color;
uniform vec3 u_key_W;   // unit vector towards the key light
uniform vec3 u_fill_W;  // unit vector towards the fill light
uniform vec3 u_half_W;  // normalize(key + direction to the viewer)
uniform float u_lit;    // 0: flat colour (axes, markers)
out vec4 o_color;
void main() {
  vec4 color = u_color * v_color;
  if (u_lit < 0.5) {
    o_color = color;
    return;
  }
  // Two-sided: open CAD shells and the inside of a basket face the viewer too.
  vec3 n = normalize(gl_FrontFacing ? v_n_W : -v_n_W);
  float shadow = 1.0;
#ifdef SHADOW_MAP
  shadow = shadow_factor(v_p_light);
#endif
  float key = max(dot(n, u_key_W), 0.0) * shadow;
  float s = max(dot(n, u_half_W), 0.0);
  s *= s;
  s *= s;
  s *= s;
  s *= s;
  s *= s;  // ^32
  float fill = max(dot(n, u_fill_W), 0.0);
  vec3 ambient = mix(vec3(0.13, 0.12, 0.11), vec3(0.26, 0.28, 0.31), 0.5 + 0.5 * n.z);
  vec3 albedo = color.rgb * color.rgb;
  vec3 c = albedo * (ambient + 0.95 * key * vec3(1.0, 0.98, 0.94) + 0.32 * fill) +
           vec3(0.30 * s * shadow);
  c = sqrt(min(c, vec3(1.0)));
#ifdef GRID
  if (n.z > 0.9) c = mix(c, vec3(0.30, 0.32, 0.35), grid_alpha(v_p_W, u_grid_centre_W, 4.0));
#endif
  o_color = vec4(c, color.a);
}
)";

inline constexpr const char* kDepthVertex = R"(
layout(location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_light_view_proj;
void main() { gl_Position = u_light_view_proj * (u_model * vec4(a_position, 1.0)); }
)";

inline constexpr const char* kDepthFragment = R"(
void main() {}
)";

// The grid on its own plane, for scenes without a floor object. With a shadow map it
// shows the key light's shadow; for planar shadows it only marks the ground (stencil)
// and keeps every fragment.
inline constexpr const char* kGridVertex = R"(
layout(location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view_proj;
out vec3 v_p_W;
#ifdef SHADOW_MAP
uniform mat4 u_light_view_proj;
out vec4 v_p_light;
#endif
void main() {
  vec4 p_W = u_model * vec4(a_position, 1.0);
  v_p_W = p_W.xyz;
#ifdef SHADOW_MAP
  v_p_light = u_light_view_proj * p_W;
#endif
  gl_Position = u_view_proj * p_W;
}
)";

inline constexpr const char* kGridFragment = R"(
in vec3 v_p_W;
#ifdef SHADOW_MAP
in vec4 v_p_light;
#endif
uniform vec3 u_centre_W;
uniform float u_radius;
uniform vec3 u_line_rgb;
uniform float u_keep;  // 1: never discard (the plane receives planar shadows)
out vec4 o_color;
void main() {
  float a = grid_alpha(v_p_W, u_centre_W, u_radius);
  float s = 0.0;
#ifdef SHADOW_MAP
  s = (1.0 - shadow_factor(v_p_light)) * 0.45 * grid_fade(v_p_W, u_centre_W, u_radius);
#endif
  float alpha = a + s * (1.0 - a);
  if (alpha < 0.003 && u_keep < 0.5) discard;
  o_color = vec4(u_line_rgb * (a / max(alpha, 1e-4)), alpha);
}
)";

// Planar projected shadows: caster geometry flattened onto a receiver's top face along
// the key light. What lay below the face and what falls outside it is clipped away
// (gl_ClipDistance, per triangle; a discard would run the shader for every fragment
// before the stencil test could reject it); the stencil buffer limits the rest to
// pixels where that face is visible and darkens each pixel once per pass.
inline constexpr const char* kPlanarVertex = R"(
layout(location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view_proj;
uniform vec3 u_light_W;   // towards the light, z > 0
uniform float u_plane_z;  // receiver top face height in W
uniform mat4 u_X_RW;      // world -> receiver face frame (face centre, z up)
uniform vec2 u_half;      // half extents of the receiver face
void main() {
  vec3 p_W = (u_model * vec4(a_position, 1.0)).xyz;
  float height = p_W.z - u_plane_z;
  vec3 q_W = p_W - u_light_W * (height / u_light_W.z);
  vec2 q_R = (u_X_RW * vec4(q_W, 1.0)).xy;
  gl_ClipDistance[0] = height - 0.0005;
  gl_ClipDistance[1] = u_half.x - q_R.x;
  gl_ClipDistance[2] = u_half.x + q_R.x;
  gl_ClipDistance[3] = u_half.y - q_R.y;
  gl_ClipDistance[4] = u_half.y + q_R.y;
  gl_Position = u_view_proj * vec4(q_W, 1.0);
}
)";

inline constexpr const char* kPlanarFragment = R"(
uniform float u_alpha;
out vec4 o_color;
void main() { o_color = vec4(0.0, 0.0, 0.0, u_alpha); }
)";

}  // namespace scs::render::shaders
