#include "ui/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QUrl>
#include <algorithm>
#include <cmath>
#include <utility>

#include "core/input/sdl_gamepad.h"
#include "ui/arbitration_dock.h"
#include "ui/automaton_plot_dock.h"
#include "ui/camera_input.h"
#include "ui/code_editor.h"
#include "ui/control_modes_dock.h"
#include "ui/input_dock.h"
#include "ui/keyboard_input.h"
#include "ui/main_window_common.h"
#include "ui/sim_frame.h"
#include "ui/study_dock.h"
#include "ui/template_editor_dock.h"
#include "ui/viewport.h"
#include "ui/viewport_placeholder.h"
#include "ui/viewport_widget.h"

namespace scs::ui {

namespace {

const QString kAppTitle = QStringLiteral("Shared Control Studio");
// The viewport's rate while the participant's screen shows a study trial: the
// experimenter's monitor of it.
constexpr double kMonitorViewHz = 10.0;

// Text for docks whose panels arrive in later issues: says what will be there, fakes nothing.
QWidget* make_pending_panel(const QString& text) {
  auto* label = new QLabel(text);
  label->setWordWrap(true);
  label->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  label->setMargin(8);
  label->setEnabled(false);  // greyed: nothing to interact with yet
  return label;
}

// Platforms without OpenGL windows, where QOpenGLWidget would crash.
bool platform_lacks_opengl() {
  const QString platform = QGuiApplication::platformName();
  return platform == QLatin1String("offscreen") || platform == QLatin1String("minimal");
}

}  // namespace

bool study_blocks(MainWindow& window, const QString& what) {
  if (!window.study_dock().session_running()) return false;
  const QString text = MainWindow::tr(
                           "%1 is blocked while a study session runs: the trial's task is the "
                           "protocol's. Pause or abort the trial in the Study dock.")
                           .arg(what);
  window.statusBar()->showMessage(text, 8000);
  window.log(LogLevel::kWarning, text);
  return true;
}

MainWindow::MainWindow(Session& session, const GuiOptions& options, QWidget* parent)
    : MainWindow(nullptr, &session, options, parent) {}

MainWindow::MainWindow(const GuiOptions& options, QWidget* parent)
    : MainWindow(std::make_unique<Session>(std::make_shared<InputPipeline>()), nullptr, options,
                 parent) {}

MainWindow::MainWindow(std::unique_ptr<Session> own_session, Session* session,
                       const GuiOptions& options, QWidget* parent)
    : QMainWindow(parent),
      options_(options),
      own_session_(std::move(own_session)),
      session_(session != nullptr ? session : own_session_.get()) {
  setObjectName(QStringLiteral("main_window"));
  setWindowTitle(kAppTitle);
  setAcceptDrops(true);
  // Tabs on top read better for the stacked side panels than the default bottom tabs.
  setTabPosition(Qt::AllDockWidgetAreas, QTabWidget::North);
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks |
                 QMainWindow::AllowNestedDocks);

  error_reporter_ = [this](const QString& title, const QString& text) {
    QMessageBox::critical(this, title, text);
  };
  file_chooser_ = [this](const QString& caption, const QString& dir, const QString& filter) {
    return QFileDialog::getOpenFileName(this, caption, dir, filter);
  };
  save_file_chooser_ = [this](const QString& caption, const QString& dir, const QString& filter) {
    return QFileDialog::getSaveFileName(this, caption, dir, filter);
  };

  // The pipeline before the docks (the Input dock shows it); its devices after them (they
  // log).
  input_ = session_->input();
  keyboard_ = std::make_shared<KeyboardState>();
  input_->add_source(keyboard_);
  create_viewport(options);
  create_docks();
  create_actions_and_menus();
  create_status_bar();
  update_simulation_actions();
  restore_settings();
  create_input();
  session_->set_listener(this);
  // The arbitration task's agent a_R: the shipped DQN (§IV-B), loaded once at start; if its
  // weights cannot be used, the greedy policy, and the log says why.
  if (!session_->reach_agent()) {
    if (const Expected<void> agent = session_->load_reach_agent(); !agent) {
      log(LogLevel::kWarning, tr("The arbitration agent (DQN) could not be loaded, the greedy "
                                 "policy stands in: %1")
                                  .arg(qstr(agent.error().str())));
    }
  }

  // Explicit --package-path entries win over ROS_PACKAGE_PATH (PackageMap's rule).
  UrdfLoadOptions& load_options = session_->urdf_options();
  load_options.packages = PackageMap::from_environment();
  for (const std::string& spec : options.package_paths) {
    if (const auto added = load_options.packages.add_spec(spec); !added) {
      log(LogLevel::kWarning,
          tr("Ignoring package path '%1': %2").arg(qstr(spec), qstr(added.error().message)));
    }
  }

  // The display loop reads the sim's latest snapshot at screen rate; the status bar at 4 Hz.
  display_timer_ = new QTimer(this);
  display_timer_->setTimerType(Qt::PreciseTimer);
  display_timer_->setInterval(kDisplayIntervalMs);
  connect(display_timer_, &QTimer::timeout, this, &MainWindow::display_tick);
  display_timer_->start();
  status_timer_ = new QTimer(this);
  status_timer_->setInterval(kStatusIntervalMs);
  connect(status_timer_, &QTimer::timeout, this, &MainWindow::refresh_status);
  status_timer_->start();
  // A session that already runs something: show it.
  if (session_->scene() != nullptr) scene_changed();
  if (session_->robot() != nullptr) robot_changed();
  show_scheme();
}

