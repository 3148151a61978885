#include "ui/gui_main.h"

#include <QApplication>
#include <QIcon>
#include <QTimer>

#include "ui/main_window.h"

namespace scs::ui {

int run_gui(int argc, char** argv, const GuiOptions& options) {
  // QApplication keeps a reference to argc, so it must outlive the application object.
  int qt_argc = argc;
  QApplication app(qt_argc, argv);
  QApplication::setOrganizationName(QStringLiteral("scstudio"));
  QApplication::setApplicationName(QStringLiteral("scstudio"));
  QApplication::setApplicationVersion(QStringLiteral(SCS_VERSION));
  // Matches packaging/scstudio.desktop, so Wayland compositors find the icon and name.
  QApplication::setDesktopFileName(QStringLiteral("scstudio"));
  QApplication::setWindowIcon(QIcon::fromTheme(QStringLiteral("scstudio")));

  MainWindow window(options);
  window.show();
  // Load after the event loop starts, so an error dialog opens over a visible window.
  const QString robot = QString::fromStdString(options.robot);
  if (!robot.isEmpty())
    QTimer::singleShot(0, &window, [&window, robot] { window.load_robot(robot); });
  return QApplication::exec();
}

}  // namespace scs::ui
