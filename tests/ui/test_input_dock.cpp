// The Input dock: devices, live state, the active bindings (shipped, from a file, edited),
// remapping by pressing the control, saving; and the window's device-lost banner.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QFileInfo>
#include <QLabel>
#include <QPushButton>
#include <QRegularExpression>
#include <QTableWidget>
#include <QTest>
#include <QTreeWidget>
#include <QWheelEvent>
#include <filesystem>
#include <mutex>
#include <string>

#include "core/input/bindings.h"
#include "core/input/input_source.h"
#include "support/test_paths.h"
#include "support/ui_fixture.h"
#include "ui/input_dock.h"
#include "ui/viewport.h"

namespace scs::test {
namespace {

// A gamepad the test plugs in and out, read by the sim thread like SDL's.
class FakePad final : public InputSource {
 public:
  static constexpr int kId = 4242;
  FakePad() {
    state_.id = kId;
    state_.kind = DeviceKind::kGamepad;
    state_.name = "Fake Pad";
    state_.axes.assign(kGamepadAxisCount, 0.0f);
    state_.buttons.assign(kGamepadButtonCount, 0);
  }
  void poll(std::int64_t, double, InputFrame& frame) override {
    const std::lock_guard lock(mutex_);
    if (connected_) frame.devices.push_back(state_);
  }
  void set_connected(bool connected) {
    const std::lock_guard lock(mutex_);
    connected_ = connected;
  }
  void set_axis(const char* name, float value) {
    const std::lock_guard lock(mutex_);
    state_.axes[static_cast<std::size_t>(gamepad_axis_index(name))] = value;
  }
  void set_button(const char* name, bool down) {
    const std::lock_guard lock(mutex_);
    state_.buttons[static_cast<std::size_t>(gamepad_button_index(name))] = down ? 1 : 0;
  }

 private:
  std::mutex mutex_;
  bool connected_ = true;
  DeviceState state_;
};

QString q(const std::string& s) { return QString::fromStdString(s); }

class InputDockTest : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    window_ = &make_window();
    dock_ = &window_->input_dock();
    dir_ = make_temp_dir("scs-ui-input");
  }
  template <typename T>
  T* child(const char* name) {
    T* w = window_->findChild<T*>(QString::fromLatin1(name));
    EXPECT_NE(w, nullptr) << name;
    return w;
  }
  void load_robot() {
    const std::string path = dir_ + "/arm.urdf";
    write_file(path, small_urdf("input_arm"));
    ASSERT_TRUE(window_->load_robot_file(q(path)));
    sync(*window_);
  }
  // Ticks, then the window's input timer once.
  void tick(int ms = 4) {
    run_wall_ms(*window_, ms);
    window_->input_tick();
  }
  void focus_viewport() {
    window_->show();
    window_->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(window_));
    window_->viewport().widget()->setFocus(Qt::OtherFocusReason);
  }
  QString control_in_table(const char* row_label) {
    auto* table = child<QTableWidget>("input.binding_table");
    for (int r = 0; r < table->rowCount(); ++r) {
      if (table->item(r, 0)->text() == QString::fromLatin1(row_label)) {
        return table->item(r, 1)->text();
      }
    }
    ADD_FAILURE() << "no row " << row_label;
    return {};
  }
  void choose_file(const std::string& path) {
    window_->set_file_chooser(
        [path](const QString&, const QString&, const QString&) { return q(path); });
  }
  QAction* pause_action() { return child<QAction>("action.pause"); }

  ui::MainWindow* window_ = nullptr;
  ui::InputDock* dock_ = nullptr;
  std::string dir_;
};

