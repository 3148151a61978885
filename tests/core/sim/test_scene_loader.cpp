// Scene files: the shipped table scene, and the messages for broken scene files.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "core/sim/scene.h"
#include "support/test_paths.h"

namespace scs {
namespace {

std::string load_error(const std::string& yaml) {
  const Expected<Scene> scene = load_scene_string(yaml, "bad.yaml");
  if (scene.ok()) return "(loaded without error)";
  return scene.error().str();
}

// A valid object to build broken files around (lines 3-7 of each test file).
const char* kHeader = "name: t\nobjects:\n";

TEST(TableScene, HasTheListedObjects) {
  const Expected<Scene> scene = load_scene_by_name("table");
  ASSERT_TRUE(scene.ok()) << scene.error().str();
  EXPECT_EQ(scene->name, "table");
  for (const char* name :
       {"floor", "table", "mug", "bottle", "cabinet", "drawer", "shelf", "shelf_can", "shelf_box",
        "basket", "red_cube", "green_cube", "blue_cube", "yellow_cube"}) {
    EXPECT_NE(scene->find(name), nullptr) << name;
  }
  // Four ~5 cm cuboids whose colour is what their name says.
  const std::map<std::string, int> dominant = {
      {"red_cube", 0}, {"green_cube", 1}, {"blue_cube", 2}};
  for (const char* name : {"red_cube", "green_cube", "blue_cube", "yellow_cube"}) {
    const SceneObject* cube = scene->find(name);
    ASSERT_NE(cube, nullptr);
    ASSERT_EQ(cube->parts.size(), 1u);
    EXPECT_EQ(cube->parts[0].type, Geometry::Type::kBox);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(cube->parts[0].box_size_m[k], 0.05, 0.01) << name;
    EXPECT_TRUE(cube->graspable) << name;
    EXPECT_GT(cube->mass_kg, 0.0) << name;
    const Eigen::Vector4d c = cube->parts[0].material.rgba;
    if (const auto it = dominant.find(name); it != dominant.end()) {
      for (int k = 0; k < 3; ++k) {
        if (k != it->second) {
          EXPECT_GT(c[it->second], c[k] + 0.3) << name;
        }
      }
    } else {  // yellow: red and green high, blue low
      EXPECT_GT(std::min(c[0], c[1]), c[2] + 0.5);
    }
  }
  // The drawer slides on a prismatic joint out of a static cabinet.
  const SceneObject* drawer = scene->find("drawer");
  ASSERT_NE(drawer, nullptr);
  ASSERT_TRUE(drawer->joint.has_value());
  EXPECT_EQ(drawer->joint->parent, "cabinet");
  EXPECT_TRUE(scene->find("cabinet")->is_static());
  EXPECT_FALSE(drawer->is_static());
  EXPECT_NEAR(drawer->joint->lower_m, 0.0, 1e-12);
  EXPECT_GE(drawer->joint->upper_m, 0.15);
  EXPECT_TRUE(scene->find("shelf")->is_static());
  EXPECT_TRUE(scene->find("shelf_can")->graspable);
  EXPECT_TRUE(scene->find("shelf_box")->graspable);
  // Frames of interest later features refer to.
  EXPECT_EQ(scene->find("mug")->frames.count("rim"), 1u);
  EXPECT_EQ(scene->find("bottle")->frames.count("tip"), 1u);
  EXPECT_EQ(drawer->frames.count("handle"), 1u);
  EXPECT_TRUE(scene->X_WB.has_value());
}

TEST(TableScene, GraspablesLieOnTheTableWithinReachOfTheShoulder) {
  const Expected<Scene> scene = load_scene_by_name("table");
  ASSERT_TRUE(scene.ok()) << scene.error().str();
  const Eigen::Vector3d p_W_shoulder(0.0, 0.0, 0.33);  // Panda joint 2, about Jaco's too
  int graspables = 0;
  for (const SceneObject& o : scene->objects) {
    if (!o.graspable) continue;
    ++graspables;
    if (o.joint) continue;  // the drawer is grasped by its handle, checked below
    const Eigen::Vector3d p = o.X_WO.translation();
    EXPECT_GT(p.x(), 0.2) << o.name << " is in front of the robot";
    EXPECT_GE(p.z(), 0.0) << o.name << " is on or above the table top";
    EXPECT_LT((p - p_W_shoulder).norm(), 0.8) << o.name;
  }
  EXPECT_GE(graspables, 8);
  const SceneObject* drawer = scene->find("drawer");
  const Eigen::Vector3d p_handle = (drawer->X_WO * drawer->frames.at("handle")).translation();
  EXPECT_LT((p_handle - p_W_shoulder).norm(), 0.8);
}

TEST(TableScene, IsListedAmongTheAvailableScenes) {
  const std::vector<std::string> names = available_scene_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "table"), names.end());
}

