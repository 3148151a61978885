// OffscreenRenderer: its own context on a QOffscreenSurface, drawing into a
// multisampled framebuffer resolved into a plain one for read-back.
#include <QGuiApplication>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLFramebufferObject>
#include <QSurfaceFormat>
#include <algorithm>

#include "render/gui_application.h"
#include "render/renderer.h"
#include "render/view_quality.h"

namespace scs::render {

struct OffscreenRenderer::Impl {
  int width = 0, height = 0;
  std::unique_ptr<QOpenGLContext> context;
  std::unique_ptr<QOffscreenSurface> surface;
  std::unique_ptr<QOpenGLFramebufferObject> msaa;     // drawn into (if samples > 1)
  std::unique_ptr<QOpenGLFramebufferObject> resolve;  // read back from
  std::unique_ptr<Renderer> renderer;
  std::string description;
  int samples = 1;

  ~Impl() {
    // GL objects go while their context is current.
    if (context && surface && context->makeCurrent(surface.get())) {
      renderer.reset();
      msaa.reset();
      resolve.reset();
      context->doneCurrent();
    }
  }

  void draw(const FrameState& frame, const Camera& camera, const VisualAids& aids) {
    context->makeCurrent(surface.get());
    QOpenGLFramebufferObject* target = msaa ? msaa.get() : resolve.get();
    target->bind();
    renderer->render(frame, camera, aids, width, height, target->handle());
    if (msaa) {
      QOpenGLFramebufferObject::blitFramebuffer(resolve.get(), msaa.get(), GL_COLOR_BUFFER_BIT,
                                                GL_NEAREST);
    }
  }
};

OffscreenRenderer::OffscreenRenderer() : impl_(std::make_unique<Impl>()) {}
OffscreenRenderer::~OffscreenRenderer() = default;

Expected<std::unique_ptr<OffscreenRenderer>> OffscreenRenderer::create(int width_px, int height_px,
                                                                       RenderOptions options) {
  if (width_px <= 0 || height_px <= 0 || width_px > 16384 || height_px > 16384) {
    return render_error("image size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                        " out of range (1..16384)");
  }
  if (qobject_cast<QGuiApplication*>(QCoreApplication::instance()) == nullptr) {
    return render_error("OffscreenRenderer needs a QGuiApplication (see render/gui_application.h)");
  }
  std::unique_ptr<OffscreenRenderer> r(new OffscreenRenderer());
  Impl& d = *r->impl_;
  d.width = width_px;
  d.height = height_px;
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  d.context = std::make_unique<QOpenGLContext>();
  d.context->setFormat(format);
  if (!d.context->create()) {
    return render_error(std::string("cannot create an OpenGL 3.3 core context (platform '") +
                        QGuiApplication::platformName().toStdString() + "'); " + kNeedsDisplayHint);
  }
  d.surface = std::make_unique<QOffscreenSurface>();
  d.surface->setFormat(d.context->format());
  d.surface->create();
  if (!d.surface->isValid() || !d.context->makeCurrent(d.surface.get())) {
    return render_error(
        std::string("cannot make an OpenGL context current on an offscreen surface; ") +
        kNeedsDisplayHint);
  }
  QOpenGLExtraFunctions* gl = d.context->extraFunctions();
  auto gl_string = [&](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(gl->glGetString(name));
    return std::string(s != nullptr ? s : "?");
  };
  d.description = "OpenGL " + gl_string(GL_VERSION) + ", " + gl_string(GL_RENDERER);

  GLint max_samples = 1;
  gl->glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  // Auto: the interactive view's choice (4x MSAA costs a software rasteriser more than
  // half of every frame).
  const int wanted = options.msaa_samples > 0
                         ? options.msaa_samples
                         : view_quality_for(gl_string(GL_RENDERER), max_samples).msaa_samples;
  const int samples = std::clamp(wanted, 1, std::max(1, static_cast<int>(max_samples)));
  d.samples = samples;
  QOpenGLFramebufferObjectFormat resolve_format;
  resolve_format.setInternalTextureFormat(GL_RGBA8);
  // Depth and stencil (planar shadows) where the frame is drawn.
  resolve_format.setAttachment(samples > 1 ? QOpenGLFramebufferObject::NoAttachment
                                           : QOpenGLFramebufferObject::CombinedDepthStencil);
  d.resolve = std::make_unique<QOpenGLFramebufferObject>(width_px, height_px, resolve_format);
  if (samples > 1) {
    QOpenGLFramebufferObjectFormat msaa_format;
    msaa_format.setInternalTextureFormat(GL_RGBA8);
    msaa_format.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
    msaa_format.setSamples(samples);
    d.msaa = std::make_unique<QOpenGLFramebufferObject>(width_px, height_px, msaa_format);
  }
  if (!d.resolve->isValid() || (d.msaa && !d.msaa->isValid())) {
    return render_error("cannot create a " + std::to_string(width_px) + "x" +
                        std::to_string(height_px) + " framebuffer with " + std::to_string(samples) +
                        " samples");
  }
  d.renderer = std::make_unique<Renderer>(std::move(options));
  if (auto ready = d.renderer->initialize(); !ready) return ready.error();
  return r;
}

Renderer& OffscreenRenderer::renderer() { return *impl_->renderer; }

QImage OffscreenRenderer::render(const FrameState& frame, const Camera& camera,
                                 const VisualAids& aids) {
  impl_->draw(frame, camera, aids);
  // toImage() flips rows (GL's origin is bottom-left) and un-premultiplies.
  return impl_->resolve->toImage(true).convertToFormat(QImage::Format_RGB32);
}

void OffscreenRenderer::render_only(const FrameState& frame, const Camera& camera,
                                    const VisualAids& aids) {
  impl_->draw(frame, camera, aids);
  impl_->context->functions()->glFinish();
}

int OffscreenRenderer::msaa_samples() const { return impl_->samples; }
int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }
std::string OffscreenRenderer::gl_description() const { return impl_->description; }

}  // namespace scs::render
