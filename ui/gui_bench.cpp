#include "ui/gui_bench.h"

#include <time.h>

#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QLabel>
#include <QSettings>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <numbers>

#include "core/common/quantile.h"
#include "ui/gui_main.h"
#include "ui/main_window.h"
#include "ui/task_dock.h"
#include "ui/viewport_widget.h"

namespace scs::ui {

namespace {

Diagnostic bench_error(const std::string& message) {
  Diagnostic d;
  d.file = "bench gui";
  d.message = message;
  return d;
}

double cpu_ms(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}
// CPU time of the calling thread: the GUI thread's own work, without the time it waits
// for events or for the rasteriser's worker threads.
double thread_cpu_ms() { return cpu_ms(CLOCK_THREAD_CPUTIME_ID); }
double process_cpu_ms() { return cpu_ms(CLOCK_PROCESS_CPUTIME_ID); }

// The QApplication of the bench, if it has to make one (GL needs an X display): nullptr if
// one exists, an error if there is no display to draw on.
Expected<std::unique_ptr<QApplication>> make_application() {
  if (QCoreApplication::instance() != nullptr) return std::unique_ptr<QApplication>();
  const char* display = std::getenv("DISPLAY");
  const char* qpa = std::getenv("QT_QPA_PLATFORM");
  const std::string platform = qpa != nullptr ? qpa : "";
  if (!platform.empty() && platform.rfind("xcb", 0) != 0) {
    return bench_error("needs the xcb platform with OpenGL (QT_QPA_PLATFORM is '" + platform +
                       "'); run under xvfb-run -a");
  }
  if (display == nullptr || *display == '\0') {
    return bench_error("no X display (DISPLAY is not set); run under xvfb-run -a");
  }
  set_default_surface_format();
  static int argc = 1;
  static char name[] = "scstudio";
  static char* argv[] = {name, nullptr};
  return std::make_unique<QApplication>(argc, argv);
}

// Spins the event loop for `ms` milliseconds of wall time.
void run_for_ms(int ms) {
  QEventLoop loop;
  QTimer::singleShot(ms, &loop, &QEventLoop::quit);
  loop.exec();
}

// Which docks a participant's session has in front of it, by control: the ones showing
// the running control are raised in their tab stacks.
std::vector<const char*> docks_to_raise(const GuiBenchOptions& o) {
  if (o.control == "classic" || o.control == "adaptive-dof") return {"dock.modes", "dock.plots"};
  if (o.control == "arbitration") return {"dock.arbitration", "dock.plots"};
  return {"dock.task", "dock.plots"};
}

// Starts the control the options ask for; an error text if it did not start.
std::string start_control(MainWindow& window, const GuiBenchOptions& o) {
  if (o.control.empty()) {
    if (o.template_name.empty()) return {};
    const QString name = QString::fromStdString(o.template_name);
    int index = window.task_dock().template_combo()->findData(name);
    if (index < 0) index = 1;  // a template file: any entry but "none"
    window.choose_template(index, name);
    if (!window.template_source()) return "template '" + o.template_name + "' did not start";
    return {};
  }
  if (o.control == "direct") {
    window.choose_control(0);
  } else if (o.control == "classic") {
    window.choose_control(1);
    if (!window.dof_source()) return "classic DoF control did not start";
  } else if (o.control == "adaptive-dof") {
    window.choose_control(2);
    if (!window.dof_source()) return "adaptive DoF control did not start";
  } else if (o.control == "arbitration") {
    window.choose_control(MainWindow::kArbitrationControl);
    if (!window.arbitration_source()) return "arbitration did not start";
  } else {
    return "unknown control '" + o.control +
           "' (expected direct, classic, adaptive-dof or arbitration)";
  }
  return {};
}

// The scripted user: holds W, A, S, D in turn (0.6 s each, 0.15 s apart), so the robot
// moves under every scheme (continuous axes, DoF modes, discrete arbitration steps).
class ScriptedKeys {
 public:
  explicit ScriptedKeys(KeyboardState& keyboard) : keyboard_(keyboard) { clock_.start(); }
  void tick() {
    static constexpr const char* kKeys[] = {"W", "A", "S", "D"};
    const double t_s = static_cast<double>(clock_.elapsed()) * 1e-3;
    const auto slot = static_cast<long long>(std::floor(t_s / 0.75));
    const bool down = t_s - static_cast<double>(slot) * 0.75 < 0.6;
    const char* key = kKeys[slot % 4];
    if (held_ != nullptr && (held_ != key || !down)) {
      keyboard_.set_key(held_, false);
      held_ = nullptr;
    }
    if (down && held_ == nullptr) {
      keyboard_.set_key(key, true);
      held_ = key;
    }
  }
  void release() {
    if (held_ != nullptr) keyboard_.set_key(held_, false);
    held_ = nullptr;
  }

