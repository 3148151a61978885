#include "ui/viewport_widget.h"

#include <QApplication>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions>
#include <QVBoxLayout>
#include <algorithm>

#include "render/raster_threads.h"
#include "render/view_quality.h"

namespace scs::ui {

namespace {

// nice +5: a CPU weight a third of the simulation thread's (the kernel's table: 335 against
// 1024), so on two cores it gets the ~0.6 core adaptive DoF control needs (its wrist
// camera) while both rasteriser threads and the GUI thread are busy.
constexpr int kRasteriserNiceIncrement = 5;

}  // namespace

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

// --- the GL surface -------------------------------------------------------------------------

ViewportSurface::ViewportSurface(ViewportWidget* host)
    : QOpenGLWindow(QOpenGLWindow::NoPartialUpdate), host_(host) {
  setFormat(ViewportWidget::surface_format());
  // Input goes through to the main window, as if the surface were not there: the keys to
  // its focus widget and shortcuts, the mouse to this widget (the container ignores it).
  setFlag(Qt::WindowDoesNotAcceptFocus);
  setFlag(Qt::WindowTransparentForInput);
  connect(this, &QOpenGLWindow::frameSwapped, host_, &ViewportWidget::frame_presented);
}

ViewportSurface::~ViewportSurface() { release_gl(); }

void ViewportSurface::release_gl() {
  // GL objects must be deleted with their context current, before it goes away.
  if (!renderer_ && !msaa_) return;
  makeCurrent();
  renderer_.reset();
  msaa_.reset();
  doneCurrent();
}

bool ViewportSurface::event(QEvent* event) {
  // Where the platform cannot make the surface transparent for input, its events arrive
  // here: the camera and teleoperation get them all the same (the window's shortcuts do
  // not, the surface is no widget window).
  switch (event->type()) {
    case QEvent::MouseButtonPress:
    case QEvent::MouseButtonRelease:
    case QEvent::MouseButtonDblClick:
    case QEvent::MouseMove:
    case QEvent::Wheel:
    case QEvent::KeyPress:
    case QEvent::KeyRelease:
      // The surface covers the widget exactly: the positions are the widget's too.
      QCoreApplication::sendEvent(host_, event);
      return true;
    default:
      return QOpenGLWindow::event(event);
  }
}

void ViewportSurface::initializeGL() {
  // A new platform window (the container was reparented) brings a new context: drop what
  // the old one owned.
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &ViewportSurface::release_gl,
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
  if (const auto ready = renderer->initialize(); !ready) {
    host_->message(LogLevel::kError, tr("The 3-D view is unavailable (OpenGL %1.%2): %3")
                                         .arg(got.majorVersion())
                                         .arg(got.minorVersion())
                                         .arg(QString::fromStdString(ready.error().message)));
    return;
  }
  renderer_ = std::move(renderer);
  host_->content_dirty_ = true;
  if (render::is_software_renderer_name(gl_string(GL_RENDERER))) {
    const int lowered = render::lower_rasteriser_thread_priority(kRasteriserNiceIncrement);
    host_->message(LogLevel::kInfo,
                   tr("Software rendering (%1): no multisampling, planar shadows; %2 "
                      "rasteriser threads run below the simulation's priority")
                       .arg(QString::fromStdString(gl_string(GL_RENDERER)))
                       .arg(lowered));
  }
}

void ViewportSurface::upload_content() {
  host_->content_dirty_ = false;
  std::vector<std::string> warnings;
  if (host_->model_ != nullptr) warnings = renderer_->set_robot(*host_->model_, host_->tcp_link_);
  static const Scene kEmpty;
  for (std::string& w : renderer_->set_scene(host_->scene_ != nullptr ? *host_->scene_ : kEmpty))
    warnings.push_back(std::move(w));
  for (const std::string& w : warnings) {
    host_->message(LogLevel::kWarning, QString::fromStdString(w));
  }
}

unsigned int ViewportSurface::target_framebuffer(int width_px, int height_px) {
  if (wanted_samples_ <= 1) return defaultFramebufferObject();
  if (!msaa_ || msaa_->width() != width_px || msaa_->height() != height_px) {
    QOpenGLFramebufferObjectFormat format;
    format.setInternalTextureFormat(GL_RGBA8);
    format.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
    format.setSamples(wanted_samples_);
    msaa_ = std::make_unique<QOpenGLFramebufferObject>(width_px, height_px, format);
    samples_ = 0;  // measured again at the next frame
    if (!msaa_->isValid()) {
      host_->message(LogLevel::kWarning, tr("No %1x multisampled framebuffer: the 3-D view "
                                            "draws without anti-aliasing")
                                             .arg(wanted_samples_));
      msaa_.reset();
      wanted_samples_ = 1;
      return defaultFramebufferObject();
    }
  }
  return msaa_->handle();
}

void ViewportSurface::paintGL() {
  QOpenGLExtraFunctions* gl = context()->extraFunctions();
  if (!renderer_ || !host_->frame_) {
    // No renderer or nothing to show yet: a plain background, not garbage.
    gl->glClearColor(0.93f, 0.94f, 0.96f, 1.0f);
    gl->glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    return;
  }
  const qint64 t0_ns = host_->clock_.nsecsElapsed();
  if (host_->content_dirty_) upload_content();
  const qreal dpr = devicePixelRatio();
  const int w = static_cast<int>(width() * dpr), h = static_cast<int>(height() * dpr);
  const unsigned int fbo = target_framebuffer(w, h);
  if (samples_ == 0) {
    gl->glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    GLint samples = 0;
    gl->glGetIntegerv(GL_SAMPLES, &samples);
    samples_ = std::max(1, static_cast<int>(samples));
  }
  renderer_->render(*host_->frame_, host_->camera_, host_->aids_, w, h, fbo);
  if (msaa_) {
    // Resolve into the window's framebuffer.
    gl->glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_->handle());
    gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
    gl->glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl->glBindFramebuffer(GL_FRAMEBUFFER, defaultFramebufferObject());
  }
  const qint64 t1_ns = host_->clock_.nsecsElapsed();
  last_paint_ms_ = static_cast<double>(t1_ns - t0_ns) * 1e-6;
  host_->fps_.frame(static_cast<double>(t1_ns) * 1e-9);
  host_->frame_drawn();
}

