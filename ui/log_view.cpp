#include "ui/log_view.h"

#include <QScrollBar>
#include <QTime>

namespace scs::ui {

namespace {
// Enough for a long session; older lines are dropped so memory stays bounded.
constexpr int kMaxLines = 20000;
}  // namespace

LogView::LogView(QWidget* parent) : QPlainTextEdit(parent) {
  setObjectName(QStringLiteral("log.view"));
  setReadOnly(true);
  // A dropped .urdf must reach the main window, not be pasted here as text.
  setAcceptDrops(false);
  setLineWrapMode(QPlainTextEdit::NoWrap);
  setMaximumBlockCount(kMaxLines);
  setFont(QFont(QStringLiteral("monospace")));
  setAccessibleName(tr("Log"));
}

QString LogView::level_name(Level level) {
  switch (level) {
    case Level::kDebug:
      return QStringLiteral("debug");
    case Level::kInfo:
      return QStringLiteral("info");
    case Level::kWarning:
      return QStringLiteral("warning");
    case Level::kError:
      return QStringLiteral("error");
  }
  return QStringLiteral("info");
}

void LogView::append_message(Level level, const QString& text) {
  // Wall-clock stamps are fine here: the log is for the person at the screen, the study
  // log with simulation time lives in core.
  const QString stamp = QTime::currentTime().toString(QStringLiteral("HH:mm:ss"));
  appendPlainText(stamp + QLatin1Char(' ') + level_name(level).leftJustified(7) + QLatin1Char(' ') +
                  text);
  verticalScrollBar()->setValue(verticalScrollBar()->maximum());
}

}  // namespace scs::ui