 private:
  KeyboardState& keyboard_;
  QElapsedTimer clock_;
  const char* held_ = nullptr;
};

// Keeps the automaton driving: on again after a reset, and a new trial once the goal is
// reached (a participant's next trial), so the arm moves for the whole run.
// Returns true when it started a new trial.
bool keep_automaton_driving(MainWindow& window) {
  const std::shared_ptr<TemplateCommandSource>& source = window.template_source();
  if (!source || window.runner() == nullptr) return false;
  const TaskStatus s = source->status();
  if (s.goal_reached) {
    window.runner()->reset();
    return true;
  } else if (!s.autonomy_on && !source->autonomy_toggle_pending() && s.ticks > 0) {
    source->request_autonomy_toggle();
  }
  return false;
}

struct FrameRecord {
  double t_s;       // wall time since the measurement began
  double cpu_ms;    // GUI thread CPU time since the previous frame
  double paint_ms;  // the viewport's paintGL
};

void fill_window_facts(MainWindow& window, ViewportWidget& viewport, GuiBenchResult* r) {
  r->window_width_px = window.width();
  r->window_height_px = window.height();
  r->viewport_width_px = viewport.width();
  r->viewport_height_px = viewport.height();
  r->msaa_samples = viewport.msaa_samples();
  r->shadows = viewport.shadows();
  r->gl = viewport.gl_description();
  for (QDockWidget* d : window.findChildren<QDockWidget*>()) {
    const std::string name = d->windowTitle().toStdString();
    if (d->toggleViewAction()->isChecked()) r->docks_shown.push_back(name);
    if (d->isVisible() && !d->visibleRegion().isEmpty()) r->docks_visible.push_back(name);
  }
  const auto text = [&](const char* name) {
    const auto* label = window.statusBar()->findChild<QLabel*>(QString::fromLatin1(name));
    return label != nullptr ? label->text().toStdString() : std::string();
  };
  window.refresh_status();
  r->status_fps = text("status.fps");
  r->status_rtf = text("status.rtf");
}

// Shows the window at the bench's size with every dock, loads the scene and robot and
// starts the control; an error text if any of it failed.
std::string open_window(MainWindow& window, const GuiBenchOptions& options,
                        GuiBenchResult* result) {
  window.reset_layout();
  window.resize(options.width_px, options.height_px);
  window.show();
  window.load_startup_content();
  if (window.robot() == nullptr)
    return "the robot did not load: " + window.log_text().toStdString();
  if (const std::string e = start_control(window, options); !e.empty()) {
    return e + (result->errors.empty() ? std::string() : ": " + result->errors[0]);
  }
  for (const char* name : docks_to_raise(options)) {
    if (auto* d = window.findChild<QDockWidget*>(QString::fromLatin1(name))) d->raise();
  }
  result->control = options.control.empty()
                        ? options.template_name + (options.autonomy ? " + automaton" : " + keys")
                        : options.control;
  return {};
}

// What drives the window during the run: the automaton (kept on) or the scripted keys,
// and the camera's quarter orbit.
class Drivers {
 public:
  Drivers(MainWindow& window, const GuiBenchOptions& options, GuiBenchResult* result)
      : window_(window),
        keys_(window.keyboard()),
        total_s_(options.warmup_s + options.seconds),
        automaton_(options.control.empty() && !options.template_name.empty() && options.autonomy) {
    drive_.setInterval(50);
    QObject::connect(&drive_, &QTimer::timeout, [this, result] {
      if (!automaton_) {
        keys_.tick();
      } else if (keep_automaton_driving(window_)) {
        ++result->new_trials;
      }
    });
    drive_.start();
    orbit_clock_.start();
    orbit_.setInterval(10);
    QObject::connect(&orbit_, &QTimer::timeout, [this] { turn_camera(); });
    orbit_.start();
  }
  void stop() {
    drive_.stop();
    orbit_.stop();
    keys_.release();
  }

 private:
  void turn_camera() {
    const double target =
        0.5 * std::numbers::pi * static_cast<double>(orbit_clock_.elapsed()) * 1e-3 / total_s_;
    render::Camera c = window_.camera_controller().camera();
    c.orbit(target - orbited_rad_, 0.0);
    orbited_rad_ = target;
    window_.camera_controller().set_camera(c);
  }