TEST_F(InputDockTest, ListsTheKeyboardWithItsKeysAndTheCommand) {
  EXPECT_FALSE(child<QLabel>("input.devices_note")->isHidden())
      << "nothing is read before a robot runs";
  Bindings keys;
  keys.name = "Test keys";
  keys.device = DeviceKind::kKeyboard;
  keys.x.resize(3);
  keys.x[0].positive = ControlRef{"W"};
  dock_->set_bindings(keys, "");
  load_robot();
  window_->keyboard().set_key("W", true);
  tick();

  auto* devices = child<QTreeWidget>("input.devices");
  QTreeWidgetItem* keyboard = nullptr;
  for (int i = 0; i < devices->topLevelItemCount(); ++i) {
    if (devices->topLevelItem(i)->text(0) == QStringLiteral("Keyboard")) {
      keyboard = devices->topLevelItem(i);
    }
  }
  ASSERT_NE(keyboard, nullptr);
  EXPECT_EQ(keyboard->text(1), QStringLiteral("keyboard"));
  EXPECT_TRUE(child<QLabel>("input.devices_note")->isHidden());
  devices->setCurrentItem(keyboard);
  EXPECT_EQ(child<QLabel>("input.pressed")->text(), QStringLiteral("Pressed: W"));
  EXPECT_EQ(child<QLabel>("input.command.x")->text(), QStringLiteral("(+1.00, +0.00, +0.00)"));
  EXPECT_EQ(child<QLabel>("input.command.deadman")->text(), QStringLiteral("not bound"));

  window_->keyboard().set_key("W", false);
  tick();
  EXPECT_EQ(child<QLabel>("input.pressed")->text(), QStringLiteral("Pressed: none"));
  EXPECT_EQ(child<QLabel>("input.command.x")->text(), QStringLiteral("(+0.00, +0.00, +0.00)"));
}

TEST_F(InputDockTest, StartsWithTheShippedGamepadAndKeyboardBindings) {
  for (const auto& [kind, name] :
       {std::pair{DeviceKind::kGamepad, "gamepad"}, std::pair{DeviceKind::kKeyboard, "keyboard"}}) {
    SCOPED_TRACE(name);
    const Expected<Bindings> shipped = load_shipped_bindings(name);
    ASSERT_TRUE(shipped.ok()) << shipped.error().str();
    ASSERT_NE(dock_->bindings(kind), nullptr);
    EXPECT_EQ(*dock_->bindings(kind), *shipped);
    EXPECT_FALSE(dock_->edited(kind));
    const std::string label = std::string("input.bindings_file.") + name;
    EXPECT_EQ(child<QLabel>(label.c_str())->text(),
              QString::fromLatin1(name) + QStringLiteral(".yaml"));
  }
  EXPECT_EQ(window_->input_pipeline()->bindings().size(), 2u);
  EXPECT_EQ(dock_->bindings(DeviceKind::kJoystick), nullptr);

  // The status bar names the devices and, in its tooltip, the files.
  load_robot();
  tick();
  window_->refresh_status();
  auto* status = child<QLabel>("status.input");
  EXPECT_TRUE(status->text().contains(QStringLiteral("Keyboard (") +
                                      q(dock_->bindings(DeviceKind::kKeyboard)->name) +
                                      QLatin1Char(')')))
      << status->text().toStdString();
  EXPECT_TRUE(status->toolTip().contains(q(bindings_dir() + "/keyboard.yaml")))
      << status->toolTip().toStdString();
}

TEST_F(InputDockTest, ChoosingShippedBindingsMakesThemActive) {
  // Any shipped gamepad bindings but the default one.
  std::string other;
  std::string other_name;
  for (const std::string& name : shipped_bindings_names()) {
    const Expected<Bindings> b = load_shipped_bindings(name);
    if (b.ok() && b->device == DeviceKind::kGamepad && name != "gamepad") {
      other = name;
      other_name = b->name;
    }
  }
  // The one-handed layout ships beside the default one: losing it is a failure.
  ASSERT_FALSE(other.empty()) << "only one shipped gamepad layout";
  load_robot();
  auto* combo = child<QComboBox>("input.bindings.gamepad");
  const int index = combo->findData(QStringLiteral("shipped:") + q(other));
  ASSERT_GE(index, 0);
  combo->setCurrentIndex(index);
  ASSERT_NE(dock_->bindings(DeviceKind::kGamepad), nullptr);
  EXPECT_EQ(dock_->bindings(DeviceKind::kGamepad)->name, other_name);
  tick();
  const InputStatus status = window_->input_pipeline()->status();
  EXPECT_NE(std::find(status.bindings.begin(), status.bindings.end(), other_name),
            status.bindings.end())
      << "the sim thread's mappers use them";

  // "(none)": the gamepad drives nothing.
  combo->setCurrentIndex(combo->findData(QStringLiteral("none")));
  EXPECT_EQ(dock_->bindings(DeviceKind::kGamepad), nullptr);
  EXPECT_EQ(window_->input_pipeline()->bindings().size(), 1u);
  EXPECT_TRUE(errors_.empty());
}

