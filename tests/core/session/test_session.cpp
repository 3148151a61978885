// The Session (core/session/session.h): what a user of the GUI or a subcommand notices
// when they load, switch and reset. A bad robot, scene or template changes nothing and
// says why; a new scheme keeps the robot where it stands; reset puts it home; without a
// key nothing moves, whichever scheme drives.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "core/input/bindings.h"
#include "core/input/input_pipeline.h"
#include "core/input/input_source.h"
#include "core/robot/robot_registry.h"
#include "core/sct/sct_yaml.h"
#include "core/session/session.h"

namespace scs {
namespace {

namespace fs = std::filesystem;

struct Counts final : SessionListener {
  int robot = 0, scene = 0, scheme = 0, reset = 0;
  void robot_changed() override { ++robot; }
  void scene_changed() override { ++scene; }
  void scheme_changed() override { ++scheme; }
  void session_reset() override { ++reset; }
};

SessionOptions headless() {
  SessionOptions o;
  o.driving = SessionOptions::Driving::kHeadless;
  return o;
}

class SessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    pipeline_->add_source(keyboard_);
    pipeline_->set_bindings({resolve_bindings("keyboard").value()});
    session_.set_listener(&counts_);
    ASSERT_TRUE(session_.load_scene("table").ok());
    Expected<void> robot = session_.load_robot("panda");
    ASSERT_TRUE(robot.ok()) << robot.error().str();
  }
  void run(int ticks) {
    for (int i = 0; i < ticks; ++i) (void)session_.tick();
  }
  [[nodiscard]] Eigen::Vector3d p_WT() const { return session_.loop()->tcp_pose().translation(); }
  // A file in a fresh temporary folder.
  std::string write_file(const std::string& name, const std::string& text) {
    const fs::path dir = fs::temp_directory_path() / ("scs_session_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path path = dir / name;
    std::ofstream(path) << text;
    return path.string();
  }

  std::shared_ptr<KeyboardState> keyboard_ = std::make_shared<KeyboardState>();
  std::shared_ptr<InputPipeline> pipeline_ = std::make_shared<InputPipeline>();
  Counts counts_;
  Session session_{pipeline_, headless()};
};

TEST_F(SessionTest, ABadRobotFileKeepsTheRobotBeforeAndReturnsTheDiagnostic) {
  const ControlLoop* loop = session_.loop();
  const std::string path = write_file("broken.urdf", "<robot name=\"broken\">\n  <link name=");
  const Expected<void> loaded = session_.load_robot_file(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.error().str(),
            path +
                ":2: malformed XML: Error=XML_ERROR_PARSING_ATTRIBUTE ErrorID=7 (0x7) Line "
                "number=2: XMLElement name=link");
  ASSERT_NE(session_.robot(), nullptr);
  EXPECT_EQ(session_.robot()->spec.id, "panda");
  EXPECT_EQ(session_.loop(), loop) << "the panda keeps running in the same loop";
  EXPECT_EQ(counts_.robot, 1) << "only the panda was reported";
}

TEST_F(SessionTest, AnUnknownRobotOrSceneNameSaysWhatThereIs) {
  std::string robots, scenes;
  for (const RobotSpec& r : RobotRegistry::builtin().robots())
    robots += (robots.empty() ? "" : ", ") + r.id;
  for (const std::string& n : available_scene_names()) scenes += (scenes.empty() ? "" : ", ") + n;
  ASSERT_NE(robots.find("panda"), std::string::npos);
  ASSERT_NE(scenes.find("table"), std::string::npos);

  const Expected<void> robot = session_.load_robot("no_such_robot");
  ASSERT_FALSE(robot.ok());
  EXPECT_EQ(robot.error().message, "Unknown robot 'no_such_robot'. Known robots: " + robots +
                                       ". A path to a .urdf file works too.");
  const Expected<void> scene = session_.load_scene("attic");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().message, "Unknown scene 'attic'. Shipped scenes: " + scenes +
                                       ". A path to a .yaml file works too.");
  EXPECT_EQ(session_.scene()->name, "table");
  EXPECT_EQ(session_.robot()->spec.id, "panda");
}