// An own session's runner stops (and joins) before anything it could touch goes away; an
// application's session just stops reporting to this window.
MainWindow::~MainWindow() {
  session_->set_listener(nullptr);
  // A running study session ends (aborted) while the session it drives is still there.
  delete study_dock_;
  study_dock_ = nullptr;
  own_session_.reset();
}

void MainWindow::create_viewport(const GuiOptions& options) {
  const bool use_gl =
      options.viewport == GuiOptions::ViewportKind::kOpenGl ||
      (options.viewport == GuiOptions::ViewportKind::kAuto && !platform_lacks_opengl());
  if (use_gl) {
    auto* gl = new ViewportWidget(this);
    viewport_ = gl;
  } else {
    viewport_ = new ViewportPlaceholder(this);
  }
  setCentralWidget(viewport_->widget());
  new CameraInput(&camera_, viewport_->widget());  // owned by the widget
  viewport_->set_frame_callback([this] { on_frame_drawn(); });
  viewport_->set_message_callback(
      [this](LogLevel level, const QString& text) { log(level, text); });
  viewport_->set_content(nullptr, -1, nullptr);
  // The keyboard drives the robot where the user looks: the viewport takes the focus on a
  // click (CameraInput) and has it from the start.
  viewport_->widget()->setFocusPolicy(Qt::ClickFocus);
  viewport_->widget()->setFocus(Qt::OtherFocusReason);
}

void MainWindow::create_input() {
  keyboard_input_ = new KeyboardInput(keyboard_, this, viewport_->widget());
  // Gamepads are a bonus, never a requirement: without SDL the keyboard still drives.
  Expected<std::unique_ptr<SdlGamepadSource>> sdl = SdlGamepadSource::create();
  if (sdl.ok()) {
    gamepads_ = std::move(sdl).value();
    input_->add_source(gamepads_);
  } else {
    log(LogLevel::kWarning, tr("Gamepads are unavailable (%1); the keyboard still works")
                                .arg(qstr(sdl.error().message)));
  }
  for (const char* name : {"gamepad", "keyboard"}) {
    Expected<Bindings> b = load_shipped_bindings(name);
    if (!b.ok()) {
      log(LogLevel::kWarning,
          tr("No default %1 bindings: %2").arg(QString::fromLatin1(name), qstr(b.error().str())));
      continue;
    }
    const std::string source = b->source;
    input_dock_->set_bindings(std::move(b).value(), source);
  }
  // The keyboard is always there: its bindings are what the editor shows first.
  if (input_dock_->bindings(DeviceKind::kKeyboard) != nullptr) {
    input_dock_->set_edited_kind(DeviceKind::kKeyboard);
  }
  connect(input_dock_, &InputDock::bindings_changed, this, [this] { refresh_status(); });
  input_timer_ = new QTimer(this);
  input_timer_->setInterval(kInputIntervalMs);
  connect(input_timer_, &QTimer::timeout, this, &MainWindow::input_tick);
  input_timer_->start();
}

void MainWindow::create_docks() {
  log_view_ = new LogView;
  task_dock_ = new TaskDock;
  connect(task_dock_, &TaskDock::template_chosen, this,
          [this](int index, const QString& name) { choose_template(index, name); });
  // Template authoring: the engine enters the state at the sim thread's next tick.
  connect(task_dock_, &TaskDock::jump_requested, this, [this](const QString& state, bool run) {
    if (!template_source() || study_blocks(*this, run ? tr("Run From Here") : tr("A state jump")))
      return;
    (void)template_source()->request_jump(state.toStdString(), run);
    log(LogLevel::kInfo,
        run ? tr("Run the automaton from state %1").arg(state) : tr("Jump to state %1").arg(state));
  });
  add_dock("dock.task", tr("Task"), task_dock_);
  add_dock("dock.autonomy", tr("Autonomy"),
           make_pending_panel(tr("Automaton settings (autonomy level) will appear here.")));
  // Classic cardinal modes or adaptive DoF control, with the smart-glasses panel.
  control_modes_ = new ControlModesDock;
  connect(control_modes_, &ControlModesDock::control_chosen, this,
          [this](int choice) { choose_control(choice); });
  add_dock("dock.modes", tr("Control Modes"), control_modes_);
  // The reach-and-grasp task with adaptive arbitration: method, goal, beta/e_x, trials.
  arbitration_dock_ = new ArbitrationDock;
  connect(arbitration_dock_, &ArbitrationDock::run_toggled, this, [this](bool on) {
    choose_control(on ? kArbitrationControl : ControlModesDock::kDirect);
  });
  connect(arbitration_dock_, &ArbitrationDock::method_chosen, this, [this](int m) {
    const auto method = static_cast<arb::ArbitrationMethod>(m);
    // Without a running task: remembered by the selector for the next start.
    if (!arbitration_source()) return;
    session_->set_arbitration_method(method);
    log(LogLevel::kInfo, tr("Arbitration method: %1 (from the next step)")
                             .arg(QString::fromUtf8(arb::arbitration_method_label(method))));
  });
  add_dock("dock.arbitration", tr("Arbitration"), arbitration_dock_);
  // The live plots of the running trial: user and automaton commands, kappa, the loss.
  automaton_plot_ = new AutomatonPlotDock;
  add_dock("dock.plots", tr("Plots"), automaton_plot_);
  add_dock("dock.study", tr("Study"), create_study_dock());
  QDockWidget* editor = add_dock("dock.editor", tr("Template Editor"), create_template_editor());
  connect(template_editor_, &TemplateEditorDock::title_changed, editor, [editor](const QString& t) {
    editor->setWindowTitle(MainWindow::tr("Template Editor — %1").arg(t));
  });
  add_dock("dock.log", tr("Log"), log_view_);
  InputDock::Hooks hooks;
  hooks.log = [this](LogLevel level, const QString& text) { log(level, text); };
  hooks.report_error = [this](const QString& title, const QString& text) {
    report_error(title, text);
  };
  hooks.open_file = [this](const QString& caption, const QString& dir, const QString& filter) {
    return file_chooser_ ? file_chooser_(caption, dir, filter) : QString();
  };
  hooks.save_file = [this](const QString& caption, const QString& dir, const QString& filter) {
    return save_file_chooser_ ? save_file_chooser_(caption, dir, filter) : QString();
  };
  input_dock_ = new InputDock(input_, std::move(hooks));
  add_dock("dock.input", tr("Input"), input_dock_);
  reset_layout();
}

