#pragma once
// Shared by the ui tests: one lazily created QApplication (GTest::gtest_main owns main()),
// settings isolated per process, and a fixture that fails on unexpected Qt warnings.
#include <gtest/gtest.h>

#include <QApplication>
#include <QSettings>
#include <QStandardPaths>
#include <QString>
#include <QStringList>
#include <QTemporaryDir>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "core/control/realtime_runner.h"
#include "ui/main_window.h"

namespace scs::test {

// Qt warnings, criticals and fatals since the last clear.
inline QStringList& qt_problems() {
  static QStringList problems;
  return problems;
}

// QPlatformWindow's defaults say this when the offscreen plugin lacks a window-manager
// feature (propagateSizeHints(), raise(), ...): a fact about the test platform, not our code.
inline bool is_offscreen_platform_noise(const QString& message) {
  return message.startsWith(QLatin1String("This plugin does not support "));
}

inline void record_qt_message(QtMsgType type, const QMessageLogContext& /*context*/,
                              const QString& message) {
  if (is_offscreen_platform_noise(message)) return;
  std::fprintf(stderr, "qt: %s\n", qPrintable(message));
  if (type == QtWarningMsg || type == QtCriticalMsg || type == QtFatalMsg) {
    qt_problems() << message;
  }
  if (type == QtFatalMsg) std::abort();
}

inline QApplication& ensure_qapp() {
  static QApplication* app = [] {
    // Before the first QSettings: keeps the user's real settings out of reach. ctest runs
    // test cases as parallel processes, so each process also gets its own directory.
    QStandardPaths::setTestModeEnabled(true);
    static QTemporaryDir settings_dir;
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings_dir.path());
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings_dir.path());
    qInstallMessageHandler(record_qt_message);
    static int argc = 1;
    static char arg0[] = "scstudio_ui_tests";
    static char* argv[] = {arg0, nullptr};
    // Never deleted: it must outlive every widget a test leaves behind.
    return new QApplication(argc, argv);
  }();
  return *app;
}

// Errors MainWindow would have shown in a modal dialog.
struct ReportedError {
  QString title;
  QString text;
};

class UiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ensure_qapp();
    QSettings(QStringLiteral("scstudio"), QStringLiteral("scstudio")).clear();
    qt_problems().clear();
  }
  void TearDown() override {
    windows_.clear();
    EXPECT_TRUE(qt_problems().isEmpty()) << "unexpected Qt warnings:\n"
                                         << qt_problems().join(QLatin1Char('\n')).toStdString();
  }

  // A window whose error dialogs are recorded in errors_ instead of shown. Its simulation
  // runs on a ManualClock of its own (clock_of(w)): no tick happens unless a test
  // advances that clock, so nothing depends on the speed of the machine.
  ui::MainWindow& make_window(const ui::GuiOptions& options = {}) {
    windows_.push_back(std::make_unique<ui::MainWindow>(options));
    ui::MainWindow& w = *windows_.back();
    auto clock = std::make_shared<ManualClock>();
    clocks_[&w] = clock;
    w.set_runner_clock(clock);
    w.set_error_reporter([this](const QString& title, const QString& text) {
      errors_.push_back({title, text});
    });
    // A real file dialog would block the offscreen run; tests that want one install theirs.
    w.set_file_chooser([](const QString& caption, const QString&, const QString&) {
      ADD_FAILURE() << "unexpected file dialog: " << caption.toStdString();
      return QString();
    });
    w.set_save_file_chooser([](const QString& caption, const QString&, const QString&) {
      ADD_FAILURE() << "unexpected save dialog: " << caption.toStdString();
      return QString();
    });
    return w;
  }

  ManualClock& clock_of(const ui::MainWindow& w) { return *clocks_.at(&w); }
  // Waits until w's sim thread applied what was queued and sleeps again.
  void sync(const ui::MainWindow& w) { ASSERT_TRUE(clock_of(w).wait_idle()) << "sim thread stuck"; }
  // Wall time passes for w's simulation, in 1 ms increments, each waited for.
  void run_wall_ms(const ui::MainWindow& w, int ms) {
    ASSERT_TRUE(clock_of(w).advance_and_wait(1'000'000, ms)) << "sim thread stuck";
  }

  std::vector<ReportedError> errors_;

 private:
  // Declared before windows_: the windows (and their sim threads) go first.
  std::map<const ui::MainWindow*, std::shared_ptr<ManualClock>> clocks_;
  std::vector<std::unique_ptr<ui::MainWindow>> windows_;
};

// A one-joint arm with primitive shapes only, so it loads without mesh files.
inline std::string small_urdf(const std::string& robot_name, const std::string& mesh_uri = "") {
  const std::string link1_visual = mesh_uri.empty() ? "<cylinder radius='0.04' length='0.3'/>"
                                                    : "<mesh filename='" + mesh_uri + "'/>";
  return "<?xml version='1.0'?>\n"
         "<robot name='" +
         robot_name +
         "'>\n"
         "  <link name='base'>\n"
         "    <visual><geometry><box size='0.2 0.2 0.1'/></geometry></visual>\n"
         "  </link>\n"
         "  <link name='link1'>\n"
         "    <inertial><mass value='1.0'/>"
         "<inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial>\n"
         "    <visual><geometry>" +
         link1_visual +
         "</geometry></visual>\n"
         "  </link>\n"
         "  <joint name='joint1' type='revolute'>\n"
         "    <parent link='base'/><child link='link1'/>\n"
         "    <origin xyz='0 0 0.1' rpy='0 0 0'/><axis xyz='0 0 1'/>\n"
         "    <limit lower='-2.0' upper='2.0' effort='10' velocity='1.0'/>\n"
         "  </joint>\n"
         "</robot>\n";
}

}  // namespace scs::test
