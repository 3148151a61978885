// Key scripts, input recordings and replays: a recorded run replayed through the same
// bindings reproduces the robot's final state bit for bit; broken files name their line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "core/control/control_loop.h"
#include "core/control/teleop.h"
#include "core/input/input_pipeline.h"
#include "core/input/input_recording.h"
#include "core/input/input_source.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

TEST(KeyScript, EventsApplyFromTheFirstTickAtOrAfterTheirTime) {
  auto s = KeyScript::parse("# drive forward\n0.002 press w\n0.004 release W\n", "s.keys");
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_EQ(s->events().size(), 2u);
  EXPECT_EQ(s->events()[0].key, "W");
  std::vector<std::size_t> pressed;
  for (int tick = 0; tick < 6; ++tick) {
    InputFrame f;
    s->poll(tick, tick * 0.001, f);
    ASSERT_EQ(f.devices.size(), 1u);
    pressed.push_back(f.devices[0].keys.size());
  }
  EXPECT_EQ(pressed, (std::vector<std::size_t>{0, 0, 1, 1, 0, 0}));
}

TEST(KeyScript, MistakesNameTheLine) {
  struct Case {
    const char* text;
    int line;
    const char* message;
  } cases[] = {
      {"0.1 press W\nabc press W\n", 2, "bad time 'abc'"},
      {"0.5 press W\n0.1 release W\n", 2, "before the previous event"},
      {"0.1 hold W\n", 1, "expected 'press' or 'release'"},
      {"\n\n0.1 press Warp\n", 3, "unknown key 'Warp'"},
      {"-1 press W\n", 1, "bad time"},
  };
  for (const Case& c : cases) {
    auto s = KeyScript::parse(c.text, "bad.keys");
    ASSERT_FALSE(s.ok()) << c.text;
    EXPECT_EQ(s.error().line, c.line) << c.text;
    EXPECT_THAT(s.error().str(), HasSubstr(c.message)) << c.text;
    EXPECT_THAT(s.error().str(), HasSubstr("bad.keys:")) << c.text;
  }
  EXPECT_FALSE(KeyScript::load_file("/nonexistent.keys").ok());
}

TEST(KeyboardState, UnknownKeysAreRefusedAndReleaseAllClears) {
  KeyboardState k;
  EXPECT_TRUE(k.set_key("left shift", true));
  EXPECT_FALSE(k.set_key("Hyper", true));
  EXPECT_EQ(k.pressed(), std::vector<std::string>{"Left Shift"});
  k.release_all();
  EXPECT_TRUE(k.pressed().empty());
}

DeviceState gamepad(int id, float x) {
  DeviceState d;
  d.id = id;
  d.kind = DeviceKind::kGamepad;
  d.name = "Pad \"quoted\"";
  d.axes = {x, -0.123456789f, 1.0f / 3.0f, 0.f, 0.f, 1.f};
  d.buttons.assign(kGamepadButtonCount, 0);
  d.buttons[3] = 1;
  return d;
}

