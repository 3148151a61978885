#include "ui/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QCloseEvent>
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
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QUrl>
#include <algorithm>
#include <cmath>
#include <utility>

#include "core/arbitration/agent_factory.h"
#include "core/arbitration/arbitration_settings.h"
#include "core/control/teleop.h"
#include "core/input/sdl_gamepad.h"
#include "core/sct/sct_yaml.h"
#include "ui/arbitration_dock.h"
#include "ui/automaton_plot_dock.h"
#include "ui/camera_input.h"
#include "ui/control_modes_dock.h"
#include "ui/input_dock.h"
#include "ui/keyboard_input.h"
#include "ui/sim_frame.h"
#include "ui/template_editor_dock.h"
#include "ui/viewport.h"
#include "ui/viewport_placeholder.h"
#include "ui/viewport_widget.h"

namespace scs::ui {

namespace {

const QString kAppTitle = QStringLiteral("Shared Control Studio");
const QString kPlaceholder = QStringLiteral("—");

// QSettings keys. Organisation and application are both "scstudio".
const QString kGeometryKey = QStringLiteral("main_window/geometry");
const QString kStateKey = QStringLiteral("main_window/state");
const QString kLastRobotDirKey = QStringLiteral("paths/last_robot_dir");
const QString kLastSceneDirKey = QStringLiteral("paths/last_scene_dir");
const QString kStrictUrdfKey = QStringLiteral("robots/strict_urdf_loading");

QSettings app_settings() {
  return QSettings(QStringLiteral("scstudio"), QStringLiteral("scstudio"));
}

QString qstr(const std::string& s) { return QString::fromStdString(s); }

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

QString speed_text(double speed) { return QStringLiteral("×") + QString::number(speed, 'g', 3); }

// "action.speed.x0_25" for 0.25.
QString speed_action_name(double speed) {
  return QStringLiteral("action.speed.x") +
         QString::number(speed, 'g', 3).replace(QLatin1Char('.'), QLatin1Char('_'));
}

struct PresetEntry {
  render::CameraPreset preset;
  const char* name;  // object name suffix
  const char* text;
  Qt::Key key;  // with Ctrl
};
const PresetEntry kPresets[] = {
    {render::CameraPreset::kFront, "front", QT_TRANSLATE_NOOP("MainWindow", "&Front"), Qt::Key_1},
    {render::CameraPreset::kSide, "side", QT_TRANSLATE_NOOP("MainWindow", "&Side"), Qt::Key_2},
    {render::CameraPreset::kTop, "top", QT_TRANSLATE_NOOP("MainWindow", "&Top"), Qt::Key_3},
    {render::CameraPreset::kOverShoulder, "over_shoulder",
     QT_TRANSLATE_NOOP("MainWindow", "&Over the Shoulder (Wheelchair User)"), Qt::Key_4},
    {render::CameraPreset::kIso, "iso", QT_TRANSLATE_NOOP("MainWindow", "&Isometric"), Qt::Key_5},
};

}  // namespace

MainWindow::MainWindow(const GuiOptions& options, QWidget* parent)
    : QMainWindow(parent), options_(options) {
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
  input_ = std::make_shared<InputPipeline>();
  keyboard_ = std::make_shared<KeyboardState>();
  input_->add_source(keyboard_);
  create_viewport(options);
  create_docks();
  create_actions_and_menus();
  create_status_bar();
  update_simulation_actions();
  restore_settings();
  create_input();
  // The arbitration task's agent a_R: the shipped DQN (§IV-B), loaded once at start; if its
  // weights cannot be used, the greedy policy, and the log says why.
  if (Expected<arb::ArbitrationSettings> settings = arb::load_shipped_arbitration_settings()) {
    Expected<std::shared_ptr<const arb::ReachAgent>> agent =
        arb::make_reach_agent("dqn", settings->task);
    if (agent) {
      reach_agent_ = std::move(agent).value();
    } else {
      log(LogLevel::kWarning, tr("The arbitration agent (DQN) could not be loaded, the greedy "
                                 "policy stands in: %1")
                                  .arg(qstr(agent.error().str())));
    }
  }

  // Explicit --package-path entries win over ROS_PACKAGE_PATH (PackageMap's rule).
  load_options_.packages = PackageMap::from_environment();
  for (const std::string& spec : options.package_paths) {
    std::string error;
    if (!load_options_.packages.add_spec(spec, &error)) {
      log(LogLevel::kWarning, tr("Ignoring package path '%1': %2").arg(qstr(spec), qstr(error)));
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
}

// The runner's thread stops (and joins) before anything it could touch goes away.
MainWindow::~MainWindow() { runner_.reset(); }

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
    if (!arbitration_source_) return;  // remembered by the selector for the next start
    const auto method = static_cast<arb::ArbitrationMethod>(m);
    arbitration_source_->set_method(method);
    log(LogLevel::kInfo, tr("Arbitration method: %1 (from the next step)")
                             .arg(QString::fromUtf8(arb::arbitration_method_label(method))));
  });
  add_dock("dock.arbitration", tr("Arbitration"), arbitration_dock_);
  // The live plots of the running trial: user and automaton commands, kappa, the loss.
  automaton_plot_ = new AutomatonPlotDock;
  add_dock("dock.plots", tr("Plots"), automaton_plot_);
  add_dock("dock.study", tr("Study"),
           make_pending_panel(tr("The study protocol, participant and trial status will "
                                 "appear here.")));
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
  hooks.running = [this] { return template_source_; };
  hooks.scene_objects = [this] {
    std::vector<std::string> names;
    if (scene_) {
      for (const SceneObject& o : scene_->objects) names.push_back(o.name);
    }
    return names;
  };
  hooks.robot_id = [this] { return robot_ ? robot_->spec.id : std::string(); };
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

void MainWindow::create_actions_and_menus() {
  // Teleoperation owns WASD/QE, arrows, space, shift and 1-9 unmodified, so every shortcut
  // here is Ctrl+something or an F-key.
  QMenu* file_menu = menuBar()->addMenu(tr("&File"));
  file_menu->setObjectName(QStringLiteral("menu.file"));
  QAction* open_robot = file_menu->addAction(tr("Open Robot &URDF…"));
  open_robot->setObjectName(QStringLiteral("action.open_robot"));
  open_robot->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_O));
  open_robot->setStatusTip(tr("Load a robot description (URDF file)"));
  connect(open_robot, &QAction::triggered, this, &MainWindow::open_robot_dialog);

  // The loader's fallbacks (docs/architecture.md, URDF loading) unless the user wants refusals.
  QAction* strict_urdf = file_menu->addAction(tr("S&trict URDF Loading"));
  strict_urdf->setObjectName(QStringLiteral("action.strict_urdf"));
  strict_urdf->setCheckable(true);
  strict_urdf->setChecked(app_settings().value(kStrictUrdfKey, false).toBool());
  strict_urdf->setStatusTip(
      tr("Refuse a robot with a missing mesh file or a moving link without mass instead of "
         "loading it with a fallback and a warning"));
  load_options_.strict = strict_urdf->isChecked();
  connect(strict_urdf, &QAction::toggled, this, [this](bool on) {
    load_options_.strict = on;
    app_settings().setValue(kStrictUrdfKey, on);
  });

  QAction* open_scene = file_menu->addAction(tr("Open &Scene…"));
  open_scene->setObjectName(QStringLiteral("action.open_scene"));
  open_scene->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O));
  open_scene->setStatusTip(tr("Load a scene file (YAML)"));
  connect(open_scene, &QAction::triggered, this, &MainWindow::open_scene_dialog);

  QMenu* shipped = file_menu->addMenu(tr("Shipped Scenes"));
  shipped->setObjectName(QStringLiteral("menu.file.scenes"));
  for (const std::string& name : available_scene_names()) {
    QAction* a = shipped->addAction(qstr(name));
    a->setObjectName(QStringLiteral("action.scene.") + qstr(name));
    a->setStatusTip(tr("Load the shipped scene '%1'").arg(qstr(name)));
    connect(a, &QAction::triggered, this, [this, name] { load_scene(qstr(name)); });
  }
  shipped->setEnabled(!shipped->actions().isEmpty());

  file_menu->addSeparator();
  QAction* quit = file_menu->addAction(tr("&Quit"));
  quit->setObjectName(QStringLiteral("action.quit"));
  quit->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Q));
  quit->setMenuRole(QAction::QuitRole);
  connect(quit, &QAction::triggered, this, &QWidget::close);

  QMenu* view_menu = menuBar()->addMenu(tr("&View"));
  view_menu->setObjectName(QStringLiteral("menu.view"));
  create_view_menu_items(view_menu);
  view_menu->addSeparator();
  for (QDockWidget* d : std::as_const(docks_)) {
    QAction* toggle = d->toggleViewAction();
    toggle->setObjectName(QStringLiteral("action.toggle.") + d->objectName());
    view_menu->addAction(toggle);
  }
  view_menu->addSeparator();
  QAction* reset_layout_action = view_menu->addAction(tr("&Reset Layout"));
  reset_layout_action->setObjectName(QStringLiteral("action.reset_layout"));
  connect(reset_layout_action, &QAction::triggered, this, &MainWindow::reset_layout);

  create_simulation_menu();

  QMenu* help_menu = menuBar()->addMenu(tr("&Help"));
  help_menu->setObjectName(QStringLiteral("menu.help"));
  QAction* about = help_menu->addAction(tr("&About Shared Control Studio"));
  about->setObjectName(QStringLiteral("action.about"));
  about->setMenuRole(QAction::AboutRole);
  connect(about, &QAction::triggered, this, &MainWindow::show_about);
}

