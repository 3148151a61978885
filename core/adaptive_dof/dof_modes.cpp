#include "core/adaptive_dof/dof_modes.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "core/common/precondition.h"

namespace scs::adof {

namespace {

// Columns shorter than this are no direction (a degenerate eigenvector, a zero row).
constexpr double kMinColumnNorm = 1e-9;

// An orthonormal basis of span(d) (Gram-Schmidt; a dependent column adds nothing).
int orthonormal_basis(const DofSet& d, std::array<Motion, kInputAxes>& q) {
  int n = 0;
  for (const Motion& col : d.columns()) {
    Motion v = col;
    for (int i = 0; i < n; ++i) v -= q[i].dot(v) * q[i];
    const double norm = v.norm();
    if (norm > 1e-6) q[n++] = v / norm;
  }
  return n;
}

// The largest angle between a column of `from` and span(to).
double largest_angle_into(const DofSet& from, const DofSet& to) {
  std::array<Motion, kInputAxes> q{};
  const int n = orthonormal_basis(to, q);
  double worst = 0.0;
  for (const Motion& col : from.columns()) {
    Motion residual = col;
    for (int i = 0; i < n; ++i) residual -= q[i].dot(col) * q[i];
    const double sin_angle = std::clamp(residual.norm() / col.norm(), 0.0, 1.0);
    worst = std::max(worst, std::asin(sin_angle));
  }
  return worst;
}

}  // namespace

std::vector<CardinalMode> default_cardinal_modes() {
  return {
      {"XY", {kX, kY}},
      {"Z+yaw", {kZ, kYaw}},
      {"roll+pitch", {kRoll, kPitch}},
      {"gripper", {kGripper, -1}},
  };
}

Motion cardinal_motion(int axis) {
  Motion u = Motion::Zero();
  if (axis >= 0 && axis < kMotionDim) u[axis] = 1.0;
  return u;
}

Motion DofSet::apply(const Eigen::Vector2d& c) const {
  Motion u = Motion::Zero();
  if (!c.allFinite()) return u;
  for (int j = 0; j < m; ++j) u += c[j] * columns_E[j];
  return u;
}

DofSet DofSet::of_mode(const CardinalMode& mode, const Motion& scale) {
  DofSet d;
  for (int axis : mode.axes) {
    if (axis >= 0 && axis < kMotionDim) d.columns_E[d.m++] = scale[axis] * cardinal_motion(axis);
  }
  return d;
}

DofSet DofSet::of_columns(std::span<const Motion> columns_E) {
  DofSet d;
  for (const Motion& col : columns_E) {
    if (d.m == kInputAxes) break;
    const double norm = col.norm();
    // A NaN column would turn any input into NaN motion: not a DoF.
    if (!col.allFinite() || norm < kMinColumnNorm) continue;
    d.columns_E[d.m++] = col;
  }
  return d;
}

double dof_difference_rad(const DofSet& a, const DofSet& b) {
  if (a.empty() && b.empty()) return 0.0;
  if (a.empty() || b.empty()) return 0.5 * std::numbers::pi;
  // Both ways: XY vs X alone differs too (accepting would lose the Y).
  return std::max(largest_angle_into(a, b), largest_angle_into(b, a));
}

DofModeController::DofModeController(DofScheme scheme, std::vector<CardinalMode> modes,
                                     DofModeSettings settings)
    : scheme_(scheme), modes_(std::move(modes)), settings_(settings) {
  SCS_PRECONDITION(!modes_.empty(), "DofModeController: no cardinal modes");
  reset();
}

void DofModeController::reset() {
  counters_ = DofModeCounters{};
  counters_.time_cardinal_s.assign(modes_.size(), 0.0);
  suggestion_ = DofSet{};
  suggestion_shown_ = false;
  last_u_ = Motion::Zero();
  epoch_ = 0;
  if (scheme_ == DofScheme::kClassic) {
    cardinal_ = 0;
    controlled_ = DofSet::of_mode(modes_[0], settings_.cardinal_scale);
    first_pending_ = false;
  } else {
    cardinal_ = -1;
    controlled_ = DofSet{};  // nothing to drive until the first suggestion arrives
    first_pending_ = true;
  }
  driven_key_ = mode_key();
}

void DofModeController::set_cardinal(int index) {
  cardinal_ = index;
  controlled_ = DofSet::of_mode(modes_[static_cast<std::size_t>(index)], settings_.cardinal_scale);
  first_pending_ = false;  // the user chose: no automatic adoption after this
  ++counters_.mode_changes;
}

void DofModeController::adopt_suggestion() {
  cardinal_ = -1;
  controlled_ = suggestion_;
  ++epoch_;
  ++counters_.mode_changes;
}

Motion DofModeController::step(const DofCommand& command, std::span<const Motion> suggested_E,
                               double dt_s) {
  const int n_modes = static_cast<int>(modes_.size());
  const double shown_rad = settings_.suggestion_shown_deg * std::numbers::pi / 180.0;
  if (scheme_ == DofScheme::kAdaptive) {
    // A changing suggestion never changes what the user drives (latched, see the header).
    suggestion_ = DofSet::of_columns(suggested_E);
    if (first_pending_ && !suggestion_.empty()) {
      controlled_ = suggestion_;  // the trial's starting DoF: no gesture, no switch
      first_pending_ = false;
    }
  }

  // Several presses in one tick each count: each is a gesture the user made.
  const int forward = (command.next_mode ? 1 : 0) + (command.fallback ? 1 : 0);
  for (int i = 0; i < forward; ++i) {
    ++counters_.selection_gestures;
    // From the adaptive DoF the fallback enters at the first cardinal mode.
    set_cardinal(cardinal_ < 0 ? 0 : (cardinal_ + 1) % n_modes);
  }
  if (command.previous_mode) {
    ++counters_.selection_gestures;
    set_cardinal(cardinal_ < 0 ? n_modes - 1 : (cardinal_ + n_modes - 1) % n_modes);
  }
  if (command.accept && scheme_ == DofScheme::kAdaptive) {
    ++counters_.selection_gestures;
    const bool differs = dof_difference_rad(controlled_, suggestion_) > shown_rad;
    if (!suggestion_.empty() && (cardinal_ >= 0 || differs)) {
      adopt_suggestion();
      ++counters_.accepts;
    } else if (!suggestion_.empty()) {
      controlled_ = suggestion_;  // the same DoF within the threshold: no new mode
    }
  }

  suggestion_shown_ =
      !suggestion_.empty() && dof_difference_rad(controlled_, suggestion_) > shown_rad;

  last_u_ = controlled_.apply(command.c);  // eq. (10) with u_0 = 0: c = 0 -> u = 0
  if (!last_u_.isZero(0.0) && mode_key() != driven_key_) {
    ++counters_.mode_switches;
    driven_key_ = mode_key();
  }

  if (dt_s > 0.0 && std::isfinite(dt_s)) {
    counters_.time_s += dt_s;
    if (cardinal_ >= 0) {
      counters_.time_cardinal_s[static_cast<std::size_t>(cardinal_)] += dt_s;
    } else {
      counters_.time_adaptive_s += dt_s;
    }
  }
  return last_u_;
}

}  // namespace scs::adof