QWidget* MainWindow::create_template_editor() {
  TemplateEditorDock::Hooks hooks;
  hooks.running = [this] { return session_->template_source(); };
  hooks.scene_objects = [this] {
    std::vector<std::string> names;
    if (const Scene* scene = session_->scene()) {
      for (const SceneObject& o : scene->objects) names.push_back(o.name);
    }
    return names;
  };
  hooks.robot_id = [this] {
    const Robot* robot = session_->robot();
    return robot != nullptr ? robot->spec.id : std::string();
  };
  hooks.world = [this]() -> std::optional<sct::WorldState> {
    const std::shared_ptr<const SimSnapshot> snap = runner() ? runner()->snapshot() : nullptr;
    if (!snap || snap->X_WL.empty()) return std::nullopt;
    sct::WorldState w;  // what the viewport shows: the latest tick's poses
    w.t_s = snap->sample.t_s;
    w.X_WB = snap->X_WL.front();  // the root link is the base
    w.X_WT = snap->sample.X_WT;
    w.X_WO = snap->X_WO;
    w.grasped_object = snap->sample.grasped_object;
    return w;
  };
  hooks.open_file = [this](const QString& caption, const QString& dir, const QString& filter) {
    return file_chooser_ ? file_chooser_(caption, dir, filter) : QString();
  };
  hooks.save_file = [this](const QString& caption, const QString& dir, const QString& filter) {
    return save_file_chooser_ ? save_file_chooser_(caption, dir, filter) : QString();
  };
  hooks.log = [this](LogLevel level, const QString& text) { log(level, text); };
  template_editor_ = new TemplateEditorDock(std::move(hooks));
  return template_editor_;
}

QDockWidget* MainWindow::add_dock(const char* object_name, const QString& title, QWidget* content) {
  auto* dock = new QDockWidget(title, this);
  // The objectName is the key saveState()/restoreState() use: never rename without
  // bumping kLayoutVersion.
  dock->setObjectName(QString::fromLatin1(object_name));
  dock->setWidget(content);
  docks_.append(dock);
  return dock;
}

void MainWindow::reset_layout() {
  // Re-adding every dock is more reliable than restoring a state captured before the
  // window was ever shown (its sizes are not laid out yet).
  const auto dock = [this](const char* name) {
    return findChild<QDockWidget*>(QString::fromLatin1(name), Qt::FindDirectChildrenOnly);
  };
  for (QDockWidget* d : std::as_const(docks_)) {
    d->setFloating(false);
    removeDockWidget(d);
  }
  addDockWidget(Qt::LeftDockWidgetArea, dock("dock.task"));
  tabifyDockWidget(dock("dock.task"), dock("dock.autonomy"));
  tabifyDockWidget(dock("dock.autonomy"), dock("dock.modes"));
  tabifyDockWidget(dock("dock.modes"), dock("dock.arbitration"));
  addDockWidget(Qt::RightDockWidgetArea, dock("dock.plots"));
  tabifyDockWidget(dock("dock.plots"), dock("dock.study"));
  tabifyDockWidget(dock("dock.study"), dock("dock.editor"));
  tabifyDockWidget(dock("dock.editor"), dock("dock.input"));
  addDockWidget(Qt::BottomDockWidgetArea, dock("dock.log"));
  for (QDockWidget* d : std::as_const(docks_)) d->show();
  dock("dock.task")->raise();
  dock("dock.plots")->raise();
  resizeDocks({dock("dock.task"), dock("dock.plots")}, {280, 320}, Qt::Horizontal);
  resizeDocks({dock("dock.log")}, {160}, Qt::Vertical);
}

void MainWindow::show_template_editor() {
  QDockWidget* d =
      findChild<QDockWidget*>(QStringLiteral("dock.editor"), Qt::FindDirectChildrenOnly);
  if (d == nullptr) return;
  d->show();
  d->raise();
  // An empty editor opens the running template: what the author wants to change.
  if (template_editor_->editor()->document()->isEmpty() && template_source()) {
    (void)template_editor_->open_running();
  }
  template_editor_->editor()->setFocus(Qt::ShortcutFocusReason);
}