// Scrolling the dock with the wheel over a bindings chooser used to switch the keyboard to
// the next shipped layout (a plain QComboBox takes every wheel event passing over it).
TEST_F(InputDockTest, TheWheelScrollsPastTheBindingsChoosersWithoutChangingThem) {
  window_->show();
  auto* combo = child<QComboBox>("input.bindings.keyboard");
  ASSERT_NE(combo, nullptr);
  const std::string before = dock_->bindings(DeviceKind::kKeyboard)->name;
  const auto wheel = [&](int steps) {
    for (int i = 0; i < steps; ++i) {
      const QPointF at(combo->width() / 2.0, combo->height() / 2.0);
      QWheelEvent down(at, combo->mapToGlobal(at), QPoint(), QPoint(0, -120), Qt::NoButton,
                       Qt::NoModifier, Qt::NoScrollPhase, false);
      QApplication::sendEvent(combo, &down);
    }
  };
  wheel(3);
  EXPECT_EQ(dock_->bindings(DeviceKind::kKeyboard)->name, before);

  // Once the user has clicked into it, the wheel chooses as in any combo box.
  window_->activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(window_));
  combo->setFocus(Qt::MouseFocusReason);
  ASSERT_TRUE(combo->hasFocus());
  wheel(1);
  EXPECT_NE(dock_->bindings(DeviceKind::kKeyboard)->name, before);
}

TEST_F(InputDockTest, AMalformedFileIsReportedWithFileAndLineAndChangesNothing) {
  const Bindings before = *dock_->bindings(DeviceKind::kKeyboard);
  const std::string path = dir_ + "/broken.yaml";
  write_file(path,
             "name: Broken\n"
             "device: keyboard\n"
             "x:\n"
             "  - {positive: NoSuchKey, negative: S}\n"
             "  - null\n"
             "  - null\n");
  choose_file(path);
  child<QPushButton>("input.load_bindings")->click();
  ASSERT_EQ(errors_.size(), 1u);
  const QString text = errors_[0].text;
  EXPECT_TRUE(text.contains(
      QRegularExpression(QRegularExpression::escape(q(path)) + QStringLiteral(":4:\\d+:"))))
      << text.toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("NoSuchKey"))) << text.toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("stay active"))) << text.toStdString();
  EXPECT_TRUE(window_->log_text().contains(q(path) + QStringLiteral(":4:")))
      << window_->log_text().toStdString();
  EXPECT_EQ(*dock_->bindings(DeviceKind::kKeyboard), before) << "the previous bindings stay";

  // An unknown key, and YAML that does not parse: the same.
  write_file(path, "name: Typo\ndevice: keyboard\nactoins: {pause: P}\n");
  child<QPushButton>("input.load_bindings")->click();
  ASSERT_EQ(errors_.size(), 2u);
  EXPECT_TRUE(errors_[1].text.contains(q(path) + QStringLiteral(":3:")))
      << errors_[1].text.toStdString();
  write_file(path, "name: [unclosed\n");
  child<QPushButton>("input.load_bindings")->click();
  ASSERT_EQ(errors_.size(), 3u);
  EXPECT_TRUE(errors_[2].text.startsWith(q(path) + QLatin1Char(':')))
      << errors_[2].text.toStdString();
  EXPECT_EQ(*dock_->bindings(DeviceKind::kKeyboard), before);
}