TEST(SceneLoader, ReadsPosesPartsFramesAndDefaults) {
  const Expected<Scene> scene = load_scene_string(R"(name: mini
robot:
  base: {xyz: [0.1, 0, 0.5], rpy: [0, 0, 1.5707963267948966]}
gravity: [0, 0, -1.62]
objects:
  - name: plate
    shape: cylinder
    radius: 0.1
    length: 0.02
    mass: 0.4
    pose: {xyz: [1, 2, 3], rpy: [0, 0, 1.5707963267948966]}
    frames:
      centre: {xyz: [0, 0, 0.01]}
  - name: stand
    mass: 0
    pose: {xyz: [0, 0, 0]}
    rgba: [1, 0, 0, 1]
    parts:
      - {shape: box, size: [0.1, 0.2, 0.3], pose: {xyz: [0, 0, 0.15]}}
      - {shape: sphere, radius: 0.05, rgba: [0, 0, 1, 1]}
)",
                                                  "mini.yaml");
  ASSERT_TRUE(scene.ok()) << scene.error().str();
  ASSERT_EQ(scene->objects.size(), 2u);
  EXPECT_NEAR(scene->gravity_W.z(), -1.62, 1e-12);
  ASSERT_TRUE(scene->X_WB.has_value());
  EXPECT_TRUE(scene->X_WB->translation().isApprox(Eigen::Vector3d(0.1, 0, 0.5)));
  const SceneObject& plate = scene->objects[0];
  EXPECT_EQ(plate.parts[0].type, Geometry::Type::kCylinder);
  EXPECT_DOUBLE_EQ(plate.parts[0].radius_m, 0.1);
  EXPECT_DOUBLE_EQ(plate.friction, 0.8);  // default
  EXPECT_FALSE(plate.graspable);          // default
  // yaw 90 deg: the object's x axis points along world y.
  EXPECT_TRUE(
      (plate.X_WO.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-9));
  const auto X_WF = frame_in_world(plate, plate.X_WO, "centre");
  ASSERT_TRUE(X_WF.has_value());
  EXPECT_TRUE(X_WF->translation().isApprox(Eigen::Vector3d(1, 2, 3.01), 1e-12));
  EXPECT_FALSE(frame_in_world(plate, plate.X_WO, "rim").has_value());
  const SceneObject& stand = scene->objects[1];
  EXPECT_TRUE(stand.is_static());
  ASSERT_EQ(stand.parts.size(), 2u);
  EXPECT_NEAR(stand.parts[0].X_LG.translation().z(), 0.15, 1e-12);
  EXPECT_EQ(stand.parts[0].material.rgba, Eigen::Vector4d(1, 0, 0, 1));  // the object's colour
  EXPECT_EQ(stand.parts[1].material.rgba, Eigen::Vector4d(0, 0, 1, 1));  // its own
}

TEST(SceneLoader, UnknownShapeNamesLineColumnAndKey) {
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: box1
    shape: cone
    mass: 1
    pose: {xyz: [0, 0, 0]}
)"),
            "bad.yaml:4:12: unknown shape 'cone' (expected box, cylinder, sphere or mesh) "
            "(objects[0].shape)");
}

TEST(SceneLoader, NegativeMass) {
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: ok
    shape: sphere
    radius: 0.1
    mass: 1
    pose: {xyz: [0, 0, 0]}
  - name: heavy
    shape: sphere
    radius: 0.1
    mass: -2
    pose: {xyz: [0, 0, 0]}
)"),
            "bad.yaml:11:11: mass must be >= 0 (0 = static), got -2 (objects[1].mass)");
}

