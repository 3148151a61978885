#pragma once
// The studio's main window: the 3-D viewport in the centre, docks, menus, status bar.
// It shows a Session (core/session/session.h), which owns the robot, the scene, the
// RealtimeRunner that simulates them and the active control scheme; the window turns
// menus and docks into Session calls and draws what the session reports.
//
// Threads: the runner ticks on its thread; the session only queues actions on it
// (pause, step, speed, reset) and this window reads its latest snapshot from a display
// timer, so neither side ever waits for the other.
//
// Input: the window adds the keyboard (and gamepads through SDL when SDL starts) to the
// session's InputPipeline. The runner steps the pipeline on the sim thread, once per tick;
// the window only feeds key events in and reads the pipeline's status, pressed actions
// (pause, abort) and warnings from its input timer.
#include <QMainWindow>
#include <QString>
#include <QStringList>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/adaptive_dof/dof_command_source.h"
#include "core/arbitration/arbitration_command_source.h"
#include "core/arbitration/reach_agent.h"
#include "core/control/realtime_runner.h"
#include "core/input/input_mapper.h"
#include "core/input/input_pipeline.h"
#include "core/input/input_source.h"
#include "core/robot/robot_model.h"
#include "core/robot/robot_registry.h"
#include "core/robot/urdf_loader.h"
#include "core/sct/template_command_source.h"
#include "core/session/session.h"
#include "core/sim/scene.h"
#include "render/frame_state.h"
#include "ui/camera_controller.h"
#include "ui/gui_main.h"
#include "ui/log_view.h"
#include "ui/task_dock.h"

class QAction;
class QActionGroup;
class QCloseEvent;
class QDockWidget;
class QDragEnterEvent;
class QDropEvent;
class QLabel;
class QMenu;
class QMimeData;
class QTimer;

namespace scs {
class SdlGamepadSource;
}

namespace scs::ui {

class ArbitrationDock;
class AutomatonPlotDock;
class ControlModesDock;
class InputDock;
class KeyboardInput;
class StudyDock;
class TemplateEditorDock;
class Viewport;

class MainWindow : public QMainWindow, private SessionListener {
  Q_OBJECT

 public:
  // Shows a user-facing error. The default opens a modal QMessageBox::critical; tests swap
  // it for a recorder so an offscreen run never blocks on a dialog.
  using ErrorReporter = std::function<void(const QString& title, const QString& text)>;
  // Asks for a file to open; empty = cancelled. Default: QFileDialog::getOpenFileName.
  using FileChooser =
      std::function<QString(const QString& caption, const QString& dir, const QString& filter)>;

  // Bumped whenever docks are added or renamed, so a stale saved layout is ignored.
  // 2: the Input dock, 3: live plots in Plots, 4: the Arbitration dock
  static constexpr int kLayoutVersion = 4;
  // The speeds of Simulation > Speed, slowest first.
  static constexpr double kSpeeds[] = {0.25, 0.5, 1.0, 2.0, 4.0};
  static constexpr int kDisplayIntervalMs = 16;  // ~60 Hz
  static constexpr int kStatusIntervalMs = 250;  // 4 Hz
  // Pressed actions, warnings and the Input dock: ~30 Hz, so pause and abort feel at once.
  static constexpr int kInputIntervalMs = 33;

