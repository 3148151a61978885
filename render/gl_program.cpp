#include "render/gl_program.h"

#include "render/shaders.h"

namespace scs::render {

void Locations::look_up(QOpenGLShaderProgram& p) {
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

Expected<void> build_program(Program* out, const std::string& defines, const std::string& vertex,
                             const std::string& fragment, const char* name) {
  out->program = std::make_unique<QOpenGLShaderProgram>();
  QOpenGLShaderProgram& p = *out->program;
  const std::string head = std::string(shaders::kVersion) + defines;
  if (!p.addShaderFromSourceCode(QOpenGLShader::Vertex, (head + vertex).c_str()) ||
      !p.addShaderFromSourceCode(QOpenGLShader::Fragment, (head + fragment).c_str())) {
    return render_error(std::string(name) + " shader: " + p.log().toStdString());
  }
  p.bindAttributeLocation("a_position", 0);
  p.bindAttributeLocation("a_normal", 1);
  p.bindAttributeLocation("a_color", 2);
  if (!p.link()) {
    return render_error(std::string(name) + " shader link: " + p.log().toStdString());
  }
  out->loc.look_up(p);
  return {};
}

}  // namespace scs::render
