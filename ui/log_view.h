#pragma once
// The read-only message list shown in the Log dock.
#include <QPlainTextEdit>
#include <QString>

namespace scs::ui {

class LogView : public QPlainTextEdit {
  Q_OBJECT

 public:
  enum class Level { kDebug, kInfo, kWarning, kError };
  Q_ENUM(Level)

  explicit LogView(QWidget* parent = nullptr);

  // Appends "HH:mm:ss LEVEL text" and keeps the newest line in view.
  void append_message(Level level, const QString& text);

  [[nodiscard]] static QString level_name(Level level);
};

using LogLevel = LogView::Level;

}  // namespace scs::ui
