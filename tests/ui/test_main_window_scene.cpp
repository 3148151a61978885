// Loading scenes (File > Open Scene, shipped scenes), and what a failed load of a robot or
// a scene leaves behind: the previous simulation, still running.
#include <QAction>
#include <QMenu>
#include <QSignalSpy>
#include <QTest>
#include <filesystem>

#include "support/test_paths.h"
#include "support/ui_fixture.h"
#include "ui/viewport_placeholder.h"

namespace scs::test {
namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

// One static box: a scene the robot can stand in, different from the table.
std::string one_box_scene(const std::string& name) {
  return "name: " + name +
         "\n"
         "objects:\n"
         "  - name: crate\n"
         "    shape: box\n"
         "    size: [0.2, 0.2, 0.2]\n"
         "    mass: 0\n"
         "    pose: {xyz: [0.6, 0.4, 0.1]}\n";
}

class MainWindowScene : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    dir_ = make_temp_dir("scs-ui-scene");
  }
  std::string write(const std::string& name, const std::string& contents) {
    const std::string path = dir_ + "/" + name;
    write_file(path, contents);
    return path;
  }
  QAction* action(ui::MainWindow& w, const char* name) {
    return w.findChild<QAction*>(QString::fromLatin1(name));
  }
  // The window with the table and a small arm, running; 50 ms simulated.
  ui::MainWindow& running_window() {
    ui::MainWindow& w = make_window();
    EXPECT_TRUE(w.load_scene(QStringLiteral("table")));
    EXPECT_TRUE(w.load_robot_file(q(write("arm.urdf", small_urdf("first_arm")))));
    if (w.runner() != nullptr) {
      sync(w);  // the first wake is done, so 1 ms of wall time = exactly 1 tick from here
      run_wall_ms(w, 50);
    }
    return w;
  }
  std::string dir_;
};

TEST_F(MainWindowScene, ShippedSceneLoadsByNameAndFromTheMenu) {
  ui::MainWindow& w = make_window();
  QMenu* shipped = w.findChild<QMenu*>(QStringLiteral("menu.file.scenes"));
  ASSERT_NE(shipped, nullptr);
  QStringList names;
  for (QAction* a : shipped->actions()) names << a->text();
  EXPECT_TRUE(names.contains(QStringLiteral("table")))
      << names.join(QLatin1Char(',')).toStdString();

  action(w, "action.scene.table")->trigger();
  EXPECT_TRUE(errors_.empty());
  EXPECT_EQ(w.scene(), QStringLiteral("table"));
  ASSERT_NE(w.scene_model(), nullptr);
  EXPECT_GT(w.scene_model()->objects.size(), 3u);
  EXPECT_TRUE(w.log_text().contains(QStringLiteral("Loaded scene table")))
      << w.log_text().toStdString();
  EXPECT_EQ(w.runner(), nullptr) << "no robot yet, nothing to simulate";
  // Without a robot the viewport still shows the scene's objects where the file puts them.
  auto& viewport = dynamic_cast<ui::ViewportPlaceholder&>(w.viewport());
  EXPECT_EQ(viewport.last_frame().X_WO.size(), w.scene_model()->objects.size());
  EXPECT_TRUE(viewport.last_frame().X_WL.empty());
}