TEST_F(SessionTest, ABadSceneFileKeepsTheSceneBefore) {
  const std::string path = write_file("broken.yaml", "name: broken\nobjects: [\n");
  const Expected<void> loaded = session_.load_scene(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.error().str(), path + ":3:1: YAML syntax error: end of sequence flow not found");
  ASSERT_NE(session_.scene(), nullptr);
  EXPECT_EQ(session_.scene()->name, "table");
  EXPECT_EQ(counts_.scene, 1);
}

TEST_F(SessionTest, SwitchingTheSchemeKeepsRobotSceneAndTheRobotsPosture) {
  keyboard_->set_key("W", true);
  run(300);
  keyboard_->set_key("W", false);
  run(50);
  const Eigen::Vector3d p_moved = p_WT();
  const double t_s = session_.loop()->sim().time_s();
  const ControlLoop* loop = session_.loop();
  const Robot* robot = session_.robot();
  const Scene* scene = session_.scene();

  for (const SchemeKind kind :
       {SchemeKind::kClassicModes, SchemeKind::kTemplate, SchemeKind::kArbitration,
        SchemeKind::kAdaptiveDof, SchemeKind::kDirect}) {
    SCOPED_TRACE(scheme_kind_name(kind));
    SchemeSpec spec{kind, kind == SchemeKind::kTemplate ? "grasp" : "", {}};
    const Expected<void> chosen = session_.choose_scheme(spec);
    ASSERT_TRUE(chosen.ok()) << chosen.error().str();
    EXPECT_EQ(session_.scheme().kind, kind);
    EXPECT_EQ(session_.robot(), robot);
    EXPECT_EQ(session_.scene(), scene);
    EXPECT_EQ(session_.loop(), loop) << "no new simulation: the robot stays where it is";
    EXPECT_EQ(session_.loop()->sim().time_s(), t_s);
    EXPECT_LT((p_WT() - p_moved).norm(), 1e-9);
    EXPECT_EQ(session_.template_source() != nullptr, kind == SchemeKind::kTemplate);
    EXPECT_EQ(session_.dof_source() != nullptr,
              kind == SchemeKind::kClassicModes || kind == SchemeKind::kAdaptiveDof);
    EXPECT_EQ(session_.arbitration_source() != nullptr, kind == SchemeKind::kArbitration);
  }
  EXPECT_EQ(counts_.scheme, 5);
}

TEST_F(SessionTest, ATemplateThatDoesNotLoadKeepsTheSchemeBefore) {
  ASSERT_TRUE(session_.choose_scheme({SchemeKind::kClassicModes, "", {}}).ok());
  const std::shared_ptr<CommandSource> before = session_.command_source();
  const Expected<void> chosen = session_.choose_scheme({SchemeKind::kTemplate, "no_such", {}});
  ASSERT_FALSE(chosen.ok());
  EXPECT_EQ(chosen.error().str(),
            "no_such: no such template file, and no shipped template of that name (shipped: "
            "drawer-open, grasp, pick-and-place, pour, push-cube)");
  EXPECT_EQ(session_.scheme().kind, SchemeKind::kClassicModes);
  EXPECT_EQ(session_.command_source(), before);
  EXPECT_NE(session_.dof_source(), nullptr);
  EXPECT_EQ(counts_.scheme, 1);
}

TEST_F(SessionTest, ResetPutsTheRobotHomeAtTimeZeroAndKeepsTheScheme) {
  const Eigen::Vector3d p_home = p_WT();
  ASSERT_TRUE(session_.choose_scheme({SchemeKind::kDirect, "", {}}).ok());
  keyboard_->set_key("W", true);
  run(300);
  keyboard_->set_key("W", false);
  ASSERT_GT((p_WT() - p_home).norm(), 0.01) << "W moved the hand";
  const std::shared_ptr<CommandSource> source = session_.command_source();

  session_.reset();
  EXPECT_EQ(session_.loop()->sim().time_s(), 0.0);
  EXPECT_LT((p_WT() - p_home).norm(), 1e-9);
  EXPECT_EQ(session_.command_source(), source);
  EXPECT_EQ(session_.robot()->spec.id, "panda");
  EXPECT_EQ(counts_.reset, 1);
}