void MainWindow::create_view_menu_items(QMenu* view_menu) {
  QMenu* camera_menu = view_menu->addMenu(tr("&Camera"));
  camera_menu->setObjectName(QStringLiteral("menu.view.camera"));
  for (const PresetEntry& p : kPresets) {
    QAction* a = camera_menu->addAction(tr(p.text));
    a->setObjectName(QStringLiteral("action.camera.") + QString::fromLatin1(p.name));
    a->setShortcut(QKeySequence(Qt::CTRL | p.key));
    const render::CameraPreset preset = p.preset;
    connect(a, &QAction::triggered, this, [this, preset] { camera_.apply_preset(preset); });
  }
  camera_menu->addSeparator();
  follow_action_ = camera_menu->addAction(tr("&Follow End-Effector"));
  follow_action_->setObjectName(QStringLiteral("action.camera.follow"));
  follow_action_->setCheckable(true);
  follow_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_F));
  follow_action_->setStatusTip(tr("Keep the camera centred on the end-effector"));
  connect(follow_action_, &QAction::toggled, this, [this](bool on) { camera_.set_follow(on); });

  QMenu* aids_menu = view_menu->addMenu(tr("Visual &Aids"));
  aids_menu->setObjectName(QStringLiteral("menu.view.aids"));
  struct Aid {
    const char* name;
    QString text;
    bool render::VisualAids::*flag;
  };
  const Aid aids[] = {
      {"link_frames", tr("&Link Frames"), &render::VisualAids::link_frames},
      {"target_ghost", tr("End-Effector &Target Ghost"), &render::VisualAids::target_ghost},
      {"collision_geometry", tr("&Collision Geometry"), &render::VisualAids::collision_geometry},
      {"contact_points", tr("Contact &Points"), &render::VisualAids::contact_points},
      {"workspace_bounds", tr("&Workspace Bounds"), &render::VisualAids::workspace_bounds},
      {"manifold_cues", tr("&Manifold Cues"), &render::VisualAids::manifold_cues},
      {"automaton_ghost", tr("Automaton &Ghost"), &render::VisualAids::automaton_ghost},
      {"dof_arrows", tr("Adaptive &DoF Arrows"), &render::VisualAids::dof_arrows},
  };
  for (const Aid& aid : aids) {
    QAction* a = aids_menu->addAction(aid.text);
    a->setObjectName(QStringLiteral("action.aid.") + QString::fromLatin1(aid.name));
    a->setCheckable(true);
    a->setChecked(aids_.*aid.flag);
    bool render::VisualAids::*flag = aid.flag;
    connect(a, &QAction::toggled, this, [this, flag](bool on) {
      aids_.*flag = on;
      ++aids_revision_;
    });
  }
}

