// Shared Control Templates as YAML (docs/sct-yaml.md): the full format loads into the model
// with SI units and radians, saves and loads back equal, and every mistake of a file is
// reported with file, line, column and key path.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/sct/sct_yaml.h"
#include "support/test_paths.h"

namespace scs::sct {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kDeg = M_PI / 180.0;

// Every feature of the format once.
constexpr const char* kPour = R"(name: pour
description: Pour from the grasped bottle into the mug.
objects: [bottle, mug, table]
initial: translate
goal: retreat
frames:
  bottle_tip: {parent: bottle, xyz: [0, 0, 0.24]}
  mug_rim: {parent: mug, xyz: [0, 0, 0.10], rpy_deg: [0, 0, 90]}
  spout: {parent: bottle_tip, xyz: [0.01, 0, 0]}
states:
  translate:
    description: Move the bottle towards the mug.
    mapping:
      controlled: bottle_tip
      axes:
        - {input: x1, translate: [1, 0, 0], frame: world, gain: 0.08}
        - {input: x2, translate: [0, 2, 0], gain: 0.08}
        - {input: x3, rotate: [0, 0, 1], frame: world, pivot: mug, gain_deg: 20}
    constraints:
      - {max_tilt: {axis: [0, 0, 1], reference: [0, 0, 1], max_deg: 100}, name: spill limit}
      - {box: {frame: world, min: [0.2, -0.4, 0.0], max: [0.8, 0.4, 0.6]}}
    on_enter: {gripper: close}
    transitions:
      - to: tilt
        when: {distance: {a: bottle_tip, b: mug_rim}, below: 0.12}
        hysteresis: 0.01
  tilt:
    mapping:
      controlled: spout
      axes:
        - {input: x1, rotate: [1, 0, 0], frame: mug_rim, gain_deg: 15}
      orient_towards: {target: mug, axis: [0, 0, 1], up: [0, 0, 1]}
    constraints:
      - {cone: {frame: mug_rim, axis: [0, 0, 1], half_angle_deg: 30}}
      - {plane: {frame: table, normal: [0, 0, 1], offset: 0.05}}
      - {distance: {frame: mug, min: 0.05, max: 0.5}}
      - {cylinder: {frame: mug, radius: 0.2, z_min: 0.0, z_max: 0.4}}
    transitions:
      - to: translate
        when: {distance: {a: bottle_tip, b: mug_rim}, above: 0.15}
      - to: pour_out
        when: {angle: {a: bottle, axis_a: [0, 0, 1], b: world, axis_b: [0, 0, 1]}, above_deg: 60}
        hysteresis_deg: 5
  pour_out:
    auto_motion: {target: mug_rim, xyz: [0, 0, 0.1], rpy_deg: [180, 0, 0], position: true, orientation: false, speed: 0.04, rate_deg: 30}
    constraints:
      - {orientation_lock: {frame: world}}
      - {orientation_lock: {frame: mug, rpy_deg: [0, 45, 0]}, name: keep level}
    transitions:
      - to: place
        when: {time: {}, above: 2.0}
  place:
    mapping:
      path: {input: x2, frame: table, points: [[0, 0, 0], [-0.2, 0, 0], [-0.2, 0.1, 0]], gain: 0.05}
    transitions:
      - to: release
        when: {force: {axis: [0, 0, 1]}, above: 5.0}
        expected_motion: [0, 0, -1]
      - to: release
        when: {axis_distance: {a: tcp, b: table, axis: [0, 0, 1], frame: world}, below: 0.05}
  release:
    on_enter: {gripper: open}
    transitions:
      - to: retreat
        when: {gripper: {released: true}}
      - to: translate
        when: {gripper: {grasped: bottle}}
  retreat: {}
robots:
  jaco: {gain_scale: 0.8, frames: {bottle_tip: {xyz: [0, 0, 0.25]}, mug_rim: {xyz: [0, 0, 0.11]}}}
  panda: {frames: {mug_rim: {rpy_deg: [0, 0, 0]}}}
)";

