#include "core/study/direct_scripted_user.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace scs::study {

DirectScriptedUser::DirectScriptedUser(ParticipantModel profile, std::uint64_t seed,
                                       double grasp_wait_s)
    : profile_(std::move(profile)), grasp_wait_s_(grasp_wait_s), rng_(seed) {}

void DirectScriptedUser::next_goal() {
  x_.setZero();
  next_look_s_ = 0.0;
  descending_ = false;
  closing_since_s_ = -1.0;
}

DirectScriptedUser::Look DirectScriptedUser::look(const Eigen::Vector3d& p_WT,
                                                  const Eigen::Vector3d& p_WG) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ++looks_;
  // Above the cube until lined up over it, then down onto it (the open fingers clear it
  // from above, not from the side).
  const Eigen::Vector3d p_above = p_WG + Eigen::Vector3d(0.0, 0.0, kAbove_m);
  if ((p_WT - p_WG).head<2>().norm() < kLinedUp_m) descending_ = true;
  if ((p_WT - p_WG).head<2>().norm() > 2.0 * kLinedUp_m) descending_ = false;
  Eigen::Vector3d e_W = (descending_ ? p_WG : p_above) - p_WT;
  if (!descending_ && p_WT.z() < p_above.z() - 0.01) e_W.head<2>().setZero();  // up first
  Eigen::Vector3d x = e_W / kFullDeflection_m;
  if (x.norm() > 1.0) x.normalize();
  const double delay_s = profile_.reaction_time_s.draw(rng_);
  if (unit(rng_) < profile_.error_rate && x.norm() > 0.0) {
    Eigen::Vector3d axis(unit(rng_) - 0.5, unit(rng_) - 0.5, unit(rng_) - 0.5);
    if (axis.norm() > 1e-6) {
      x = Eigen::AngleAxisd(profile_.direct_misjudge_max_rad * unit(rng_), axis.normalized()) * x;
    }
  }
  return {x.cwiseMax(-1.0).cwiseMin(1.0), delay_s};
}

InputCommand DirectScriptedUser::act(double t_s, const Eigen::Vector3d& p_WT,
                                     const Eigen::Vector3d& p_WG) {
  InputCommand input;
  input.device_connected = true;
  if (descending_ && (p_WT - p_WG).norm() < kAt_m) {
    // There: hands off the stick, close until the grasp registers; after a while without
    // one, open again and look anew.
    x_.setZero();
    if (closing_since_s_ < 0.0) closing_since_s_ = t_s;
    if (t_s - closing_since_s_ < grasp_wait_s_) {
      input.held.set(static_cast<std::size_t>(Action::kGripperClose));
      return input;
    }
    input.held.set(static_cast<std::size_t>(Action::kGripperOpen));
    if (t_s - closing_since_s_ > grasp_wait_s_ + 0.5) {
      closing_since_s_ = -1.0;
      descending_ = false;
      next_look_s_ = t_s;
    }
    return input;
  }
  if (t_s >= next_look_s_) {
    const Look l = look(p_WT, p_WG);
    x_ = l.x;
    next_look_s_ = t_s + l.delay_s;
  }
  input.x = x_;
  return input;
}

}  // namespace scs::study
