#pragma once
// What an interactive view draws with, chosen by the OpenGL renderer (no GL needed, so
// the choice is tested without a context). A software rasteriser (Mesa llvmpipe on the
// lab's 2-core machines) pays for every sample and every texture fetch on the CPU, and the
// simulation thread shares those cores: there the view drops multisampling and draws the
// planar shadows. A GPU keeps 4x multisampling and the shadow map.
#include <string_view>

#include "render/renderer.h"

namespace scs::render {

struct ViewQuality {
  int msaa_samples = 4;  // 1 = no multisampling
  ShadowMode shadows = ShadowMode::kShadowMap;
};

// True for Mesa's llvmpipe/softpipe/swrast, SwiftShader and other CPU rasterisers, by the
// GL_RENDERER string.
[[nodiscard]] bool is_software_renderer_name(std::string_view gl_renderer);

// The view's choice for a renderer; `max_samples` is its GL_MAX_SAMPLES (the choice never
// asks for more).
[[nodiscard]] ViewQuality view_quality_for(std::string_view gl_renderer, int max_samples);

}  // namespace scs::render