void MainWindow::update_simulation_actions() {
  // Nothing to simulate without a robot; stepping only makes sense while paused.
  const bool have_robot = session_->robot() != nullptr;
  pause_action_->setEnabled(have_robot);
  reset_action_->setEnabled(have_robot);
  step_action_->setEnabled(have_robot && pause_action_->isChecked());
  const auto index =
      std::find(std::begin(kSpeeds), std::end(kSpeeds), session_->speed()) - std::begin(kSpeeds);
  faster_action_->setEnabled(index + 1 < static_cast<long>(std::size(kSpeeds)));
  slower_action_->setEnabled(index > 0);
}

void MainWindow::set_speed(double speed) {
  session_->set_speed(speed);
  if (QAction* a = findChild<QAction*>(speed_action_name(speed))) a->setChecked(true);
  update_simulation_actions();
  statusBar()->showMessage(tr("Simulation speed %1").arg(speed_text(speed)), 2000);
  refresh_status();
}

void MainWindow::change_speed(int direction) {
  const auto* it = std::find(std::begin(kSpeeds), std::end(kSpeeds), session_->speed());
  const auto index = std::clamp<long>((it - std::begin(kSpeeds)) + direction, 0,
                                      static_cast<long>(std::size(kSpeeds)) - 1);
  set_speed(kSpeeds[index]);
}

void MainWindow::update_title() {
  const RobotModel* r = robot();
  setWindowTitle(r != nullptr ? qstr(r->name) + QStringLiteral(" — ") + kAppTitle : kAppTitle);
}

const RobotModel* MainWindow::robot() const {
  return session_->robot() != nullptr ? &session_->robot()->model : nullptr;
}
const Scene* MainWindow::scene_model() const { return session_->scene(); }
QString MainWindow::robot_file() const { return qstr(session_->robot_source()); }
QString MainWindow::scene() const {
  return session_->scene() != nullptr ? qstr(session_->scene()->name) : QString();
}

void MainWindow::set_error_reporter(ErrorReporter reporter) {
  error_reporter_ = std::move(reporter);
}

void MainWindow::set_file_chooser(FileChooser chooser) { file_chooser_ = std::move(chooser); }

void MainWindow::set_save_file_chooser(FileChooser chooser) {
  save_file_chooser_ = std::move(chooser);
}

void MainWindow::set_runner_clock(std::shared_ptr<Clock> clock) {
  session_->set_clock(std::move(clock));
}

void MainWindow::report_error(const QString& title, const QString& text) {
  if (error_reporter_) error_reporter_(title, text);
}

void MainWindow::log(LogLevel level, const QString& text) {
  log_view_->append_message(level, text);
}

QString MainWindow::log_text() const { return log_view_->toPlainText(); }

// --- loading -------------------------------------------------------------------------------

bool MainWindow::report_load_failure(const Diagnostic& error, const QString& what,
                                     const QString& file) {
  const QString title =
      what == QLatin1String("robot") ? tr("Could not load robot") : tr("Could not load scene");
  // A name nobody knows is no file's problem: its message says what there is instead.
  const QString diagnostic = qstr(error.file.empty() ? error.message : error.str());
  log(LogLevel::kError, tr("%1: %2").arg(title, diagnostic));
  statusBar()->showMessage(tr("%1 from %2").arg(title, file), 5000);
  QString text = diagnostic;
  if (what == QLatin1String("robot") && robot() != nullptr) {
    text += QStringLiteral("\n\n") +
            tr("The robot loaded before (%1) is still loaded.").arg(qstr(robot()->name));
  } else if (what == QLatin1String("scene") && scene_model() != nullptr) {
    text +=
        QStringLiteral("\n\n") + tr("The scene loaded before (%1) is still loaded.").arg(scene());
  }
  report_error(title, text);
  return false;
}

bool MainWindow::robot_loaded_from(const Expected<void>& result, const QString& file) {
  if (!result) return report_load_failure(result.error(), QStringLiteral("robot"), file);
  const RobotModel& model = *robot();
  const QString name = qstr(model.name);
  const QString source = robot_file();
  log(LogLevel::kInfo, tr("Loaded robot %1 (%2 DoF) from %3").arg(name).arg(model.dof).arg(source));
  for (const std::string& warning : model.warnings) {
    // The loader's own warnings start with file:line already; urdfdom's do not.
    const QString w = qstr(warning);
    log(LogLevel::kWarning, w.startsWith(source) ? w : tr("%1: %2").arg(source, w));
  }
  statusBar()->showMessage(tr("Loaded robot %1").arg(name), 5000);
  Q_EMIT robot_loaded(name);
  return true;
}

bool MainWindow::scene_loaded_from(const Expected<void>& result, const QString& file) {
  if (!result) return report_load_failure(result.error(), QStringLiteral("scene"), file);
  log(LogLevel::kInfo, tr("Loaded scene %1 (%2 objects) from %3")
                           .arg(scene())
                           .arg(scene_model()->objects.size())
                           .arg(qstr(session_->scene_source())));
  statusBar()->showMessage(tr("Loaded scene %1").arg(scene()), 5000);
  Q_EMIT scene_loaded(scene());
  return true;
}

bool MainWindow::load_robot_file(const QString& path) {
  if (study_blocks(*this, tr("Loading a robot"))) return false;
  return robot_loaded_from(session_->load_robot_file(path.toStdString()), path);
}