// The safety rule through the session: without a key, whatever the scheme, the hand holds.
TEST_F(SessionTest, WithoutAKeyNoSchemeMovesTheRobot) {
  for (const SchemeKind kind :
       {SchemeKind::kDirect, SchemeKind::kClassicModes, SchemeKind::kAdaptiveDof,
        SchemeKind::kTemplate, SchemeKind::kArbitration}) {
    SCOPED_TRACE(scheme_kind_name(kind));
    session_.reset();
    ASSERT_TRUE(
        session_.choose_scheme({kind, kind == SchemeKind::kTemplate ? "grasp" : "", {}}).ok());
    run(1);
    const Eigen::Vector3d p_0 = p_WT();
    const Eigen::VectorXd q_0 = session_.loop()->sim().q();
    for (int i = 0; i < 1000; ++i) {
      Command issued;
      (void)session_.tick(&issued);
      ASSERT_FALSE(issued.twist_W.squaredNorm() > 0.0) << "tick " << i;
      ASSERT_EQ(issued.gripper, GripperCommand::kNone) << "tick " << i;
    }
    EXPECT_LT((p_WT() - p_0).norm(), 1e-3) << "1 s without a key";
    EXPECT_LT((session_.loop()->sim().q() - q_0).cwiseAbs().maxCoeff(), 1e-3);
  }
}

// A study's sessions read one robot and one scene: given shared, they are not copied.
TEST(SessionTrial, SharesTheRobotAndTheSceneItIsGiven) {
  SessionOptions o;
  o.driving = SessionOptions::Driving::kHeadless;
  Session a(std::make_shared<InputPipeline>(), o), b(std::make_shared<InputPipeline>(), o);
  auto robot = std::make_shared<const Robot>(resolve_robot("panda").value());
  auto scene = std::make_shared<const Scene>(load_scene_by_name("table").value());
  for (Session* s : {&a, &b}) {
    ASSERT_TRUE(s->set_scene(scene, "table").ok());
    ASSERT_TRUE(s->set_robot(robot, "panda").ok());
    EXPECT_EQ(s->robot(), robot.get());
    EXPECT_EQ(s->scene(), scene.get());
  }
}

// An arbitration trial: one goal per fresh scene, reset() moving on to the next goal of
// the order its seed shuffles (the GUI's arbitration source does the same at a reset).
TEST_F(SessionTest, AnArbitrationTrialsResetMovesOnToTheNextGoalOnAFreshScene) {
  SchemeSettings settings;
  settings.goal_order_seed = 7;
  ASSERT_TRUE(
      session_
          .start_trial({SchemeKind::kArbitration, "", arb::ArbitrationMethod::kAnnealing}, settings)
          .ok());
  const std::vector<std::string> order = reach_goal_order(ArbitrationControllerOptions{}, 7);
  ASSERT_NE(session_.trial().arbitration, nullptr);
  EXPECT_EQ(session_.trial().arbitration->goal_order(), order);
  EXPECT_EQ(session_.trial().arbitration->seed(), 7u);
  EXPECT_EQ(session_.trial().arbitration->method(), arb::ArbitrationMethod::kAnnealing);
  const Eigen::Vector3d p_home = p_WT();
  for (int g = 0; g < static_cast<int>(order.size()); ++g) {
    SCOPED_TRACE(g);
    ASSERT_NE(session_.trial().arbitration, nullptr);
    EXPECT_EQ(session_.trial_goal(), g);
    EXPECT_EQ(session_.trial().arbitration->current_goal(), order[static_cast<std::size_t>(g)]);
    // The hand moved away: the next goal starts at home, at t = 0, tick 0.
    session_.loop()->sim().set_joint_positions(session_.loop()->sim().q() * 0.9);
    (void)session_.tick_with(Command{});
    session_.reset();
    EXPECT_EQ(session_.loop()->sim().time_s(), 0.0);
    EXPECT_EQ(session_.ticks(), 0);
    EXPECT_LT((p_WT() - p_home).norm(), 1e-9);
  }
  EXPECT_EQ(session_.trial().arbitration, nullptr) << "no goal after the last";
}