// 1-based line and column of the first `needle` in `text`.
std::pair<int, int> where(const std::string& text, const std::string& needle) {
  const std::size_t pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  if (pos == std::string::npos) return {0, 0};
  const std::size_t line_start = text.rfind('\n', pos);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
  const int column =
      static_cast<int>(pos - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  return {line, column};
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

std::string dump(const std::vector<Diagnostic>& errors) {
  std::string out;
  for (const Diagnostic& d : errors) out += "  " + d.str() + "\n";
  return out;
}

Template load_ok(const std::string& yaml) {
  std::vector<Diagnostic> all;
  Expected<Template> t = load_template_string(yaml, "t.yaml", &all);
  EXPECT_TRUE(t.ok()) << dump(all);
  EXPECT_TRUE(all.empty()) << dump(all);
  return t.ok() ? t.value() : Template{};
}

TEST(SctYaml, PourTemplateLoadsIntoTheModel) {
  const Template t = load_ok(kPour);
  EXPECT_EQ(t.name, "pour");
  EXPECT_EQ(t.description, "Pour from the grasped bottle into the mug.");
  EXPECT_EQ(t.source, "t.yaml");
  EXPECT_EQ(t.objects, (std::vector<std::string>{"bottle", "mug", "table"}));
  EXPECT_EQ(t.initial, "translate");
  EXPECT_EQ(t.goal, "retreat");

  ASSERT_EQ(t.frames.size(), 3u);
  EXPECT_EQ(t.frames[0].name, "bottle_tip");
  EXPECT_EQ(t.frames[0].parent, "bottle");
  EXPECT_EQ(t.frames[0].line, where(kPour, "bottle_tip: {").first);
  EXPECT_TRUE(t.frames[0].X_PF.linear().isIdentity(0.0));
  EXPECT_EQ(t.frames[0].X_PF.translation(), Eigen::Vector3d(0, 0, 0.24));
  const Eigen::Matrix3d Rz90 = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  EXPECT_TRUE(t.frame("mug_rim")->X_PF.linear().isApprox(Rz90, 1e-15));
  EXPECT_EQ(t.frame("spout")->parent, "bottle_tip");

  // States in file order.
  std::vector<std::string> names;
  for (const State& s : t.states) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"translate", "tilt", "pour_out", "place", "release",
                                             "retreat"}));
  const State& translate = t.states[0];
  EXPECT_EQ(translate.line, where(kPour, "  translate:").first);
  EXPECT_EQ(translate.description, "Move the bottle towards the mug.");
  EXPECT_EQ(translate.mapping.controlled, "bottle_tip");
  ASSERT_EQ(translate.mapping.axes.size(), 3u);
  EXPECT_EQ(translate.mapping.axes[0].input, 0);
  EXPECT_EQ(translate.mapping.axes[0].kind, MotionKind::kTranslate);
  EXPECT_EQ(translate.mapping.axes[0].gain, 0.08);                      // m/s as written
  EXPECT_EQ(translate.mapping.axes[1].axis, Eigen::Vector3d(0, 1, 0));  // normalised
  EXPECT_EQ(translate.mapping.axes[1].frame, "world");                  // the default
  const AxisMapping& orbit = translate.mapping.axes[2];
  EXPECT_EQ(orbit.input, 2);
  EXPECT_EQ(orbit.kind, MotionKind::kRotate);
  EXPECT_EQ(orbit.pivot, "mug");
  EXPECT_DOUBLE_EQ(orbit.gain, 20 * kDeg);  // deg/s -> rad/s
  EXPECT_EQ(translate.on_enter_gripper, GripperAction::kClose);
  ASSERT_EQ(translate.constraints.size(), 2u);
  EXPECT_EQ(translate.constraints[0].name, "spill limit");
  const auto& tilt_limit = std::get<MaxTilt>(translate.constraints[0].shape);
  EXPECT_DOUBLE_EQ(tilt_limit.max_angle_rad, 100 * kDeg);
  EXPECT_EQ(translate.constraints[1].name, "box");  // the shape when no name is given
  EXPECT_EQ(std::get<Box>(translate.constraints[1].shape).max, Eigen::Vector3d(0.8, 0.4, 0.6));
  ASSERT_EQ(translate.transitions.size(), 1u);
  const Transition& near = translate.transitions[0];
  EXPECT_EQ(near.to, "tilt");
  EXPECT_EQ(near.metric.kind, MetricKind::kDistance);
  EXPECT_EQ(near.metric.a, "bottle_tip");
  EXPECT_EQ(near.metric.b, "mug_rim");
  EXPECT_EQ(near.when, Comparison::kBelow);
  EXPECT_EQ(near.threshold, 0.12);
  EXPECT_EQ(near.hysteresis, 0.01);
  EXPECT_EQ(near.line, where(kPour, "- to: tilt").first);

  const State& tilt = t.states[1];
  ASSERT_TRUE(tilt.mapping.orient.has_value());
  EXPECT_EQ(tilt.mapping.orient->target, "mug");
  EXPECT_DOUBLE_EQ(std::get<Cone>(tilt.constraints[0].shape).half_angle_rad, 30 * kDeg);
  EXPECT_EQ(std::get<Plane>(tilt.constraints[1].shape).offset_m, 0.05);
  EXPECT_EQ(std::get<DistanceBounds>(tilt.constraints[2].shape).max_m, 0.5);
  EXPECT_EQ(std::get<Cylinder>(tilt.constraints[3].shape).radius_m, 0.2);
  const Transition& tip = tilt.transitions[1];
  EXPECT_EQ(tip.metric.kind, MetricKind::kAngle);
  EXPECT_EQ(tip.metric.a, "bottle");
  EXPECT_EQ(tip.metric.b, "world");
  EXPECT_EQ(tip.when, Comparison::kAbove);
  EXPECT_DOUBLE_EQ(tip.threshold, 60 * kDeg);
  EXPECT_DOUBLE_EQ(tip.hysteresis, 5 * kDeg);

  const State& pour_out = t.states[2];
  ASSERT_TRUE(pour_out.auto_motion.has_value());
  EXPECT_EQ(pour_out.auto_motion->target, "mug_rim");
  EXPECT_FALSE(pour_out.auto_motion->orientation);
  EXPECT_EQ(pour_out.auto_motion->speed_m_s, 0.04);
  EXPECT_DOUBLE_EQ(pour_out.auto_motion->rate_rad_s, 30 * kDeg);
  EXPECT_TRUE(pour_out.auto_motion->X_target_goal.linear().isApprox(
      Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-15));
  const auto& free_lock = std::get<OrientationLock>(pour_out.constraints[0].shape);
  EXPECT_FALSE(free_lock.R_FC.has_value());  // captured on entering the state
  const auto& given_lock = std::get<OrientationLock>(pour_out.constraints[1].shape);
  ASSERT_TRUE(given_lock.R_FC.has_value());
  EXPECT_TRUE(given_lock.R_FC->isApprox(
      Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).matrix(), 1e-15));
  EXPECT_EQ(pour_out.transitions[0].metric.kind, MetricKind::kTime);
  EXPECT_EQ(pour_out.transitions[0].threshold, 2.0);

  const State& place = t.states[3];
  ASSERT_TRUE(place.mapping.path.has_value());
  EXPECT_EQ(place.mapping.path->input, 1);
  EXPECT_EQ(place.mapping.path->points.size(), 3u);
  const Transition& contact = place.transitions[0];
  EXPECT_EQ(contact.metric.kind, MetricKind::kForce);
  EXPECT_EQ(contact.metric.a, "tcp");
  EXPECT_EQ(contact.threshold, 5.0);
  EXPECT_EQ(contact.expected_motion, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(place.transitions[1].metric.kind, MetricKind::kAxisDistance);
  EXPECT_EQ(place.transitions[1].metric.b, "table");

  const State& release = t.states[4];
  EXPECT_EQ(release.on_enter_gripper, GripperAction::kOpen);
  EXPECT_EQ(release.transitions[0].metric.kind, MetricKind::kGripper);
  EXPECT_EQ(release.transitions[0].metric.object, "");  // released: anything
  EXPECT_EQ(release.transitions[0].when, Comparison::kBelow);
  EXPECT_EQ(release.transitions[0].threshold, 0.5);
  EXPECT_EQ(release.transitions[1].metric.object, "bottle");
  EXPECT_EQ(release.transitions[1].when, Comparison::kAbove);
  EXPECT_EQ(release.transitions[1].threshold, 0.5);
  EXPECT_TRUE(t.states[5].transitions.empty());

  ASSERT_EQ(t.overrides.size(), 2u);
  const RobotOverride& jaco = t.overrides.at("jaco");
  EXPECT_EQ(jaco.gain_scale, 0.8);
  EXPECT_EQ(jaco.frame_offsets.at("bottle_tip").translation(), Eigen::Vector3d(0, 0, 0.25));
  // An override without rpy_deg keeps the frame's rotation; one without xyz its position.
  EXPECT_EQ(jaco.frame_offsets.at("mug_rim").linear(), t.frame("mug_rim")->X_PF.linear());
  const RobotOverride& panda = t.overrides.at("panda");
  EXPECT_EQ(panda.gain_scale, 1.0);
  EXPECT_TRUE(panda.frame_offsets.at("mug_rim").linear().isIdentity(0.0));
  EXPECT_EQ(panda.frame_offsets.at("mug_rim").translation(), Eigen::Vector3d(0, 0, 0.10));
}