bool MainWindow::load_robot(const QString& id_or_path) {
  if (study_blocks(*this, tr("Loading a robot"))) return false;
  for (const Diagnostic& d : RobotRegistry::builtin().errors()) {
    log(LogLevel::kWarning, tr("Skipped robot: %1").arg(qstr(d.str())));
  }
  return robot_loaded_from(session_->load_robot(id_or_path.toStdString()), id_or_path);
}

bool MainWindow::load_scene_file(const QString& path) {
  if (study_blocks(*this, tr("Loading a scene"))) return false;
  return scene_loaded_from(session_->load_scene_file(path.toStdString()), path);
}

bool MainWindow::load_scene(const QString& name_or_path) {
  if (study_blocks(*this, tr("Loading a scene"))) return false;
  return scene_loaded_from(session_->load_scene(name_or_path.toStdString()), name_or_path);
}

void MainWindow::robot_changed() {
  const Robot& r = *session_->robot();
  shown_snapshot_.reset();  // a new runner
  frame_dirty_ = true;
  update_autonomy();  // a runner to apply the requests: the action is enabled
  viewport_->set_content(&r.model, r.tcp_link, scene_model());
  frame_home();
  update_title();
  update_simulation_actions();
  display_tick();
  refresh_status();
}

void MainWindow::scene_changed() {
  shown_snapshot_.reset();
  frame_dirty_ = true;
  const Robot* r = session_->robot();
  viewport_->set_content(robot(), r != nullptr ? r->tcp_link : -1, scene_model());
  if (r == nullptr) frame_home();
  display_tick();
  refresh_status();
}

// --- the control scheme ----------------------------------------------------------------------

void MainWindow::choose_control(int choice) {
  if (study_blocks(*this, tr("Changing the control scheme"))) {
    show_scheme();  // the menu and the docks show what still drives
    return;
  }
  const bool had_template = session_->scheme().kind == SchemeKind::kTemplate;
  SchemeSpec spec;
  if (choice == kArbitrationControl) {
    spec.kind = SchemeKind::kArbitration;
    spec.method = arbitration_dock_->method();
  } else if (choice == ControlModesDock::kClassic || choice == ControlModesDock::kAdaptive) {
    spec.kind = choice == ControlModesDock::kAdaptive ? SchemeKind::kAdaptiveDof
                                                      : SchemeKind::kClassicModes;
  } else if (had_template) {
    // "Direct" of the Control Modes dock: no DoF scheme; the template keeps driving.
    log(LogLevel::kInfo, tr("Control: direct teleoperation"));
    show_scheme();
    return;
  }
  // A fresh source each time: a new run, counters from zero. One command source drives.
  if (const Expected<void> chosen = session_->choose_scheme(spec); !chosen) {
    const QString diagnostic = qstr(chosen.error().str());
    log(LogLevel::kError, tr("Could not start arbitration: %1").arg(diagnostic));
    report_error(tr("Could not start arbitration"), diagnostic);  // the scheme before stays
    show_scheme();
    return;
  }
  if (had_template) log(LogLevel::kInfo, tr("Template: none (direct teleoperation)"));
  switch (spec.kind) {
    case SchemeKind::kArbitration:
      log(LogLevel::kInfo,
          tr("Control: arbitration, reach and grasp (%1, seed %2; W/S, A/D, R/F one step, C "
             "grasps, O lets go)")
              .arg(QString::fromUtf8(arb::arbitration_method_label(spec.method)))
              .arg(arbitration_source()->settings().seed));
      break;
    case SchemeKind::kAdaptiveDof:
      log(LogLevel::kInfo, tr("Control: adaptive DoF (accept: Space / pad A, cardinal fallback: "
                              "X / pad B)"));
      break;
    case SchemeKind::kClassicModes:
      log(LogLevel::kInfo,
          tr("Control: classic cardinal modes (next mode: Tab / pad right shoulder)"));
      break;
    default:
      log(LogLevel::kInfo, tr("Control: direct teleoperation"));
      break;
  }
}

void MainWindow::choose_template(int index, const QString& name) {
  if (study_blocks(*this, tr("Changing the template"))) {
    task_dock_->select_template(template_index_);  // the previous choice stays
    return;
  }
  if (index <= 0 || name.isEmpty()) {
    // "None" ends a running template; a DoF scheme or the arbitration keeps driving.
    if (session_->scheme().kind == SchemeKind::kTemplate) (void)session_->choose_scheme({});
    template_index_ = 0;
    log(LogLevel::kInfo, tr("Template: none (direct teleoperation)"));
    return;
  }
  // A fresh source each time: the template starts again in its initial state.
  const Expected<void> chosen =
      session_->choose_scheme({SchemeKind::kTemplate, name.toStdString(), {}});
  if (!chosen) {
    const QString diagnostic = qstr(chosen.error().str());
    log(LogLevel::kError, tr("Could not load template %1: %2").arg(name, diagnostic));
    report_error(tr("Could not load template"), diagnostic);
    task_dock_->select_template(template_index_);  // the previous choice stays
    return;
  }
  template_index_ = index;
  log(LogLevel::kInfo, tr("Template: %1").arg(name));
}

void MainWindow::scheme_changed() {
  if (session_->scheme().kind != SchemeKind::kTemplate && template_index_ != 0) {
    template_index_ = 0;
    task_dock_->select_template(0);
  }
  show_scheme();
}

