// Loading robots: file menu path, errors through the reporter hook, drag and drop.
#include <QAction>
#include <QDropEvent>
#include <QMimeData>
#include <QSignalSpy>
#include <QTest>
#include <QUrl>
#include <filesystem>

#include "core/robot/robot_registry.h"
#include "support/test_paths.h"
#include "support/ui_fixture.h"
#include "ui/viewport_placeholder.h"

namespace scs::test {
namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

class MainWindowLoading : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    dir_ = make_temp_dir("scs-ui-loading");
  }
  std::string write(const std::string& name, const std::string& contents) {
    const std::string path = dir_ + "/" + name;
    write_file(path, contents);
    return path;
  }
  std::string dir_;
};

TEST_F(MainWindowLoading, GoodUrdfUpdatesTitleViewportAndLog) {
  ui::MainWindow& w = make_window();
  const std::string path = write("arm.urdf", small_urdf("tiny_arm"));
  QSignalSpy loaded(&w, &ui::MainWindow::robot_loaded);

  ASSERT_TRUE(w.load_robot_file(q(path)));

  EXPECT_TRUE(errors_.empty());
  ASSERT_NE(w.robot(), nullptr);
  EXPECT_EQ(w.robot()->name, "tiny_arm");
  EXPECT_EQ(w.robot_file(), q(path));
  EXPECT_TRUE(w.windowTitle().startsWith(QStringLiteral("tiny_arm")))
      << w.windowTitle().toStdString();
  EXPECT_TRUE(w.windowTitle().contains(QStringLiteral("Shared Control Studio")));
  const QString expected_log = QStringLiteral("Loaded robot tiny_arm (1 DoF) from ") + q(path);
  EXPECT_TRUE(w.log_text().contains(expected_log)) << w.log_text().toStdString();
  auto* viewport = qobject_cast<ui::ViewportPlaceholder*>(w.centralWidget());
  ASSERT_NE(viewport, nullptr);
  EXPECT_TRUE(viewport->text().contains(QStringLiteral("tiny_arm (1 DoF)")))
      << viewport->text().toStdString();
  ASSERT_EQ(loaded.count(), 1);
  EXPECT_EQ(loaded.at(0).at(0).toString(), QStringLiteral("tiny_arm"));
}

TEST_F(MainWindowLoading, MalformedUrdfIsReportedAndThePreviousRobotStays) {
  ui::MainWindow& w = make_window();
  ASSERT_TRUE(w.load_robot_file(q(write("good.urdf", small_urdf("first_arm")))));
  const QString title = w.windowTitle();
  const std::string bad = write("broken.urdf", "<robot name='broken'>\n  <link name='a'>\n");

  EXPECT_FALSE(w.load_robot_file(q(bad)));

  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_EQ(errors_[0].title, QStringLiteral("Could not load robot"));
  // The dialog names the file and the line, as Diagnostic::str() does.
  EXPECT_TRUE(errors_[0].text.startsWith(q(bad) + QStringLiteral(":")))
      << errors_[0].text.toStdString();
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("malformed XML")))
      << errors_[0].text.toStdString();
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("first_arm")))
      << "tells that the previous robot is still loaded: " << errors_[0].text.toStdString();
  // The same diagnostic is in the log, marked as an error.
  const QString log = w.log_text();
  EXPECT_TRUE(log.contains(QStringLiteral("error"))) << log.toStdString();
  EXPECT_TRUE(log.contains(q(bad))) << log.toStdString();
  // Nothing lost.
  EXPECT_EQ(w.windowTitle(), title);
  ASSERT_NE(w.robot(), nullptr);
  EXPECT_EQ(w.robot()->name, "first_arm");
  EXPECT_TRUE(w.robot_file().endsWith(QStringLiteral("good.urdf")));
}

// small_urdf without link1's <inertial>: the loader computes one, or refuses when strict.
std::string massless_urdf() {
  std::string urdf = small_urdf("massless");
  const std::string inertial_begin = "<inertial>";
  const auto from = urdf.find(inertial_begin);
  const auto to = urdf.find("</inertial>") + std::string("</inertial>").size();
  urdf.erase(from, to - from);
  return urdf;
}

QAction* strict_urdf_action(ui::MainWindow& w) {
  return w.findChild<QAction*>(QStringLiteral("action.strict_urdf"));
}

TEST_F(MainWindowLoading, AMovingLinkWithoutInertialLoadsWithAWarningInTheLog) {
  ui::MainWindow& w = make_window();
  ASSERT_NE(strict_urdf_action(w), nullptr);
  EXPECT_FALSE(strict_urdf_action(w)->isChecked());  // the default: RViz-like, fallbacks
  const std::string path = write("massless.urdf", massless_urdf());

  ASSERT_TRUE(w.load_robot_file(q(path)));
  EXPECT_TRUE(errors_.empty());
  ASSERT_NE(w.robot(), nullptr);
  EXPECT_TRUE(w.log_text().contains(
      q(path + ":6: moving link (joint 'joint1') has no <inertial>; mass 1.508 kg and inertia "
               "computed from its visual geometry (cylinder) at 1000 kg/m^3 (link 'link1')")))
      << w.log_text().toStdString();
  EXPECT_FALSE(w.log_text().contains(q(path + ": " + path))) << "the file named once";
}

