#pragma once
// The studio's main window: placeholder viewport, docks, menus, status bar.
// The simulation, renderer and panels plug in here in later issues.
#include <QMainWindow>
#include <QString>
#include <QStringList>
#include <functional>
#include <optional>

#include "core/robot/robot_model.h"
#include "core/robot/urdf_loader.h"
#include "ui/gui_main.h"
#include "ui/log_view.h"

class QAction;
class QCloseEvent;
class QDockWidget;
class QDragEnterEvent;
class QDropEvent;
class QLabel;
class QMimeData;

namespace scs::ui {

class ViewportPlaceholder;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  // Shows a user-facing error. The default opens a modal QMessageBox::critical; tests swap
  // it for a recorder so an offscreen run never blocks on a dialog.
  using ErrorReporter = std::function<void(const QString& title, const QString& text)>;
  // Asks for a file to open; empty = cancelled. Default: QFileDialog::getOpenFileName.
  using FileChooser =
      std::function<QString(const QString& caption, const QString& dir, const QString& filter)>;

  // Bumped whenever docks are added or renamed, so a stale saved layout is ignored.
  static constexpr int kLayoutVersion = 1;

  explicit MainWindow(const GuiOptions& options = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  // Loads a URDF file. On failure the error is reported and logged, and the robot that was
  // loaded before stays loaded. Returns true on success.
  bool load_robot_file(const QString& path);
  // `id_or_path` is a robot id of RobotRegistry::builtin() ("panda") or a path to a .urdf.
  bool load_robot(const QString& id_or_path);

  void set_error_reporter(ErrorReporter reporter);
  void set_file_chooser(FileChooser chooser);

  // nullptr until a robot is loaded. Out of line: inlined, g++'s -Wnull-dereference flags
  // every caller that checks the result first.
  [[nodiscard]] const RobotModel* robot() const;
  [[nodiscard]] const QString& robot_file() const { return robot_file_; }
  [[nodiscard]] const QString& scene() const { return scene_; }
  [[nodiscard]] QString log_text() const;

  // The local .urdf file a drag carries, or empty if it carries none.
  [[nodiscard]] static QString urdf_from_mime(const QMimeData* mime);

 public Q_SLOTS:
  void log(scs::ui::LogLevel level, const QString& text);
  // Docks back to their default areas, all shown, none floating.
  void reset_layout();

 Q_SIGNALS:
  // Simulation requests; the simulation issue connects these to the sim loop.
  void pause_toggled(bool paused);
  void step_requested();
  void reset_requested();
  void robot_loaded(const QString& robot_name);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void create_docks();
  void create_actions_and_menus();
  void create_status_bar();
  QDockWidget* add_dock(const char* object_name, const QString& title, QWidget* content);
  void open_robot_dialog();
  void show_about();
  void report_error(const QString& title, const QString& text);
  void update_simulation_actions();
  void update_title();
  void save_settings() const;
  void restore_settings();

  UrdfLoadOptions load_options_;
  QString scene_;
  std::optional<RobotModel> robot_;
  QString robot_file_;
  ErrorReporter error_reporter_;
  FileChooser file_chooser_;

  ViewportPlaceholder* viewport_ = nullptr;
  LogView* log_view_ = nullptr;
  QList<QDockWidget*> docks_;
  QAction* pause_action_ = nullptr;
  QAction* step_action_ = nullptr;
  QAction* reset_action_ = nullptr;
};

}  // namespace scs::ui
