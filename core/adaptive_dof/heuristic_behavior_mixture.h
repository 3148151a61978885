#pragma once
// The mixture of behaviors and the choice of DoFs, adaptive-dof-heuristic-behaviors §3.2-3.4:
// E_M and Cov_M from all weighted sigma points (eqs. (8)-(9)), S = Cov_M + E_M E_M^T and
// D = its m leading eigenvectors (eq. (14)), u = D c (u_0 = 0: no input, no motion).
//
// Units. Translations are in m, rotations in rad, the gripper in its own unit; eq. (14)'s
// eigenvectors depend on how these are weighed against each other. All of (8)-(14) is
// therefore computed in a metric space where a rotation is multiplied by a length
// (MixtureMetricSettings::rotation_length_m) and the gripper by another: q~ = W q with
// W = diag(1, 1, 1, L, L, L, g). The suggested axes d~ are unit in that metric; the motion
// columns are d = W^-1 d~, so a unit input moves the TCP at 1 m/s along a pure translation
// or turns it at 1/L rad/s about a pure rotation (a point L from the TCP at 1 m/s).
//
// Continuity. Eigenvectors come with arbitrary sign and in eigenvalue order, which swaps
// when two eigenvalues cross; the arrow shown to the user must not jump. DofAxisTracker
// keeps slots: each tick's m leading eigenvectors are assigned to last tick's slots by the
// largest total |overlap| (all assignments, m <= 4), and each takes the sign that continues
// its slot. A slot whose axis is new (overlap below ContinuitySettings::min_overlap) takes
// the sign along E_M. Axes with (numerically) zero eigenvalue are arbitrary in S's null
// space: they keep last tick's axis, made orthogonal to the determined ones.
#include <array>
#include <memory>
#include <span>
#include <vector>

#include "core/adaptive_dof/adaptive_dof_settings.h"
#include "core/adaptive_dof/behavior.h"
#include "core/adaptive_dof/motion.h"

namespace scs::adof {

// W = diag(1, 1, 1, L, L, L, g) of the file comment.
[[nodiscard]] Motion metric_scale(const MixtureMetricSettings& s);

// eqs. (8), (9) and (14) in the metric space. A set's weight omega_b is spread evenly over
// its points (mu_b and S_b are plain averages, eqs. (2)-(4)), so a point of set b carries
// omega_b / |Q_b|; all divided by sum omega_b.
struct MixtureMoments {
  double total_weight = 0.0;            // sum omega_b
  Motion E_M = Motion::Zero();          // eq. (8)
  MotionCov Cov_M = MotionCov::Zero();  // eq. (9)
  MotionCov S = MotionCov::Zero();      // eq. (14): Cov_M + E_M E_M^T
};
// All zero when no set has weight.
[[nodiscard]] MixtureMoments mixture_moments(const SigmaPointSets& sets, const Motion& scale);

// One suggested DoF: a column of D.
struct SuggestedDof {
  Motion axis_E = Motion::Zero();       // column of D in motion units (u = D c), in E
  Motion metric_axis = Motion::Zero();  // unit in the metric space (an eigenvector of S)
  double eigenvalue = 0.0;              // of S, m^2 (metric space)
  int rank = 0;                         // 0: the largest eigenvalue
  bool is_new = true;                   // not continued from last tick (first tick, or no overlap)
};

class DofAxisTracker {
 public:
  DofAxisTracker(int dof_count, const ContinuitySettings& settings);
  // Eigen-decomposes S (metric space) and updates the slots. `E_M` chooses the sign of new
  // axes. Allocation-free.
  void update(const MotionCov& S, const Motion& E_M, const Motion& scale);
  void reset() { have_previous_ = false; }
  [[nodiscard]] int dof_count() const { return m_; }
  [[nodiscard]] const std::array<SuggestedDof, kMaxSuggestedDofs>& axis_slots() const {
    return slots_;
  }
  // The slot holding the leading eigenvector (eq. (14)'s first DoF).
  [[nodiscard]] int leading_slot() const;

 private:
  int m_;
  ContinuitySettings settings_;
  bool have_previous_ = false;
  std::array<SuggestedDof, kMaxSuggestedDofs> slots_{};
};

// What one update suggests, for the controller and the UI.
struct DofSuggestion {
  int m = 0;
  std::array<SuggestedDof, kMaxSuggestedDofs> dofs{};  // slot order, continuous over ticks
  std::array<Motion, kMaxSuggestedDofs> columns_E{};   // dofs[j].axis_E: the columns of D
  int leading = 0;                                     // the slot of the leading eigenvector
  MixtureMoments moments;

  [[nodiscard]] std::span<const Motion> columns() const {
    return {columns_E.data(), static_cast<std::size_t>(m)};
  }
  [[nodiscard]] const SuggestedDof& first() const { return dofs[leading]; }
  // u = D c (eq. (10) with u_0 = 0, eq. (14)); entries of c past m are ignored.
  [[nodiscard]] Motion motion(std::span<const double> c) const;
};

// One behavior's share of the tick, for the UI's debug view.
struct BehaviorContribution {
  BehaviorKind behavior = BehaviorKind::kLookAround;
  SigmaPart part = SigmaPart::kWhole;
  int target_id = -1;
  double weight = 0.0;        // omega_b
  double weight_share = 0.0;  // omega_b / sum omega
  double trace_share = 0.0;   // its part of trace(S): how much it shapes the suggestion
};

// The seven behaviors of §4 plus the mixture: the paper's algorithm (Fig. 2) per tick.
class HeuristicBehaviorMixture {
 public:
  // The seven behaviors with `settings`.
  explicit HeuristicBehaviorMixture(const AdaptiveDofSettings& settings);
  // Any behaviors (tests, experiments).
  HeuristicBehaviorMixture(const AdaptiveDofSettings& settings,
                           std::vector<std::unique_ptr<Behavior>> behaviors);

  // Behaviors -> sigma points -> eqs. (8), (9), (14) -> continuous axes. Allocation-free
  // once the buffers have grown to the number of targets.
  const DofSuggestion& update(const DofSituation& situation);
  // Forget last tick's axes (a new trial): the next update starts fresh.
  void reset();

  [[nodiscard]] const DofSuggestion& suggestion() const { return suggestion_; }
  [[nodiscard]] const SigmaPointSets& sigma_points() const { return sets_; }
  // Per set of the last update; computed on demand (allocates; UI and logs only).
  [[nodiscard]] std::vector<BehaviorContribution> contributions() const;
  [[nodiscard]] const AdaptiveDofSettings& settings() const { return settings_; }
  [[nodiscard]] const Motion& scale() const { return scale_; }

 private:
  AdaptiveDofSettings settings_;
  Motion scale_;
  std::vector<std::unique_ptr<Behavior>> behaviors_;
  SigmaPointSets sets_;
  DofAxisTracker tracker_;
  DofSuggestion suggestion_;
};

// The seven behaviors of §4 with `settings`, in the paper's order.
[[nodiscard]] std::vector<std::unique_ptr<Behavior>> make_default_behaviors(
    const AdaptiveDofSettings& settings);

}  // namespace scs::adof
