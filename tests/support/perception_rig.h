#pragma once
// Shared by the Perception* tests: the shipped Panda in a small scene built in code
// (a table top and objects at known poses), and a way to point the wrist camera.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/control/control_loop.h"
#include "core/perception/perception.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"

namespace scs::perception::test {

// The table top of the shipped table scene: its surface is W's z = 0.
inline SceneObject table_top() {
  SceneObject o;
  o.name = "table";
  Geometry g;
  g.type = Geometry::Type::kBox;
  g.box_size_m = Eigen::Vector3d(1.6, 1.6, 0.04);
  g.X_LG.translation() = Eigen::Vector3d(0.0, 0.0, -0.02);
  o.parts.push_back(g);
  o.X_WO.translation() = Eigen::Vector3d(0.40, 0.0, 0.0);
  return o;
}

// A box of `size` resting on the table (frame at its centre), yaw about W's z.
inline SceneObject box(const std::string& name, const Eigen::Vector3d& size, double x, double y,
                       double yaw = 0.0, double mass_kg = 0.1) {
  SceneObject o;
  o.name = name;
  Geometry g;
  g.type = Geometry::Type::kBox;
  g.box_size_m = size;
  o.parts.push_back(g);
  o.mass_kg = mass_kg;
  o.graspable = true;
  o.X_WO.translation() = Eigen::Vector3d(x, y, 0.5 * size.z());
  o.X_WO.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
  return o;
}

// An upright cylinder resting on the table (frame at its centre).
inline SceneObject cylinder(const std::string& name, double radius, double length, double x,
                            double y) {
  SceneObject o;
  o.name = name;
  Geometry g;
  g.type = Geometry::Type::kCylinder;
  g.radius_m = radius;
  g.length_m = length;
  o.parts.push_back(g);
  o.mass_kg = 0.1;
  o.graspable = true;
  o.X_WO.translation() = Eigen::Vector3d(x, y, 0.5 * length);
  return o;
}

// A free sphere centred at p_WO.
inline SceneObject sphere(const std::string& name, double radius, const Eigen::Vector3d& p_WO) {
  SceneObject o;
  o.name = name;
  Geometry g;
  g.type = Geometry::Type::kSphere;
  g.radius_m = radius;
  o.parts.push_back(g);
  o.mass_kg = 0.1;
  o.X_WO.translation() = p_WO;
  return o;
}

inline Scene scene_with(std::vector<SceneObject> objects) {
  Scene s;
  s.name = "perception-test";
  s.X_WB = Eigen::Isometry3d::Identity();
  s.objects.push_back(table_top());
  for (SceneObject& o : objects) s.objects.push_back(std::move(o));
  return s;
}

inline std::unique_ptr<ControlLoop> panda_in(const Scene& scene) {
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  if (spec == nullptr) throw std::runtime_error("the registry has no panda");
  Expected<std::unique_ptr<ControlLoop>> loop = ControlLoop::create(*spec, scene);
  if (!loop.ok()) throw std::runtime_error(loop.error().str());
  return std::move(loop.value());
}

// Moves the arm (teleport, gripper open) so that the wrist camera with mount X_EC on the
// TCP sits at p_W_eye and looks at p_W_target; the camera's roll follows the home pose,
// which keeps the IK near its posture.
inline void point_camera(ControlLoop* loop, const Eigen::Isometry3d& X_EC,
                         const Eigen::Vector3d& p_W_eye, const Eigen::Vector3d& p_W_target) {
  const Eigen::Isometry3d X_WT_home = loop->kinematics().link_pose(loop->home(), loop->tcp_link());
  const Eigen::Matrix3d R_WC_home = (X_WT_home * X_EC).linear();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = Eigen::Quaterniond::FromTwoVectors(R_WC_home.col(2), p_W_target - p_W_eye)
                      .toRotationMatrix() *
                  R_WC_home;
  X_WC.translation() = p_W_eye;
  const Eigen::Isometry3d X_WT = X_WC * X_EC.inverse();
  const IkResult r = loop->ik().solve(X_WT, loop->home(), loop->home());
  if (!r.converged) throw std::runtime_error("IK did not converge for the camera pose");
  loop->sim().set_joint_positions(r.q);
  loop->reset_target_to_actual();
}

inline std::unique_ptr<Perception> perception_on(const ControlLoop& loop,
                                                 const PerceptionSettings& settings = {}) {
  Expected<std::unique_ptr<Perception>> p =
      Perception::create(loop.sim(), loop.spec().tcp_link, settings);
  if (!p.ok()) throw std::runtime_error(p.error().str());
  return std::move(p.value());
}

inline const DetectedObject* find_detection(const std::vector<DetectedObject>& detections, int id) {
  for (const DetectedObject& d : detections) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

}  // namespace scs::perception::test
