#pragma once
// The simulated wrist RGB-D camera of adaptive-dof-heuristic-behaviors §4.2: a pinhole
// camera fixed to a robot link (X_EC) that renders, by casting one ray per pixel into the
// Bullet world (Simulation::ray_cast), a depth image and a per-pixel segment id. The
// segment id is the scene object's index: it stands in for the masks of the segmentation
// model (FastSAM), exact and with ids that stay the same from frame to frame. Robot
// pixels (the fingers) are masked as kSegmentRobot, as a real system masks its own gripper.
// There is no colour image: nothing downstream uses one but the segmenter it replaces.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/perception/perception_settings.h"
#include "core/sim/simulation.h"

namespace scs::perception {

inline constexpr int kSegmentNone = -1;   // no return within range
inline constexpr int kSegmentRobot = -2;  // a robot link (the fingers)

// One depth + segment frame. Images are row-major: index v * width + u.
struct CameraFrame {
  double t_s = 0.0;  // simulation time of the render
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  std::vector<float> depth_m;  // z in C (not the ray length); +inf = no return
  std::vector<int> segment;    // scene object index >= 0, kSegmentNone or kSegmentRobot

  [[nodiscard]] int width() const { return intrinsics.width_px; }
  [[nodiscard]] int height() const { return intrinsics.height_px; }
  [[nodiscard]] float depth(int u, int v) const {
    return depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(width()) +
                   static_cast<std::size_t>(u)];
  }
  [[nodiscard]] int segment_at(int u, int v) const {
    return segment[static_cast<std::size_t>(v) * static_cast<std::size_t>(width()) +
                   static_cast<std::size_t>(u)];
  }
  // The point seen at pixel (u, v) at depth z (back-projection with the camera matrix).
  [[nodiscard]] Eigen::Vector3d point_C(int u, int v, double z) const {
    return {z * (u - intrinsics.cx_px) / intrinsics.fx_px,
            z * (v - intrinsics.cy_px) / intrinsics.fy_px, z};
  }
};

// Pixel rectangle [u0, u1] x [v0, v1] (inclusive).
struct PixelRect {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;
  [[nodiscard]] bool empty() const { return u1 < u0 || v1 < v0; }
};

class WristCamera {
 public:
  // The camera on `mount_link` (a model link index; for the Panda the TCP link
  // "panda_hand_tcp"). Errors: bad settings, an unknown link, a grasp zone that is
  // behind the camera or outside the image. `sim` must outlive the camera.
  [[nodiscard]] static Expected<WristCamera> create(const Simulation& sim, int mount_link,
                                                    const CameraSettings& settings = {});
  [[nodiscard]] static Expected<WristCamera> create(const Simulation& sim,
                                                    const std::string& mount_link,
                                                    const CameraSettings& settings = {});

  // Camera pose at the simulation's current state: X_WE X_EC.
  [[nodiscard]] Eigen::Isometry3d X_WC() const;
  // Renders the current state into `frame` (its buffers are reused).
  void render(CameraFrame* frame);
  // Eq. (23) px: pixels of the grasp zone's image whose depth point lies in the zone
  // between the fingers (robot pixels excluded: the fingers themselves are no object).
  [[nodiscard]] int close_pixels(const CameraFrame& frame) const;

  [[nodiscard]] const CameraSettings& settings() const { return settings_; }
  [[nodiscard]] int mount_link() const { return mount_link_; }
  [[nodiscard]] const PixelRect& grasp_zone_px() const { return zone_px_; }

 private:
  WristCamera() = default;

  const Simulation* sim_ = nullptr;
  CameraSettings settings_;
  int mount_link_ = -1;
  PixelRect zone_px_;
  Eigen::Isometry3d X_CE_ = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> ray_C_;  // per pixel: (x/z, y/z, 1) in C
  RayCastOptions ray_options_;
  std::vector<Ray> rays_;  // scratch, reused per frame
  std::vector<RayHit> hits_;
};

}  // namespace scs::perception