TEST(SceneLoader, MissingKeyPointsAtTheObject) {
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: box1
    shape: box
    size: [0.1, 0.1, 0.1]
    pose: {xyz: [0, 0, 0]}
)"),
            "bad.yaml:3:5: missing required key 'mass' (objects[0].mass)");
  EXPECT_EQ(load_error("name: t\n"), "bad.yaml:1:1: missing required key 'objects' (objects)");
}

TEST(SceneLoader, WrongType) {
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: box1
    shape: box
    size: [0.1, 0.1, 0.1]
    mass: 1
    pose: 5
)"),
            "bad.yaml:7:11: expected a map, got a scalar (objects[0].pose)");
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: box1
    shape: box
    size: [0.1, 0.1]
    mass: 1
    pose: {xyz: [0, 0, 0]}
)"),
            "bad.yaml:5:11: expected a list of 3 numbers, got 2 entries (objects[0].size)");
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: box1
    shape: box
    size: [0.1, 0.1, 0.1]
    mass: "2"
    pose: {xyz: [0, 0, 0]}
)"),
            "bad.yaml:6:11: expected a number, got the string \"2\" (objects[0].mass)");
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: box1
    shape: box
    size: [0.1, 0.1, 0.1]
    mass: 1
    graspable: maybe
    pose: {xyz: [0, 0, 0]}
)"),
            "bad.yaml:7:16: expected true or false, got 'maybe' (objects[0].graspable)");
}

TEST(SceneLoader, BadNumberInANestedList) {
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: box1
    shape: box
    size: [0.1, 0.1, 0.1]
    mass: 1
    pose: {xyz: [0, 1.2.3, 0]}
)"),
            "bad.yaml:7:21: bad number '1.2.3' (objects[0].pose.xyz[1])");
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: stand
    mass: 0
    pose: {xyz: [0, 0, 0]}
    parts:
      - {shape: box, size: [0.1, 0.2, 0.3]}
      - {shape: box, size: [0.1, 0.2, -0.3]}
)"),
            "bad.yaml:8:39: box size must be > 0, got -0.3 (objects[0].parts[1].size[2])");
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: box1
    shape: box
    size: [0.1, 0.1, 0.1]
    mass: .nan
    pose: {xyz: [0, 0, 0]}
)"),
            "bad.yaml:6:11: bad number '.nan' (objects[0].mass)");
}

TEST(SceneLoader, UnknownKeysAreErrorsWithASuggestion) {
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: box1
    shape: box
    size: [0.1, 0.1, 0.1]
    mass: 1
    frictoin: 0.5
    pose: {xyz: [0, 0, 0]}
)"),
            "bad.yaml:7:5: unknown key 'frictoin'; did you mean 'friction'? "
            "(objects[0].frictoin)");
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: box1
    shape: box
    size: [0.1, 0.1, 0.1]
    mass: 1
    pose: {xyz: [0, 0, 0], colour: red}
)"),
            "bad.yaml:7:28: unknown key 'colour' (objects[0].pose.colour)");
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: ball
    shape: sphere
    radius: 0.1
    size: [0.1, 0.1, 0.1]
    mass: 1
    pose: {xyz: [0, 0, 0]}
)"),
            "bad.yaml:6:11: key 'size' does not apply to shape 'sphere' (objects[0].size)");
}

TEST(SceneLoader, JointRules) {
  const std::string drawer = R"(  - name: drawer
    shape: box
    size: [0.2, 0.2, 0.1]
    mass: 1
    pose: {xyz: [0, 0, 0]}
    joint: {type: prismatic, parent: PARENT, axis: [1, 0, 0], lower: 0, upper: 0.2}
  - name: cabinet
    shape: box
    size: [0.3, 0.3, 0.3]
    mass: MASS
    pose: {xyz: [0, 0, 0]}
)";
  auto with = [&](const std::string& parent, const std::string& mass) {
    std::string s = std::string(kHeader) + drawer;
    s.replace(s.find("PARENT"), 6, parent);
    s.replace(s.find("MASS"), 4, mass);
    return s;
  };
  EXPECT_EQ(load_scene_string(with("cabinet", "0"), "ok.yaml").ok(), true);
  EXPECT_EQ(load_error(with("cabinett", "0")),
            "bad.yaml:8:38: joint parent 'cabinett' is not an object of this scene "
            "(objects[0].joint.parent)");
  EXPECT_EQ(load_error(with("cabinet", "3")),
            "bad.yaml:8:38: joint parent 'cabinet' must be static (mass 0) "
            "(objects[0].joint.parent)");
  std::string revolute = with("cabinet", "0");
  revolute.replace(revolute.find("prismatic"), 9, "revolute");
  EXPECT_EQ(load_error(revolute),
            "bad.yaml:8:19: unknown joint type 'revolute' (only prismatic is supported) "
            "(objects[0].joint.type)");
}

