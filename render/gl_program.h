#pragma once
// A linked shader program of the renderer and its uniform locations (internal to
// render/). Needs the renderer's context current.
#include <QOpenGLShaderProgram>
#include <memory>
#include <string>

#include "render/render_error.h"

namespace scs::render {

// Uniform locations of one program, looked up once (-1 where a variant lacks one).
struct Locations {
  int model = -1, normal_matrix = -1, view_proj = -1, light_view_proj = -1, color = -1, key = -1,
      fill = -1, half = -1, lit = -1, grid_centre = -1, shadow_map = -1, shadow_strength = -1,
      shadow_texel = -1, centre = -1, radius = -1, line_rgb = -1, keep = -1, light = -1,
      plane_z = -1, X_RW = -1, half_extents = -1, alpha = -1;

  void look_up(QOpenGLShaderProgram& p);
};

struct Program {
  std::unique_ptr<QOpenGLShaderProgram> program;
  Locations loc;
};

// Compiles "#version 330 core", `defines`, then the sources; attributes 0, 1, 2 are
// a_position, a_normal, a_color. An error naming `name` and quoting the GL log if it fails.
[[nodiscard]] Expected<void> build_program(Program* out, const std::string& defines,
                                           const std::string& vertex, const std::string& fragment,
                                           const char* name);

}  // namespace scs::render