TEST_F(InputDockTest, AGoodFileReplacesTheBindingsOfItsDeviceKind) {
  const std::string path = dir_ + "/mine.yaml";
  write_file(path, "name: Mine\ndevice: keyboard\nactions: {pause: Space}\n");
  choose_file(path);
  child<QPushButton>("input.load_bindings")->click();
  EXPECT_TRUE(errors_.empty());
  ASSERT_NE(dock_->bindings(DeviceKind::kKeyboard), nullptr);
  EXPECT_EQ(dock_->bindings(DeviceKind::kKeyboard)->name, "Mine");
  EXPECT_NE(dock_->bindings(DeviceKind::kGamepad), nullptr) << "the gamepad's stay";
  EXPECT_EQ(child<QLabel>("input.bindings_file.keyboard")->text(), QStringLiteral("mine.yaml"));
  EXPECT_EQ(dock_->edited_kind(), DeviceKind::kKeyboard);
  EXPECT_EQ(control_in_table("pause"), QStringLiteral("Space"));
  EXPECT_EQ(child<QComboBox>("input.bindings.keyboard")->currentText(), QStringLiteral("Mine"));
}

TEST_F(InputDockTest, RemappingAnActionByPressingAKey) {
  load_robot();
  focus_viewport();
  dock_->set_edited_kind(DeviceKind::kKeyboard);
  ASSERT_TRUE(dock_->select_row("pause"));
  auto* remap = child<QPushButton>("input.remap");
  remap->click();
  ASSERT_TRUE(dock_->capturing());
  EXPECT_TRUE(child<QLabel>("input.capture")->text().contains(QStringLiteral("Esc cancels")));
  // The key goes wherever the focus is; the capture takes it before anyone else.
  QTest::keyClick(remap, Qt::Key_K);
  EXPECT_FALSE(dock_->capturing());
  const Bindings* keys = dock_->bindings(DeviceKind::kKeyboard);
  ASSERT_TRUE(keys->actions[static_cast<int>(Action::kPause)]);
  EXPECT_EQ(keys->actions[static_cast<int>(Action::kPause)]->control, "K");
  EXPECT_TRUE(dock_->edited(DeviceKind::kKeyboard));
  EXPECT_EQ(control_in_table("pause"), QStringLiteral("K"));
  EXPECT_TRUE(
      child<QLabel>("input.bindings_file.keyboard")->text().contains(QStringLiteral("edited")));
  EXPECT_TRUE(window_->keyboard().pressed().empty()) << "the captured key drove nothing";
  EXPECT_FALSE(pause_action()->isChecked());

  // The new key pauses, live.
  QTest::keyPress(window_->viewport().widget(), Qt::Key_K);
  tick();
  EXPECT_TRUE(pause_action()->isChecked());
  QTest::keyRelease(window_->viewport().widget(), Qt::Key_K);
  tick();

  // Esc cancels and changes nothing; no shortcut fires while capturing.
  ASSERT_TRUE(dock_->select_row("abort"));
  const Bindings before = *dock_->bindings(DeviceKind::kKeyboard);
  remap->click();
  ASSERT_TRUE(dock_->capturing());
  QTest::keyClick(remap, Qt::Key_Escape);
  EXPECT_FALSE(dock_->capturing());
  EXPECT_EQ(*dock_->bindings(DeviceKind::kKeyboard), before);
  EXPECT_TRUE(pause_action()->isChecked()) << "Esc (abort) did not reach the robot either";
}

TEST_F(InputDockTest, RemappingAChannelByMovingAGamepadAxis) {
  auto pad = std::make_shared<FakePad>();
  window_->input_pipeline()->add_source(pad);
  load_robot();
  tick();
  dock_->set_edited_kind(DeviceKind::kGamepad);
  ASSERT_TRUE(dock_->select_row("x1 +"));
  dock_->start_capture();
  ASSERT_TRUE(dock_->capturing());
  pad->set_axis("righty", -0.3f);  // not far enough
  tick();
  EXPECT_TRUE(dock_->capturing());
  pad->set_axis("righty", -0.9f);  // pushed up: SDL's y is down
  tick();
  EXPECT_FALSE(dock_->capturing());
  const Bindings* b = dock_->bindings(DeviceKind::kGamepad);
  ASSERT_EQ(b->x.size(), 3u);
  ASSERT_TRUE(b->x[0].axis);
  EXPECT_EQ(b->x[0].axis->control, "righty");
  EXPECT_TRUE(b->x[0].invert) << "up was the direction wanted for +x";
  EXPECT_EQ(control_in_table("x1 +"), QStringLiteral("righty (axis, inverted)"));

  // A button for an action, while paused (the pipeline only polls then).
  pause_action()->trigger();
  pad->set_axis("righty", 0.0f);
  ASSERT_TRUE(dock_->select_row("gripper_open"));
  dock_->start_capture();
  pad->set_button("x", true);
  tick();
  EXPECT_FALSE(dock_->capturing());
  EXPECT_EQ(dock_->bindings(DeviceKind::kGamepad)->actions[0]->control, "x");
}