TEST_F(MainWindowLoading, StrictUrdfLoadingIsRememberedAndRefusesAsBefore) {
  {
    ui::MainWindow& first = make_window();
    strict_urdf_action(first)->trigger();
    EXPECT_TRUE(strict_urdf_action(first)->isChecked());
  }
  // A window opened later (the next start) keeps it, and loading honours it.
  ui::MainWindow& w = make_window();
  ASSERT_TRUE(strict_urdf_action(w)->isChecked());
  const std::string path = write("massless.urdf", massless_urdf());

  EXPECT_FALSE(w.load_robot_file(q(path)));
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_TRUE(errors_[0].text.contains(
      q(path + ":6: moving link (joint 'joint1') has no mass: add an <inertial> with a positive "
               "mass (link 'link1')")))
      << errors_[0].text.toStdString();
  EXPECT_EQ(w.robot(), nullptr);
  EXPECT_EQ(w.windowTitle(), QStringLiteral("Shared Control Studio"));
}

TEST_F(MainWindowLoading, InvalidRobotErrorNamesTheElement) {
  ui::MainWindow& w = make_window();
  // Well-formed XML, but the moving link has no mass: the loader's own validation.
  strict_urdf_action(w)->setChecked(true);
  const std::string path = write("massless.urdf", massless_urdf());

  EXPECT_FALSE(w.load_robot_file(q(path)));
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_TRUE(errors_[0].text.contains(q(path))) << errors_[0].text.toStdString();
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("link1"))) << errors_[0].text.toStdString();
  EXPECT_EQ(w.robot(), nullptr);
  EXPECT_EQ(w.windowTitle(), QStringLiteral("Shared Control Studio"));
}

TEST_F(MainWindowLoading, MissingFileIsReported) {
  ui::MainWindow& w = make_window();
  const QString path = q(dir_ + "/nope.urdf");
  EXPECT_FALSE(w.load_robot_file(path));
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_EQ(errors_[0].text, path + QStringLiteral(": file not found"));
  EXPECT_TRUE(w.log_text().contains(path + QStringLiteral(": file not found")));
}

TEST_F(MainWindowLoading, ShippedPandaLoads) {
  const std::string panda = assets_dir() + "/robots/panda/panda.urdf";
  ASSERT_TRUE(std::filesystem::exists(panda)) << panda;
  ui::MainWindow& w = make_window();
  ASSERT_TRUE(w.load_robot_file(q(panda)))
      << (errors_.empty() ? "" : errors_[0].text.toStdString());
  ASSERT_NE(w.robot(), nullptr);
  EXPECT_GE(w.robot()->dof, 7);
  EXPECT_TRUE(w.windowTitle().contains(q(w.robot()->name)));
  EXPECT_TRUE(w.log_text().contains(QStringLiteral("Loaded robot ") + q(w.robot()->name)));
}

TEST_F(MainWindowLoading, DefaultRobotIdLoadsThroughTheRegistry) {
  const ui::GuiOptions defaults;
  const RobotSpec* spec = RobotRegistry::builtin().find(defaults.robot);
  // The default robot ships with the app: its absence is a broken checkout, not a skip.
  ASSERT_NE(spec, nullptr) << "no robots/" << defaults.robot << "/robot.yaml in "
                           << scs::assets_dir();
  ui::MainWindow& w = make_window(defaults);
  ASSERT_TRUE(w.load_robot(q(defaults.robot)))
      << (errors_.empty() ? "" : errors_[0].text.toStdString());
  EXPECT_EQ(w.robot_file(), q(spec->urdf_path));
  EXPECT_TRUE(w.log_text().contains(QStringLiteral("Loaded robot "))) << w.log_text().toStdString();
}

TEST_F(MainWindowLoading, RobotIdsResolveThroughTheRegistry) {
  ui::MainWindow& w = make_window();
  EXPECT_FALSE(w.load_robot(QStringLiteral("no_such_robot")));
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("Unknown robot 'no_such_robot'")))
      << errors_[0].text.toStdString();
  EXPECT_EQ(w.robot(), nullptr);
}