TEST(SctYaml, SavedTemplateLoadsBackEqualBitForBit) {
  const Template t = load_ok(kPour);
  const std::string yaml = template_to_yaml(t);
  std::vector<Diagnostic> all;
  Expected<Template> again = load_template_string(yaml, "again.yaml", &all);
  ASSERT_TRUE(again.ok()) << dump(all) << yaml;
  EXPECT_EQ(*again, t) << yaml;
  // Writing is a fixed point, and angles come out as the degrees that went in.
  EXPECT_EQ(template_to_yaml(*again), yaml);
  EXPECT_THAT(yaml, HasSubstr("max_deg: 100}"));
  EXPECT_THAT(yaml, HasSubstr("rpy_deg: [0, 0, 90]"));
  EXPECT_THAT(yaml, HasSubstr("gain_deg: 20}"));
  EXPECT_THAT(yaml, HasSubstr("above_deg: 60}"));
  EXPECT_THAT(yaml, HasSubstr("gain: 0.08}"));
}

TEST(SctYaml, EveryDegreeValueRoundTripsExactly) {
  // Angles written with up to three decimals, all over their ranges, and random rotations.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-180.0, 180.0), pitch(-89.9, 89.9), tilt(0.001, 180);
  std::string yaml = "name: angles\nobjects: [cup]\ninitial: s0\ngoal: s0\nframes:\n";
  char buf[1024];
  for (int i = 0; i < 300; ++i) {
    std::snprintf(buf, sizeof buf, "  f%d: {parent: cup, rpy_deg: [%.3f, %.3f, %.3f]}\n", i,
                  any(rng), pitch(rng), any(rng));
    yaml += buf;
  }
  yaml += "states:\n";
  for (int i = 0; i < 300; ++i) {
    std::snprintf(buf, sizeof buf,
                  "  s%d:\n    constraints:\n      - {max_tilt: {max_deg: %.3f}}\n"
                  "      - {cone: {frame: cup, half_angle_deg: %.2f}}\n"
                  "    mapping: {axes: [{input: x1, rotate: [0, 0, 1], gain_deg: %.1f}]}\n"
                  "    transitions:\n      - to: s%d\n"
                  "        when: {angle: {b: cup}, below_deg: %.4f}\n        hysteresis_deg: %g\n",
                  i, tilt(rng), 0.01 + 89.98 * (i / 300.0), 0.1 * (i + 1), (i + 1) % 300, tilt(rng),
                  i * 0.5);
    yaml += buf;
  }
  // Whole degrees and right angles (where sin and cos are inexact), angles past 180 as a
  // file may give them, and gimbal lock (pitch +-90: only roll - yaw or roll + yaw counts).
  yaml += "  edge:\n    constraints:\n";
  for (const char* rpy :
       {"-180, 0, 0", "0, -90, 0", "0, 0, 90", "45, 0, -45", "90, 0, -90", "180, 0, 0",
        "179, 89, -179", "30, 60, 120", "200, 100, -300", "-270, 360, 540", "30, 90, 0",
        "45, -90, 10", "90, 90, 90", "0.5, 90, 12.25", "-135, -90, 180"}) {
    yaml += std::string("      - {orientation_lock: {rpy_deg: [") + rpy + "]}}\n";
  }
  const Template t = load_ok(yaml);
  ASSERT_EQ(t.frames.size(), 300u);
  const std::string saved = template_to_yaml(t);
  const Template again = load_ok(saved);
  EXPECT_TRUE(again == t);
  for (std::size_t i = 0; i < t.frames.size(); ++i) {
    EXPECT_EQ(again.frames[i].X_PF.matrix(), t.frames[i].X_PF.matrix()) << t.frames[i].name;
  }
  for (std::size_t i = 0; i < t.states.size(); ++i) {
    EXPECT_TRUE(again.states[i] == t.states[i]) << t.states[i].name;
    for (std::size_t j = 0; j < t.states[i].constraints.size(); ++j) {
      EXPECT_TRUE(again.states[i].constraints[j] == t.states[i].constraints[j])
          << t.states[i].name << " constraint " << j;
    }
  }
}

