#pragma once
// The ui tests that run a study session live through the window: the window fixture plus
// waiting for the session engine's queued calls and driving a trial until it ends.
#include <QApplication>
#include <QObject>
#include <QPushButton>
#include <chrono>
#include <functional>
#include <thread>

#include "support/ui_fixture.h"
#include "ui/live_study.h"
#include "ui/main_window.h"
#include "ui/study_dock.h"

namespace scs::test {

class LiveStudyUiTest : public UiTest {
 protected:
  // Processes events (the engine's queued calls) until `done`, at most `timeout_s`.
  static bool pump(const std::function<bool()>& done, double timeout_s = 60.0) {
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
    while (!done()) {
      if (std::chrono::steady_clock::now() > end) return false;
      QApplication::processEvents(QEventLoop::AllEvents, 5);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
  }
  static QPushButton* button(ui::MainWindow& w, const char* name) {
    return w.findChild<QPushButton*>(QString::fromLatin1(name));
  }
  // Wall time passes for the running trial in 50 ms wakes until it has ended (the next
  // trial of the condition may follow at once).
  bool drive_until_trial_ends(ui::MainWindow& w, ui::StudyDock& dock, double max_s) {
    int ended = 0;
    const QMetaObject::Connection c = QObject::connect(dock.live(), &ui::LiveStudy::trial_ended,
                                                       [&ended](const QString&) { ++ended; });
    for (int i = 0; i < static_cast<int>(max_s / 0.05) && ended == 0; ++i) {
      if (!clock_of(w).advance_and_wait(50'000'000)) break;
      QApplication::processEvents(QEventLoop::AllEvents, 5);
    }
    const bool done = ended > 0 || pump([&] { return ended > 0; }, 5.0);
    QObject::disconnect(c);
    return done;
  }
};

}  // namespace scs::test