  // Shows `session`, which must outlive the window (the application's).
  MainWindow(Session& session, const GuiOptions& options, QWidget* parent = nullptr);
  // A window with a session of its own (tests, embedders).
  explicit MainWindow(const GuiOptions& options = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  // Loads a URDF file (robot.yaml-less: the flange and gripper are inferred). On failure
  // the error is reported and logged, and the robot that was loaded before keeps running.
  bool load_robot_file(const QString& path);
  // `id_or_path` is a robot id of RobotRegistry::builtin() ("panda") or a path to a .urdf.
  bool load_robot(const QString& id_or_path);
  // A scene file. On failure as above: the previous scene keeps running.
  bool load_scene_file(const QString& path);
  // `name_or_path` is a shipped scene ("table") or a path to a scene .yaml file.
  bool load_scene(const QString& name_or_path);
  // The scene, then the robot of the GuiOptions; logs the time to the first frame.
  void load_startup_content();

  void set_error_reporter(ErrorReporter reporter);
  void set_file_chooser(FileChooser chooser);
  // Asks for a file to save to; empty = cancelled. Default: QFileDialog::getSaveFileName.
  void set_save_file_chooser(FileChooser chooser);
  // The wall clock of the runners created from now on (tests pass a ManualClock).
  void set_runner_clock(std::shared_ptr<Clock> clock);

  // nullptr until a robot is loaded. Out of line: inlined, g++'s -Wnull-dereference flags
  // every caller that checks the result first.
  [[nodiscard]] const RobotModel* robot() const;
  [[nodiscard]] QString robot_file() const;
  // Name of the loaded scene; empty if none.
  [[nodiscard]] QString scene() const;
  [[nodiscard]] const Scene* scene_model() const;  // out of line, as robot()
  [[nodiscard]] QString log_text() const;
  // The session this window shows.
  [[nodiscard]] Session& session() const { return *session_; }
  // nullptr until a robot is loaded.
  [[nodiscard]] RealtimeRunner* runner() const { return session_->runner(); }
  [[nodiscard]] Viewport& viewport() const { return *viewport_; }
  [[nodiscard]] CameraController& camera_controller() { return camera_; }
  [[nodiscard]] const render::VisualAids& visual_aids() const { return aids_; }
  [[nodiscard]] double speed() const { return session_->speed(); }
  // The input devices and bindings every runner of this window reads.
  [[nodiscard]] const std::shared_ptr<InputPipeline>& input_pipeline() const {
    return session_->input();
  }
  // The keyboard as a device (fed by key events on the viewport and the window).
  [[nodiscard]] KeyboardState& keyboard() const { return *keyboard_; }
  [[nodiscard]] InputDock& input_dock() const { return *input_dock_; }
  [[nodiscard]] TaskDock& task_dock() const { return *task_dock_; }
  [[nodiscard]] AutomatonPlotDock& automaton_plot_dock() const { return *automaton_plot_; }
  [[nodiscard]] TemplateEditorDock& template_editor() const { return *template_editor_; }
  // Simulation > Autonomy: checked while the SCIA automaton drives (it reflects the
  // template's status, also when the autonomy button toggled it).
  [[nodiscard]] QAction* autonomy_action() const { return autonomy_action_; }
  // The running template (null: direct teleoperation).
  [[nodiscard]] const std::shared_ptr<TemplateCommandSource>& template_source() const {
    return session_->template_source();
  }
  [[nodiscard]] ControlModesDock& control_modes_dock() const { return *control_modes_; }
  // The running DoF control (null: direct teleoperation or a template).
  [[nodiscard]] const std::shared_ptr<DofCommandSource>& dof_source() const {
    return session_->dof_source();
  }
  // Simulation > Control's fourth scheme, after ControlModesDock::Choice's three.
  static constexpr int kArbitrationControl = 3;
  // What the Control Modes dock's combo does (ControlModesDock::Choice): direct, classic or
  // adaptive DoF control; or kArbitrationControl, the reach-and-grasp task with the
  // Arbitration dock's method. A scheme replaces a running template, and a template the
  // scheme: one command source drives.
  void choose_control(int choice);
  [[nodiscard]] ArbitrationDock& arbitration_dock() const { return *arbitration_dock_; }
  // The experimenter's console.
  [[nodiscard]] StudyDock& study_dock() const { return *study_dock_; }
  // File > Record Input: the input frames of free driving into a recording file (null
  // while not recording).
  [[nodiscard]] const std::shared_ptr<InputRecorder>& input_recorder() const {
    return input_recorder_;
  }
  // The running reach-and-grasp task (null: another control scheme).
  [[nodiscard]] const std::shared_ptr<ArbitrationCommandSource>& arbitration_source() const {
    return session_->arbitration_source();
  }
  // What the Task dock's combo does: 0 = none, else a template name or file. A template
  // that does not load is reported and the previous choice stays.
  void choose_template(int index, const QString& name);
  // Whether SDL started (gamepads and joysticks are read); false = keyboard only.
  [[nodiscard]] bool gamepads_available() const { return gamepads_ != nullptr; }

  // The local .urdf file a drag carries, or empty if it carries none.
  [[nodiscard]] static QString urdf_from_mime(const QMimeData* mime);

 public Q_SLOTS:
  void log(scs::ui::LogLevel level, const QString& text);
  // Docks back to their default areas, all shown, none floating.
  void reset_layout();
  // The Template Editor's dock shown, in front of its tab group, its text focused (Ctrl+E).
  void show_template_editor();
  // Hands the viewport the latest snapshot if anything changed (display timer).
  void display_tick();
  // Sim time, real-time factor, FPS, input device (status timer).
  void refresh_status();
  // Input actions (pause, abort), warnings (device lost) and the Input dock (input timer).
  void input_tick();

 Q_SIGNALS:
  // Emitted after the request went to the runner.
  void pause_toggled(bool paused);
  void step_requested();
  void reset_requested();
  void robot_loaded(const QString& robot_name);
  void scene_loaded(const QString& scene_name);
  void first_frame(double seconds_since_start);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  MainWindow(std::unique_ptr<Session> own_session, Session* session, const GuiOptions& options,
             QWidget* parent);
  void create_viewport(const GuiOptions& options);
  void create_docks();
  void create_actions_and_menus();
  void create_view_menu_items(QMenu* view_menu);
  void create_simulation_menu();
  void create_status_bar();
  void create_input();
  void handle_input_action(Action action);
  void handle_input_notice(const InputNotice& notice);
  void update_input_banner(const InputFrame& frame);
  // The Autonomy action's check mark and enabled state, the "Automaton driving" banner.
  void update_autonomy();
  // The Control Modes dock from the running DoF control's status, if it moved (input
  // timer: the smart glasses follow a mode key at once, not at the display's rate).
  void refresh_control_modes();
  QWidget* create_template_editor();
  // ui/main_window_study.cpp: the Study dock and what the window does for a session.
  QWidget* create_study_dock();
  // The Task dock shows `source` (a study trial's template; null: the studio's own).
  void show_trial_template(std::shared_ptr<const TemplateCommandSource> source);
  void open_startup_study();  // the --study of the command line, or the crashed session
  QDockWidget* add_dock(const char* object_name, const QString& title, QWidget* content);
  void open_robot_dialog();
  void open_scene_dialog();
  // File > Record Input toggled: asks for the file and starts, or finishes the file.
  void record_input(bool on);
  void show_about();
  void report_error(const QString& title, const QString& text);
  // Logs and reports a failed load (`what`: "robot" or "scene"), naming what stays loaded.
  bool report_load_failure(const Diagnostic& error, const QString& what, const QString& file);
  bool robot_loaded_from(const Expected<void>& result, const QString& file);
  bool scene_loaded_from(const Expected<void>& result, const QString& file);
  // SessionListener: the window follows the session, whoever changed it.
  void robot_changed() override;
  void scene_changed() override;
  void scheme_changed() override;
  // The Control menu, the Control Modes, Arbitration, Task and Plots docks for the
  // session's scheme.
  void show_scheme();
  void frame_home();
  void set_speed(double speed);
  void change_speed(int direction);
  void update_simulation_actions();
  void update_title();
  void on_frame_drawn();
  void save_settings() const;
  void restore_settings();

  GuiOptions options_;
  std::unique_ptr<Session> own_session_;  // null: the window shows the application's
  Session* session_;                      // never null
  ErrorReporter error_reporter_;
  FileChooser file_chooser_;
  FileChooser save_file_chooser_;

  // Input: the session's pipeline (it outlives the session's runner).
  std::shared_ptr<InputPipeline> input_;
  std::shared_ptr<KeyboardState> keyboard_;
  std::shared_ptr<SdlGamepadSource> gamepads_;  // null: SDL did not start
  KeyboardInput* keyboard_input_ = nullptr;
  InputDock* input_dock_ = nullptr;
  TaskDock* task_dock_ = nullptr;
  AutomatonPlotDock* automaton_plot_ = nullptr;
  TemplateEditorDock* template_editor_ = nullptr;
  ControlModesDock* control_modes_ = nullptr;
  QActionGroup* control_group_ = nullptr;  // Simulation > Control: direct, classic, adaptive, arb.
  ArbitrationDock* arbitration_dock_ = nullptr;
  StudyDock* study_dock_ = nullptr;
  std::shared_ptr<InputRecorder> input_recorder_;  // File > Record Input
  QAction* record_action_ = nullptr;
  int template_index_ = 0;  // its Task dock entry
  // The template the Task and Plots docks show, so a new one (a new plot) is told apart.
  const TemplateCommandSource* shown_template_ = nullptr;
  // Banner texts: per device kind lost, and an experimenter abort.
  std::vector<std::pair<DeviceKind, QString>> lost_devices_;
  QString abort_banner_;

  Viewport* viewport_ = nullptr;  // the central widget
  CameraController camera_;
  render::VisualAids aids_;
  std::uint64_t aids_revision_ = 0;
  // What the viewport shows, to redraw only on change.
  std::shared_ptr<const SimSnapshot> shown_snapshot_;
  std::optional<render::FrameState> frame_;
  std::uint64_t shown_camera_revision_ = ~0ull;
  std::uint64_t shown_aids_revision_ = ~0ull;
  bool frame_dirty_ = true;
  std::int64_t shown_dof_ticks_ = -1;  // DofControlStatus::ticks the dock shows
  bool first_frame_logged_ = false;
  double last_show_s_ = -1e9;          // seconds_since_process_start() of the last show_frame()
  double startup_load_begin_s_ = 0.0;  // seconds_since_process_start() around
  double startup_load_end_s_ = 0.0;    // load_startup_content()
  std::string logged_runner_error_;    // each failed reset is logged once

  LogView* log_view_ = nullptr;
  QList<QDockWidget*> docks_;
  QAction* pause_action_ = nullptr;
  QAction* step_action_ = nullptr;
  QAction* reset_action_ = nullptr;
  QAction* follow_action_ = nullptr;
  QAction* faster_action_ = nullptr;
  QAction* slower_action_ = nullptr;
  QAction* autonomy_action_ = nullptr;
  QActionGroup* speed_group_ = nullptr;
  QMenu* speed_menu_ = nullptr;
  QTimer* display_timer_ = nullptr;
  QTimer* status_timer_ = nullptr;
  QTimer* input_timer_ = nullptr;
  QLabel* input_banner_ = nullptr;
  QLabel* automaton_banner_ = nullptr;
};

}  // namespace scs::ui