TEST(SctYaml, RadiansNotFromDegreesComeBackWithinTolerance) {
  // A template built in code may hold radians no decimal degree maps to exactly (and
  // rotations whose rpy lies on the gimbal-lock pitch); they come back within 1e-12.
  Template t;
  t.name = "code";
  t.objects = {"cup"};
  t.initial = t.goal = "s";
  FrameDef f;
  f.name = "f";
  f.parent = "cup";
  f.X_PF.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  t.frames.push_back(f);
  f.name = "locked";
  f.X_PF.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()))
                        .matrix();
  t.frames.push_back(f);
  State s;
  s.name = "s";
  s.constraints.push_back(
      {"tilt", MaxTilt{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), 1.0}, 0});
  t.states.push_back(s);
  const Template again = load_ok(template_to_yaml(t));
  ASSERT_EQ(again.frames.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(again.frames[i].X_PF.linear().isApprox(t.frames[i].X_PF.linear(), 1e-12))
        << t.frames[i].name;
  }
  EXPECT_NEAR(std::get<MaxTilt>(again.states[0].constraints[0].shape).max_angle_rad, 1.0, 1e-12);
  // Once loaded, the template is a fixed point of saving.
  EXPECT_TRUE(load_ok(template_to_yaml(again)) == again);
}

TEST(SctYaml, WhenKeysMayComeInAnyOrder) {
  const Template a = load_ok(kPour);
  const Template b =
      load_ok(replace(kPour, "when: {distance: {a: bottle_tip, b: mug_rim}, below: 0.12}",
                      "when: {below: 0.12, distance: {b: mug_rim, a: bottle_tip}}"));
  EXPECT_TRUE(a == b);
}

