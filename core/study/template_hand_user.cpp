#include "core/study/template_hand_user.h"

namespace scs::study {

TemplateHandUser::TemplateHandUser(ParticipantModel profile, std::uint64_t seed)
    : profile_(std::move(profile)), rng_(seed) {}

Eigen::Vector3d TemplateHandUser::x(double t_s, const Eigen::Vector3d& wanted_x) {
  if (t_s < look_again_s_) return held_;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const UniformRange& range = profile_.reaction_time_s.pick(rng_);
  look_again_s_ = t_s + range.min + (range.max - range.min) * u(rng_);
  // The stick is deflected at most fully: the wanted motion's direction, at its strength.
  Eigen::Vector3d x = wanted_x;
  if (x.norm() > 1.0) x.normalize();
  if (u(rng_) < profile_.error_rate && x.norm() > 0.0) {
    // A wrong push: a random direction at the same strength, not the wanted one.
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Vector3d r(n(rng_), n(rng_), n(rng_));
    if (r.dot(x) > 0.0) r = -r;
    x = r.normalized() * x.norm();
  }
  held_ = x;
  return held_;
}

}  // namespace scs::study