void MainWindow::show_scheme() {
  int shown = ControlModesDock::kDirect;
  switch (session_->scheme().kind) {
    case SchemeKind::kArbitration:
      shown = kArbitrationControl;
      break;
    case SchemeKind::kAdaptiveDof:
      shown = ControlModesDock::kAdaptive;
      break;
    case SchemeKind::kClassicModes:
      shown = ControlModesDock::kClassic;
      break;
    default:
      break;
  }
  control_modes_->select(shown == kArbitrationControl ? -1 : shown);  // none of its three
  if (control_group_ != nullptr) control_group_->actions().at(shown)->setChecked(true);
  control_modes_->show_status(nullptr);
  shown_dof_ticks_ = -1;
  arbitration_dock_->set_source(arbitration_source());
  if (template_source().get() != shown_template_) {
    shown_template_ = template_source().get();
    task_dock_->set_source(template_source());
    automaton_plot_->set_source(template_source());  // a new template, a new plot
  }
  update_autonomy();
  // The next frame carries the new scheme's cues (none yet), even while paused.
  shown_snapshot_.reset();
  frame_dirty_ = true;
}

void MainWindow::load_startup_content() {
  startup_load_begin_s_ = seconds_since_process_start();
  // The scene first, so the robot's runner is built once, in its scene.
  if (!options_.scene.empty()) load_scene(qstr(options_.scene));
  if (!options_.robot.empty()) load_robot(qstr(options_.robot));
  if (!options_.template_name.empty()) {
    const int index = task_dock_->template_combo()->findData(qstr(options_.template_name));
    if (index > 0) {
      task_dock_->select_template(index);
      choose_template(index, qstr(options_.template_name));
    } else {
      log(LogLevel::kError, tr("No shipped template '%1'").arg(qstr(options_.template_name)));
    }
  }
  startup_load_end_s_ = seconds_since_process_start();
  open_startup_study();
}

void MainWindow::frame_home() {
  // Frame the robot at home: the box around its link frames, with a margin for the link
  // bodies around them and some of the workspace in front.
  Eigen::Vector3d focus(0.3, 0.0, 0.3);
  double size_m = 1.2;
  if (runner() != nullptr) {
    const std::shared_ptr<const SimSnapshot> s = runner()->snapshot();
    if (!s->X_WL.empty()) {
      Eigen::AlignedBox3d box(s->sample.X_WT.translation());
      for (const Eigen::Isometry3d& X : s->X_WL) box.extend(X.translation());
      box.min() -= Eigen::Vector3d::Constant(0.1);
      box.max() += Eigen::Vector3d::Constant(0.1);
      focus = box.center();
      size_m = std::max(1.0, 1.25 * box.sizes().norm());
    }
  } else if (const Scene* scene = scene_model()) {
    focus = scene->X_WB ? Eigen::Vector3d(scene->X_WB->translation()) : Eigen::Vector3d::Zero();
  }
  camera_.set_home(focus, size_m);
  camera_.apply_preset(render::CameraPreset::kIso);
}

// --- display and status ---------------------------------------------------------------------

void MainWindow::display_tick() {
  // While the participant's screen shows the trial, this view is the experimenter's
  // monitor: a few frames a second, so the participant's view and the simulation get the
  // machine (two full-rate views halve both on a software rasteriser).
  if (study_dock_ != nullptr && study_dock_->participant_view_active() &&
      seconds_since_process_start() - last_show_s_ < 1.0 / kMonitorViewHz) {
    return;
  }
  bool changed = frame_dirty_;
  if (runner() != nullptr) {
    std::shared_ptr<const SimSnapshot> snapshot = runner()->snapshot();
    if (snapshot != shown_snapshot_) {
      render::FrameState next = frame_from_snapshot(*snapshot);
      if (template_source()) add_task_overlay(template_source()->status(), &next);
      // The arrows only: the Control Modes dock reads the whole status at its own rate.
      if (dof_source()) next.dof_arrows = dof_source()->arrows();
      shown_snapshot_ = std::move(snapshot);
      // A still robot in a still scene draws the same picture: no frame for it.
      if (!frame_ || frame_dirty_ || !same_picture(next, *frame_)) {
        frame_ = std::move(next);
        changed = true;
      }
    }
  } else if (frame_dirty_) {
    frame_ = scene_model() != nullptr ? frame_from_scene(*scene_model()) : render::FrameState{};
  }
  frame_dirty_ = false;
  if (!frame_) return;
  if (runner() != nullptr) camera_.update_follow(frame_->X_WT);
  // Unchanged picture, no frame: a paused sim costs no rendering.
  if (!changed && camera_.revision() == shown_camera_revision_ &&
      aids_revision_ == shown_aids_revision_) {
    return;
  }
  shown_camera_revision_ = camera_.revision();
  shown_aids_revision_ = aids_revision_;
  last_show_s_ = seconds_since_process_start();
  viewport_->show_frame(*frame_, camera_.camera(), aids_);
}