TEST(SctYaml, DefaultsAndShortForms) {
  const Template t = load_ok(R"(name: short
objects: []
initial: a
goal: b
states:
  a:
    mapping: {axes: [{input: x1, translate: [0, 0, 3], gain: 0.1}]}
    constraints: [{orientation_lock: {}}, {distance: {frame: base, max: 0.9}}]
    transitions:
      - {to: b, when: {force: {}, below: -2}}
      - {to: b, when: {time: , above: 1}}
      - {to: b, when: {gripper: {grasped: true}}}
      - {to: a, when: {axis_distance: {b: world}, below: -0.5}}
  b:
)");
  EXPECT_TRUE(t.objects.empty());
  ASSERT_EQ(t.states.size(), 2u);
  const State& a = t.states[0];
  EXPECT_EQ(a.mapping.controlled, "tcp");
  EXPECT_EQ(a.mapping.axes[0].frame, "world");
  EXPECT_EQ(a.mapping.axes[0].axis, Eigen::Vector3d(0, 0, 1));
  const auto& lock = std::get<OrientationLock>(a.constraints[0].shape);
  EXPECT_EQ(lock.frame, "world");
  EXPECT_FALSE(lock.R_FC.has_value());
  EXPECT_EQ(a.constraints[0].name, "orientation lock");
  EXPECT_EQ(std::get<DistanceBounds>(a.constraints[1].shape).min_m, 0.0);
  EXPECT_EQ(a.transitions[0].metric.kind, MetricKind::kForce);
  EXPECT_EQ(a.transitions[0].metric.a, "tcp");
  EXPECT_EQ(a.transitions[0].metric.axis, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(a.transitions[0].threshold, -2.0);  // forces are signed
  EXPECT_FALSE(a.transitions[0].expected_motion.has_value());
  EXPECT_EQ(a.transitions[1].metric.kind, MetricKind::kTime);
  EXPECT_EQ(a.transitions[2].metric.object, "");  // grasped: anything
  EXPECT_EQ(a.transitions[2].when, Comparison::kAbove);
  EXPECT_EQ(a.transitions[3].metric.a, "tcp");
  EXPECT_EQ(a.transitions[3].threshold, -0.5);  // axis distances are signed
  State b;
  b.name = "b";
  EXPECT_TRUE(t.states[1] == b);
  EXPECT_TRUE(load_ok(template_to_yaml(t)) == t) << template_to_yaml(t);
}

// The small template the mistakes below are made in.
constexpr const char* kBase = R"(name: pour
objects: [bottle, mug, table]
initial: translate
goal: retreat
frames:
  bottle_tip: {parent: bottle, xyz: [0, 0, 0.24]}
  mug_rim: {parent: mug, xyz: [0, 0, 0.10]}
states:
  translate:
    mapping:
      controlled: bottle_tip
      axes:
        - {input: x1, translate: [1, 0, 0], gain: 0.08}
        - {input: x2, rotate: [0, 0, 1], pivot: mug, gain_deg: 20}
    constraints:
      - {max_tilt: {max_deg: 100}}
      - {cone: {frame: mug_rim, half_angle_deg: 30}}
    auto_motion: {target: mug, xyz: [0, 0, 0.1]}
    on_enter: {gripper: close}
    transitions:
      - to: tilt
        when: {distance: {a: bottle_tip, b: mug_rim}, below: 0.12}
  tilt:
    mapping:
      path: {input: x1, points: [[0, 0, 0], [0, 0, 0.1]], gain: 0.05}
    transitions:
      - to: retreat
        when: {angle: {a: bottle, b: world}, above_deg: 60}
  retreat: {}
)";

constexpr const char* kFrameList =
    " (frames are world, base, tcp, the objects [bottle, mug, table] and frames: "
    "[bottle_tip, mug_rim])";

struct Mistake {
  std::string from, to;  // the edit of kBase
  std::string at;        // where the error points in the edited text
  std::string message;
  std::string key;
};