void MainWindow::create_simulation_menu() {
  QMenu* sim_menu = menuBar()->addMenu(tr("&Simulation"));
  sim_menu->setObjectName(QStringLiteral("menu.simulation"));
  pause_action_ = sim_menu->addAction(tr("&Pause"));
  pause_action_->setObjectName(QStringLiteral("action.pause"));
  pause_action_->setCheckable(true);  // checked = paused
  pause_action_->setShortcut(QKeySequence(Qt::Key_F5));
  pause_action_->setStatusTip(tr("Pause or resume the simulation"));
  connect(pause_action_, &QAction::toggled, this, [this](bool paused) {
    if (runner_) runner_->set_paused(paused);
    if (!paused) abort_banner_.clear();  // resuming acknowledges an abort
    update_simulation_actions();
    Q_EMIT pause_toggled(paused);
  });

  step_action_ = sim_menu->addAction(tr("S&tep"));
  step_action_->setObjectName(QStringLiteral("action.step"));
  step_action_->setShortcut(QKeySequence(Qt::Key_F6));
  step_action_->setStatusTip(tr("Advance the paused simulation by one control tick"));
  connect(step_action_, &QAction::triggered, this, [this] {
    if (runner_) runner_->step();
    Q_EMIT step_requested();
  });

  reset_action_ = sim_menu->addAction(tr("&Reset"));
  reset_action_->setObjectName(QStringLiteral("action.reset"));
  reset_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  reset_action_->setStatusTip(tr("Put the robot and the scene back in their initial state"));
  connect(reset_action_, &QAction::triggered, this, [this] {
    if (runner_) runner_->reset();
    log(LogLevel::kInfo, tr("Simulation reset"));
    Q_EMIT reset_requested();
  });

  sim_menu->addSeparator();
  speed_menu_ = sim_menu->addMenu(tr("Spee&d"));
  speed_menu_->setObjectName(QStringLiteral("menu.simulation.speed"));
  speed_group_ = new QActionGroup(this);
  speed_group_->setExclusive(true);
  for (const double s : kSpeeds) {
    QAction* a = speed_menu_->addAction(speed_text(s));
    a->setObjectName(speed_action_name(s));
    a->setCheckable(true);
    a->setChecked(s == speed_);
    a->setStatusTip(tr("Simulated seconds per wall-clock second: %1").arg(s));
    speed_group_->addAction(a);
    connect(a, &QAction::triggered, this, [this, s] { set_speed(s); });
  }
  speed_menu_->addSeparator();
  faster_action_ = speed_menu_->addAction(tr("&Faster"));
  faster_action_->setObjectName(QStringLiteral("action.speed.faster"));
  // Ctrl+= is Ctrl++ without Shift on most layouts; the keypad plus works too.
  faster_action_->setShortcuts(
      {QKeySequence(Qt::CTRL | Qt::Key_Equal), QKeySequence(Qt::CTRL | Qt::Key_Plus)});
  connect(faster_action_, &QAction::triggered, this, [this] { change_speed(+1); });
  slower_action_ = speed_menu_->addAction(tr("&Slower"));
  slower_action_->setObjectName(QStringLiteral("action.speed.slower"));
  slower_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Minus));
  connect(slower_action_, &QAction::triggered, this, [this] { change_speed(-1); });

  sim_menu->addSeparator();
  // The control scheme (the Control Modes dock's combo, or the Arbitration dock's run
  // button), on function keys: letters and Ctrl+digits are taken by teleoperation and the
  // camera presets.
  QMenu* control_menu = sim_menu->addMenu(tr("&Control"));
  control_menu->setObjectName(QStringLiteral("menu.simulation.control"));
  control_group_ = new QActionGroup(this);
  const struct {
    const char* name;
    const char* text;
    int key;
  } schemes[] = {{"direct", "&Direct Teleoperation", Qt::Key_F7},
                 {"classic", "&Classic Cardinal Modes", Qt::Key_F8},
                 {"adaptive", "&Adaptive DoF", Qt::Key_F9},
                 {"arbitration", "A&rbitration (Reach and Grasp)", Qt::Key_F10}};
  static_assert(static_cast<int>(std::size(schemes)) == kArbitrationControl + 1);
  for (int i = 0; i < static_cast<int>(std::size(schemes)); ++i) {
    QAction* a = control_menu->addAction(tr(schemes[i].text));
    a->setObjectName(QStringLiteral("action.control.") + QString::fromLatin1(schemes[i].name));
    a->setCheckable(true);
    a->setChecked(i == 0);
    a->setShortcut(QKeySequence(schemes[i].key));
    control_group_->addAction(a);
    connect(a, &QAction::triggered, this, [this, i] { choose_control(i); });
  }
  sim_menu->addSeparator();
  // Ctrl+T: T unmodified is the autonomy button of the shipped keyboard bindings, read by
  // the input pipeline when the viewport has the focus; this works from any panel.
  autonomy_action_ = sim_menu->addAction(tr("&Autonomy"));
  autonomy_action_->setObjectName(QStringLiteral("action.autonomy"));
  autonomy_action_->setCheckable(true);  // checked = the automaton drives
  autonomy_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_T));
  autonomy_action_->setStatusTip(
      tr("Let the template's automaton drive the robot, or take control back"));
  autonomy_action_->setEnabled(false);
  // triggered, not toggled: update_autonomy() sets the check mark from the status without
  // sending a request.
  connect(autonomy_action_, &QAction::triggered, this, [this](bool on) {
    if (!template_source_) return;
    template_source_->request_autonomy_toggle();
    log(LogLevel::kInfo,
        on ? tr("Autonomy on: the automaton drives") : tr("Autonomy off: the user drives"));
  });
  // Ctrl+Return: hot-reload the Template Editor's text into the running simulation.
  sim_menu->addAction(template_editor_->apply_action());
}

