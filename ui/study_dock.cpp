#include "ui/study_dock.h"

#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMainWindow>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSettings>
#include <QTextEdit>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>

#include "core/input/input_source.h"
#include "core/study/study_file.h"
#include "core/study/study_log.h"
#include "ui/key_names.h"
#include "ui/live_study.h"
#include "ui/participant_window.h"

namespace scs::ui {
namespace {

QString qstr(const std::string& s) { return QString::fromStdString(s); }

QSettings settings() { return QSettings(QStringLiteral("scstudio"), QStringLiteral("scstudio")); }

QLabel* value_label(const char* name, QWidget* parent) {
  auto* label = new QLabel(QStringLiteral("—"), parent);
  label->setObjectName(QString::fromLatin1(name));
  label->setWordWrap(true);
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return label;
}

// A path a word-wrapping label may break after each '/' (a zero-width space there).
QString breakable_path(QString path) {
  return path.replace(QLatin1Char('/'), QStringLiteral("/\u200B"));
}

QPushButton* button(const char* name, const QString& text, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(QString::fromLatin1(name));
  return b;
}

// While a session runs, the participant's keys drive the robot wherever the experimenter's
// window has its focus (one keyboard, two windows: the experimenter clicks Pause, and the
// participant drives on): a key a focused button or list would take goes to the keyboard
// the session reads instead. Text fields keep their keys (the experimenter typing a note).
// Shortcuts never arrive here as key presses (Qt takes them first), so Ctrl+Alt+S etc. work.
class SessionKeys : public QObject {
 public:
  SessionKeys(std::shared_ptr<KeyboardState> keyboard, QWidget* window)
      : QObject(window), keyboard_(std::move(keyboard)), window_(window) {}

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override {
    if (event->type() != QEvent::KeyPress && event->type() != QEvent::KeyRelease) return false;
    auto* widget = qobject_cast<QWidget*>(watched);
    if (widget == nullptr || !in_window(widget) || takes_text(widget)) return false;
    auto* key = static_cast<QKeyEvent*>(event);
    if (key->key() == Qt::Key_Backtab) return false;  // the keyboard's way to move the focus
    const std::string name = sdl_key_name(*key);
    if (name.empty()) return false;
    if (!key->isAutoRepeat()) keyboard_->set_key(name, event->type() == QEvent::KeyPress);
    return true;
  }

 private:
  // The experimenter's window or one of its floating docks; not a dialog, not a menu.
  [[nodiscard]] bool in_window(const QWidget* w) const {
    const QWidget* top = w->window();
    return top == window_ ||
           (qobject_cast<const QDockWidget*>(top) != nullptr && window_->isAncestorOf(top));
  }
  static bool takes_text(const QWidget* w) {
    if (const auto* e = qobject_cast<const QLineEdit*>(w)) return !e->isReadOnly();
    if (const auto* e = qobject_cast<const QPlainTextEdit*>(w)) return !e->isReadOnly();
    if (const auto* e = qobject_cast<const QTextEdit*>(w)) return !e->isReadOnly();
    if (qobject_cast<const QAbstractSpinBox*>(w) != nullptr) return true;
    const auto* combo = qobject_cast<const QComboBox*>(w);
    return combo != nullptr && combo->isEditable();
  }

