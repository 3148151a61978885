#include "render/view_quality.h"

#include <algorithm>

namespace scs::render {

bool is_software_renderer_name(std::string_view gl_renderer) {
  for (const std::string_view name :
       {"llvmpipe", "softpipe", "swrast", "Software", "SwiftShader"}) {
    if (gl_renderer.find(name) != std::string_view::npos) return true;
  }
  return false;
}

ViewQuality view_quality_for(std::string_view gl_renderer, int max_samples) {
  ViewQuality q;
  if (is_software_renderer_name(gl_renderer)) {
    // 4x MSAA costs llvmpipe more than half of a 1280x720 frame; the shadow map's
    // per-pixel texture fetches cost it more than the planar shadows' extra geometry.
    q.msaa_samples = 1;
    q.shadows = ShadowMode::kPlanar;
  } else {
    q.msaa_samples = 4;
    q.shadows = ShadowMode::kShadowMap;
  }
  q.msaa_samples = std::clamp(q.msaa_samples, 1, std::max(1, max_samples));
  return q;
}

}  // namespace scs::render