void MainWindow::on_frame_drawn() {
  if (first_frame_logged_ || robot() == nullptr) return;
  first_frame_logged_ = true;
  const double t = seconds_since_process_start();
  QString text = tr("First frame after %1 s (since the process started").arg(t, 0, 'f', 2);
  // Where the time went, for whoever has to make startup faster.
  if (startup_load_end_s_ > 0.0) {
    text += tr("; loading the scene and robot took %1–%2 s, the renderer the rest")
                .arg(startup_load_begin_s_, 0, 'f', 2)
                .arg(startup_load_end_s_, 0, 'f', 2);
  }
  log(LogLevel::kInfo, text + QStringLiteral(")"));
  Q_EMIT first_frame(t);
}

void MainWindow::refresh_status() {
  const auto label = [this](const char* name) {
    return statusBar()->findChild<QLabel*>(QString::fromLatin1(name));
  };
  QLabel* time = label("status.simtime");
  QLabel* rtf = label("status.rtf");
  QLabel* fps = label("status.fps");
  QLabel* input = label("status.input");
  if (runner() == nullptr) {
    time->setText(kPlaceholder);
    rtf->setText(kPlaceholder);
    input->setText(kPlaceholder);
  } else {
    const RunnerStatus s = runner()->status();
    time->setText(tr("t = %1 s").arg(s.sim_time_s, 0, 'f', 2));
    QString text;
    if (s.paused) {
      text = tr("paused");
    } else {
      text = tr("RTF %1").arg(s.real_time_factor, 0, 'f', 2);
      if (s.speed != 1.0) text += QStringLiteral(" (") + speed_text(s.speed) + QStringLiteral(")");
      // Falling behind means the machine cannot keep up: say so, do not hide it.
      if (s.behind) text += tr(" behind");
    }
    rtf->setText(text);
    rtf->setToolTip(tr("Real-time factor (simulated time / wall time); speed %1%2")
                        .arg(speed_text(s.speed),
                             s.dropped_s > 0.0
                                 ? tr("; %1 s dropped to keep up").arg(s.dropped_s, 0, 'f', 2)
                                 : QString()));
    const InputStatus input_status = input_->status();
    input->setText(input_dock_->device_summary(input_status));
    input->setToolTip(
        tr("Active input devices and bindings:\n%1").arg(input_dock_->bindings_summary()));
    for (const SimEvent& e : runner()->take_events()) {
      log(e.kind == SimEvent::Kind::kStateRestored || e.kind == SimEvent::Kind::kInputRejected
              ? LogLevel::kWarning
              : LogLevel::kInfo,
          tr("t = %1 s: %2")
              .arg(static_cast<double>(e.step) * runner()->dt_s(), 0, 'f', 3)
              .arg(qstr(e.message)));
    }
    if (s.last_error != logged_runner_error_) {
      logged_runner_error_ = s.last_error;
      if (!s.last_error.empty()) log(LogLevel::kError, qstr(s.last_error));
    }
  }
  if (robot() == nullptr && scene_model() == nullptr) {
    fps->setText(kPlaceholder);
  } else if (seconds_since_process_start() - last_show_s_ > 1.0) {
    // Nothing changed for a second (paused, camera still): no frames is right, not slow.
    fps->setText(tr("idle"));
  } else {
    fps->setText(tr("%1 FPS").arg(qRound(viewport_->fps())));
  }
}

// --- input -----------------------------------------------------------------------------------

void MainWindow::input_tick() {
  for (const Action a : input_->take_pressed_actions()) handle_input_action(a);
  for (const InputNotice& n : input_->take_notices()) handle_input_notice(n);
  if (gamepads_) {
    for (const std::string& m : gamepads_->take_messages()) {
      const bool info =
          m.starts_with("connected ") || m.starts_with("disconnected ") ||
          (m.starts_with("mappings: ") && m.find("bad line") == std::string::npos &&
           m.find("not found") == std::string::npos && m.find("cannot") == std::string::npos);
      log(info ? LogLevel::kInfo : LogLevel::kWarning, tr("Gamepads: %1").arg(qstr(m)));
    }
  }
  const InputStatus status = input_->status();
  update_input_banner(status.frame);
  input_dock_->update_status(status);
  update_autonomy();
  if (dof_source()) refresh_control_modes();
  // The reach task's trials each start from a fresh scene: the user opened the gripper on
  // a grasped goal.
  if (arbitration_source() && runner() && arbitration_source()->take_next_trial_request()) {
    session_->reset();
    log(LogLevel::kInfo, tr("Arbitration: the scene is reset for the next trial"));
  }
}

void MainWindow::refresh_control_modes() {
  // The status moves every 20 ticks; its copy (the mode logic) only when it did.
  const std::int64_t ticks = dof_source()->status_ticks();
  if (ticks == shown_dof_ticks_) return;
  shown_dof_ticks_ = ticks;
  const DofControlStatus status = dof_source()->status();
  control_modes_->show_status(&status);
}

void MainWindow::update_autonomy() {
  autonomy_action_->setEnabled(template_source() != nullptr && runner() != nullptr);
  const bool on = template_source() && template_source()->status().autonomy_on;
  // A request the sim has not applied yet (paused): the check mark says what was asked.
  if (!template_source() || !template_source()->autonomy_toggle_pending()) {
    autonomy_action_->setChecked(on);
  }
  automaton_banner_->setVisible(on);
}

