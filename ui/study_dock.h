#pragma once
// The experimenter's console (the Study dock): a new study from a protocol file or an
// existing study database; the participant (ID, group, notes; a warning when the ID is in
// the study already) and their counterbalanced order before the start; then the live
// session (ui/live_study.h): condition k of n, trial i of m, the trial's timer, the task's
// state, the last trial's result and metrics; start, pause, abort trial, repeat trial, skip
// condition; notes into the log with the time. The participant's screen is a window of its
// own (ui/participant_window.h).
//
// Shortcuts: Ctrl+Alt+letter, which no shipped teleoperation binding reads (a test checks
// it against every keyboard binding, as for the menus).
//
// On start-up after a crash, check_interrupted() asks "Session P07 of study X was
// interrupted at condition 2, trial 3 — resume?" for the last study database used, and
// resumes it as the engine does (the interrupted trial runs again).
#include <QString>
#include <QWidget>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/session/session.h"
#include "core/study/protocol.h"
#include "ui/gui_main.h"

class QAction;
class QCheckBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QPushButton;
class QTimer;

namespace scs {
class KeyboardState;
}

namespace scs::ui {

class LiveStudy;
class ParticipantWindow;

class StudyDock : public QWidget {
  Q_OBJECT

 public:
  using FileChooser =
      std::function<QString(const QString& caption, const QString& dir, const QString& filter)>;
  // A yes/no question; default: a modal QMessageBox. Tests answer it.
  using Asker = std::function<bool(const QString& title, const QString& text)>;
  using ErrorReporter = std::function<void(const QString& title, const QString& text)>;

  StudyDock(Session& session, std::shared_ptr<KeyboardState> keyboard,
            GuiOptions::ViewportKind viewport, QWidget* parent = nullptr);
  ~StudyDock() override;

  void set_open_file_chooser(FileChooser chooser) { open_chooser_ = std::move(chooser); }
  void set_save_file_chooser(FileChooser chooser) { save_chooser_ = std::move(chooser); }
  void set_asker(Asker asker) { asker_ = std::move(asker); }
  void set_error_reporter(ErrorReporter reporter) { error_reporter_ = std::move(reporter); }

  // A new study database at `db_path` for the protocol file; false (reported) on error.
  bool new_study(const QString& protocol_path, const QString& db_path);
  // An existing study database (its protocol is the one stored in it).
  bool open_study(const QString& db_path);
  // The resume question for the last study database used, if a session in it was
  // interrupted; true if the experimenter chose to resume (the session runs).
  bool check_interrupted();
  // Fills in the participant's ID (its order and any warning follow).
  void set_participant(const QString& id);

  [[nodiscard]] ParticipantWindow& participant_window();
  [[nodiscard]] LiveStudy* live() const { return live_.get(); }
  [[nodiscard]] QString db_path() const { return db_path_; }
  // The experimenter's actions, with their shortcuts.
  [[nodiscard]] QList<QAction*> experimenter_actions() const;
  // A session runs (the experimenter's window must not change the task meanwhile).
  [[nodiscard]] bool session_running() const;
  // The participant's screen is shown and shows the trial's view.
  [[nodiscard]] bool participant_view_active() const;
  // Quitting mid-session: asks "A session is running — quit and keep it resumable?";
  // true (quit) at once when no session runs.
  bool confirm_quit();
  // Ends a running session's thread for a quit: the session is left interrupted (as after
  // a crash), so the resume question offers it at the next start; nothing done is lost.
  void interrupt_session();

  static inline const QString kLastStudyKey = QStringLiteral("study/last_database");

 Q_SIGNALS:
  // A session started (true) or ended, was interrupted (false).
  void running_changed(bool running);
  // The template the running trial drives with changed (null: no template trial runs):
  // the window's Task dock shows it while the trial runs.
  void trial_template_changed(std::shared_ptr<const scs::TemplateCommandSource> source);

 public Q_SLOTS:
  // The progress labels and the trial's timer (a 4 Hz timer calls it).
  void refresh();

 private:
  void build();
  QAction* add_action(const char* name, const QString& text, int key, void (StudyDock::*slot)());
  void choose_new_study();
  void choose_open_study();
  bool load(const QString& db_path, std::optional<study::Protocol> protocol);
  void participant_edited();
  void start_pressed();
  void pause_pressed();
  void abort_pressed();
  void repeat_pressed();
  void skip_pressed();
  void note_pressed();
  bool start_session(bool resume);
  void session_finished(bool ok, const QString& message);
  void report(const QString& title, const QString& text);
  void update_buttons();
  // While a session runs, keys in the experimenter's window drive the robot (SessionKeys).
  void set_session_keys(bool on);

  Session& session_;
  std::shared_ptr<KeyboardState> keyboard_;
  GuiOptions::ViewportKind viewport_kind_;
  std::optional<study::Protocol> protocol_;
  QString db_path_;
  std::unique_ptr<LiveStudy> live_;
  ParticipantWindow* participant_ = nullptr;  // a top-level window of its own, owned here
  FileChooser open_chooser_, save_chooser_;
  Asker asker_;
  ErrorReporter error_reporter_;

  QLabel* study_label_ = nullptr;
  QLineEdit* participant_edit_ = nullptr;
  QLineEdit* group_edit_ = nullptr;
  QPlainTextEdit* participant_notes_ = nullptr;
  QLabel* duplicate_label_ = nullptr;
  QLabel* order_label_ = nullptr;
  QLabel* condition_label_ = nullptr;
  QLabel* trial_label_ = nullptr;
  QLabel* timer_label_ = nullptr;
  QLabel* state_label_ = nullptr;
  QLabel* last_trial_label_ = nullptr;
  QLabel* session_label_ = nullptr;
  QPushButton* start_button_ = nullptr;
  QPushButton* pause_button_ = nullptr;
  QPushButton* abort_button_ = nullptr;
  QPushButton* repeat_button_ = nullptr;
  QPushButton* skip_button_ = nullptr;
  QLineEdit* note_edit_ = nullptr;
  QPlainTextEdit* notes_log_ = nullptr;
  QCheckBox* show_participant_ = nullptr;
  QCheckBox* full_screen_ = nullptr;
  QAction* start_action_ = nullptr;
  QAction* pause_action_ = nullptr;
  QAction* abort_action_ = nullptr;
  QAction* repeat_action_ = nullptr;
  QAction* skip_action_ = nullptr;
  QAction* note_action_ = nullptr;
  QLabel* view_fps_label_ = nullptr;
  QTimer* timer_ = nullptr;
  QObject* session_keys_ = nullptr;                           // the key filter while a session runs
  bool shown_running_ = false;                                // what running_changed last said
  std::shared_ptr<const TemplateCommandSource> shown_stage_;  // trial_template_changed's
  bool paused_ = false;
};

}  // namespace scs::ui