// Each mistake is an edit of kBase; `at` is where the error points in the edited text.
const std::string kState = "states.translate.";
const std::string kTransition0 = kState + "transitions[0].";
const Mistake kMistakes[] = {
    {"    transitions:\n      - to: tilt", "    tranistions:\n      - to: tilt", "tranistions",
     "unknown key 'tranistions'; did you mean 'transitions'?", kState + "tranistions"},
    {"controlled: bottle_tip", "controlled: bottel", "bottel",
     std::string("unknown frame 'bottel'; did you mean 'bottle'?") + kFrameList,
     kState + "mapping.controlled"},
    {"b: mug_rim}", "b: saucer}", "saucer", std::string("unknown frame 'saucer'") + kFrameList,
     kTransition0 + "when.distance.b"},
    {"- to: tilt", "- to: tlit", "tlit", "transition to unknown state 'tlit'; did you mean 'tilt'?",
     kTransition0 + "to"},
    {"- to: tilt", "- to: spill", "spill",
     "transition to unknown state 'spill' (states are translate, tilt, retreat)",
     kTransition0 + "to"},
    {"      - to: retreat\n", "      - to: translate\n", "retreat",
     "goal state 'retreat' cannot be reached from initial state 'translate' (reachable: "
     "translate, tilt)",
     "goal"},
    {"initial: translate", "initial: transalte", "transalte",
     "unknown state 'transalte'; did you mean 'translate'?", "initial"},
    {"initial: translate", "automaton: {samples: 100, gamma: 2.5}\ninitial: translate", "2.5",
     "gamma must be in (0, 1], got 2.5", "automaton.gamma"},
    {"initial: translate", "automaton: {samples: 12.5}\ninitial: translate", "12.5",
     "samples must be a whole number in [5, 10000], got 12.5", "automaton.samples"},
    {"initial: translate", "automaton: {elite: 1}\ninitial: translate", "1}",
     "elite must be a fraction in (0, 1), got 1", "automaton.elite"},
    {"initial: translate", "automaton: {samples: 100, kappa: 3}\ninitial: translate", "kappa",
     "unknown key 'kappa'", "automaton.kappa"},
    {"goal: retreat\n", "", "name: pour", "missing required key 'goal'", "goal"},
    {"objects: [bottle, mug, table]\n", "", "name: pour", "missing required key 'objects'",
     "objects"},
    // units
    {"max_deg: 100", "max: 100", "max: 100", "max_tilt takes degrees: write max_deg",
     kState + "constraints[0].max_tilt.max"},
    {"half_angle_deg: 30", "half_angle: 30", "half_angle:",
     "cone takes degrees: write half_angle_deg", kState + "constraints[1].cone.half_angle"},
    {"above_deg: 60", "below: 1.0", "below: 1.0",
     "angle thresholds are in degrees: write below_deg", "states.tilt.transitions[0].when.below"},
    {"above_deg: 60", "above: 60", "above: 60", "angle thresholds are in degrees: write above_deg",
     "states.tilt.transitions[0].when.above"},
    {"below: 0.12", "below_deg: 0.12", "below_deg",
     "only angle thresholds are in degrees: write below", kTransition0 + "when.below_deg"},
    {"gain_deg: 20", "gain: 20", "gain: 20",
     "rotation gains are in degrees per second: write gain_deg", kState + "mapping.axes[1].gain"},
    {"gain: 0.08", "gain_deg: 0.08", "gain_deg: 0.08",
     "translation gains are in metres per second: write gain", kState + "mapping.axes[0].gain_deg"},
    {"xyz: [0, 0, 0.1]}", "xyz: [0, 0, 0.1], rate: 30}", "rate:",
     "rotation rates are in degrees per second: write rate_deg", kState + "auto_motion.rate"},
    {"xyz: [0, 0, 0.24]}", "xyz: [0, 0, 0.24], rpy: [0, 0, 1]}",
     "rpy:", "angles are in degrees: write rpy_deg", "frames.bottle_tip.rpy"},
    {"        when: {angle: {a: bottle, b: world}, above_deg: 60}\n",
     "        when: {angle: {a: bottle, b: world}, above_deg: 60}\n        hysteresis: 2\n",
     "hysteresis", "angle hysteresis is in degrees: write hysteresis_deg",
     "states.tilt.transitions[0].hysteresis"},
    // ranges
    {"max_deg: 100", "max_deg: 200", "200", "max_deg must lie in (0, 180] degrees, got 200",
     kState + "constraints[0].max_tilt.max_deg"},
    {"max_deg: 100", "max_deg: 0", "0}}", "max_deg must lie in (0, 180] degrees, got 0",
     kState + "constraints[0].max_tilt.max_deg"},
    {"half_angle_deg: 30", "half_angle_deg: 90", "90",
     "half_angle_deg must lie in (0, 90) degrees, got 90",
     kState + "constraints[1].cone.half_angle_deg"},
    {"above_deg: 60", "above_deg: 270", "270",
     "an angle threshold must lie in [0, 180] degrees, got 270",
     "states.tilt.transitions[0].when.above_deg"},
    {"below: 0.12", "below: -0.12", "-0.12",
     "a distance threshold must be >= 0 (metres), got -0.12", kTransition0 + "when.below"},
    {"{cone: {frame: mug_rim, half_angle_deg: 30}}",
     "{cylinder: {frame: mug, radius: -0.2, z_min: 0, z_max: 0.4}}", "-0.2",
     "radius must be > 0, got -0.2", kState + "constraints[1].cylinder.radius"},
    {"{cone: {frame: mug_rim, half_angle_deg: 30}}", "{distance: {frame: mug, min: -0.1}}", "-0.1",
     "min must be >= 0, got -0.1", kState + "constraints[1].distance.min"},
    {"{cone: {frame: mug_rim, half_angle_deg: 30}}",
     "{box: {frame: mug, min: [0, 0, 0], max: [1, -1, 1]}}", "-1, 1]",
     "max must not be less than min in y", kState + "constraints[1].box.max[1]"},
    // structure
    {"translate: [1, 0, 0]", "translate: [0, 0, 0]", "[0, 0, 0]",
     "a direction must not be the zero vector", kState + "mapping.axes[0].translate"},
    {"translate: [1, 0, 0], gain", "translate: [1, 0, 0], rotate: [1, 0, 0], gain", "{input: x1",
     "give exactly one of translate: or rotate: (the axis of the motion)",
     kState + "mapping.axes[0]"},
    {"input: x1, translate", "input: x4, translate", "x4", "input must be x1, x2 or x3, got 'x4'",
     kState + "mapping.axes[0].input"},
    {"translate: [1, 0, 0], gain", "translate: [1, 0, 0], pivot: mug, gain", "pivot",
     "pivot is for rotate axes (the point they turn about)", kState + "mapping.axes[0].pivot"},
    {", [0, 0, 0.1]], gain: 0.05", "], gain: 0.05", "[[0, 0, 0]]",
     "a path needs at least 2 points, got 1", "states.tilt.mapping.path.points"},
    {"{gripper: close}", "{gripper: grab}", "grab", "gripper must be open or close, got 'grab'",
     kState + "on_enter.gripper"},
    {"{max_tilt: {max_deg: 100}}",
     "{max_tilt: {max_deg: 100}, cone: {frame: mug, half_angle_deg: 9}}", "cone: {frame: mug,",
     "a constraint has one shape; got max_tilt and cone (write two constraints)",
     kState + "constraints[0].cone"},
    {"{max_tilt: {max_deg: 100}}", "{name: nothing}", "{name: nothing}",
     "a constraint needs one of max_tilt, cone, plane, distance, box, cylinder, orientation_lock",
     kState + "constraints[0]"},
    {"when: {distance: {a: bottle_tip, b: mug_rim}, below: 0.12}",
     "when: {distance: {a: bottle_tip, b: mug_rim}}", "{distance: {a: bottle_tip, b: mug_rim}}",
     "a condition needs a threshold: below or above", kTransition0 + "when"},
    {"below: 0.12}", "below: 0.12, above: 0.2}", "{distance: {a: bottle_tip",
     "give one of below or above, not both", kTransition0 + "when"},
    {"below: 0.12}", "below: 0.12, time: {}}",
     "time:", "a condition has one metric; got distance and time", kTransition0 + "when.time"},
    {"{angle: {a: bottle, b: world}, above_deg: 60}", "{gripper: {grasped: bottle}, above: 0.5}",
     "above: 0.5",
     "a gripper condition has no threshold: it fires when the object is grasped or released",
     "states.tilt.transitions[0].when.above"},
    {"{angle: {a: bottle, b: world}, above_deg: 60}", "{gripper: {grasped: botle}}", "botle",
     "unknown object 'botle'; did you mean 'bottle'? (objects: [bottle, mug, table])",
     "states.tilt.transitions[0].when.gripper.grasped"},
    {"        when: {distance: {a: bottle_tip, b: mug_rim}, below: 0.12}\n",
     "        when: {distance: {a: bottle_tip, b: mug_rim}, below: 0.12}\n"
     "        expected_motion: [0, 0, -1]\n",
     "expected_motion",
     "expected_motion is for force conditions (the way to move to feel the force)",
     kTransition0 + "expected_motion"},
    // names
    {"  retreat: {}\n", "  retreat: {}\n  tilt: {}\n", "tilt: {}",
     "duplicate state 'tilt' (first defined on line 23)", "states.tilt"},
    {"  mug_rim: {parent: mug", "  bottle_tip: {parent: mug}\n  mug_rim: {parent: mug",
     "bottle_tip: {parent: mug}", "duplicate frame 'bottle_tip' (first defined on line 6)",
     "frames.bottle_tip"},
    {"  mug_rim: {parent: mug", "  table: {parent: world}\n  mug_rim: {parent: mug", "table: {",
     "'table' is a scene object (objects:); give this frame another name", "frames.table"},
    {"  mug_rim: {parent: mug", "  tcp: {parent: world}\n  mug_rim: {parent: mug", "tcp: {",
     "'tcp' is a builtin frame; give this frame another name", "frames.tcp"},
    {"objects: [bottle, mug, table]", "objects: [bottle, mug, table, mug]", "mug]",
     "object 'mug' is listed twice", "objects[3]"},
    {"parent: bottle, xyz", "parent: botle, xyz", "botle",
     std::string("unknown frame 'botle'; did you mean 'bottle'?") + kFrameList,
     "frames.bottle_tip.parent"},
    {"  bottle_tip: {parent: bottle, xyz: [0, 0, 0.24]}\n  mug_rim: {parent: mug,",
     "  bottle_tip: {parent: mug_rim, xyz: [0, 0, 0.24]}\n  mug_rim: {parent: bottle_tip,",
     "mug_rim,", "frames form a cycle: bottle_tip -> mug_rim -> bottle_tip",
     "frames.bottle_tip.parent"},
    {"  retreat: {}\n", "  retreat: {}\nrobots:\n  jaco: {frames: {mug: {xyz: [0, 0, 0]}}}\n",
     "mug: {xyz", "robot overrides move frames defined under frames:; 'mug' is a scene object",
     "robots.jaco.frames.mug"},
    {"  retreat: {}\n",
     "  retreat: {}\nrobots:\n  jaco: {frames: {bottle_tpi: {xyz: [0, 0, 0]}}}\n", "bottle_tpi",
     "unknown frame 'bottle_tpi'; did you mean 'bottle_tip'? (robot overrides move frames "
     "defined under frames: [bottle_tip, mug_rim])",
     "robots.jaco.frames.bottle_tpi"},
    {"  retreat: {}\n", "  retreat: {}\nrobots:\n  jaco: {gain_scale: -2}\n", "-2}",
     "gain_scale must be > 0, got -2", "robots.jaco.gain_scale"},
};

