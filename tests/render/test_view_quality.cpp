// The interactive view's renderer-dependent choice (no GL): a software rasteriser gets no
// multisampling and the planar shadows, a GPU 4x multisampling and the shadow map, never
// more samples than the driver offers.
#include <gtest/gtest.h>

#include "render/view_quality.h"

namespace scs::render {
namespace {

// GL_RENDERER strings as the drivers print them.
constexpr const char* kLlvmpipe = "llvmpipe (LLVM 15.0.6, 256 bits)";
constexpr const char* kSoftpipe = "softpipe";
constexpr const char* kSwiftShader = "Google SwiftShader";
constexpr const char* kIntel = "Mesa Intel(R) UHD Graphics 620 (KBL GT2)";
constexpr const char* kNvidia = "NVIDIA GeForce RTX 3060/PCIe/SSE2";
constexpr const char* kAmd = "AMD Radeon RX 6600 (navi23, LLVM 15.0.6, DRM 3.49, 6.1.0-13-amd64)";

TEST(ViewQuality, SoftwareRasterisersDrawWithoutMultisamplingAndWithPlanarShadows) {
  for (const char* renderer : {kLlvmpipe, kSoftpipe, kSwiftShader}) {
    SCOPED_TRACE(renderer);
    EXPECT_TRUE(is_software_renderer_name(renderer));
    const ViewQuality q = view_quality_for(renderer, 8);
    EXPECT_EQ(q.msaa_samples, 1);
    EXPECT_EQ(q.shadows, ShadowMode::kPlanar);
  }
}

TEST(ViewQuality, GpusKeepFourTimesMultisamplingAndTheShadowMap) {
  // The AMD string names LLVM too (the shader compiler): it is still a GPU.
  for (const char* renderer : {kIntel, kNvidia, kAmd}) {
    SCOPED_TRACE(renderer);
    EXPECT_FALSE(is_software_renderer_name(renderer));
    const ViewQuality q = view_quality_for(renderer, 8);
    EXPECT_EQ(q.msaa_samples, 4);
    EXPECT_EQ(q.shadows, ShadowMode::kShadowMap);
  }
}

TEST(ViewQuality, NeverAsksForMoreSamplesThanTheDriverOffers) {
  EXPECT_EQ(view_quality_for(kIntel, 2).msaa_samples, 2);
  EXPECT_EQ(view_quality_for(kIntel, 0).msaa_samples, 1) << "no GL_MAX_SAMPLES: no MSAA";
  EXPECT_EQ(view_quality_for(kLlvmpipe, 0).msaa_samples, 1);
}

}  // namespace
}  // namespace scs::render