TEST_F(MainWindowScene, OpenSceneAsksForAYamlFileAndTheRobotMovesIntoIt) {
  ui::MainWindow& w = running_window();
  ASSERT_NE(w.runner(), nullptr);
  const RealtimeRunner* before = w.runner();
  const std::string path = write("scenes/crate.yaml", one_box_scene("crate_scene"));
  QStringList asked;
  w.set_file_chooser([&](const QString& caption, const QString& dir, const QString& filter) {
    EXPECT_EQ(caption, QStringLiteral("Open Scene"));
    EXPECT_TRUE(filter.contains(QStringLiteral("*.yaml"))) << filter.toStdString();
    asked << dir;
    return q(path);
  });
  w.show();
  w.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&w));
  QTest::keyClick(&w, Qt::Key_O, Qt::ControlModifier | Qt::ShiftModifier);

  ASSERT_EQ(asked.size(), 1);
  EXPECT_EQ(asked[0], q(scs::assets_dir() + "/scenes")) << "first time: the shipped scenes";
  EXPECT_TRUE(errors_.empty()) << (errors_.empty() ? "" : errors_[0].text.toStdString());
  EXPECT_EQ(w.scene(), QStringLiteral("crate_scene"));
  // A new simulation: same robot, new scene, from t = 0.
  ASSERT_NE(w.runner(), nullptr);
  EXPECT_NE(w.runner(), before);
  EXPECT_EQ(w.runner()->scene().name, "crate_scene");
  EXPECT_EQ(w.runner()->robot().model.name, "first_arm");
  EXPECT_EQ(w.runner()->snapshot()->X_WO.size(), 1u);
  EXPECT_EQ(w.runner()->status().step, 0);
  EXPECT_TRUE(w.runner()->status().running);
  auto& viewport = dynamic_cast<ui::ViewportPlaceholder&>(w.viewport());
  EXPECT_EQ(viewport.scene(), QStringLiteral("crate_scene"));
}

TEST_F(MainWindowScene, BrokenSceneIsReportedAndThePreviousSimulationKeepsRunning) {
  ui::MainWindow& w = running_window();
  RealtimeRunner* before = w.runner();
  ASSERT_NE(before, nullptr);
  const std::int64_t step_before = before->status().step;
  const std::string bad =
      write("bad.yaml",
            "name: bad\nobjects:\n  - name: x\n    shape: blob\n"
            "    size: [0.1, 0.1, 0.1]\n    mass: 0\n    pose: {xyz: [0, 0, 0]}\n");

  EXPECT_FALSE(w.load_scene_file(q(bad)));

  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_EQ(errors_[0].title, QStringLiteral("Could not load scene"));
  EXPECT_TRUE(errors_[0].text.startsWith(q(bad) + QStringLiteral(":4:")))
      << "file:line of the bad value: " << errors_[0].text.toStdString();
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("blob"))) << errors_[0].text.toStdString();
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("(table) is still loaded")))
      << errors_[0].text.toStdString();
  EXPECT_TRUE(w.log_text().contains(QStringLiteral("Could not load scene: ") + q(bad)))
      << w.log_text().toStdString();
  // Nothing lost: the same simulation, still ticking.
  EXPECT_EQ(w.scene(), QStringLiteral("table"));
  ASSERT_EQ(w.runner(), before);
  run_wall_ms(w, 20);
  EXPECT_EQ(before->status().step, step_before + 20);
}

TEST_F(MainWindowScene, UnknownSceneNameListsTheShippedOnes) {
  ui::MainWindow& w = make_window();
  EXPECT_FALSE(w.load_scene(QStringLiteral("attic")));
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_TRUE(errors_[0].text.startsWith(QStringLiteral("Unknown scene 'attic'. Shipped scenes: ")))
      << errors_[0].text.toStdString();
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("table")));
  EXPECT_TRUE(w.scene().isEmpty());
}

TEST_F(MainWindowScene, MissingSceneFileNamesTheFile) {
  ui::MainWindow& w = make_window();
  const QString path = q(dir_ + "/nope.yaml");
  EXPECT_FALSE(w.load_scene(path));
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_TRUE(errors_[0].text.startsWith(path)) << errors_[0].text.toStdString();
}

