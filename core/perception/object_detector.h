#pragma once
// The post-processing of adaptive-dof-heuristic-behaviors §4.2 "Perception": each segment
// of a wrist camera frame becomes an object with 3-D extents and a centre, and a target
// only if it is within reach, of a size the gripper takes and has chasms beside it deep
// enough for the fingertips. Per segment (docs/perception.md has the reasoning):
//   1. its largest connected part (cv::connectedComponentsWithStats, 8-connected);
//   2. its pixels back-projected with depth and the camera matrix to points in W;
//   3. the rotated minimal bounding box (cv::minAreaRect) of the points' footprint on the
//      horizontal support plane gives the two horizontal extents and the yaw; the top is
//      the highest point, the bottom the support seen beside the object (or the lowest
//      point when the support is not seen): extents (w >= d, h), centre = box centre;
//   4. the chasm check: a band ring_px wide around the segment, split into the four sides
//      of the segment's rotated box in the image, must be deeper than the object's surface
//      next to it by fingertip_depth_m on two opposite sides;
//   5. filters: fully in the image, extents within [min_extent, max_extent], the narrower
//      horizontal side within the gripper's opening, centre within reach of the base.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/perception/perception_settings.h"
#include "core/perception/wrist_camera.h"

namespace scs::perception {

struct DetectedObject {
  int id = -1;  // segment id (scene object index); -1 = none (memory merges by proximity)
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();  // centre of the bounding box, in W
  // (w, d, h): horizontal sides of the rotated box, w >= d, and the height. Seen from
  // the front only, d is the visible depth, a lower bound.
  Eigen::Vector3d extents_m = Eigen::Vector3d::Zero();
  double yaw_W_rad = 0.0;      // direction of the w side about W's z, in (-pi/2, pi/2]
  int pixel_count = 0;         // of the largest connected part
  double front_depth_m = 0.0;  // nearest depth of the segment (z in C)
  // Per rotated-box side (+a, -a, +b, -b in the image): fraction of band pixels deeper
  // than the object's surface next to them by fingertip_depth_m.
  Eigen::Vector4d chasm_fraction = Eigen::Vector4d::Zero();
  bool graspable = false;
  std::string reject_reason;  // every failed check, "; "-separated; empty if graspable
};

class ObjectDetector {
 public:
  ObjectDetector() = default;  // default settings
  [[nodiscard]] static Expected<ObjectDetector> create(const DetectorSettings& settings);

  // Every segment (scene object index >= 0) of `frame` with at least min_segment_px
  // pixels, graspable or not, in increasing id order. p_WR = the robot base (reach origin).
  [[nodiscard]] std::vector<DetectedObject> detect(const CameraFrame& frame,
                                                   const Eigen::Vector3d& p_WR) const;

  [[nodiscard]] const DetectorSettings& settings() const { return settings_; }

 private:
  explicit ObjectDetector(const DetectorSettings& settings) : settings_(settings) {}
  DetectorSettings settings_;
};

}  // namespace scs::perception
