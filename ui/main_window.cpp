#include "ui/main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QSettings>
#include <QStatusBar>
#include <QUrl>
#include <utility>

#include "core/robot/robot_registry.h"
#include "ui/viewport_placeholder.h"

namespace scs::ui {

namespace {

const QString kAppTitle = QStringLiteral("Shared Control Studio");
const QString kPlaceholder = QStringLiteral("—");

// QSettings keys. Organisation and application are both "scstudio".
const QString kGeometryKey = QStringLiteral("main_window/geometry");
const QString kStateKey = QStringLiteral("main_window/state");
const QString kLastRobotDirKey = QStringLiteral("paths/last_robot_dir");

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

}  // namespace

MainWindow::MainWindow(const GuiOptions& options, QWidget* parent)
    : QMainWindow(parent), scene_(qstr(options.scene)) {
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

  viewport_ = new ViewportPlaceholder(this);
  viewport_->set_scene(scene_);
  setCentralWidget(viewport_);

  create_docks();
  create_actions_and_menus();
  create_status_bar();
  update_simulation_actions();
  restore_settings();

  // Explicit --package-path entries win over ROS_PACKAGE_PATH (PackageMap's rule).
  load_options_.packages = PackageMap::from_environment();
  for (const std::string& spec : options.package_paths) {
    std::string error;
    if (!load_options_.packages.add_spec(spec, &error)) {
      log(LogLevel::kWarning, tr("Ignoring package path '%1': %2").arg(qstr(spec), qstr(error)));
    }
  }
}

MainWindow::~MainWindow() = default;

void MainWindow::create_docks() {
  log_view_ = new LogView;
  add_dock("dock.task", tr("Task"),
           make_pending_panel(tr("The active Shared Control Template, its state and the task "
                                 "progress will appear here.")));
  add_dock("dock.autonomy", tr("Autonomy"),
           make_pending_panel(tr("Automaton and arbitration settings (autonomy level, "
                                 "blending) will appear here.")));
  add_dock("dock.modes", tr("Control Modes"),
           make_pending_panel(tr("Control modes and DoF mappings (classic or adaptive) will "
                                 "appear here.")));
  add_dock("dock.plots", tr("Plots"),
           make_pending_panel(tr("Live plots of inputs, arbitration and task metrics will "
                                 "appear here.")));
  add_dock("dock.study", tr("Study"),
           make_pending_panel(tr("The study protocol, participant and trial status will "
                                 "appear here.")));
  add_dock("dock.editor", tr("Template Editor"),
           make_pending_panel(tr("The SCT YAML editor will appear here.")));
  add_dock("dock.log", tr("Log"), log_view_);
  reset_layout();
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
  addDockWidget(Qt::RightDockWidgetArea, dock("dock.plots"));
  tabifyDockWidget(dock("dock.plots"), dock("dock.study"));
  tabifyDockWidget(dock("dock.study"), dock("dock.editor"));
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

  QAction* open_scene = file_menu->addAction(tr("Open &Scene…"));
  open_scene->setObjectName(QStringLiteral("action.open_scene"));
  // Scene files load with the simulation (next issue); a dialog that loads nothing would lie.
  open_scene->setEnabled(false);
  open_scene->setStatusTip(tr("Scene files can be opened once the simulation is available"));

  file_menu->addSeparator();
  QAction* quit = file_menu->addAction(tr("&Quit"));
  quit->setObjectName(QStringLiteral("action.quit"));
  quit->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Q));
  quit->setMenuRole(QAction::QuitRole);
  connect(quit, &QAction::triggered, this, &QWidget::close);

  QMenu* view_menu = menuBar()->addMenu(tr("&View"));
  view_menu->setObjectName(QStringLiteral("menu.view"));
  for (QDockWidget* d : std::as_const(docks_)) {
    QAction* toggle = d->toggleViewAction();
    toggle->setObjectName(QStringLiteral("action.toggle.") + d->objectName());
    view_menu->addAction(toggle);
  }
  view_menu->addSeparator();
  QAction* reset_layout_action = view_menu->addAction(tr("&Reset Layout"));
  reset_layout_action->setObjectName(QStringLiteral("action.reset_layout"));
  connect(reset_layout_action, &QAction::triggered, this, &MainWindow::reset_layout);

  QMenu* sim_menu = menuBar()->addMenu(tr("&Simulation"));
  sim_menu->setObjectName(QStringLiteral("menu.simulation"));
  pause_action_ = sim_menu->addAction(tr("&Pause"));
  pause_action_->setObjectName(QStringLiteral("action.pause"));
  pause_action_->setCheckable(true);  // checked = paused
  pause_action_->setShortcut(QKeySequence(Qt::Key_F5));
  pause_action_->setStatusTip(tr("Pause or resume the simulation"));
  connect(pause_action_, &QAction::toggled, this, [this](bool paused) {
    update_simulation_actions();
    Q_EMIT pause_toggled(paused);
  });

  step_action_ = sim_menu->addAction(tr("S&tep"));
  step_action_->setObjectName(QStringLiteral("action.step"));
  step_action_->setShortcut(QKeySequence(Qt::Key_F6));
  step_action_->setStatusTip(tr("Advance the paused simulation by one control tick"));
  connect(step_action_, &QAction::triggered, this, &MainWindow::step_requested);

  reset_action_ = sim_menu->addAction(tr("&Reset"));
  reset_action_->setObjectName(QStringLiteral("action.reset"));
  reset_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  reset_action_->setStatusTip(tr("Put the robot and the scene back in their initial state"));
  connect(reset_action_, &QAction::triggered, this, &MainWindow::reset_requested);

  QMenu* help_menu = menuBar()->addMenu(tr("&Help"));
  help_menu->setObjectName(QStringLiteral("menu.help"));
  QAction* about = help_menu->addAction(tr("&About Shared Control Studio"));
  about->setObjectName(QStringLiteral("action.about"));
  about->setMenuRole(QAction::AboutRole);
  connect(about, &QAction::triggered, this, &MainWindow::show_about);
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
}

