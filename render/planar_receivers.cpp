#include "render/planar_receivers.h"

#include <cmath>
#include <numbers>

namespace scs::render {

std::optional<Receiver> top_face(const Eigen::Matrix4f& M) {
  const float cos_tilt = std::cos(5.0f * std::numbers::pi_v<float> / 180.0f);
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3f axis = M.block<3, 1>(0, a);
    const float len = axis.norm();
    if (len <= 0.0f || std::abs(axis.z()) < cos_tilt * len) continue;
    const Eigen::Vector3f du = M.block<3, 1>(0, (a + 1) % 3), dv = M.block<3, 1>(0, (a + 2) % 3);
    Receiver r;
    r.half = Eigen::Vector2f(0.5f * du.norm(), 0.5f * dv.norm());
    if (4.0f * r.half.x() * r.half.y() < 0.01f) return std::nullopt;  // a cube: too small
    const Eigen::Vector3f c_W = M.block<3, 1>(0, 3) + (axis.z() > 0.0f ? 0.5f : -0.5f) * axis;
    Eigen::Matrix4f X_WR = Eigen::Matrix4f::Identity();
    X_WR.block<3, 1>(0, 0) = du.normalized();
    X_WR.block<3, 1>(0, 1) = dv.normalized();
    X_WR.block<3, 1>(0, 2) = du.normalized().cross(dv.normalized());
    X_WR.block<3, 1>(0, 3) = c_W;
    r.X_RW = X_WR.inverse();
    r.z = c_W.z();
    for (float su : {-0.5f, 0.5f}) {
      for (float sv : {-0.5f, 0.5f}) r.xy.extend((c_W + su * du + sv * dv).head<2>());
    }
    return r;
  }
  return std::nullopt;
}

bool shadowed_by_higher_face(const Eigen::AlignedBox3f& box, const Receiver& r,
                             const std::vector<Receiver>& receivers,
                             const Eigen::Vector3f& light_W) {
  for (const Receiver& h : receivers) {
    if (h.z <= r.z + 1e-3f || box.min().z() < h.z - 1e-3f) continue;
    bool inside = true;
    for (int corner = 0; corner < 8 && inside; ++corner) {
      const Eigen::Vector3f p = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(corner));
      const Eigen::Vector3f q_W = p - light_W * ((p.z() - h.z) / light_W.z());
      const Eigen::Vector4f q_R = h.X_RW * q_W.homogeneous();
      inside = std::abs(q_R.x()) <= h.half.x() && std::abs(q_R.y()) <= h.half.y();
    }
    if (inside) return true;
  }
  return false;
}

}  // namespace scs::render
