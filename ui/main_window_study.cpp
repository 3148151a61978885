// The main window's side of a study session: the Study dock, what the window's other
// docks do while a session runs, and the study given on the command line.
#include <QDockWidget>
#include <QFileInfo>
#include <QScrollArea>

#include "ui/main_window.h"
#include "ui/main_window_common.h"
#include "ui/study_dock.h"
#include "ui/task_dock.h"
#include "ui/template_editor_dock.h"

namespace scs::ui {

QWidget* MainWindow::create_study_dock() {
  study_dock_ = new StudyDock(*session_, keyboard_, options_.viewport);
  study_dock_->set_open_file_chooser(
      [this](const QString& caption, const QString& dir, const QString& filter) {
        return file_chooser_(caption, dir, filter);
      });
  study_dock_->set_save_file_chooser(
      [this](const QString& caption, const QString& dir, const QString& filter) {
        return save_file_chooser_(caption, dir, filter);
      });
  study_dock_->set_error_reporter(
      [this](const QString& title, const QString& text) { report_error(title, text); });
  // Scrolled: the console's rows must not set the window's minimum size (a window 900 px
  // wide keeps its docks). They fit the dock's default width without scrolling sideways.
  auto* study_scroll = new QScrollArea;
  study_scroll->setWidgetResizable(true);
  study_scroll->setFrameShape(QFrame::NoFrame);
  study_scroll->setWidget(study_dock_);
  // While a session runs, the template editor applies nothing (the task stays the trial's)
  // and the Task dock is read-only; afterwards it shows the studio's template again.
  connect(study_dock_, &StudyDock::running_changed, this, [this](bool running) {
    template_editor_->apply_action()->setEnabled(!running);
    template_editor_->apply_action()->setStatusTip(
        running ? tr("A study session is running: templates are applied after it ends")
                : QString());
    if (!running) show_trial_template(nullptr);
    task_dock_->set_read_only(running);
  });
  connect(study_dock_, &StudyDock::trial_template_changed, this,
          [this](std::shared_ptr<const TemplateCommandSource> source) {
            show_trial_template(std::move(source));
          });
  return study_scroll;
}

void MainWindow::show_trial_template(std::shared_ptr<const TemplateCommandSource> source) {
  // The trial's template while one runs; else the studio's own (the session's scheme).
  task_dock_->set_source(source ? std::move(source) : template_source());
}

void MainWindow::open_startup_study() {
  // After a crash: the interrupted session of the last study, to resume.
  if (study_dock_->check_interrupted() || options_.study.empty()) return;
  // A database opens; a protocol starts a new study next to it (or opens the one there).
  QString db = qstr(options_.study);
  const bool protocol = db.endsWith(QLatin1String(".yaml")) || db.endsWith(QLatin1String(".yml"));
  if (protocol) db = db.left(db.lastIndexOf(QLatin1Char('.'))) + QStringLiteral(".db");
  const bool opened = protocol && !QFileInfo::exists(db)
                          ? study_dock_->new_study(qstr(options_.study), db)
                          : study_dock_->open_study(db);
  if (!opened) return;
  study_dock_->set_participant(qstr(options_.participant));
  for (QDockWidget* d : std::as_const(docks_)) {
    if (d->isAncestorOf(study_dock_)) d->raise();
  }
}

}  // namespace scs::ui