  MainWindow& window_;
  ScriptedKeys keys_;
  double total_s_;
  bool automaton_;
  QTimer drive_, orbit_;
  QElapsedTimer orbit_clock_;
  double orbited_rad_ = 0.0;
};

struct Measurement {
  std::vector<FrameRecord> frames;
  double wall_s = 0.0;
  RunnerStatus before, after;
  double gui_cpu_s = 0.0;
  double process_cpu_s = 0.0;
};

// Every presented frame for `seconds`, with the GUI thread's CPU time since the previous.
Measurement measure(MainWindow& window, ViewportWidget& viewport, double seconds) {
  Measurement m;
  QElapsedTimer wall;
  double last_cpu_ms = thread_cpu_ms();
  const double gui_cpu0_ms = last_cpu_ms, process_cpu0_ms = process_cpu_ms();
  m.before = window.runner()->status();
  wall.start();
  const QMetaObject::Connection swapped =
      QObject::connect(&viewport, &ViewportWidget::frame_presented, [&] {
        const double cpu = thread_cpu_ms();
        m.frames.push_back({static_cast<double>(wall.nsecsElapsed()) * 1e-9, cpu - last_cpu_ms,
                            viewport.last_paint_ms()});
        last_cpu_ms = cpu;
      });
  run_for_ms(static_cast<int>(std::lround(seconds * 1e3)));
  QObject::disconnect(swapped);
  m.wall_s = static_cast<double>(wall.nsecsElapsed()) * 1e-9;
  m.after = window.runner()->status();
  m.gui_cpu_s = (thread_cpu_ms() - gui_cpu0_ms) * 1e-3;
  m.process_cpu_s = (process_cpu_ms() - process_cpu0_ms) * 1e-3;
  return m;
}

void summarise(const Measurement& m, double dt_s, double seconds, GuiBenchResult* r) {
  const int buckets = static_cast<int>(std::floor(seconds));
  r->frames_per_second.assign(static_cast<std::size_t>(buckets), 0);
  std::vector<double> cpu_ms, paint_ms;
  for (const FrameRecord& f : m.frames) {
    const auto b = static_cast<int>(std::floor(f.t_s));
    if (b < buckets) ++r->frames_per_second[static_cast<std::size_t>(b)];
    cpu_ms.push_back(f.cpu_ms);
    paint_ms.push_back(f.paint_ms);
  }
  const std::vector<double> per_second(r->frames_per_second.begin(), r->frames_per_second.end());
  r->frames = static_cast<int>(m.frames.size());
  r->fps = quantile(per_second, 0.5);
  r->fps_p10 = quantile(per_second, 0.1);
  r->busiest_frame_ms = cpu_ms.empty() ? 0.0 : *std::max_element(cpu_ms.begin(), cpu_ms.end());
  r->median_frame_busy_ms = quantile(cpu_ms, 0.5);
  r->median_paint_ms = quantile(paint_ms, 0.5);
  r->real_time_factor =
      static_cast<double>(m.after.ticks - m.before.ticks) * dt_s / (m.wall_s * m.after.speed);
  r->dropped_s = m.after.dropped_s - m.before.dropped_s;
  const double sim_cpu_s = m.after.cpu_s - m.before.cpu_s;
  r->process_cores = m.process_cpu_s / m.wall_s;
  r->gui_thread_cores = m.gui_cpu_s / m.wall_s;
  r->sim_thread_cores = sim_cpu_s / m.wall_s;
  r->other_threads_cores = std::max(0.0, m.process_cpu_s - m.gui_cpu_s - sim_cpu_s) / m.wall_s;
}

}  // namespace

Expected<GuiBenchResult> run_gui_bench(const GuiBenchOptions& options) {
  if (!(options.seconds >= 1.0) || !(options.warmup_s >= 0.0)) {
    return bench_error("need --seconds >= 1");
  }
  if (!options.control.empty() && !options.template_name.empty()) {
    return bench_error("--control and --template exclude each other: one command source drives");
  }
  auto made = make_application();
  if (!made) return made.error();
  const std::unique_ptr<QApplication> app = std::move(made.value());
  // The user's saved window state must not change what is measured, nor the bench the
  // user's: settings go to a directory of this run.
  const QTemporaryDir settings_dir;
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings_dir.path());

  GuiOptions gui;
  gui.robot = options.robot;
  gui.scene = options.scene;
  gui.viewport = GuiOptions::ViewportKind::kOpenGl;
  MainWindow window(gui);
  GuiBenchResult result;
  window.set_error_reporter([&result](const QString& title, const QString& text) {
    result.errors.push_back(title.toStdString() + ": " + text.toStdString());
  });
  auto* viewport = dynamic_cast<ViewportWidget*>(&window.viewport());
  if (viewport == nullptr) return bench_error("the window has no OpenGL viewport");
  if (const std::string e = open_window(window, options, &result); !e.empty()) {
    return bench_error(e);
  }
  Drivers drivers(window, options, &result);
  run_for_ms(static_cast<int>(std::lround(options.warmup_s * 1e3)));
  const Measurement m = measure(window, *viewport, options.seconds);
  drivers.stop();
  summarise(m, window.runner()->dt_s(), options.seconds, &result);
  fill_window_facts(window, *viewport, &result);
  return result;
}

}  // namespace scs::ui
