#include "core/perception/wrist_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scs::perception {

Expected<WristCamera> WristCamera::create(const Simulation& sim, const std::string& mount_link,
                                          const CameraSettings& settings) {
  const int link = sim.model().link_index(mount_link);
  if (link < 0) {
    return perception_settings_error("camera mount link", "robot '" + sim.model().name +
                                                              "' has no link '" + mount_link +
                                                              "' to mount the wrist camera on");
  }
  return create(sim, link, settings);
}

Expected<WristCamera> WristCamera::create(const Simulation& sim, int mount_link,
                                          const CameraSettings& settings) {
  if (auto d = validate(settings)) return *d;
  const int n_links = static_cast<int>(sim.model().links.size());
  if (mount_link < 0 || mount_link >= n_links) {
    return perception_settings_error(
        "camera mount link", "link index " + std::to_string(mount_link) +
                                 " out of range (robot has " + std::to_string(n_links) + " links)");
  }
  WristCamera cam;
  cam.sim_ = &sim;
  cam.settings_ = settings;
  cam.mount_link_ = mount_link;
  cam.X_CE_ = settings.X_EC.inverse();
  const CameraIntrinsics& k = settings.intrinsics;

  // The grasp zone's image: the bounding rectangle of its projected corners.
  const Eigen::Vector3d& h = settings.grasp_zone_half_extents_m;
  double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo;
  double v_lo = u_lo, v_hi = -u_lo;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner_E =
        settings.p_EZ + Eigen::Vector3d((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(),
                                        (c & 4) ? h.z() : -h.z());
    const Eigen::Vector3d p_C = cam.X_CE_ * corner_E;
    if (!(p_C.z() > 1e-3)) {
      return perception_settings_error(
          "camera.grasp_zone_half_extents_m",
          "the grasp zone between the fingers is (partly) behind the camera: check X_EC");
    }
    const double u = k.cx_px + k.fx_px * p_C.x() / p_C.z();
    const double v = k.cy_px + k.fy_px * p_C.y() / p_C.z();
    u_lo = std::min(u_lo, u);
    u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  }
  // Pixel centres inside the projected rectangle, clipped to the image.
  cam.zone_px_.u0 = std::max(0, static_cast<int>(std::ceil(u_lo)));
  cam.zone_px_.u1 = std::min(k.width_px - 1, static_cast<int>(std::floor(u_hi)));
  cam.zone_px_.v0 = std::max(0, static_cast<int>(std::ceil(v_lo)));
  cam.zone_px_.v1 = std::min(k.height_px - 1, static_cast<int>(std::floor(v_hi)));
  if (cam.zone_px_.empty()) {
    return perception_settings_error(
        "camera.grasp_zone_half_extents_m",
        "the grasp zone between the fingers is outside the image: check X_EC");
  }

  const auto n = static_cast<std::size_t>(k.width_px) * static_cast<std::size_t>(k.height_px);
  cam.ray_C_.resize(n);
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      cam.ray_C_[static_cast<std::size_t>(v * k.width_px + u)] =
          Eigen::Vector3d((u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1.0);
    }
  }
  cam.rays_.resize(n);
  cam.hits_.reserve(n);
  if (!settings.see_mount_body) cam.ray_options_.ignored_links.push_back(mount_link);
  return cam;
}

Eigen::Isometry3d WristCamera::X_WC() const {
  return sim_->link_pose(mount_link_) * settings_.X_EC;
}

void WristCamera::render(CameraFrame* frame) {
  const Eigen::Isometry3d X_WC_now = X_WC();
  const Eigen::Vector3d p_WC = X_WC_now.translation();
  // Rays reach depth max_range (z in C), so depth = fraction * max_range.
  const Eigen::Matrix3d M = X_WC_now.linear() * settings_.max_range_m;
  for (std::size_t i = 0; i < ray_C_.size(); ++i) {
    rays_[i].p_WA = p_WC;
    rays_[i].p_WB = p_WC + M * ray_C_[i];
  }
  sim_->ray_cast(rays_, &hits_, ray_options_);

  frame->t_s = sim_->time_s();
  frame->intrinsics = settings_.intrinsics;
  frame->X_WC = X_WC_now;
  frame->depth_m.resize(ray_C_.size());
  frame->segment.resize(ray_C_.size());
  const auto range = static_cast<float>(settings_.max_range_m);
  for (std::size_t i = 0; i < hits_.size(); ++i) {
    const RayHit& hit = hits_[i];
    if (!hit.hit) {
      frame->depth_m[i] = std::numeric_limits<float>::infinity();
      frame->segment[i] = kSegmentNone;
      continue;
    }
    frame->depth_m[i] = static_cast<float>(hit.fraction) * range;
    frame->segment[i] =
        hit.object >= 0 ? hit.object : (hit.link >= 0 ? kSegmentRobot : kSegmentNone);
  }
}

int WristCamera::close_pixels(const CameraFrame& frame) const {
  if (frame.width() != settings_.intrinsics.width_px ||
      frame.height() != settings_.intrinsics.height_px || frame.depth_m.size() != ray_C_.size() ||
      frame.segment.size() != ray_C_.size()) {
    return 0;  // not a frame of this camera
  }
  const Eigen::Vector3d& h = settings_.grasp_zone_half_extents_m;
  int count = 0;
  for (int v = zone_px_.v0; v <= zone_px_.v1; ++v) {
    for (int u = zone_px_.u0; u <= zone_px_.u1; ++u) {
      const float z = frame.depth(u, v);
      if (!std::isfinite(z) || frame.segment_at(u, v) == kSegmentRobot) continue;
      const Eigen::Vector3d p_EZ_point =
          settings_.X_EC * frame.point_C(u, v, static_cast<double>(z)) - settings_.p_EZ;
      if ((p_EZ_point.cwiseAbs().array() <= h.array()).all()) ++count;
    }
  }
  return count;
}

}  // namespace scs::perception