// A template sequence as the trial's scheme: next_template() runs them in turn on one
// loop, the k-th automaton seeded seed + k, and tick() is driven by the running one.
TEST_F(SessionTest, ATemplateTrialRunsItsSequenceInTurnEachAutomatonItsOwnSeed) {
  SchemeSettings settings;
  settings.templates = {sct::resolve_template("grasp").value(),
                        sct::resolve_template("pour").value()};
  settings.automaton_seed = 40;
  ASSERT_TRUE(session_.start_trial({SchemeKind::kTemplate, "", {}}, settings).ok());
  EXPECT_EQ(session_.trial().sct, nullptr) << "the arm may be placed before the first";
  for (const char* name : {"grasp", "pour"}) {
    SCOPED_TRACE(name);
    const Expected<bool> started = session_.next_template();
    ASSERT_TRUE(started.ok() && *started);
    ASSERT_NE(session_.trial().sct, nullptr);
    EXPECT_EQ(session_.trial().sct->engine().templ().name, name);
    EXPECT_EQ(session_.trial().sct->options().automaton.seed,
              40u + static_cast<std::uint64_t>(session_.trial_template() - 1));
    // The template commands the TCP's pose (direct teleoperation never does).
    Command issued;
    (void)session_.tick(&issued);
    EXPECT_TRUE(issued.X_WT.has_value()) << "tick() is driven by the running template";
  }
  const Expected<bool> more = session_.next_template();
  ASSERT_TRUE(more.ok());
  EXPECT_FALSE(*more);
}

// The GUI's way: a runner on its own thread, paused before the load, stays paused.
TEST(SessionRealtime, PauseAndSpeedCarryOverToTheRunnerOfANewScene) {
  auto clock = std::make_shared<ManualClock>();
  Session session(std::make_shared<InputPipeline>());
  session.set_clock(clock);
  ASSERT_TRUE(session.load_robot("panda").ok());
  ASSERT_NE(session.runner(), nullptr);
  session.set_paused(true);
  session.set_speed(2.0);
  ASSERT_TRUE(session.load_scene("table").ok());
  RealtimeRunner* runner = session.runner();
  ASSERT_NE(runner, nullptr);
  EXPECT_EQ(runner->scene().name, "table");
  ASSERT_TRUE(clock->advance_and_wait(1'000'000, 50));
  const RunnerStatus s = runner->status();
  EXPECT_TRUE(s.paused);
  EXPECT_EQ(s.speed, 2.0);
  EXPECT_EQ(s.step, 0) << "paused from its first tick";
  session.set_paused(false);
  ASSERT_TRUE(clock->wait_idle());
  ASSERT_TRUE(clock->advance_and_wait(1'000'000, 50));
  // 50 ms of wall time at x2 is 100 ticks; the resume lands at a wake (every 2 ms, 4 ticks
  // at x2), so up to one wake's ticks may be missing.
  const std::int64_t steps = runner->status().step;
  EXPECT_GE(steps, 96);
  EXPECT_LE(steps, 100);
}

// Simulation > Whole-Body Control in the GUI: the running loop follows the toggle at once,
// and a Reset keeps it (it used to reach only the runner of the next robot or scene).
TEST(SessionRealtime, TheWholeBodyToggleReachesTheRunningLoopAndItsResets) {
  auto clock = std::make_shared<ManualClock>();
  Session session(std::make_shared<InputPipeline>());
  session.set_clock(clock);
  ASSERT_TRUE(session.load_scene("table").ok());
  ASSERT_TRUE(session.load_robot("justin").ok());
  RealtimeRunner* runner = session.runner();
  ASSERT_NE(runner, nullptr);
  ASSERT_TRUE(clock->advance_and_wait(1'000'000, 5));
  EXPECT_TRUE(runner->status().whole_body);
  session.set_whole_body(false);
  ASSERT_TRUE(clock->advance_and_wait(1'000'000, 5));
  EXPECT_FALSE(runner->status().whole_body) << "the running loop is still whole-body";
  session.reset();
  ASSERT_TRUE(clock->advance_and_wait(1'000'000, 5));
  EXPECT_EQ(session.runner(), runner);
  EXPECT_FALSE(runner->status().whole_body) << "the reset's loop went back to whole-body";
  session.set_whole_body(true);
  ASSERT_TRUE(clock->advance_and_wait(1'000'000, 5));
  EXPECT_TRUE(runner->status().whole_body);
}

}  // namespace
}  // namespace scs