void MainWindow::create_status_bar() {
  const auto add = [this](const char* name, const QString& tip) {
    auto* label = new QLabel(kPlaceholder, this);
    label->setObjectName(QString::fromLatin1(name));
    label->setToolTip(tip);
    label->setMinimumWidth(80);
    label->setAlignment(Qt::AlignCenter);
    statusBar()->addPermanentWidget(label);
  };
  add("status.simtime", tr("Simulation time"));
  add("status.rtf", tr("Real-time factor (simulated time / wall time)"));
  add("status.fps", tr("Rendered frames per second"));
  add("status.input", tr("Active input device"));
  // Device lost, experimenter abort: red, left of the permanent labels, hidden otherwise.
  input_banner_ = new QLabel(this);
  input_banner_->setObjectName(QStringLiteral("status.input_warning"));
  input_banner_->setStyleSheet(
      QStringLiteral("QLabel { color: white; background: #c62828; font-weight: bold; "
                     "padding: 1px 6px; border-radius: 3px; }"));
  input_banner_->hide();
  statusBar()->insertPermanentWidget(0, input_banner_);
  automaton_banner_ = new QLabel(tr("Automaton driving"), this);
  automaton_banner_->setObjectName(QStringLiteral("status.automaton"));
  automaton_banner_->setToolTip(
      tr("The template's automaton drives the robot: press the "
         "autonomy button or Ctrl+T to take control back"));
  automaton_banner_->setStyleSheet(
      QStringLiteral("QLabel { color: white; background: #1976d2; font-weight: bold; "
                     "padding: 1px 6px; border-radius: 3px; }"));
  automaton_banner_->hide();
  statusBar()->insertPermanentWidget(1, automaton_banner_);
}

