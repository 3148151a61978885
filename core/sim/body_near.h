#pragma once
// Where a robot body outside the hand comes near the scene: what the simulation measures
// (Simulation::body_clearance) and the whole-body IK keeps away from the surroundings
// (core/control/whole_body_ik.h). Its own header so the IK does not include the simulation.
#include <Eigen/Core>

namespace scs {

struct BodyNear {
  int link = -1;            // the body's first model link (the body moves with it)
  int object = -1;          // the scene object
  double distance_m = 0.0;  // < 0 when penetrating
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  // unit, from the object towards the body
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   // the nearest point on the body
};

}  // namespace scs