void MainWindow::handle_input_action(Action action) {
  switch (action) {
    case Action::kPause:
      if (!pause_action_->isEnabled()) return;
      pause_action_->trigger();  // checkable: toggles, exactly as the menu does
      log(LogLevel::kInfo, pause_action_->isChecked() ? tr("Paused from the input device")
                                                      : tr("Resumed from the input device"));
      break;
    case Action::kAbort: {
      if (runner() == nullptr) return;
      if (!pause_action_->isChecked()) pause_action_->setChecked(true);
      const double t = runner()->snapshot()->sample.t_s;
      log(LogLevel::kError,
          tr("Experimenter abort at t = %1 s: the simulation is paused").arg(t, 0, 'f', 3));
      abort_banner_ = tr("Experimenter abort — simulation paused");
      statusBar()->showMessage(tr("Experimenter abort"), 10000);
      break;
    }
    default:
      break;  // motion, gripper and modes are read on the sim thread
  }
}

void MainWindow::handle_input_notice(const InputNotice& notice) {
  const bool lost = notice.kind == InputNotice::Kind::kLost;
  log(lost ? LogLevel::kWarning : LogLevel::kInfo, tr("Input: %1").arg(qstr(notice.text)));
  // Any news of that kind (lost again, resumed, replaced) replaces the banner's.
  std::erase_if(lost_devices_, [&](const auto& entry) { return entry.first == notice.device; });
  if (lost) {
    QString what = qstr(device_kind_name(notice.device));
    if (!what.isEmpty()) what[0] = what[0].toUpper();
    lost_devices_.emplace_back(notice.device, tr("%1 disconnected — motion stopped").arg(what));
    input_banner_->setToolTip(qstr(notice.text));
  }
}

void MainWindow::update_input_banner(const InputFrame& frame) {
  // A device of the lost kind is back: the mapper reads it again.
  std::erase_if(lost_devices_,
                [&](const auto& entry) { return frame.first(entry.first) != nullptr; });
  QStringList parts;
  if (!abort_banner_.isEmpty()) parts << abort_banner_;
  for (const auto& entry : lost_devices_) parts << entry.second;
  const QString text = parts.join(QStringLiteral(" · "));
  if (input_banner_->text() != text) input_banner_->setText(text);
  input_banner_->setVisible(!text.isEmpty());
}

// --- dialogs and drops ---------------------------------------------------------------------------

void MainWindow::open_robot_dialog() {
  if (!file_chooser_) return;
  QSettings settings = app_settings();
  QString dir = settings.value(kLastRobotDirKey).toString();
  if (dir.isEmpty()) dir = qstr(assets_dir()) + QStringLiteral("/robots");
  const QString path =
      file_chooser_(tr("Open Robot URDF"), dir, tr("URDF files (*.urdf *.URDF);;All files (*)"));
  if (path.isEmpty()) return;  // cancelled
  // Remembered even if loading fails: the user will likely fix the file and retry from there.
  settings.setValue(kLastRobotDirKey, QFileInfo(path).absolutePath());
  load_robot_file(path);
}

void MainWindow::open_scene_dialog() {
  if (!file_chooser_) return;
  QSettings settings = app_settings();
  QString dir = settings.value(kLastSceneDirKey).toString();
  if (dir.isEmpty()) dir = qstr(assets_dir()) + QStringLiteral("/scenes");
  const QString path =
      file_chooser_(tr("Open Scene"), dir, tr("Scene files (*.yaml *.yml);;All files (*)"));
  if (path.isEmpty()) return;
  settings.setValue(kLastSceneDirKey, QFileInfo(path).absolutePath());
  load_scene_file(path);
}

void MainWindow::show_about() {
  QMessageBox::about(
      this, tr("About Shared Control Studio"),
      tr("<h3>Shared Control Studio %1</h3>"
         "<p>Shared-control user studies on simulated robot arms: Shared Control Templates, "
         "adaptive arbitration and adaptive DoF control.</p>"
         "<p>Built with Qt %2.</p>")
          .arg(QStringLiteral(SCS_VERSION), QString::fromLatin1(qVersion())));
}

QString MainWindow::urdf_from_mime(const QMimeData* mime) {
  if (mime == nullptr || !mime->hasUrls()) return {};
  for (const QUrl& url : mime->urls()) {
    if (!url.isLocalFile()) continue;
    const QString path = url.toLocalFile();
    if (path.endsWith(QStringLiteral(".urdf"), Qt::CaseInsensitive)) return path;
  }
  return {};
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (!urdf_from_mime(event->mimeData()).isEmpty()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const QString path = urdf_from_mime(event->mimeData());
  if (path.isEmpty()) return;
  event->acceptProposedAction();
  load_robot_file(path);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!template_editor_->confirm_discard()) {
    event->ignore();  // unsaved template edits: the user cancelled
    return;
  }
  // Mid-session: quit only when the experimenter says so; the session stays resumable.
  if (!study_dock_->confirm_quit()) {
    event->ignore();
    return;
  }
  save_settings();
  study_dock_->interrupt_session();  // also closes the participant's window
  QMainWindow::closeEvent(event);
}

void MainWindow::save_settings() const {
  QSettings settings = app_settings();
  settings.setValue(kGeometryKey, saveGeometry());
  settings.setValue(kStateKey, saveState(kLayoutVersion));
}

void MainWindow::restore_settings() {
  const QSettings settings = app_settings();
  if (!restoreGeometry(settings.value(kGeometryKey).toByteArray())) resize(1280, 800);
  // A missing or outdated state keeps the default layout built by reset_layout().
  restoreState(settings.value(kStateKey).toByteArray(), kLayoutVersion);
}

}  // namespace scs::ui
