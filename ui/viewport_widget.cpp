#include "ui/viewport_widget.h"

#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions>
#include <algorithm>

#include "render/view_quality.h"

namespace scs::ui {

QSurfaceFormat ViewportWidget::surface_format() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setSamples(0);
  return format;
}

ViewportWidget::ViewportWidget(QWidget* parent) : QOpenGLWidget(parent) {
  setObjectName(QStringLiteral("viewport"));
  setFormat(surface_format());
  setMinimumSize(320, 240);
  setAccessibleName(tr("Viewport"));
  // Focus on click: teleoperation will read its keys where the user looks.
  setFocusPolicy(Qt::ClickFocus);
  clock_.start();
}

ViewportWidget::~ViewportWidget() { release_gl(); }

void ViewportWidget::release_gl() {
  // GL objects must be deleted with their context current, before it goes away.
  if (!renderer_ && !msaa_) return;
  makeCurrent();
  renderer_.reset();
  msaa_.reset();
  doneCurrent();
}

void ViewportWidget::initializeGL() {
  // Reparenting the widget recreates the context: drop what the old one owned.
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &ViewportWidget::release_gl,
          Qt::UniqueConnection);
  const QSurfaceFormat got = context()->format();
  QOpenGLFunctions* f = context()->functions();
  const auto gl_string = [f](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(f->glGetString(name));
    return std::string(s != nullptr ? s : "?");
  };
  gl_description_ = "OpenGL " + gl_string(GL_VERSION) + ", " + gl_string(GL_RENDERER);
  GLint max_samples = 1;
  f->glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  const render::ViewQuality quality =
      render::view_quality_for(gl_string(GL_RENDERER), static_cast<int>(max_samples));
  wanted_samples_ = quality.msaa_samples;
  msaa_.reset();
  samples_ = 0;
  render::RenderOptions options;
  options.shadows = quality.shadows;
  auto renderer = std::make_unique<render::Renderer>(options);
  std::string error;
  if (!renderer->initialize(&error)) {
    message(LogLevel::kError, tr("The 3-D view is unavailable (OpenGL %1.%2): %3")
                                  .arg(got.majorVersion())
                                  .arg(got.minorVersion())
                                  .arg(QString::fromStdString(error)));
    return;
  }
  renderer_ = std::move(renderer);
  content_dirty_ = true;
}

void ViewportWidget::set_content(const RobotModel* model, int tcp_link, const Scene* scene) {
  model_ = model;
  tcp_link_ = tcp_link;
  scene_ = scene;
  content_dirty_ = true;
  frame_.reset();  // the old frame indexes the old robot's links
  update();
}

void ViewportWidget::upload_content() {
  content_dirty_ = false;
  std::vector<std::string> warnings;
  if (model_ != nullptr) warnings = renderer_->set_robot(*model_, tcp_link_);
  static const Scene kEmpty;
  for (std::string& w : renderer_->set_scene(scene_ != nullptr ? *scene_ : kEmpty))
    warnings.push_back(std::move(w));
  for (const std::string& w : warnings) message(LogLevel::kWarning, QString::fromStdString(w));
}

void ViewportWidget::show_frame(const render::FrameState& frame, const render::Camera& camera,
                                const render::VisualAids& aids) {
  frame_ = frame;
  camera_ = camera;
  aids_ = aids;
  update();
}

std::string ViewportWidget::shadows() const {
  return renderer_ ? render::to_string(renderer_->stats().shadows) : "";
}

unsigned int ViewportWidget::target_framebuffer(int width_px, int height_px) {
  if (wanted_samples_ <= 1) return defaultFramebufferObject();
  if (!msaa_ || msaa_->width() != width_px || msaa_->height() != height_px) {
    QOpenGLFramebufferObjectFormat format;
    format.setInternalTextureFormat(GL_RGBA8);
    format.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
    format.setSamples(wanted_samples_);
    msaa_ = std::make_unique<QOpenGLFramebufferObject>(width_px, height_px, format);
    samples_ = 0;  // measured again at the next frame
    if (!msaa_->isValid()) {
      message(LogLevel::kWarning, tr("No %1x multisampled framebuffer: the 3-D view draws "
                                     "without anti-aliasing")
                                      .arg(wanted_samples_));
      msaa_.reset();
      wanted_samples_ = 1;
      return defaultFramebufferObject();
    }
  }
  return msaa_->handle();
}

double ViewportWidget::fps() { return fps_.fps(static_cast<double>(clock_.nsecsElapsed()) * 1e-9); }

void ViewportWidget::paintGL() {
  if (!renderer_ || !frame_) {
    // No renderer or nothing to show yet: a plain background, not garbage.
    QOpenGLFunctions* gl = context()->functions();
    gl->glClearColor(0.93f, 0.94f, 0.96f, 1.0f);
    gl->glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    return;
  }
  const qint64 t0_ns = clock_.nsecsElapsed();
  if (content_dirty_) upload_content();
  const qreal dpr = devicePixelRatioF();
  const int w = static_cast<int>(width() * dpr), h = static_cast<int>(height() * dpr);
  const unsigned int fbo = target_framebuffer(w, h);
  if (samples_ == 0) {
    QOpenGLFunctions* gl = context()->functions();
    gl->glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    GLint samples = 0;
    gl->glGetIntegerv(GL_SAMPLES, &samples);
    samples_ = std::max(1, static_cast<int>(samples));
  }
  renderer_->render(*frame_, camera_, aids_, w, h, fbo);
  if (msaa_) {
    // Resolve into the widget's framebuffer, which Qt composites into the window.
    QOpenGLExtraFunctions* gl = context()->extraFunctions();
    gl->glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_->handle());
    gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
    gl->glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl->glBindFramebuffer(GL_FRAMEBUFFER, defaultFramebufferObject());
  }
  const qint64 t1_ns = clock_.nsecsElapsed();
  last_paint_ms_ = static_cast<double>(t1_ns - t0_ns) * 1e-6;
  fps_.frame(static_cast<double>(t1_ns) * 1e-9);
  frame_drawn();
}

}  // namespace scs::ui
