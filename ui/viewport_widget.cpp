#include "ui/viewport_widget.h"

#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <algorithm>

namespace scs::ui {

QSurfaceFormat ViewportWidget::surface_format() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setSamples(4);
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
  if (!renderer_) return;
  makeCurrent();
  renderer_.reset();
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
  auto renderer = std::make_unique<render::Renderer>();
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
  if (samples_ == 0) {
    GLint samples = 0;
    context()->functions()->glGetIntegerv(GL_SAMPLES, &samples);
    samples_ = std::max(1, static_cast<int>(samples));
  }
  const qreal dpr = devicePixelRatioF();
  renderer_->render(*frame_, camera_, aids_, static_cast<int>(width() * dpr),
                    static_cast<int>(height() * dpr), defaultFramebufferObject());
  const qint64 t1_ns = clock_.nsecsElapsed();
  last_paint_ms_ = static_cast<double>(t1_ns - t0_ns) * 1e-6;
  fps_.frame(static_cast<double>(t1_ns) * 1e-9);
  frame_drawn();
}

}  // namespace scs::ui