  std::shared_ptr<KeyboardState> keyboard_;
  QWidget* window_;
};

}  // namespace

StudyDock::StudyDock(Session& session, std::shared_ptr<KeyboardState> keyboard,
                     GuiOptions::ViewportKind viewport, QWidget* parent)
    : QWidget(parent), session_(session), keyboard_(std::move(keyboard)), viewport_kind_(viewport) {
  setObjectName(QStringLiteral("study_dock"));
  open_chooser_ = [this](const QString& caption, const QString& dir, const QString& filter) {
    return QFileDialog::getOpenFileName(this, caption, dir, filter);
  };
  save_chooser_ = [this](const QString& caption, const QString& dir, const QString& filter) {
    return QFileDialog::getSaveFileName(this, caption, dir, filter);
  };
  asker_ = [this](const QString& title, const QString& text) {
    return QMessageBox::question(this, title, text) == QMessageBox::Yes;
  };
  error_reporter_ = [this](const QString& title, const QString& text) {
    QMessageBox::critical(this, title, text);
  };
  build();
  timer_ = new QTimer(this);
  timer_->setInterval(250);
  connect(timer_, &QTimer::timeout, this, &StudyDock::refresh);
  timer_->start();
  update_buttons();
}

StudyDock::~StudyDock() {
  set_session_keys(false);
  live_.reset();  // the engine's thread ends before the windows it shows go
  delete participant_;
}

bool StudyDock::session_running() const { return live_ && live_->running(); }

bool StudyDock::participant_view_active() const {
  return participant_ != nullptr && participant_->isVisible() &&
         participant_->page() == QLatin1String("trial");
}

bool StudyDock::confirm_quit() {
  if (!session_running()) return true;
  return asker_(tr("A session is running"),
                tr("A session is running — quit and keep it resumable?\n\nEverything done so "
                   "far stays in the study database; the trial that runs now is run again when "
                   "the session is resumed at the next start."));
}

void StudyDock::interrupt_session() {
  // A shown participant's window would keep the application from quitting.
  if (participant_ != nullptr) participant_->hide();
  if (!live_) return;
  const bool was_running = live_->running();
  live_.reset();  // cancels what the engine waits for; the session is left interrupted
  set_session_keys(false);
  if (was_running) {
    session_label_->setText(tr("Interrupted: Start resumes it"));
    participant_edited();
  }
  update_buttons();
}

void StudyDock::set_session_keys(bool on) {
  if (on == (session_keys_ != nullptr)) return;
  if (on) {
    QWidget* main = window();  // the main window, also when this dock floats
    for (QWidget* w = this; w != nullptr; w = w->parentWidget()) {
      if (qobject_cast<QMainWindow*>(w) != nullptr) main = w;
    }
    session_keys_ = new SessionKeys(keyboard_, main);
    QApplication::instance()->installEventFilter(session_keys_);
  } else {
    QApplication::instance()->removeEventFilter(session_keys_);
    delete session_keys_;
    session_keys_ = nullptr;
    keyboard_->release_all();  // a key held as the session ended does not stay held
  }
}

QAction* StudyDock::add_action(const char* name, const QString& text, int key,
                               void (StudyDock::*slot)()) {
  auto* a = new QAction(text, this);
  a->setObjectName(QString::fromLatin1(name));
  a->setShortcut(QKeySequence(
      QKeyCombination(Qt::ControlModifier | Qt::AltModifier, static_cast<Qt::Key>(key))));
  // The experimenter's window, wherever the focus is in it (the participant's has none).
  a->setShortcutContext(Qt::WindowShortcut);
  connect(a, &QAction::triggered, this, slot);
  addAction(a);
  return a;
}

void StudyDock::build() {
  auto* layout = new QVBoxLayout(this);
  auto* files = new QHBoxLayout;
  QPushButton* new_button = button("study.new", tr("New Study…"), this);
  QPushButton* open_button = button("study.open", tr("Open Study…"), this);
  connect(new_button, &QPushButton::clicked, this, &StudyDock::choose_new_study);
  connect(open_button, &QPushButton::clicked, this, &StudyDock::choose_open_study);
  files->addWidget(new_button);
  files->addWidget(open_button);
  layout->addLayout(files);
  study_label_ = value_label("study.name", this);
  study_label_->setText(tr("No study open."));
  layout->addWidget(study_label_);

  auto* who = new QGroupBox(tr("Participant"), this);
  auto* form = new QFormLayout(who);
  participant_edit_ = new QLineEdit(who);
  participant_edit_->setObjectName(QStringLiteral("study.participant"));
  participant_edit_->setPlaceholderText(tr("e.g. P07"));
  group_edit_ = new QLineEdit(who);
  group_edit_->setObjectName(QStringLiteral("study.group"));
  participant_notes_ = new QPlainTextEdit(who);
  participant_notes_->setObjectName(QStringLiteral("study.participant_notes"));
  participant_notes_->setMaximumHeight(60);
  duplicate_label_ = value_label("study.duplicate", who);
  duplicate_label_->setText(QString());
  duplicate_label_->setStyleSheet(QStringLiteral("color: #b35c00;"));
  order_label_ = value_label("study.order", who);
  form->addRow(tr("ID"), participant_edit_);
  form->addRow(tr("Group"), group_edit_);
  form->addRow(tr("Notes"), participant_notes_);
  form->addRow(duplicate_label_);
  form->addRow(tr("Order"), order_label_);
  connect(participant_edit_, &QLineEdit::textChanged, this, &StudyDock::participant_edited);
  layout->addWidget(who);

  auto* progress = new QGroupBox(tr("Session"), this);
  auto* p = new QFormLayout(progress);
  session_label_ = value_label("study.session", progress);
  condition_label_ = value_label("study.progress.condition", progress);
  trial_label_ = value_label("study.progress.trial", progress);
  timer_label_ = value_label("study.progress.timer", progress);
  state_label_ = value_label("study.progress.state", progress);
  last_trial_label_ = value_label("study.last_trial", progress);
  p->addRow(tr("Status"), session_label_);
  p->addRow(tr("Condition"), condition_label_);
  p->addRow(tr("Trial"), trial_label_);
  p->addRow(tr("Time"), timer_label_);
  p->addRow(tr("Task"), state_label_);
  p->addRow(tr("Last trial"), last_trial_label_);
  view_fps_label_ = value_label("study.participant_fps", progress);
  view_fps_label_->setToolTip(tr("Frames per second the participant's screen shows"));
  p->addRow(tr("Their view"), view_fps_label_);
  layout->addWidget(progress);

  start_action_ =
      add_action("action.study.start", tr("Start"), Qt::Key_S, &StudyDock::start_pressed);
  pause_action_ =
      add_action("action.study.pause", tr("Pause"), Qt::Key_P, &StudyDock::pause_pressed);
  abort_action_ =
      add_action("action.study.abort", tr("Abort Trial"), Qt::Key_A, &StudyDock::abort_pressed);
  repeat_action_ =
      add_action("action.study.repeat", tr("Repeat Trial"), Qt::Key_R, &StudyDock::repeat_pressed);
  skip_action_ =
      add_action("action.study.skip", tr("Skip Condition"), Qt::Key_K, &StudyDock::skip_pressed);
  note_action_ =
      add_action("action.study.note", tr("Add Note"), Qt::Key_N, &StudyDock::note_pressed);
  // Two to a row, so the console fits the dock's default width (and a narrower one down
  // to its minimum) without a horizontal scroll bar; the shortcut is in each tooltip.
  auto* buttons = new QGridLayout;
  start_button_ = button("study.start", tr("Start Session"), this);
  pause_button_ = button("study.pause", tr("Pause"), this);
  abort_button_ = button("study.abort", tr("Abort Trial"), this);
  repeat_button_ = button("study.repeat", tr("Repeat Trial"), this);
  skip_button_ = button("study.skip", tr("Skip Condition"), this);
  const std::pair<QPushButton*, QAction*> pairs[] = {{start_button_, start_action_},
                                                     {pause_button_, pause_action_},
                                                     {abort_button_, abort_action_},
                                                     {repeat_button_, repeat_action_},
                                                     {skip_button_, skip_action_}};
  int n = 0;
  for (const auto& [b, a] : pairs) {
    b->setToolTip(a->shortcut().toString(QKeySequence::NativeText));
    connect(b, &QPushButton::clicked, a, &QAction::trigger);
    buttons->addWidget(b, n / 2, n % 2);
    ++n;
  }
  layout->addLayout(buttons);

  auto* notes = new QHBoxLayout;
  note_edit_ = new QLineEdit(this);
  note_edit_->setObjectName(QStringLiteral("study.note"));
  note_edit_->setPlaceholderText(tr("A note for the log"));
  note_edit_->setToolTip(tr("A note for the log, with the time (%1)")
                             .arg(note_action_->shortcut().toString(QKeySequence::NativeText)));
  connect(note_edit_, &QLineEdit::returnPressed, this, &StudyDock::note_pressed);
  QPushButton* add_note = button("study.add_note", tr("Add Note"), this);
  add_note->setToolTip(tr("Add the note to the log (%1)")
                           .arg(note_action_->shortcut().toString(QKeySequence::NativeText)));
  connect(add_note, &QPushButton::clicked, this, &StudyDock::note_pressed);
  notes->addWidget(note_edit_);
  notes->addWidget(add_note);
  layout->addLayout(notes);
  notes_log_ = new QPlainTextEdit(this);
  notes_log_->setObjectName(QStringLiteral("study.notes_log"));
  notes_log_->setReadOnly(true);
  notes_log_->setMaximumHeight(80);
  layout->addWidget(notes_log_);

  auto* screens = new QHBoxLayout;
  show_participant_ = new QCheckBox(tr("Participant window"), this);
  show_participant_->setObjectName(QStringLiteral("study.show_participant"));
  full_screen_ = new QCheckBox(tr("Full screen"), this);
  full_screen_->setObjectName(QStringLiteral("study.full_screen"));
  connect(show_participant_, &QCheckBox::toggled, this, [this](bool on) {
    participant_window().setVisible(on);
    if (on && full_screen_->isChecked()) participant_window().set_full_screen(true);
  });
  connect(full_screen_, &QCheckBox::toggled, this, [this](bool on) {
    if (participant_window().isVisible()) participant_window().set_full_screen(on);
  });
  screens->addWidget(show_participant_);
  screens->addWidget(full_screen_);
  layout->addLayout(screens);
  layout->addStretch(1);
}

ParticipantWindow& StudyDock::participant_window() {
  if (participant_ == nullptr) {
    // Top-level and without a parent: the experimenter's window does not own its place.
    participant_ = new ParticipantWindow(session_, keyboard_, viewport_kind_);
  }
  return *participant_;
}

QList<QAction*> StudyDock::experimenter_actions() const {
  return {start_action_, pause_action_, abort_action_, repeat_action_, skip_action_, note_action_};
}

void StudyDock::report(const QString& title, const QString& text) {
  if (error_reporter_) error_reporter_(title, text);
}

void StudyDock::choose_new_study() {
  const QString protocol = open_chooser_(tr("Study Protocol"), QString(),
                                         tr("Study protocols (*.yaml *.yml);;All files (*)"));
  if (protocol.isEmpty()) return;
  const QString db = save_chooser_(tr("New Study Database"), QFileInfo(protocol).absolutePath(),
                                   tr("Study databases (*.db);;All files (*)"));
  if (db.isEmpty()) return;
  new_study(protocol, db);
}

void StudyDock::choose_open_study() {
  const QString db = open_chooser_(tr("Open Study Database"), QString(),
                                   tr("Study databases (*.db);;All files (*)"));
  if (!db.isEmpty()) open_study(db);
}

bool StudyDock::new_study(const QString& protocol_path, const QString& db_path) {
  Expected<study::Protocol> p = study::load_protocol_file(protocol_path.toStdString());
  if (!p) {
    report(tr("Cannot read the protocol"), qstr(p.error().str()));
    return false;
  }
  if (QFileInfo::exists(db_path)) {
    report(tr("Cannot create the study"),
           tr("%1 exists already: open it with Open Study, or choose a new file.").arg(db_path));
    return false;
  }
  return load(db_path, std::move(p.value()));
}

bool StudyDock::open_study(const QString& db_path) {
  Expected<study::Protocol> p = study::study_protocol(db_path.toStdString());
  if (!p) {
    report(tr("Cannot open the study"), qstr(p.error().str()));
    return false;
  }
  return load(db_path, std::move(p.value()));
}

bool StudyDock::load(const QString& db_path, std::optional<study::Protocol> protocol) {
  if (live_ && live_->running()) {
    report(tr("A session is running"), tr("Finish or abort the running session first."));
    return false;
  }
  // Created (or checked against its protocol) now, so a bad file is said at once.
  Expected<std::unique_ptr<study::StudyLog>> log =
      study::StudyLog::open(db_path.toStdString(), protocol->id, protocol->text);
  if (!log) {
    report(tr("Cannot open the study"), qstr(log.error().str()));
    return false;
  }
  log->reset();
  protocol_ = std::move(protocol);
  db_path_ = db_path;
  live_.reset();
  settings().setValue(kLastStudyKey, db_path);
  study_label_->setText(tr("%1 (%2)\n%3")
                            .arg(qstr(protocol_->title.empty() ? protocol_->id : protocol_->title),
                                 qstr(protocol_->id), breakable_path(db_path)));
  study_label_->setToolTip(db_path);
  participant_edited();
  update_buttons();
  return true;
}

void StudyDock::participant_edited() {
  duplicate_label_->clear();
  if (!protocol_) return;
  const std::string id = participant_edit_->text().trimmed().toStdString();
  const std::vector<study::StudyParticipant> all =
      study::study_participants(db_path_.toStdString());
  int number = static_cast<int>(all.size()) + 1;  // a new participant's
  for (const study::StudyParticipant& p : all) {
    if (p.id != id) continue;
    number = p.number;
    duplicate_label_->setText(
        p.last_session_status == "completed"
            ? tr("%1 is in this study already and has completed it: a new session needs a new ID.")
                  .arg(qstr(id))
        : p.last_session_status == "interrupted" || p.last_session_status == "running"
            ? tr("%1 is in this study already: their session was interrupted; Start resumes it.")
                  .arg(qstr(id))
            : tr("%1 is in this study already (participant %2).").arg(qstr(id)).arg(p.number));
  }
  QStringList order;
  for (const int c : study::participant_conditions(*protocol_, number)) {
    order << qstr(protocol_->conditions[static_cast<std::size_t>(c)].id);
  }
  order_label_->setText(id.empty()
                            ? QStringLiteral("—")
                            : tr("P%1: %2").arg(number).arg(order.join(QStringLiteral(" → "))));
  update_buttons();
}

void StudyDock::set_participant(const QString& id) { participant_edit_->setText(id); }

void StudyDock::start_pressed() {
  if (live_ && live_->running()) {
    if (live_->waiting_for_start()) live_->control().start();
    return;
  }
  if (!protocol_) return;
  const std::string id = participant_edit_->text().trimmed().toStdString();
  bool resume = false;
  for (const study::StudyParticipant& p : study::study_participants(db_path_.toStdString())) {
    if (p.id == id &&
        (p.last_session_status == "interrupted" || p.last_session_status == "running"))
      resume = true;
  }
  start_session(resume);
}

bool StudyDock::start_session(bool resume) {
  const std::string id = participant_edit_->text().trimmed().toStdString();
  if (id.empty()) {
    report(tr("No participant"), tr("Enter the participant's ID first."));
    return false;
  }
  live_ = std::make_unique<LiveStudy>(session_, *protocol_, db_path_.toStdString(),
                                      &participant_window());
  connect(live_.get(), &LiveStudy::condition_started, this,
          [this](const QString& condition, const QString&) {
            session_label_->setText(tr("Instructions of %1 on screen: press Start").arg(condition));
            update_buttons();
          });
  connect(live_.get(), &LiveStudy::trial_started, this, [this] {
    session_label_->setText(tr("Trial running"));
    update_buttons();
  });
  connect(live_.get(), &LiveStudy::trial_ended, this, [this](const QString& summary) {
    last_trial_label_->setText(summary);
    session_label_->setText(tr("Between trials"));
  });
  connect(live_.get(), &LiveStudy::questionnaire_shown, this,
          [this](const QString& where, const QString& q) {
            session_label_->setText(
                tr("Questionnaire %1 (%2) on the participant's screen").arg(q, where));
          });
  connect(live_.get(), &LiveStudy::finished, this, &StudyDock::session_finished);
  LiveStudy::Start s;
  s.participant_id = id;
  s.group = group_edit_->text().trimmed().toStdString();
  s.notes = participant_notes_->toPlainText().trimmed().toStdString();
  s.resume = resume;
  if (Expected<void> ok = live_->start(s); !ok) {
    report(tr("Cannot start the session"), qstr(ok.error().str()));
    live_.reset();
    return false;
  }
  if (!participant_window().isVisible()) show_participant_->setChecked(true);
  session_label_->setText(resume ? tr("Resuming") : tr("Starting"));
  paused_ = false;
  update_buttons();
  return true;
}

void StudyDock::session_finished(bool ok, const QString& message) {
  session_label_->setText(message);
  if (!ok) report(tr("The session ended"), message);
  participant_edited();
  update_buttons();
}

void StudyDock::pause_pressed() {
  if (!live_ || !live_->running()) return;
  paused_ = !paused_;
  if (paused_) {
    live_->control().pause();
  } else {
    live_->control().resume();
  }
  update_buttons();
}

void StudyDock::abort_pressed() {
  if (live_ && live_->running()) live_->control().abort_trial();
}

void StudyDock::repeat_pressed() {
  if (live_ && live_->running()) live_->control().repeat_trial();
}

void StudyDock::skip_pressed() {
  if (live_ && live_->running()) live_->control().skip_condition();
}

void StudyDock::note_pressed() {
  const QString text = note_edit_->text().trimmed();
  if (text.isEmpty()) {
    note_edit_->setFocus(Qt::ShortcutFocusReason);
    return;
  }
  if (!live_ || !live_->running()) {
    report(tr("No session"), tr("Notes go into a running session's log."));
    return;
  }
  live_->control().note(text.toStdString());  // the log stamps it with the wall time
  notes_log_->appendPlainText(QStringLiteral("%1  %2").arg(
      QDateTime::currentDateTime().toString(QStringLiteral("HH:mm:ss")), text));
  note_edit_->clear();
  // The note is in: the keys are the participant's again (a text field keeps its keys).
  if (note_edit_->hasFocus()) note_edit_->clearFocus();
}

void StudyDock::update_buttons() {
  const bool running = session_running();
  if (running != shown_running_) {
    shown_running_ = running;
    set_session_keys(running);
    Q_EMIT running_changed(running);
  }
  const bool can_start = (running && live_->waiting_for_start()) ||
                         (!running && protocol_ && !participant_edit_->text().trimmed().isEmpty());
  start_action_->setEnabled(can_start);
  start_button_->setEnabled(can_start);
  start_button_->setText(running ? tr("Start Condition") : tr("Start Session"));
  for (QAction* a : {pause_action_, abort_action_, repeat_action_, skip_action_})
    a->setEnabled(running);
  for (QPushButton* b : {pause_button_, abort_button_, repeat_button_, skip_button_})
    b->setEnabled(running);
  pause_button_->setText(paused_ ? tr("Resume") : tr("Pause"));
  pause_action_->setText(paused_ ? tr("Resume") : tr("Pause"));
  participant_edit_->setEnabled(!running);
  group_edit_->setEnabled(!running);
}

void StudyDock::refresh() {
  if (!live_) return;
  const std::shared_ptr<study::LiveTrial> trial = live_->trial();
  std::shared_ptr<const TemplateCommandSource> stage = trial ? trial->stage() : nullptr;
  if (stage != shown_stage_) {
    shown_stage_ = stage;
    Q_EMIT trial_template_changed(stage);
  }
  const LiveProgress& p = live_->progress();
  if (p.condition > 0) {
    condition_label_->setText(tr("%1 of %2: %3")
                                  .arg(p.condition)
                                  .arg(std::max(p.conditions, p.condition))
                                  .arg(p.condition_id));
  }
  if (p.trial > 0) {
    trial_label_->setText(p.practice ? tr("%1 of %2 (practice)").arg(p.trial).arg(p.trials)
                                     : tr("%1 of %2").arg(p.trial).arg(p.trials));
  }
  if (const std::shared_ptr<study::LiveTrial>& t = trial) {
    const study::LiveTrialStatus s = t->status();
    timer_label_->setText(tr("%1 s of %2 s").arg(s.t_s, 0, 'f', 1).arg(p.time_limit_s, 0, 'f', 0));
    state_label_->setText(s.state.empty() ? QStringLiteral("—") : qstr(s.state));
  }
  view_fps_label_->setText(participant_view_active()
                               ? tr("%1 FPS").arg(qRound(participant_->view_fps()))
                               : QStringLiteral("—"));
  update_buttons();
}

bool StudyDock::check_interrupted() {
  const QString db = settings().value(kLastStudyKey).toString();
  if (db.isEmpty() || !QFileInfo::exists(db)) return false;
  Expected<study::Protocol> p = study::study_protocol(db.toStdString());
  if (!p) return false;
  // Opening marks a session whose process died as interrupted.
  Expected<std::unique_ptr<study::StudyLog>> log =
      study::StudyLog::open(db.toStdString(), p->id, p->text);
  if (!log) return false;
  const std::vector<study::InterruptedSession> interrupted = (*log)->interrupted_sessions();
  log->reset();
  if (interrupted.empty()) return false;
  const study::InterruptedSession& s = interrupted.back();
  int condition = 1, trial = 1;
  if (!s.trials.empty()) {
    condition = s.trials.back().key.condition_position;
    trial = s.trials.back().key.trial_index;
  }
  const QString text = tr("Session %1 of study %2 was interrupted at condition %3, trial %4 — "
                          "resume?")
                           .arg(qstr(s.participant_id), qstr(p->id))
                           .arg(condition)
                           .arg(trial);
  if (!load(db, std::move(p.value()))) return false;
  participant_edit_->setText(qstr(s.participant_id));
  if (!asker_(tr("Resume the interrupted session?"), text)) return false;
  return start_session(true);
}

}  // namespace scs::ui