void MainWindow::update_simulation_actions() {
  // Nothing to simulate without a robot; stepping only makes sense while paused.
  const bool have_robot = robot_.has_value();
  pause_action_->setEnabled(have_robot);
  reset_action_->setEnabled(have_robot);
  step_action_->setEnabled(have_robot && pause_action_->isChecked());
}

void MainWindow::update_title() {
  setWindowTitle(robot_ ? qstr(robot_->name) + QStringLiteral(" — ") + kAppTitle : kAppTitle);
}

const RobotModel* MainWindow::robot() const { return robot_ ? &*robot_ : nullptr; }

void MainWindow::set_error_reporter(ErrorReporter reporter) {
  error_reporter_ = std::move(reporter);
}

void MainWindow::set_file_chooser(FileChooser chooser) { file_chooser_ = std::move(chooser); }

void MainWindow::report_error(const QString& title, const QString& text) {
  if (error_reporter_) error_reporter_(title, text);
}

void MainWindow::log(LogLevel level, const QString& text) {
  log_view_->append_message(level, text);
}

QString MainWindow::log_text() const { return log_view_->toPlainText(); }

bool MainWindow::load_robot_file(const QString& path) {
  Expected<RobotModel> result = load_urdf_file(path.toStdString(), load_options_);
  if (!result.ok()) {
    const QString diagnostic = qstr(result.error().str());
    log(LogLevel::kError, tr("Could not load robot: %1").arg(diagnostic));
    statusBar()->showMessage(tr("Could not load robot from %1").arg(path), 5000);
    QString text = diagnostic;
    if (robot_) {
      text += QStringLiteral("\n\n") +
              tr("The robot loaded before (%1) is still loaded.").arg(qstr(robot_->name));
    }
    report_error(tr("Could not load robot"), text);
    return false;
  }
  robot_ = std::move(result).value();
  robot_file_ = path;
  const QString name = qstr(robot_->name);
  viewport_->set_robot(tr("%1 (%2 DoF) from %3").arg(name).arg(robot_->dof).arg(path));
  update_title();
  update_simulation_actions();
  log(LogLevel::kInfo, tr("Loaded robot %1 (%2 DoF) from %3").arg(name).arg(robot_->dof).arg(path));
  for (const std::string& warning : robot_->warnings) {
    log(LogLevel::kWarning, tr("%1: %2").arg(path, qstr(warning)));
  }
  statusBar()->showMessage(tr("Loaded robot %1").arg(name), 5000);
  Q_EMIT robot_loaded(name);
  return true;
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
    return load_robot_file(qstr(spec->urdf_path));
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
