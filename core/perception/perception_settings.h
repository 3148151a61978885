#pragma once
// Settings of the perception stand-in (adaptive-dof-heuristic-behaviors §4.2 "Perception",
// docs/perception.md): the simulated wrist RGB-D camera, the post-processing of its
// segments into graspable objects, and the object memory. SI units unless a name says
// otherwise (_px = pixels). Plain structs with defaults; validate_*() names the bad field.
//
// Frames: E = the link the camera is mounted on (the TCP: z forward out of the gripper,
// y the fingers' travel), C = the camera's optical frame (OpenCV: x right, y down, z
// along the optical axis), W = world.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "core/common/diagnostic.h"

namespace scs::perception {

// Pinhole model; pixel (u, v) has its centre at (u, v), so the image centre is
// ((width - 1) / 2, (height - 1) / 2). 128 x 96 with f = 72 px: 83 x 67 deg, about a
// RealSense D405's depth field of view, at a resolution whose update (12 288 rays) fits a
// 30 Hz camera on one core with room to spare (bench_perception.cpp); 6 mm a pixel at
// 0.45 m, enough for extents within 1 cm.
struct CameraIntrinsics {
  int width_px = 128;
  int height_px = 96;
  double fx_px = 72.0;
  double fy_px = 72.0;
  double cx_px = 63.5;
  double cy_px = 47.5;
};

// The default mount X_EC: beside the hand, 5 cm off the gripper axis along E's x and 6 cm
// behind the TCP, tilted 25 deg towards the fingers about E's y, so the gap between the
// open fingers (and the TCP) lies in the left half of the image and what lies ahead along
// E's z in the right half. Image rows run along E's y (the fingers' travel).
[[nodiscard]] Eigen::Isometry3d default_X_EC();

struct CameraSettings {
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_EC = default_X_EC();  // camera pose in the mount link's frame E
  double max_range_m = 1.5;                 // no return beyond (depth +inf)
  double rate_hz = 30.0;                    // frame rate of Perception::update_if_due
  // The camera sits on its mount link's body: rays pass through that body (its own
  // housing). The other robot links (the fingers) are seen and masked as the robot.
  bool see_mount_body = false;
  // Grasp zone Z between the fingers, an axis-aligned box in E: a pixel is a "close
  // pixel" (eq. (23) px) when its depth point lies inside. Default: the Panda's open
  // fingers, from their base on the hand (4.5 cm behind the TCP) to 1 cm beyond the
  // TCP, 2 cm wide (the pads are 1.75 cm) and 8 cm across (the full opening).
  Eigen::Vector3d p_EZ{0.0, 0.0, -0.0175};
  Eigen::Vector3d grasp_zone_half_extents_m{0.01, 0.04, 0.0275};
};

struct DetectorSettings {
  int min_segment_px = 15;  // smaller segments (or their largest connected part) are noise
  int ring_px = 2;          // width of the band around a segment checked for chasms
  // Chasm check (§4.2): a band pixel is a chasm when its depth exceeds the object's
  // surface next to it by this much, or has no return: the fingertips fit.
  double fingertip_depth_m = 0.02;
  // A side of the segment's rotated box has a chasm when this fraction of its band does;
  // the object is graspable across an axis whose two opposite sides both have one.
  double min_chasm_fraction = 0.6;
  double gripper_max_opening_m = 0.08;  // Panda: 2 x 4 cm; across the narrower side
  double min_extent_m = 0.01;           // every extent at least this
  double max_extent_m = 0.30;           // no extent beyond (tables, shelves, walls)
  double reach_m = 0.855;               // v_max of eq. (29): centre within this of the robot base
};

struct MemorySettings {
  // t_o: weight = exp(-t_since_seen / t_o) (§4.2 "forgetting"; docs/paper-readings.md: the factor
  // of eq. (29) decreases with the time since the object was last seen).
  double forget_time_constant_s = 10.0;
  double drop_weight = 0.05;       // forgotten below this weight (t_o ln 20 = 30 s)
  double merge_distance_m = 0.05;  // a detection without id joins a remembered object
};

struct PerceptionSettings {
  CameraSettings camera;
  DetectorSettings detector;
  MemorySettings memory;
};

// An empty optional when the settings are usable, else what is wrong and where
// (element = the field, e.g. "camera.intrinsics.width_px").
[[nodiscard]] std::optional<Diagnostic> validate(const CameraSettings& settings);
[[nodiscard]] std::optional<Diagnostic> validate(const DetectorSettings& settings);
[[nodiscard]] std::optional<Diagnostic> validate(const MemorySettings& settings);
[[nodiscard]] std::optional<Diagnostic> validate(const PerceptionSettings& settings);

// A problem with the perception settings (or how they fit the robot): file "perception
// settings", the setting named in `element`.
[[nodiscard]] Diagnostic perception_settings_error(const std::string& element,
                                                   const std::string& message);

}  // namespace scs::perception