void MainWindow::update_simulation_actions() {
  // Nothing to simulate without a robot; stepping only makes sense while paused.
  const bool have_robot = robot_.has_value();
  pause_action_->setEnabled(have_robot);
  reset_action_->setEnabled(have_robot);
  step_action_->setEnabled(have_robot && pause_action_->isChecked());
  const auto index =
      std::find(std::begin(kSpeeds), std::end(kSpeeds), speed_) - std::begin(kSpeeds);
  faster_action_->setEnabled(index + 1 < static_cast<long>(std::size(kSpeeds)));
  slower_action_->setEnabled(index > 0);
}

void MainWindow::set_speed(double speed) {
  speed_ = speed;
  if (runner_) runner_->set_speed(speed);
  if (QAction* a = findChild<QAction*>(speed_action_name(speed))) a->setChecked(true);
  update_simulation_actions();
  statusBar()->showMessage(tr("Simulation speed %1").arg(speed_text(speed)), 2000);
  refresh_status();
}

void MainWindow::change_speed(int direction) {
  const auto* it = std::find(std::begin(kSpeeds), std::end(kSpeeds), speed_);
  const auto index = std::clamp<long>((it - std::begin(kSpeeds)) + direction, 0,
                                      static_cast<long>(std::size(kSpeeds)) - 1);
  set_speed(kSpeeds[index]);
}

void MainWindow::update_title() {
  setWindowTitle(robot_ ? qstr(robot_->model.name) + QStringLiteral(" — ") + kAppTitle : kAppTitle);
}

const RobotModel* MainWindow::robot() const { return robot_ ? &robot_->model : nullptr; }
const Scene* MainWindow::scene_model() const { return scene_ ? &*scene_ : nullptr; }

void MainWindow::set_error_reporter(ErrorReporter reporter) {
  error_reporter_ = std::move(reporter);
}

void MainWindow::set_file_chooser(FileChooser chooser) { file_chooser_ = std::move(chooser); }

void MainWindow::set_save_file_chooser(FileChooser chooser) {
  save_file_chooser_ = std::move(chooser);
}

void MainWindow::set_runner_clock(std::shared_ptr<Clock> clock) {
  runner_clock_ = std::move(clock);
}

void MainWindow::report_error(const QString& title, const QString& text) {
  if (error_reporter_) error_reporter_(title, text);
}

void MainWindow::log(LogLevel level, const QString& text) {
  log_view_->append_message(level, text);
}

QString MainWindow::log_text() const { return log_view_->toPlainText(); }

// --- loading -------------------------------------------------------------------------------

std::unique_ptr<RealtimeRunner> MainWindow::make_runner(const Robot& robot, const Scene& scene,
                                                        QString* error) {
  Expected<std::unique_ptr<RealtimeRunner>> created =
      RealtimeRunner::create(robot, scene, {}, runner_clock_);
  if (!created.ok()) {
    *error = qstr(created.error().str());
    return nullptr;
  }
  std::unique_ptr<RealtimeRunner> runner = std::move(created.value());
  // Queued before the thread starts, so not a single tick runs against the user's settings.
  if (pause_action_->isChecked()) runner->set_paused(true);
  runner->set_speed(speed_);
  // Every tick steps the input pipeline on the sim thread: a key or button reaches the
  // very tick that polls it. One runner at a time (install_runner joins the old one first).
  runner->set_command_source(command_source());
  return runner;
}

std::shared_ptr<CommandSource> MainWindow::command_source() const {
  if (template_source_) return template_source_;
  if (dof_source_) return dof_source_;
  if (arbitration_source_) return arbitration_source_;
  return std::make_shared<InputTeleop>(input_);
}

