// The manifold cues of the running SCT state (core/sct/manifold_cues.h): what the
// viewport draws for each active constraint of the shipped templates, placed by the
// engine in the world of the table scene.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/sct/manifold_cues.h"
#include "core/sct/sct_yaml.h"
#include "core/sct/template_command_source.h"
#include "core/sim/scene.h"

namespace scs::sct {
namespace {

using Kind = OverlayShape::Kind;

constexpr double kDeg = std::numbers::pi / 180.0;

const Scene& table() {
  static const Scene scene = load_scene_by_name("table").value();
  return scene;
}

// The table scene as the engine sees it, with the TCP at X_WT.
struct World {
  std::vector<std::string> names;
  WorldState state;

  World() {
    for (const SceneObject& o : table().objects) {
      names.push_back(o.name);
      state.X_WO.push_back(o.X_WO);
    }
  }
  Eigen::Isometry3d& X_WO(const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::runtime_error("the table scene has no " + name);
    return state.X_WO[static_cast<std::size_t>(it - names.begin())];
  }
};

Template shipped(const std::string& name) {
  Expected<Template> t = resolve_template(name);
  if (!t.ok()) throw std::runtime_error(t.error().str());
  return std::move(t.value());
}

// The cues of state `state` with the engine in `world` (as in test_sct_templates: reset,
// into the state, a zero-command tick that reads the grasp).
std::vector<OverlayShape> cues_of(const Template& t, const std::string& state, const World& world,
                                  Eigen::Isometry3d* H = nullptr) {
  auto created = SctEngine::create(t, world.names);
  if (!created.ok()) throw std::runtime_error(created.error().str());
  SctEngine& engine = *created.value();
  const int s = t.state_index(state);
  if (s < 0) throw std::runtime_error("no state " + state);
  engine.reset(world.state);
  engine.jump_to(s);
  (void)engine.step(Eigen::Vector3d::Zero(), world.state);
  if (H != nullptr) *H = engine.pose();
  return manifold_cues(engine, s, engine.pose());
}

Eigen::Isometry3d pose(const Eigen::Vector3d& p,
                       const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

// Constraint k of `state`, as the YAML gave it (the expected values: shipped templates
// get tuned, the cues must follow them).
template <typename T>
const T& constraint(const Template& t, const std::string& state, std::size_t k) {
  const int s = t.state_index(state);
  if (s < 0) throw std::runtime_error("no state " + state);
  return std::get<T>(t.states[static_cast<std::size_t>(s)].constraints.at(k).shape);
}

// Position of a template frame (parent: a scene object) in W.
Eigen::Vector3d p_W(const Template& t, World& world, const std::string& frame) {
  const FrameDef* f = t.frame(frame);
  if (f == nullptr) throw std::runtime_error("no frame " + frame);
  return world.X_WO(f->parent) * f->X_PF.translation();
}

double half_angle(const OverlayShape& cone) { return std::atan2(cone.size.x(), cone.size.z()); }
Eigen::Vector3d axis_z(const OverlayShape& s) { return s.X_WS.linear().col(2); }

MATCHER_P2(Near, expected, tolerance, "") {
  *result_listener << "is " << arg.transpose() << ", expected " << expected.transpose();
  return (arg - expected).norm() <= tolerance;
}

TEST(ManifoldCues, PourTiltShowsTheSpillLimitAsAConeAtTheTipOfTheGraspedBottle) {
  World world;
  // The bottle in the hand, tilted 30 degrees: its tip is not straight above its base.
  world.X_WO("bottle") = pose(
      {0.45, -0.05, 0.30}, Eigen::Matrix3d(Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitY())));
  world.state.X_WT = world.X_WO("bottle") * pose({0, 0, 0.18});
  world.state.grasped_object = "bottle";
  const Template pour = shipped("pour");
  const Eigen::Vector3d p_W_tip = p_W(pour, world, "tip");

  for (const char* state : {"tilt", "rotate_tip"}) {
    SCOPED_TRACE(state);
    // {max_tilt: {axis: [0, 0, 1], reference: [0, 0, 1], max_deg: 110 (tilt), 120}}
    const MaxTilt& spill = constraint<MaxTilt>(pour, state, 0);
    ASSERT_GT(spill.max_angle_rad, 90 * kDeg) << "the case this test is about";
    const std::vector<OverlayShape> cues = cues_of(pour, state, world);
    ASSERT_EQ(cues.size(), 2u) << "spill limit and over the mug";
    const OverlayShape& cone = cues[0];
    EXPECT_EQ(cone.kind, Kind::kCone);
    EXPECT_THAT(Eigen::Vector3d(cone.X_WS.translation()), Near(p_W_tip, 1e-9)) << "apex at the tip";
    EXPECT_THAT(axis_z(cone), Near(Eigen::Vector3d(spill.reference.normalized()), 1e-12))
        << "about the reference";
    EXPECT_NEAR(half_angle(cone), spill.max_angle_rad, 1e-12);
    EXPECT_LT(cone.size.z(), 0.0) << "past 90 degrees the cone opens downwards";
    EXPECT_NEAR(std::hypot(cone.size.x(), cone.size.z()), 0.12, 1e-12) << "a modest slant length";
    EXPECT_LT(cone.rgba.w(), 1.0f) << "translucent";

    // {cylinder: {frame: mug, radius: 0.06, z_min: 0.28, z_max: 0.45}}
    const Cylinder& over = constraint<Cylinder>(pour, state, 1);
    ASSERT_EQ(over.frame, "mug");
    const OverlayShape& cylinder = cues[1];
    EXPECT_EQ(cylinder.kind, Kind::kCylinder);
    const Eigen::Isometry3d& X_WM = world.X_WO("mug");
    const double z_mid = 0.5 * (over.z_min_m + over.z_max_m);
    EXPECT_THAT(Eigen::Vector3d(cylinder.X_WS.translation()),
                Near(Eigen::Vector3d(X_WM * Eigen::Vector3d(0, 0, z_mid)), 1e-12));
    EXPECT_THAT(axis_z(cylinder), Near(Eigen::Vector3d(X_WM.linear().col(2)), 1e-12));
    EXPECT_THAT(
        cylinder.size,
        Near(Eigen::Vector3d(over.radius_m, over.radius_m, over.z_max_m - over.z_min_m), 1e-12));
  }
}

TEST(ManifoldCues, PourRetreatShowsANarrowUprightConeAndThePlaneAboveTheMug) {
  World world;
  world.state.X_WT = pose({0.40, 0.05, 0.45});
  world.state.grasped_object = "bottle";
  world.X_WO("bottle") = world.state.X_WT * pose({0, 0, -0.18});
  const Template pour = shipped("pour");
  const std::vector<OverlayShape> cues = cues_of(pour, "retreat", world);
  ASSERT_EQ(cues.size(), 2u);
  EXPECT_EQ(cues[0].kind, Kind::kCone);
  // {max_tilt: {axis: [0, 0, 1], reference: [0, 0, 1], max_deg: 20}}
  const double max_tilt = constraint<MaxTilt>(pour, "retreat", 0).max_angle_rad;
  ASSERT_LT(max_tilt, 90 * kDeg) << "the case this test is about";
  EXPECT_NEAR(half_angle(cues[0]), max_tilt, 1e-12);
  EXPECT_GT(cues[0].size.z(), 0.0) << "under 90 degrees it opens upwards";
  // {plane: {frame: table, normal: [0, 0, 1], offset: 0.34}}: under the bottle's tip.
  const OverlayShape& patch = cues[1];
  EXPECT_EQ(patch.kind, Kind::kPatch);
  EXPECT_THAT(axis_z(patch), Near(Eigen::Vector3d::UnitZ(), 1e-12));
  const Plane& above = constraint<Plane>(pour, "retreat", 1);
  ASSERT_EQ(above.frame, "table");
  ASSERT_TRUE(above.normal.isApprox(Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d p_W_tip = p_W(pour, world, "tip");
  const double z_plane = world.X_WO("table").translation().z() + above.offset_m;
  EXPECT_THAT(Eigen::Vector3d(patch.X_WS.translation()),
              Near(Eigen::Vector3d(p_W_tip.x(), p_W_tip.y(), z_plane), 1e-12));
  EXPECT_NEAR(patch.size.x(), 0.3, 1e-12);
  EXPECT_NEAR(patch.size.y(), 0.3, 1e-12);
}

TEST(ManifoldCues, WithoutTheBottleInHandTheTiltLimitActsOnTheTcp) {
  // The engine constrains the TCP while the controlled frame does not ride with the hand.
  World world;
  world.state.X_WT = pose({0.40, 0.05, 0.45});
  const std::vector<OverlayShape> cues = cues_of(shipped("pour"), "tilt", world);
  ASSERT_FALSE(cues.empty());
  EXPECT_THAT(Eigen::Vector3d(cues[0].X_WS.translation()),
              Near(Eigen::Vector3d(0.40, 0.05, 0.45), 1e-12));
}

TEST(ManifoldCues, PickAndPlaceApproachPointsTheToolDownWithinFiveDegrees) {
  World world;
  world.state.X_WT = pose({0.45, 0.1, 0.35});
  const Template pick = shipped("pick-and-place");
  const std::vector<OverlayShape> cues = cues_of(pick, "approach", world);
  ASSERT_EQ(cues.size(), 2u);
  // {max_tilt: {axis: [0, 0, 1], reference: [0, 0, -1], max_deg: 5}}
  const MaxTilt& down = constraint<MaxTilt>(pick, "approach", 0);
  EXPECT_EQ(cues[0].kind, Kind::kCone);
  EXPECT_THAT(Eigen::Vector3d(cues[0].X_WS.translation()),
              Near(Eigen::Vector3d(0.45, 0.1, 0.35), 1e-12));
  EXPECT_THAT(axis_z(cues[0]), Near(Eigen::Vector3d(down.reference.normalized()), 1e-12));
  EXPECT_LT(axis_z(cues[0]).z(), -0.9) << "pointing down";
  EXPECT_NEAR(half_angle(cues[0]), down.max_angle_rad, 1e-12);
  EXPECT_EQ(cues[1].kind, Kind::kPatch);
}

TEST(ManifoldCues, GraspApproachShowsTheConeAboveTheNeckAndThePlaneAboveTheTable) {
  World world;
  world.state.X_WT = pose({0.40, 0.12, 0.42});
  Eigen::Isometry3d H;
  const Template grasp = shipped("grasp");
  const std::vector<OverlayShape> cues = cues_of(grasp, "approach", world, &H);
  ASSERT_EQ(cues.size(), 2u);
  // {cone: {frame: neck, axis: [0, 0, 1], half_angle_deg: 60}}, neck = bottle + [0, 0, 0.2]
  const Cone& from_above = constraint<Cone>(grasp, "approach", 0);
  ASSERT_EQ(from_above.frame, "neck");
  const OverlayShape& cone = cues[0];
  EXPECT_EQ(cone.kind, Kind::kCone);
  EXPECT_THAT(Eigen::Vector3d(cone.X_WS.translation()), Near(p_W(grasp, world, "neck"), 1e-12));
  EXPECT_THAT(axis_z(cone), Near(Eigen::Vector3d(from_above.axis.normalized()), 1e-12));
  EXPECT_NEAR(half_angle(cone), from_above.half_angle_rad, 1e-12);
  // {plane: {frame: table, normal: [0, 0, 1], offset: 0.12}}: under the TCP (H_t).
  const Plane& above = constraint<Plane>(grasp, "approach", 1);
  ASSERT_EQ(above.frame, "table");
  ASSERT_TRUE(above.normal.isApprox(Eigen::Vector3d::UnitZ()));
  const OverlayShape& patch = cues[1];
  EXPECT_EQ(patch.kind, Kind::kPatch);
  EXPECT_THAT(axis_z(patch), Near(Eigen::Vector3d::UnitZ(), 1e-12));
  const Eigen::Vector3d c_W = patch.X_WS.translation();
  EXPECT_NEAR(c_W.z(), world.X_WO("table").translation().z() + above.offset_m, 1e-12);
  EXPECT_NEAR(c_W.x(), H.translation().x(), 1e-12);
  EXPECT_NEAR(c_W.y(), H.translation().y(), 1e-12);
}

TEST(ManifoldCues, DrawerApproachShowsThePlaneInFrontOfTheHandleAndNothingForTheLock) {
  World world;
  // The cabinet and drawer turned, so the plane's normal must follow the handle frame.
  const Eigen::Matrix3d R(Eigen::AngleAxisd(40 * kDeg, Eigen::Vector3d::UnitZ()));
  world.X_WO("drawer").linear() = R;
  world.state.X_WT = pose({0.30, -0.30, 0.30});
  const Template drawer = shipped("drawer-open");
  const std::vector<OverlayShape> cues = cues_of(drawer, "approach", world);
  // orientation_lock "facing the handle" has no cue; the plane in front of it has one.
  ASSERT_EQ(cues.size(), 1u);
  ASSERT_TRUE(std::holds_alternative<OrientationLock>(
      drawer.states[static_cast<std::size_t>(drawer.state_index("approach"))]
          .constraints[0]
          .shape));
  const Plane& in_front = constraint<Plane>(drawer, "approach", 1);
  ASSERT_EQ(in_front.frame, "handle");
  EXPECT_EQ(cues[0].kind, Kind::kPatch);
  const Eigen::Vector3d n_W = R * in_front.normal.normalized();
  EXPECT_THAT(axis_z(cues[0]), Near(n_W, 1e-12));
  // On the boundary n . (p - p_handle) = offset.
  EXPECT_NEAR(n_W.dot(cues[0].X_WS.translation() - p_W(drawer, world, "handle")), in_front.offset_m,
              1e-12);
  // Its edges stay level on a vertical plane.
  EXPECT_NEAR(cues[0].X_WS.linear().col(0).z(), 0.0, 1e-12);
}

TEST(ManifoldCues, AStateWithoutConstraintsShowsNothing) {
  World world;
  world.state.X_WT = pose({0.40, 0.12, 0.42});
  EXPECT_TRUE(cues_of(shipped("grasp"), "close", world).empty());
  EXPECT_TRUE(cues_of(shipped("pour"), "done", world).empty());
  // Orientation locks alone: nothing either.
  EXPECT_TRUE(cues_of(shipped("grasp"), "lift", world).empty());
}

TEST(ManifoldCues, BoxAndDistanceBoundsAreDrawnInTheirFrames) {
  Expected<Template> t = load_template_string(R"(
name: bounds
objects: [mug, bottle]
initial: inside
goal: inside
states:
  inside:
    mapping:
      axes:
        - {input: x1, translate: [1, 0, 0], frame: world, gain: 0.1}
    constraints:
      - {box: {frame: mug, min: [-0.2, -0.1, 0.05], max: [0.3, 0.25, 0.4]}, name: workspace}
      - {distance: {frame: bottle, min: 0.05, max: 0.3}, name: near the bottle}
      - {distance: {frame: bottle, min: 0.1}, name: not too close}
)",
                                              "bounds.yaml");
  ASSERT_TRUE(t.ok()) << t.error().str();
  World world;
  world.state.X_WT = pose({0.45, -0.1, 0.3});
  const std::vector<OverlayShape> cues = cues_of(*t, "inside", world);
  ASSERT_EQ(cues.size(), 4u) << "a box, two shells, one shell (no max: no outer one)";
  const Eigen::Isometry3d& X_WM = world.X_WO("mug");  // turned -90 degrees about z
  EXPECT_EQ(cues[0].kind, Kind::kBox);
  EXPECT_THAT(cues[0].size, Near(Eigen::Vector3d(0.5, 0.35, 0.35), 1e-12)) << "max - min";
  EXPECT_THAT(Eigen::Vector3d(cues[0].X_WS.translation()),
              Near(Eigen::Vector3d(X_WM * Eigen::Vector3d(0.05, 0.075, 0.225)), 1e-12));
  EXPECT_TRUE(cues[0].X_WS.linear().isApprox(X_WM.linear(), 1e-12)) << "axis-aligned in the mug";
  const Eigen::Vector3d p_W_bottle = world.X_WO("bottle").translation();
  for (const auto& [i, r] : {std::pair{1, 0.3}, {2, 0.05}, {3, 0.1}}) {
    SCOPED_TRACE(i);
    const OverlayShape& shell = cues[static_cast<std::size_t>(i)];
    EXPECT_EQ(shell.kind, Kind::kSphere);
    EXPECT_THAT(Eigen::Vector3d(shell.X_WS.translation()), Near(p_W_bottle, 1e-12));
    EXPECT_THAT(shell.size, Near(Eigen::Vector3d::Constant(r), 1e-12));
  }
}

TEST(ManifoldCues, AnUnknownStateShowsNothing) {
  World world;
  auto engine = SctEngine::create(shipped("grasp"), world.names);
  ASSERT_TRUE(engine.ok()) << engine.error().str();
  engine.value()->reset(world.state);
  EXPECT_TRUE(manifold_cues(*engine.value(), -1, Eigen::Isometry3d::Identity()).empty());
  EXPECT_TRUE(manifold_cues(*engine.value(), 99, Eigen::Isometry3d::Identity()).empty());
}

TEST(ManifoldCues, TheTaskStatusCarriesTheCurrentStatesCuesEveryTick) {
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  ASSERT_NE(spec, nullptr);
  Expected<std::unique_ptr<ControlLoop>> loop = ControlLoop::create(*spec, table());
  ASSERT_TRUE(loop.ok()) << loop.error().str();
  TemplateCommandSource source(shipped("grasp"), nullptr);
  EXPECT_TRUE(source.status().cues.empty()) << "not running yet";
  Command command;
  for (std::int64_t tick = 0; tick < 5; ++tick) {
    command = source.next_command(tick, loop.value()->sim().time_s(), *loop.value());
    (void)loop.value()->tick(command);
  }
  const TaskStatus status = source.status();
  ASSERT_EQ(status.current, 0) << "approach";
  ASSERT_EQ(status.cues.size(), 2u);
  EXPECT_EQ(status.cues[0].kind, Kind::kCone);
  EXPECT_EQ(status.cues[1].kind, Kind::kPatch);
  // The plane's patch lies under this tick's target H_t.
  EXPECT_NEAR(status.cues[1].X_WS.translation().x(), command.X_WT->translation().x(), 1e-12);
  EXPECT_NEAR(status.cues[1].X_WS.translation().y(), command.X_WT->translation().y(), 1e-12);
}

TEST(ManifoldCues, ATemplateThatCannotRunHasNoCues) {
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  ASSERT_NE(spec, nullptr);
  Expected<std::unique_ptr<ControlLoop>> loop = ControlLoop::create(*spec, table());
  ASSERT_TRUE(loop.ok()) << loop.error().str();
  Template t = shipped("grasp");
  t.objects.push_back("teapot");  // not in the table scene
  TemplateCommandSource source(std::move(t), nullptr);
  (void)source.next_command(0, 0.0, *loop.value());
  EXPECT_THAT(source.status().error, ::testing::HasSubstr("teapot"));
  EXPECT_TRUE(source.status().cues.empty());
}

}  // namespace
}  // namespace scs::sct