TEST(InputRecording, FramesRoundTripExactlyAndUnchangedFramesAreNotWritten) {
  const std::string path = test::make_temp_dir("rec") + "/run.jsonl";
  RecordingHeader h;
  h.robot = "jaco";
  h.scene = "table";
  h.seed = 42;
  h.bindings_yaml = {"name: x\ndevice: keyboard\n"};
  std::vector<InputFrame> frames;
  {
    auto rec = InputRecorder::open(path, h);
    ASSERT_TRUE(rec.ok()) << rec.error().str();
    for (int t = 0; t < 10; ++t) {
      InputFrame f;
      f.tick = t;
      f.devices.push_back(gamepad(3, t < 5 ? 0.f : 0.1f * static_cast<float>(t)));
      if (t == 0) f.events.push_back({DeviceEvent::Kind::kAdded, 3, DeviceKind::kGamepad, "Pad"});
      frames.push_back(f);
      (*rec)->write(f);
    }
    ASSERT_TRUE((*rec)->finish());
  }
  auto loaded = load_input_recording(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().str();
  EXPECT_EQ(loaded->header.robot, "jaco");
  EXPECT_EQ(loaded->header.seed, 42);
  EXPECT_EQ(loaded->header.bindings_yaml, h.bindings_yaml);
  EXPECT_EQ(loaded->end_tick, 10);
  EXPECT_EQ(loaded->frames.size(), 6u);  // tick 0 (with its event), then 5..9 (x changes)
  InputPlayback playback(std::make_shared<InputRecording>(loaded.value()));
  for (int t = 0; t < 10; ++t) {
    InputFrame f;
    f.tick = t;
    playback.poll(t, 0.0, f);
    EXPECT_TRUE(f.same_content(frames[static_cast<std::size_t>(t)])) << "tick " << t;
    // Bit-exact floats, not just close ones.
    EXPECT_EQ(
        std::memcmp(f.devices[0].axes.data(),
                    frames[static_cast<std::size_t>(t)].devices[0].axes.data(), sizeof(float) * 6),
        0);
  }
}

TEST(InputRecording, BrokenFilesNameTheLineAndField) {
  const std::string dir = test::make_temp_dir("badrec");
  const std::string header =
      R"({"format":"scstudio-input","version":1,"dt_s":0.001,"robot":"panda","scene":"table","seed":1,"bindings":[]})";
  struct Case {
    std::string text;
    int line;
    const char* message;
  } cases[] = {
      {"hello\n", 1, "not JSON"},
      {R"({"format":"other"})"
       "\n",
       1, "not an scstudio input recording"},
      {header + "\n" +
           R"({"tick":0,"devices":[{"id":1,"kind":"gamepad","name":"p","axes":[2.5]}]})" +
           "\n{\"end_tick\":1}\n",
       2, "axis value outside [-1, 1]"},
      {header + "\n" + R"({"tick":3,"devices":[]})" + "\n" + R"({"tick":2,"devices":[]})" + "\n", 3,
       "ticks must increase"},
      {header + "\n" + R"({"tick":0,"devices":[]})" + "\n", 2, "no end line"},
      {header + "\n" + R"({"tick":0,"devices":[{"id":1,"kind":"wheel","name":"p"}]})" + "\n", 2,
       "unknown device kind"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = dir + "/bad" + std::to_string(i++) + ".jsonl";
    test::write_file(path, c.text);
    auto r = load_input_recording(path);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().file, path);
    EXPECT_EQ(r.error().line, c.line) << c.text << r.error().str();
    EXPECT_THAT(r.error().message, HasSubstr(c.message)) << c.text;
  }
}

const Scene& table() {
  static const Scene scene = load_scene_by_name("table").value();
  return scene;
}

struct RunResult {
  Eigen::VectorXd q;
  Eigen::Vector3d p_WT;
  long motion_ticks = 0;
};

// A headless run as `scstudio run` does it: pipeline -> teleop -> control loop.
RunResult run(std::shared_ptr<InputSource> source, const std::vector<Bindings>& bindings, int ticks,
              std::shared_ptr<InputRecorder> recorder = nullptr) {
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  auto loop = ControlLoop::create(*spec, table()).value();
  auto pipeline = std::make_shared<InputPipeline>();
  pipeline->add_source(std::move(source));
  pipeline->set_bindings(bindings);
  pipeline->set_recorder(std::move(recorder));
  InputTeleop teleop(pipeline);
  RunResult r;
  for (int i = 0; i < ticks; ++i) {
    const Command c = teleop.next_command(i, loop->sim().time_s(), *loop);
    r.motion_ticks += c.is_zero() ? 0 : 1;
    loop->tick(c);
  }
  r.q = loop->sim().q();
  r.p_WT = loop->tcp_pose().translation();
  return r;
}

TEST(InputReplay, ARecordedKeyboardRunReplaysToTheSameFinalStateBitForBit) {
  const Bindings keys = load_shipped_bindings("keyboard").value();
  auto script = KeyScript::parse(
      "0.05 press W\n0.30 press R\n0.45 release W\n0.50 press C\n0.60 release R\n0.70 release C\n",
      "drive.keys");
  ASSERT_TRUE(script.ok()) << script.error().str();
  const std::string path = test::make_temp_dir("replay") + "/drive.jsonl";
  RecordingHeader h;
  h.bindings_yaml = {bindings_to_yaml(keys)};
  std::shared_ptr<InputRecorder> recorder = InputRecorder::open(path, h).value();
  const RunResult original =
      run(std::make_shared<KeyScript>(std::move(script.value())), {keys}, 1000, recorder);
  ASSERT_TRUE(recorder->finish());
  EXPECT_GT(original.motion_ticks, 500);

  auto rec = load_input_recording(path);
  ASSERT_TRUE(rec.ok()) << rec.error().str();
  const Bindings replayed_bindings =
      load_bindings_string(rec->header.bindings_yaml[0], "rec").value();
  const RunResult replay =
      run(std::make_shared<InputPlayback>(std::make_shared<InputRecording>(rec.value())),
          {replayed_bindings}, static_cast<int>(rec->end_tick));
  ASSERT_EQ(replay.q.size(), original.q.size());
  EXPECT_EQ(std::memcmp(replay.q.data(), original.q.data(),
                        sizeof(double) * static_cast<std::size_t>(original.q.size())),
            0)
      << "replay " << replay.q.transpose() << "\noriginal " << original.q.transpose();
  EXPECT_EQ(replay.motion_ticks, original.motion_ticks);
}

TEST(InputTeleop, NoInputMeansTheRobotDoesNotMove) {
  auto keyboard = std::make_shared<KeyboardState>();
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  auto loop = ControlLoop::create(*spec, table()).value();
  const Eigen::Vector3d p0 = loop->tcp_pose().translation();
  auto pipeline = std::make_shared<InputPipeline>();
  pipeline->add_source(keyboard);
  pipeline->set_bindings(
      {load_shipped_bindings("keyboard").value(), load_shipped_bindings("gamepad").value()});
  InputTeleop teleop(pipeline);
  for (int i = 0; i < 500; ++i) {
    const Command c = teleop.next_command(i, loop->sim().time_s(), *loop);
    ASSERT_TRUE(c.is_zero()) << "tick " << i;
    loop->tick(c);
  }
  EXPECT_LT((loop->tcp_pose().translation() - p0).norm(), 1e-4);
  // A key held moves it in the bound direction (W = +x) at the teleop speed.
  keyboard->set_key("W", true);
  for (int i = 500; i < 1000; ++i) loop->tick(teleop.next_command(i, loop->sim().time_s(), *loop));
  const Eigen::Vector3d moved = loop->tcp_pose().translation() - p0;
  EXPECT_GT(moved.x(), 0.03);
  EXPECT_LT(std::abs(moved.y()), 0.01);
}

TEST(InputPipeline, PressedActionsAndWarningsReachTheUiQueueOnce) {
  auto keyboard = std::make_shared<KeyboardState>();
  InputPipeline p;
  p.add_source(keyboard);
  p.set_bindings({load_shipped_bindings("keyboard").value()});
  (void)p.step(0, 0.0);
  keyboard->set_key("P", true);
  EXPECT_TRUE(p.step(1, 0.001).is_pressed(Action::kPause));
  (void)p.step(2, 0.002);
  EXPECT_EQ(p.take_pressed_actions(), std::vector<Action>{Action::kPause});
  EXPECT_TRUE(p.take_pressed_actions().empty());
  const InputStatus s = p.status();
  EXPECT_EQ(s.steps, 3u);
  ASSERT_EQ(s.bindings.size(), 1u);
  EXPECT_EQ(s.bindings[0], "Default keyboard");
  EXPECT_EQ(s.active_devices[0], kKeyboardDeviceId);
  ASSERT_EQ(s.frame.devices.size(), 1u);
  EXPECT_EQ(s.frame.devices[0].keys, std::vector<std::string>{"P"});
}

TEST(InputPipeline, ThePauseButtonResumesFromAPauseAndIsNotPressedTwice) {
  auto keyboard = std::make_shared<KeyboardState>();
  InputPipeline p;
  p.add_source(keyboard);
  p.set_bindings({load_shipped_bindings("keyboard").value()});
  (void)p.step(0, 0.0);
  keyboard->set_key("P", true);
  EXPECT_TRUE(p.step(1, 0.001).is_pressed(Action::kPause));  // pauses
  keyboard->set_key("P", false);
  p.poll_idle(0.002);
  keyboard->set_key("P", true);
  p.poll_idle(0.002);  // pressed while paused: resume
  EXPECT_EQ(p.take_pressed_actions(), (std::vector<Action>{Action::kPause, Action::kPause}));
  const InputCommand resumed = p.step(2, 0.002);  // P still held: no third press
  EXPECT_FALSE(resumed.is_pressed(Action::kPause));
  EXPECT_TRUE(p.status().frame.edges_reset);
  EXPECT_TRUE(p.take_pressed_actions().empty());
}

TEST(KeyboardState, ATapBetweenTwoPollsIsSeenByOnePoll) {
  KeyboardState k;
  k.set_key("C", true);
  k.set_key("C", false);
  InputFrame first, second;
  k.poll(0, 0.0, first);
  k.poll(1, 0.001, second);
  EXPECT_EQ(first.devices[0].keys, std::vector<std::string>{"C"});
  EXPECT_TRUE(second.devices[0].keys.empty());
}

TEST(InputPipeline, NewBindingsTakeEffectOnTheNextStep) {
  auto keyboard = std::make_shared<KeyboardState>();
  InputPipeline p;
  p.add_source(keyboard);
  p.set_bindings({load_shipped_bindings("keyboard").value()});
  keyboard->set_key("W", true);
  EXPECT_DOUBLE_EQ(p.step(0, 0.0).x[0], 1.0);
  p.set_bindings(
      {load_bindings_string("name: n\ndevice: keyboard\nx: [{positive: I}, null, null]\n", "n.yaml")
           .value()});
  EXPECT_DOUBLE_EQ(p.step(1, 0.001).x[0], 0.0);
  keyboard->set_key("I", true);
  EXPECT_DOUBLE_EQ(p.step(2, 0.002).x[0], 1.0);
}

}  // namespace
}  // namespace scs