void MainWindow::choose_control(int choice) {
  if (choice == kArbitrationControl) {
    Expected<arb::ArbitrationSettings> settings = arb::load_shipped_arbitration_settings();
    if (settings.ok()) {
      // A fresh source each time: a new run from the first goal. The agent a_R is the DQN
      // loaded at start (null: the greedy policy, the log said why).
      arbitration_source_ = std::make_shared<ArbitrationCommandSource>(
          input_, std::move(settings).value(), arbitration_dock_->method(), reach_agent_);
      dof_source_.reset();
      if (template_source_) choose_template(0, QString());  // one command source drives
      log(LogLevel::kInfo,
          tr("Control: arbitration, reach and grasp (%1, seed %2; W/S, A/D, R/F one step, C "
             "grasps, O lets go)")
              .arg(QString::fromUtf8(arb::arbitration_method_label(arbitration_dock_->method())))
              .arg(arbitration_source_->settings().seed));
    } else {
      const QString diagnostic = qstr(settings.error().str());
      log(LogLevel::kError, tr("Could not start arbitration: %1").arg(diagnostic));
      report_error(tr("Could not start arbitration"), diagnostic);  // the scheme before stays
    }
  } else if (choice == ControlModesDock::kClassic || choice == ControlModesDock::kAdaptive) {
    const bool adaptive = choice == ControlModesDock::kAdaptive;
    // A fresh source each time: a new trial, counters from zero.
    shown_dof_ticks_ = -1;
    dof_source_ = std::make_shared<DofCommandSource>(
        adaptive ? adof::DofScheme::kAdaptive : adof::DofScheme::kClassic, input_);
    arbitration_source_.reset();
    if (template_source_) choose_template(0, QString());  // one command source drives
    log(LogLevel::kInfo, adaptive ? tr("Control: adaptive DoF (accept: Space / pad A, "
                                       "cardinal fallback: X / pad B)")
                                  : tr("Control: classic cardinal modes (next mode: Tab / "
                                       "pad right shoulder)"));
  } else {
    dof_source_.reset();
    arbitration_source_.reset();
    log(LogLevel::kInfo, tr("Control: direct teleoperation"));
  }
  int shown = ControlModesDock::kDirect;
  if (arbitration_source_) {
    shown = kArbitrationControl;
  } else if (dof_source_) {
    shown = dof_source_->scheme() == adof::DofScheme::kAdaptive ? ControlModesDock::kAdaptive
                                                                : ControlModesDock::kClassic;
  }
  control_modes_->select(shown == kArbitrationControl ? -1 : shown);  // none of its three
  if (control_group_ != nullptr) control_group_->actions().at(shown)->setChecked(true);
  control_modes_->show_status(nullptr);
  arbitration_dock_->set_source(arbitration_source_);
  if (runner_) runner_->set_command_source(command_source());
  shown_snapshot_.reset();
  frame_dirty_ = true;
}

void MainWindow::choose_template(int index, const QString& name) {
  if (index > 0 && !name.isEmpty() && (dof_source_ || arbitration_source_)) {
    dof_source_.reset();  // a template replaces the DoF control or the arbitration
    arbitration_source_.reset();
    control_modes_->select(ControlModesDock::kDirect);
    if (control_group_ != nullptr) control_group_->actions().at(0)->setChecked(true);
    control_modes_->show_status(nullptr);
    arbitration_dock_->set_source(nullptr);
  }
  if (index <= 0 || name.isEmpty()) {
    template_source_.reset();
    template_index_ = 0;
    log(LogLevel::kInfo, tr("Template: none (direct teleoperation)"));
  } else {
    Expected<sct::Template> t = sct::resolve_template(name.toStdString());
    if (!t.ok()) {
      const QString diagnostic = qstr(t.error().str());
      log(LogLevel::kError, tr("Could not load template %1: %2").arg(name, diagnostic));
      report_error(tr("Could not load template"), diagnostic);
      task_dock_->select_template(template_index_);  // the previous choice stays
      return;
    }
    // A fresh source each time: the template starts again in its initial state.
    template_source_ = std::make_shared<TemplateCommandSource>(std::move(t).value(), input_);
    template_index_ = index;
    log(LogLevel::kInfo, tr("Template: %1").arg(name));
  }
  task_dock_->set_source(template_source_);
  automaton_plot_->set_source(template_source_);  // a new template, a new plot
  if (runner_) runner_->set_command_source(command_source());
  update_autonomy();
  // The next frame carries the new template's cues (none yet), even while paused.
  shown_snapshot_.reset();
  frame_dirty_ = true;
}

void MainWindow::install_runner(std::unique_ptr<RealtimeRunner> runner) {
  runner_.reset();  // joins the old thread first (a ManualClock serves one sleeper)
  runner_ = std::move(runner);
  runner_->start();
  shown_snapshot_.reset();
  frame_dirty_ = true;
  update_autonomy();  // a runner to apply the requests: the action is enabled
}