TEST(SctYaml, EachMistakeIsOneExactErrorWithLineColumnAndKey) {
  for (const Mistake& c : kMistakes) {
    const std::string yaml = replace(kBase, c.from, c.to);
    std::vector<Diagnostic> all;
    Expected<Template> t = load_template_string(yaml, "bad.yaml", &all);
    ASSERT_FALSE(t.ok()) << yaml;
    EXPECT_EQ(all.size(), 1u) << c.to << "\n" << dump(all);
    const auto [line, column] = where(yaml, c.at);
    EXPECT_EQ(t.error().file, "bad.yaml");
    EXPECT_EQ(t.error().message, c.message) << c.to;
    EXPECT_EQ(t.error().line, line) << c.to << ": " << t.error().str();
    EXPECT_EQ(t.error().column, column) << c.to << ": " << t.error().str();
    EXPECT_EQ(t.error().element, c.key) << c.to;
  }
}

TEST(SctYaml, TheBaseOfTheMistakesIsValid) { load_ok(kBase); }

TEST(SctYaml, TheAutomatonsParametersLoadAndRoundTrip) {
  const Template t =
      load_ok(replace(kBase, "initial: translate",
                      "automaton: {samples: 200, gamma: 0.3, elite: 0.1}\ninitial: translate"));
  EXPECT_EQ(t.automaton.n_samples, 200);
  EXPECT_EQ(t.automaton.gamma, 0.3);
  EXPECT_EQ(t.automaton.p_elite, 0.1);
  EXPECT_EQ(load_ok(template_to_yaml(t)), t);
  const Template partial =
      load_ok(replace(kBase, "initial: translate", "automaton: {gamma: 0.3}\ninitial: translate"));
  EXPECT_FALSE(partial.automaton.n_samples.has_value());  // SciaOptions' default then
  EXPECT_EQ(load_ok(template_to_yaml(partial)), partial);
  EXPECT_FALSE(load_ok(kBase).automaton.gamma.has_value());
}