TEST(SceneLoader, DuplicateNamesAndStaticGraspables) {
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: cube
    shape: sphere
    radius: 0.1
    mass: 1
    pose: {xyz: [0, 0, 0]}
  - name: cube
    shape: sphere
    radius: 0.1
    mass: 1
    pose: {xyz: [0, 0, 0]}
)"),
            "bad.yaml:8:11: duplicate object name 'cube' (first defined at line 3) "
            "(objects[1].name)");
  EXPECT_EQ(load_error(std::string(kHeader) + R"(  - name: wall
    shape: box
    size: [1, 1, 1]
    mass: 0
    graspable: true
    pose: {xyz: [0, 0, 0]}
)"),
            "bad.yaml:7:16: a static object (mass 0) cannot be graspable (objects[0].graspable)");
}

TEST(SceneLoader, YamlSyntaxErrorHasALine) {
  const Expected<Scene> scene = load_scene_string("name: t\nobjects: [\n  {name: a\n", "bad.yaml");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().file, "bad.yaml");
  EXPECT_GT(scene.error().line, 0);
  EXPECT_NE(scene.error().message.find("YAML syntax error"), std::string::npos)
      << scene.error().str();
}

TEST(SceneLoader, MissingFilesAndScenes) {
  const Expected<Scene> missing = load_scene_file("/nonexistent/scene.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().str(), "/nonexistent/scene.yaml: cannot open scene file");
  const Expected<Scene> unknown = load_scene_by_name("kitchen_of_dreams");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("no scene named 'kitchen_of_dreams'"), std::string::npos);
  EXPECT_NE(unknown.error().message.find("table"), std::string::npos) << "lists what exists";
  EXPECT_FALSE(load_scene_by_name("../robots/panda/robot").ok());
}

TEST(SceneLoader, MeshPathsResolveAgainstTheSceneFile) {
  const std::string dir = test::make_temp_dir("scs-scene");
  test::write_file(
      dir + "/meshes/tetra.obj",
      "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  test::write_file(dir + "/s.yaml", R"(name: s
objects:
  - name: tetra
    shape: mesh
    mesh: meshes/tetra.obj
    scale: [2, 2, 2]
    mass: 0.1
    pose: {xyz: [0, 0, 0]}
  - name: ghost
    shape: mesh
    mesh: meshes/none.obj
    mass: 0.1
    pose: {xyz: [0, 0, 0]}
)");
  const Expected<Scene> scene = load_scene_file(dir + "/s.yaml");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().line, 11);
  EXPECT_NE(scene.error().message.find("mesh file not found"), std::string::npos);
  EXPECT_EQ(scene.error().element, "objects[1].mesh");
  test::write_file(dir + "/s.yaml", R"(name: s
objects:
  - name: tetra
    shape: mesh
    mesh: meshes/tetra.obj
    scale: [2, 2, 2]
    mass: 0.1
    pose: {xyz: [0, 0, 0]}
)");
  const Expected<Scene> ok = load_scene_file(dir + "/s.yaml");
  ASSERT_TRUE(ok.ok()) << ok.error().str();
  EXPECT_EQ(ok->objects[0].parts[0].mesh_path, dir + "/meshes/tetra.obj");
  EXPECT_EQ(ok->objects[0].parts[0].mesh_scale, Eigen::Vector3d(2, 2, 2));
}