bool MainWindow::adopt_robot(Expected<Robot> result, const QString& file) {
  const auto fail = [&](const QString& diagnostic) {
    log(LogLevel::kError, tr("Could not load robot: %1").arg(diagnostic));
    statusBar()->showMessage(tr("Could not load robot from %1").arg(file), 5000);
    QString text = diagnostic;
    if (robot_) {
      text += QStringLiteral("\n\n") +
              tr("The robot loaded before (%1) is still loaded.").arg(qstr(robot_->model.name));
    }
    report_error(tr("Could not load robot"), text);
    return false;
  };
  if (!result.ok()) return fail(qstr(result.error().str()));
  // A robot without a scene stands on the floor of an empty world.
  static const Scene kNoScene;
  QString error;
  std::unique_ptr<RealtimeRunner> runner =
      make_runner(result.value(), scene_ ? *scene_ : kNoScene, &error);
  if (!runner) return fail(error);

  robot_ = std::move(result).value();
  robot_file_ = file;
  install_runner(std::move(runner));
  viewport_->set_content(&robot_->model, robot_->tcp_link, scene_model());
  frame_home();
  const QString name = qstr(robot_->model.name);
  update_title();
  update_simulation_actions();
  log(LogLevel::kInfo,
      tr("Loaded robot %1 (%2 DoF) from %3").arg(name).arg(robot_->model.dof).arg(file));
  for (const std::string& warning : robot_->model.warnings) {
    // The loader's own warnings start with file:line already; urdfdom's do not.
    const QString w = qstr(warning);
    log(LogLevel::kWarning, w.startsWith(file) ? w : tr("%1: %2").arg(file, w));
  }
  statusBar()->showMessage(tr("Loaded robot %1").arg(name), 5000);
  Q_EMIT robot_loaded(name);
  display_tick();
  refresh_status();
  return true;
}

bool MainWindow::load_robot_file(const QString& path) {
  return adopt_robot(load_robot_from_urdf(path.toStdString(), load_options_), path);
}

bool MainWindow::load_robot(const QString& id_or_path) {
  // Ids never contain a slash, so "robots/x.urdf" or "./x" is unambiguously a file.
  if (id_or_path.endsWith(QStringLiteral(".urdf"), Qt::CaseInsensitive) ||
      id_or_path.contains(QLatin1Char('/'))) {
    return load_robot_file(id_or_path);
  }
  const RobotRegistry& registry = RobotRegistry::builtin();
  for (const Diagnostic& d : registry.errors()) {
    log(LogLevel::kWarning, tr("Skipped robot: %1").arg(qstr(d.str())));
  }
  if (const RobotSpec* spec = registry.find(id_or_path.toStdString())) {
    // Through robot.yaml: its home posture, flange, TCP and gripper, not guessed ones.
    return adopt_robot(scs::load_robot(*spec, load_options_), qstr(spec->urdf_path));
  }
  QStringList known;
  for (const RobotSpec& r : registry.robots()) known << qstr(r.id);
  const QString text =
      tr("Unknown robot '%1'. Known robots: %2. A path to a .urdf file works too.")
          .arg(id_or_path, known.isEmpty() ? tr("none found in %1").arg(qstr(assets_dir()))
                                           : known.join(QStringLiteral(", ")));
  log(LogLevel::kError, text);
  report_error(tr("Could not load robot"), text);
  return false;
}

bool MainWindow::load_scene_file(const QString& path) {
  Expected<Scene> result = scs::load_scene_file(path.toStdString());
  const auto fail = [&](const QString& diagnostic) {
    log(LogLevel::kError, tr("Could not load scene: %1").arg(diagnostic));
    statusBar()->showMessage(tr("Could not load scene from %1").arg(path), 5000);
    QString text = diagnostic;
    if (scene_) {
      text += QStringLiteral("\n\n") +
              tr("The scene loaded before (%1) is still loaded.").arg(scene_name_);
    }
    report_error(tr("Could not load scene"), text);
    return false;
  };
  if (!result.ok()) return fail(qstr(result.error().str()));
  std::unique_ptr<RealtimeRunner> runner;
  if (robot_) {
    QString error;
    runner = make_runner(*robot_, result.value(), &error);
    if (!runner) return fail(error);
  }

  scene_ = std::move(result).value();
  scene_name_ = qstr(scene_->name);
  if (runner) install_runner(std::move(runner));
  frame_dirty_ = true;
  viewport_->set_content(robot(), robot_ ? robot_->tcp_link : -1, scene_model());
  if (!robot_) frame_home();
  log(LogLevel::kInfo, tr("Loaded scene %1 (%2 objects) from %3")
                           .arg(scene_name_)
                           .arg(scene_->objects.size())
                           .arg(path));
  statusBar()->showMessage(tr("Loaded scene %1").arg(scene_name_), 5000);
  Q_EMIT scene_loaded(scene_name_);
  display_tick();
  refresh_status();
  return true;
}

bool MainWindow::load_scene(const QString& name_or_path) {
  if (name_or_path.endsWith(QStringLiteral(".yaml"), Qt::CaseInsensitive) ||
      name_or_path.endsWith(QStringLiteral(".yml"), Qt::CaseInsensitive) ||
      name_or_path.contains(QLatin1Char('/'))) {
    return load_scene_file(name_or_path);
  }
  QStringList known;
  for (const std::string& name : available_scene_names()) known << qstr(name);
  if (known.contains(name_or_path)) {
    return load_scene_file(qstr(assets_dir()) + QStringLiteral("/scenes/") + name_or_path +
                           QStringLiteral(".yaml"));
  }
  const QString text =
      tr("Unknown scene '%1'. Shipped scenes: %2. A path to a .yaml file works too.")
          .arg(name_or_path, known.isEmpty() ? tr("none found in %1/scenes").arg(qstr(assets_dir()))
                                             : known.join(QStringLiteral(", ")));
  log(LogLevel::kError, text);
  report_error(tr("Could not load scene"), text);
  return false;
}