TEST(SctYaml, SyntaxErrorNamesItsLine) {
  std::vector<Diagnostic> all;
  const std::string yaml = replace(kBase, "objects: [bottle, mug, table]", "objects: [bottle, mug");
  Expected<Template> t = load_template_string(yaml, "syntax.yaml", &all);
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(t.error().message, StartsWith("YAML syntax error: "));
  EXPECT_GT(t.error().line, 1);
  EXPECT_EQ(all.size(), 1u);
}

TEST(SctYaml, AllMistakesOfAFileAreReportedInLineOrder) {
  std::string yaml = replace(kBase, "above_deg: 60", "below: 1.0");      // line 28
  yaml = replace(yaml, "gain_deg: 20", "gain: 20");                      // line 14
  yaml = replace(yaml, "controlled: bottle_tip", "controlled: bottel");  // line 11
  std::vector<Diagnostic> all;
  Expected<Template> t = load_template_string(yaml, "three.yaml", &all);
  ASSERT_FALSE(t.ok());
  ASSERT_EQ(all.size(), 3u) << dump(all);
  EXPECT_EQ(all[0].line, 11);
  EXPECT_EQ(all[1].line, 14);
  EXPECT_EQ(all[2].line, 28);
  EXPECT_EQ(all[1].message, "rotation gains are in degrees per second: write gain_deg");
  EXPECT_EQ(all[2].message, "angle thresholds are in degrees: write below_deg");
  EXPECT_EQ(t.error().line, 11);
  EXPECT_EQ(t.error().message, std::string("unknown frame 'bottel'; did you mean 'bottle'?") +
                                   kFrameList + " (and 2 more errors)");
  for (const Diagnostic& d : all) EXPECT_EQ(d.file, "three.yaml");
}

TEST(SctYaml, MissingFileIsOneError) {
  std::vector<Diagnostic> all;
  Expected<Template> t = load_template_file("/nonexistent/pour.yaml", &all);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().file, "/nonexistent/pour.yaml");
  EXPECT_EQ(t.error().message, "cannot open file");
  EXPECT_EQ(all.size(), 1u);
}

TEST(SctYaml, ResolveTakesAFileThenAShippedName) {
  const std::string dir = test::make_temp_dir("sct-yaml");
  test::write_file(dir + "/mine.yaml", kBase);
  Expected<Template> t = resolve_template(dir + "/mine.yaml");
  ASSERT_TRUE(t.ok()) << t.error().str();
  EXPECT_EQ(t->source, dir + "/mine.yaml");
  Expected<Template> none = resolve_template("no-such-template");
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.error().message,
              StartsWith("no such template file, and no shipped template of that name (shipped: "));
}

TEST(SctYaml, TheDocumentedExampleIsValid) {
  // docs/sct-yaml.md opens with a complete template; it must stay one.
  std::ifstream in(test::assets_dir() + "/../docs/sct-yaml.md");
  ASSERT_TRUE(in) << "docs/sct-yaml.md";
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string doc = buffer.str();
  const std::size_t begin = doc.find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = doc.find("```", begin + 8);
  const Template t = load_ok(doc.substr(begin + 8, end - begin - 8));
  EXPECT_EQ(t.name, "pour");
  EXPECT_EQ(t.states.size(), 3u);
}

TEST(SctYaml, TemplatesDirSitsBesideAssets) {
  namespace fs = std::filesystem;
  EXPECT_EQ(fs::path(templates_dir()),
            (fs::path(test::assets_dir()) / ".." / "templates").lexically_normal());
}

TEST(SctYaml, EveryShippedTemplateLoadsAndRoundTrips) {
  namespace fs = std::filesystem;
  bool any_yaml = false;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(templates_dir(), ec)) {
    any_yaml = any_yaml || e.path().extension() == ".yaml";
  }
  const std::vector<std::string> names = shipped_template_names();
  if (any_yaml) {
    EXPECT_FALSE(names.empty());
  }
  for (const std::string& name : names) {
    std::vector<Diagnostic> all;
    Expected<Template> t = load_template_file(templates_dir() + "/" + name + ".yaml", &all);
    ASSERT_TRUE(t.ok()) << name << ":\n" << dump(all);
    EXPECT_TRUE(resolve_template(name).ok()) << name;
    const std::string yaml = template_to_yaml(*t);
    Expected<Template> again = load_template_string(yaml, name + " again", &all);
    ASSERT_TRUE(again.ok()) << name << ":\n" << dump(all) << yaml;
    EXPECT_TRUE(*again == *t) << name << "\n" << yaml;
  }
}

}  // namespace
}  // namespace scs::sct
