#include "core/study/dof_scripted_user.h"

#include <Eigen/QR>
#include <algorithm>
#include <utility>

namespace scs::study {

using adof::DofSet;
using adof::Motion;

DofUserProfile draw_dof_user(std::uint64_t seed, const ShelfParticipant& model) {
  // Its own stream (not the user's per-press one), so the profile does not shift the
  // reaction times drawn later. The draws in this order, whatever the ranges.
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  const auto uniform = [&rng](const UniformRange& r) {
    return std::uniform_real_distribution<double>(r.min, r.max)(rng);
  };
  DofUserProfile p;
  p.press_interval_s = uniform(model.press_interval_s);
  p.press_extra_max_s = model.press_reaction_max_s;
  p.helps_cos = uniform(model.helps_cos);
  p.helps_min = model.helps_min_m;
  p.good_cos = uniform(model.accept_cos);
  p.accept_ratio = uniform(model.accept_ratio);
  p.height_jitter_m = model.approach_height_jitter_m;
  return p;
}

DofUserProfile draw_dof_user(std::uint64_t seed, bool beginner) {
  return draw_dof_user(seed, builtin_participant(beginner).shelf);
}

DofFit fit_dof(const DofSet& d, const Motion& u_wanted, const Motion& metric) {
  DofFit f;
  if (d.empty() || !(u_wanted.norm() > 0.0)) return f;
  Eigen::Matrix<double, 7, Eigen::Dynamic> A(7, d.m);
  for (int j = 0; j < d.m; ++j) {
    A.col(j) = metric.cwiseProduct(d.columns_E[static_cast<std::size_t>(j)]);
  }
  const Motion b = metric.cwiseProduct(u_wanted);
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  for (int j = 0; j < d.m; ++j) f.c[j] = std::clamp(c[j], -1.0, 1.0);
  f.produced = A * f.c.head(d.m);
  f.amount = f.produced.norm();
  if (f.amount > 1e-12) f.cos = f.produced.dot(b) / (f.amount * b.norm());
  return f;
}

DofScriptedUser::DofScriptedUser(DofUserProfile profile, const Motion& metric, std::uint64_t seed)
    : profile_(std::move(profile)), metric_(metric), rng_(seed) {}

double DofScriptedUser::helps(const DofFit& f, const Motion& left,
                              const Eigen::Vector3d& up_E) const {
  // Down by more than a couple of millimetres while it has to go up by more than helps_min.
  const bool lowers = left.head<3>().dot(up_E) > profile_.helps_min &&
                      f.produced.head<3>().dot(up_E) < -0.5 * profile_.helps_min;
  if (lowers) return 0.0;
  return f.cos > profile_.helps_cos && f.amount > profile_.helps_min ? f.amount * f.cos : 0.0;
}

double DofScriptedUser::height_jitter_m() {
  return std::uniform_real_distribution<double>(-profile_.height_jitter_m,
                                                profile_.height_jitter_m)(rng_);
}

adof::DofCommand DofScriptedUser::act(double t_s, const adof::DofModeController& modes,
                                      const Motion& u_wanted, const Motion& left,
                                      const Eigen::Vector3d& up_E) {
  const double now = helps(fit_dof(modes.controlled(), left, metric_), left, up_E);
  const bool adaptive = modes.scheme() == adof::DofScheme::kAdaptive;
  double suggested = 0.0;
  if (adaptive && modes.suggestion_shown()) {
    // The flick: a suggestion that does the job, and clearly better than what it drives.
    const DofFit f = fit_dof(modes.suggestion(), left, metric_);
    const double h = helps(f, left, up_E);
    if (f.cos >= profile_.good_cos && h > profile_.accept_ratio * now) suggested = h;
  }
  double best = 0.0;  // some cardinal mode helps: pressing on gets there
  for (const adof::CardinalMode& mode : modes.modes()) {
    const DofSet d = DofSet::of_mode(mode, modes.settings().cardinal_scale);
    best = std::max(best, helps(fit_dof(d, left, metric_), left, up_E));
  }
  const bool accept = suggested > 0.0;
  const bool next = !accept && now <= 0.0 && best > 0.0;

  adof::DofCommand command;
  if (!accept && !next) {
    press_at_s_ = -1.0;
  } else if (press_at_s_ < 0.0) {
    // The press is wanted from now; it comes after the participant's reaction.
    std::uniform_real_distribution<double> reaction(0.0, profile_.press_extra_max_s);
    press_at_s_ = std::max(next_press_s_, t_s + reaction(rng_));
  }
  if (press_at_s_ >= 0.0 && t_s >= press_at_s_) {
    command.accept = accept;
    command.next_mode = next;
    next_press_s_ = t_s + profile_.press_interval_s;
    press_at_s_ = -1.0;
  } else if (now > 0.0) {
    command.c = fit_dof(modes.controlled(), u_wanted, metric_).c;  // drive meanwhile
  }
  return command;
}

}  // namespace scs::study