void MainWindow::load_startup_content() {
  startup_load_begin_s_ = seconds_since_process_start();
  // The scene first, so the robot's runner is built once, in its scene.
  if (!options_.scene.empty()) load_scene(qstr(options_.scene));
  if (!options_.robot.empty()) load_robot(qstr(options_.robot));
  startup_load_end_s_ = seconds_since_process_start();
}

void MainWindow::frame_home() {
  // Frame the robot at home: the box around its link frames, with a margin for the link
  // bodies around them and some of the workspace in front.
  Eigen::Vector3d focus(0.3, 0.0, 0.3);
  double size_m = 1.2;
  if (runner_) {
    const std::shared_ptr<const SimSnapshot> s = runner_->snapshot();
    if (!s->X_WL.empty()) {
      Eigen::AlignedBox3d box(s->sample.X_WT.translation());
      for (const Eigen::Isometry3d& X : s->X_WL) box.extend(X.translation());
      box.min() -= Eigen::Vector3d::Constant(0.1);
      box.max() += Eigen::Vector3d::Constant(0.1);
      focus = box.center();
      size_m = std::max(1.0, 1.25 * box.sizes().norm());
    }
  } else if (scene_) {
    focus = scene_->X_WB ? Eigen::Vector3d(scene_->X_WB->translation()) : Eigen::Vector3d::Zero();
  }
  camera_.set_home(focus, size_m);
  camera_.apply_preset(render::CameraPreset::kIso);
}

// --- display and status ---------------------------------------------------------------------

void MainWindow::display_tick() {
  bool changed = frame_dirty_;
  if (runner_) {
    std::shared_ptr<const SimSnapshot> snapshot = runner_->snapshot();
    if (snapshot != shown_snapshot_) {
      render::FrameState next = frame_from_snapshot(*snapshot);
      if (template_source_) add_task_overlay(template_source_->status(), &next);
      // The arrows only: the Control Modes dock reads the whole status at its own rate.
      if (dof_source_) next.dof_arrows = dof_source_->arrows();
      shown_snapshot_ = std::move(snapshot);
      // A still robot in a still scene draws the same picture: no frame for it.
      if (!frame_ || frame_dirty_ || !same_picture(next, *frame_)) {
        frame_ = std::move(next);
        changed = true;
      }
    }
  } else if (frame_dirty_) {
    frame_ = scene_ ? frame_from_scene(*scene_) : render::FrameState{};
  }
  frame_dirty_ = false;
  if (!frame_) return;
  if (runner_) camera_.update_follow(frame_->X_WT);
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
  if (first_frame_logged_ || !robot_) return;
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
  if (!runner_) {
    time->setText(kPlaceholder);
    rtf->setText(kPlaceholder);
    input->setText(kPlaceholder);
  } else {
    const RunnerStatus s = runner_->status();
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
    for (const SimEvent& e : runner_->take_events()) {
      log(e.kind == SimEvent::Kind::kStateRestored || e.kind == SimEvent::Kind::kInputRejected
              ? LogLevel::kWarning
              : LogLevel::kInfo,
          tr("t = %1 s: %2")
              .arg(static_cast<double>(e.step) * runner_->dt_s(), 0, 'f', 3)
              .arg(qstr(e.message)));
    }
    if (s.last_error != logged_runner_error_) {
      logged_runner_error_ = s.last_error;
      if (!s.last_error.empty()) log(LogLevel::kError, qstr(s.last_error));
    }
  }
  if (!robot_ && !scene_) {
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
  if (dof_source_) refresh_control_modes();
  // The reach task's trials each start from a fresh scene: the user opened the gripper on
  // a grasped goal.
  if (arbitration_source_ && runner_ && arbitration_source_->take_next_trial_request()) {
    runner_->reset();
    log(LogLevel::kInfo, tr("Arbitration: the scene is reset for the next trial"));
  }
}

void MainWindow::refresh_control_modes() {
  // The status moves every 20 ticks; its copy (the mode logic) only when it did.
  const std::int64_t ticks = dof_source_->status_ticks();
  if (ticks == shown_dof_ticks_) return;
  shown_dof_ticks_ = ticks;
  const DofControlStatus status = dof_source_->status();
  control_modes_->show_status(&status);
}

void MainWindow::update_autonomy() {
  autonomy_action_->setEnabled(template_source_ != nullptr && runner_ != nullptr);
  const bool on = template_source_ && template_source_->status().autonomy_on;
  // A request the sim has not applied yet (paused): the check mark says what was asked.
  if (!template_source_ || !template_source_->autonomy_toggle_pending()) {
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
      if (!runner_) return;
      if (!pause_action_->isChecked()) pause_action_->setChecked(true);
      const double t = runner_->snapshot()->sample.t_s;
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
  save_settings();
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