TEST_F(InputDockTest, SaveAsWritesAFileThatLoadsBackEqual) {
  // An edit first, so there is something of the user's own to save.
  load_robot();
  tick();
  dock_->set_edited_kind(DeviceKind::kKeyboard);
  ASSERT_TRUE(dock_->select_row("deadman"));
  dock_->start_capture();
  window_->keyboard().set_key("Left Shift", true);  // fed as the key events would
  tick();
  window_->keyboard().set_key("Left Shift", false);
  ASSERT_FALSE(dock_->capturing());
  ASSERT_TRUE(dock_->bindings(DeviceKind::kKeyboard)->deadman);

  const std::string path = dir_ + "/saved.yaml";
  QString suggested;
  window_->set_save_file_chooser([&](const QString&, const QString& dir, const QString&) {
    suggested = dir;
    return q(path);
  });
  child<QPushButton>("input.save_bindings")->click();
  EXPECT_TRUE(errors_.empty()) << (errors_.empty() ? "" : errors_[0].text.toStdString());
  EXPECT_TRUE(suggested.startsWith(ui::InputDock::default_save_dir())) << suggested.toStdString();
  EXPECT_TRUE(QDir(ui::InputDock::default_save_dir()).exists()) << "created for the user";
  const Expected<Bindings> back = load_bindings_file(path);
  ASSERT_TRUE(back.ok()) << back.error().str();
  EXPECT_EQ(*back, *dock_->bindings(DeviceKind::kKeyboard));
  EXPECT_FALSE(dock_->edited(DeviceKind::kKeyboard));
  EXPECT_EQ(child<QLabel>("input.bindings_file.keyboard")->text(), QStringLiteral("saved.yaml"));

  // A place that cannot be written: reported, and the bindings stay as they are.
  window_->set_save_file_chooser([&](const QString&, const QString&, const QString&) {
    return q(dir_ + "/no/such/dir/x.yaml");
  });
  child<QPushButton>("input.save_bindings")->click();
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("no/such/dir/x.yaml")))
      << errors_[0].text.toStdString();
  EXPECT_TRUE(window_->log_text().contains(QStringLiteral("Could not save bindings")));
}

TEST_F(InputDockTest, ALostGamepadShowsABannerUntilOneIsBack) {
  auto pad = std::make_shared<FakePad>();
  window_->input_pipeline()->add_source(pad);
  load_robot();
  tick();
  auto* banner = child<QLabel>("status.input_warning");
  EXPECT_TRUE(banner->isHidden());
  window_->refresh_status();
  EXPECT_TRUE(child<QLabel>("status.input")->text().contains(QStringLiteral("Fake Pad")));

  pad->set_connected(false);
  tick();
  EXPECT_FALSE(banner->isHidden());
  EXPECT_TRUE(banner->text().contains(QStringLiteral("Gamepad disconnected — motion stopped")))
      << banner->text().toStdString();
  EXPECT_TRUE(window_->log_text().contains(QStringLiteral("disconnected: motion stopped")))
      << window_->log_text().toStdString();
  window_->refresh_status();
  EXPECT_TRUE(child<QLabel>("status.input")->text().contains(QStringLiteral("no gamepad")));

  pad->set_connected(true);
  tick();
  EXPECT_TRUE(banner->isHidden());
}

}  // namespace
}  // namespace scs::test