// Where a robot stands: a table scene puts fixed arms on the top and mobile robots on the
// floor beside the table; one robot can have its own place.
TEST(ScenePlacement, ARobotsOwnEntryBeatsTheMobileBaseEntryWhichBeatsTheBase) {
  const Expected<Scene> scene = load_scene_string(R"(name: t
robot:
  base: {xyz: [0, 0, 0]}
  mobile_base: {xyz: [-0.5, 0, -0.75]}
  robots:
    justin: {base: {xyz: [-0.42, 0.1, -0.75], rpy: [0, 0, 0.5]}}
objects: []
)",
                                                  "t.yaml");
  ASSERT_TRUE(scene.ok()) << scene.error().str();
  const auto where = [&](const char* id, bool mobile) {
    const std::optional<Eigen::Isometry3d> X_WB = scene->base_for(id, mobile);
    return X_WB ? Eigen::Vector3d(X_WB->translation()) : Eigen::Vector3d::Constant(99);
  };
  EXPECT_EQ(where("panda", false), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(where("edan", true), Eigen::Vector3d(-0.5, 0, -0.75));
  EXPECT_EQ(where("justin", true), Eigen::Vector3d(-0.42, 0.1, -0.75));
  EXPECT_NEAR(Eigen::AngleAxisd(scene->base_for("justin", true)->linear()).angle(), 0.5, 1e-12);
  // Without a `robot:` section every robot keeps its own base pose.
  const Expected<Scene> bare = load_scene_string("name: t\nobjects: []\n", "t.yaml");
  ASSERT_TRUE(bare.ok());
  EXPECT_FALSE(bare->base_for("edan", true).has_value());
}

TEST(ScenePlacement, TheShippedTableScenesPutTheMobileRobotsOnTheFloorInFrontOfTheTable) {
  for (const char* name : {"table", "shelf"}) {
    const Expected<Scene> scene = load_scene_by_name(name);
    ASSERT_TRUE(scene.ok()) << scene.error().str();
    const SceneObject* floor = scene->find("floor");
    ASSERT_NE(floor, nullptr);
    const double floor_top_z = floor->X_WO.translation().z() + 0.5 * floor->parts[0].box_size_m.z();
    for (const char* id : {"edan", "justin"}) {
      const std::optional<Eigen::Isometry3d> X_WB = scene->base_for(id, true);
      ASSERT_TRUE(X_WB.has_value()) << name << " " << id;
      EXPECT_NEAR(X_WB->translation().z(), floor_top_z, 1e-9) << name << " " << id;
      EXPECT_LT(X_WB->translation().x(), -0.3) << name << " " << id;  // the table's near edge
    }
    EXPECT_NEAR(scene->base_for("panda", false)->translation().z(), 0.0, 1e-12) << name;
  }
}

TEST(ScenePlacement, MistakesNameLineColumnAndKey) {
  EXPECT_EQ(
      load_error("name: t\nrobot:\n  robots:\n    edna: {base: {xyz: [0, 0, 0]}}\nobjects: []\n"),
      "bad.yaml:4:5: unknown robot 'edna' (known: edan, jaco, justin, panda); did you mean "
      "'edan'? (robot.robots.edna)");
  EXPECT_EQ(load_error("name: t\nrobot:\n  robots:\n    edan: {xyz: [0, 0, 0]}\nobjects: []\n"),
            "bad.yaml:4:12: unknown key 'xyz' (robot.robots.edan.xyz)");
  EXPECT_EQ(load_error("name: t\nrobot:\n  robots:\n    edan: {}\nobjects: []\n"),
            "bad.yaml:4:11: missing required key 'base' (robot.robots.edan.base)");
  EXPECT_EQ(load_error("name: t\nrobot:\n  mobile: {xyz: [0, 0, 0]}\nobjects: []\n"),
            "bad.yaml:3:3: unknown key 'mobile' (robot.mobile)");
  EXPECT_EQ(load_error("name: t\nrobot: {}\nobjects: []\n"),
            "bad.yaml:2:8: expected base, mobile_base or robots (robot)");
  EXPECT_EQ(load_error("name: t\nrobot:\n  mobile_base: [0, 0, 0]\nobjects: []\n"),
            "bad.yaml:3:16: expected a map, got a list (robot.mobile_base)");
}

}  // namespace
}  // namespace scs