TEST_F(MainWindowLoading, PackagePathsFromOptionsResolvePackageUris) {
  // A mesh behind package://, present only through the --package-path entry.
  const std::string pkg = dir_ + "/my_arm_description";
  write_file(pkg + "/meshes/link1.stl",
             "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
             "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  const std::string urdf =
      write("pkg.urdf", small_urdf("pkg_arm", "package://my_arm/meshes/link1.stl"));

  ui::MainWindow& without = make_window();
  EXPECT_FALSE(without.load_robot_file(q(urdf)));
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("package 'my_arm' not found")))
      << errors_[0].text.toStdString();

  ui::GuiOptions options;
  options.package_paths = {"my_arm=" + pkg};
  ui::MainWindow& with = make_window(options);
  EXPECT_TRUE(with.load_robot_file(q(urdf))) << errors_.back().text.toStdString();
  EXPECT_EQ(errors_.size(), 1u);
}

TEST_F(MainWindowLoading, BadPackagePathSpecIsLogged) {
  ui::GuiOptions options;
  options.package_paths = {"just_a_dir"};
  ui::MainWindow& w = make_window(options);
  const QString log = w.log_text();
  EXPECT_TRUE(log.contains(QStringLiteral("warning"))) << log.toStdString();
  EXPECT_TRUE(log.contains(QStringLiteral("just_a_dir"))) << log.toStdString();
  EXPECT_TRUE(errors_.empty());
}

TEST_F(MainWindowLoading, OpenRobotShortcutAsksForAFileAndRemembersItsFolder) {
  ui::MainWindow& w = make_window();
  w.show();
  w.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&w));
  const std::string path = write("chosen/arm.urdf", small_urdf("chosen_arm"));
  QStringList asked_dirs;
  QString answer = q(path);
  w.set_file_chooser([&](const QString& caption, const QString& dir, const QString& filter) {
    EXPECT_EQ(caption, QStringLiteral("Open Robot URDF"));
    EXPECT_TRUE(filter.contains(QStringLiteral("*.urdf"))) << filter.toStdString();
    asked_dirs << dir;
    return answer;
  });

  QTest::keyClick(&w, Qt::Key_O, Qt::ControlModifier);
  ASSERT_EQ(asked_dirs.size(), 1);
  EXPECT_EQ(asked_dirs[0], q(scs::assets_dir() + "/robots")) << "first time: shipped robots";
  ASSERT_NE(w.robot(), nullptr);
  EXPECT_EQ(w.robot()->name, "chosen_arm");

  answer.clear();  // cancelled: nothing changes, nothing is reported
  QTest::keyClick(&w, Qt::Key_O, Qt::ControlModifier);
  ASSERT_EQ(asked_dirs.size(), 2);
  EXPECT_EQ(asked_dirs[1], q(dir_ + "/chosen")) << "then the folder of the last robot";
  EXPECT_EQ(w.robot()->name, "chosen_arm");
  EXPECT_TRUE(errors_.empty());
}

TEST_F(MainWindowLoading, DroppingAUrdfFileLoadsIt) {
  ui::MainWindow& w = make_window();
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  const std::string path = write("dropped.urdf", small_urdf("dropped_arm"));
  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile(q(path))});
  const QPoint pos = w.rect().center();

  QDragEnterEvent enter(pos, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &enter);
  EXPECT_TRUE(enter.isAccepted());
  QDropEvent drop(QPointF(pos), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &drop);
  EXPECT_TRUE(drop.isAccepted());

  ASSERT_NE(w.robot(), nullptr);
  EXPECT_EQ(w.robot()->name, "dropped_arm");
}

TEST_F(MainWindowLoading, OnlyLocalUrdfFilesAreAcceptedForDrops) {
  QMimeData text;
  text.setText(QStringLiteral("hello"));
  EXPECT_TRUE(ui::MainWindow::urdf_from_mime(&text).isEmpty());
  QMimeData yaml;
  yaml.setUrls({QUrl::fromLocalFile(QStringLiteral("/tmp/scene.yaml"))});
  EXPECT_TRUE(ui::MainWindow::urdf_from_mime(&yaml).isEmpty());
  QMimeData remote;
  remote.setUrls({QUrl(QStringLiteral("https://example.org/arm.urdf"))});
  EXPECT_TRUE(ui::MainWindow::urdf_from_mime(&remote).isEmpty());
  QMimeData mixed;
  mixed.setUrls({QUrl::fromLocalFile(QStringLiteral("/tmp/notes.txt")),
                 QUrl::fromLocalFile(QStringLiteral("/tmp/ARM.URDF"))});
  EXPECT_EQ(ui::MainWindow::urdf_from_mime(&mixed), QStringLiteral("/tmp/ARM.URDF"));
  EXPECT_TRUE(ui::MainWindow::urdf_from_mime(nullptr).isEmpty());

  ensure_qapp();
  ui::MainWindow& w = make_window();
  QDragEnterEvent enter(QPoint(5, 5), Qt::CopyAction, &yaml, Qt::LeftButton, Qt::NoModifier);
  enter.setAccepted(false);
  QApplication::sendEvent(&w, &enter);
  EXPECT_FALSE(enter.isAccepted());
}

}  // namespace
}  // namespace scs::test