TEST_F(MainWindowScene, BrokenRobotIsReportedAndThePreviousSimulationKeepsRunning) {
  ui::MainWindow& w = running_window();
  RealtimeRunner* before = w.runner();
  ASSERT_NE(before, nullptr);
  const std::int64_t step_before = before->status().step;
  EXPECT_FALSE(w.load_robot_file(q(write("broken.urdf", "<robot name='broken'>\n"))));
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_EQ(errors_[0].title, QStringLiteral("Could not load robot"));
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("first_arm")))
      << errors_[0].text.toStdString();
  ASSERT_EQ(w.runner(), before) << "the running simulation was not replaced";
  EXPECT_EQ(w.robot()->name, "first_arm");
  run_wall_ms(w, 20);
  EXPECT_EQ(before->status().step, step_before + 20) << "and it still runs";
  auto& viewport = dynamic_cast<ui::ViewportPlaceholder&>(w.viewport());
  EXPECT_TRUE(viewport.robot().contains(QStringLiteral("first_arm")));
}

TEST_F(MainWindowScene, ARobotThatCannotBeSimulatedIsRefusedToo) {
  // A valid URDF the simulation rejects (a collision box of zero size): the error comes
  // from building the new simulation, and the old one must survive that as well.
  ui::MainWindow& w = running_window();
  RealtimeRunner* before = w.runner();
  const std::string flat = write("flat.urdf",
                                 "<robot name='flat'>\n"
                                 "  <link name='only'><collision><geometry>"
                                 "<box size='0 0.1 0.1'/></geometry></collision></link>\n"
                                 "</robot>\n");
  EXPECT_FALSE(w.load_robot_file(q(flat)));
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_EQ(errors_[0].title, QStringLiteral("Could not load robot"));
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("box with a non-positive size")))
      << errors_[0].text.toStdString();
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("first_arm")));
  EXPECT_EQ(w.runner(), before);
  EXPECT_EQ(w.robot()->name, "first_arm");
  EXPECT_EQ(w.robot_file().endsWith(QStringLiteral("arm.urdf")), true);
}

TEST_F(MainWindowScene, RegistryRobotKeepsItsRobotYaml) {
  ui::MainWindow& w = make_window();
  ASSERT_TRUE(w.load_scene(QStringLiteral("table")));
  ASSERT_TRUE(w.load_robot(QStringLiteral("panda")))
      << (errors_.empty() ? "" : errors_[0].text.toStdString());
  ASSERT_NE(w.runner(), nullptr);
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  ASSERT_NE(spec, nullptr);
  EXPECT_EQ(w.runner()->robot().spec.tcp_link, spec->tcp_link) << "not a guessed flange";
  EXPECT_EQ(w.runner()->robot().spec.home_arm, spec->home_arm);
  EXPECT_EQ(w.runner()->scene().name, "table");
}

TEST_F(MainWindowScene, StartupLoadsSceneAndRobotAndLogsTheFirstFrame) {
  ui::GuiOptions options;  // panda on the table
  ui::MainWindow& w = make_window(options);
  QSignalSpy first(&w, &ui::MainWindow::first_frame);
  w.load_startup_content();
  EXPECT_TRUE(errors_.empty()) << (errors_.empty() ? "" : errors_[0].text.toStdString());
  EXPECT_EQ(w.scene(), QStringLiteral("table"));
  ASSERT_NE(w.robot(), nullptr);
  ASSERT_EQ(first.count(), 1);
  EXPECT_GT(first.at(0).at(0).toDouble(), 0.0);
  EXPECT_TRUE(w.log_text().contains(QStringLiteral("First frame after ")))
      << w.log_text().toStdString();
  // Only the first one.
  run_wall_ms(w, 10);
  w.display_tick();
  EXPECT_EQ(first.count(), 1);
}

TEST_F(MainWindowScene, StartupWithABadSceneStillShowsTheRobot) {
  ui::GuiOptions options;
  options.scene = "attic";
  ui::MainWindow& w = make_window(options);
  w.load_startup_content();
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_TRUE(errors_[0].text.contains(QStringLiteral("attic")));
  ASSERT_NE(w.robot(), nullptr) << "the robot loads into an empty world";
  ASSERT_NE(w.runner(), nullptr);
  EXPECT_TRUE(w.runner()->snapshot()->X_WO.empty());
}

}  // namespace
}  // namespace scs::test