// --- the widget -----------------------------------------------------------------------------

ViewportWidget::ViewportWidget(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("viewport"));
  setMinimumSize(320, 240);
  setAccessibleName(tr("Viewport"));
  // Focus on click: teleoperation reads its keys where the user looks.
  setFocusPolicy(Qt::ClickFocus);
  // The container is a native child window; its siblings (the docks) need not be.
  QApplication::setAttribute(Qt::AA_DontCreateNativeWidgetSiblings);
  surface_ = new ViewportSurface(this);
  container_ = QWidget::createWindowContainer(surface_, this);
  container_->setObjectName(QStringLiteral("viewport.surface"));
  container_->setFocusPolicy(Qt::NoFocus);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(container_);
  clock_.start();
}

// The container deletes the surface (and its GL objects with their context current).
ViewportWidget::~ViewportWidget() = default;

void ViewportWidget::set_content(const RobotModel* model, int tcp_link, const Scene* scene) {
  model_ = model;
  tcp_link_ = tcp_link;
  scene_ = scene;
  content_dirty_ = true;
  frame_.reset();  // the old frame indexes the old robot's links
  surface_->update();
}

void ViewportWidget::show_frame(const render::FrameState& frame, const render::Camera& camera,
                                const render::VisualAids& aids) {
  frame_ = frame;
  camera_ = camera;
  aids_ = aids;
  surface_->update();
}

std::string ViewportWidget::shadows() const {
  return surface_->renderer_ ? render::to_string(surface_->renderer_->stats().shadows) : "";
}

double ViewportWidget::fps() { return fps_.fps(static_cast<double>(clock_.nsecsElapsed()) * 1e-9); }

QImage ViewportWidget::grab_frame() {
  if (!surface_->isExposed() || surface_->context() == nullptr) return {};
  surface_->makeCurrent();
  // What paintGL leaves in the window's buffer before the swap, read back.
  surface_->paintGL();
  const qreal dpr = surface_->devicePixelRatio();
  const int w = static_cast<int>(surface_->width() * dpr);
  const int h = static_cast<int>(surface_->height() * dpr);
  QImage image(w, h, QImage::Format_RGBA8888);
  QOpenGLFunctions* gl = surface_->context()->functions();
  gl->glBindFramebuffer(GL_FRAMEBUFFER, surface_->defaultFramebufferObject());
  gl->glPixelStorei(GL_PACK_ALIGNMENT, 4);
  gl->glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, image.bits());
  surface_->doneCurrent();
  return image.mirrored();  // GL's rows run bottom-up
}

}  // namespace scs::ui
