#include "core/adaptive_dof/heuristic_behavior_mixture.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/adaptive_dof/approach_object_behavior.h"
#include "core/adaptive_dof/basic_behaviors.h"

namespace scs::adof {
namespace {

// Eigenvalues below this fraction of the largest are numerically zero: their eigenvectors
// are any basis of S's null space, so the solver's choice carries no meaning.
constexpr double kNullEigenvalueRatio = 1e-10;

// The sign of a new axis: along E_M (the behaviors lean that way, e.g. Forward's +z, Grasp's
// close), else its largest component positive, so the choice is deterministic.
Motion signed_fresh(const Motion& d, const Motion& E_M) {
  const double along = d.dot(E_M);
  if (std::abs(along) > 1e-9 * E_M.norm() && E_M.norm() > 1e-12) return along < 0.0 ? -d : d;
  Motion::Index i = 0;
  d.cwiseAbs().maxCoeff(&i);
  return d[i] < 0.0 ? -d : d;
}

}  // namespace

Motion metric_scale(const MixtureMetricSettings& s) {
  Motion w;
  w << 1.0, 1.0, 1.0, s.rotation_length_m, s.rotation_length_m, s.rotation_length_m,
      s.gripper_length_m;
  return w;
}

MixtureMoments mixture_moments(const SigmaPointSets& sets, const Motion& scale) {
  MixtureMoments m;
  for (const SigmaSet& b : sets.sets()) {
    if (b.count > 0) m.total_weight += b.weight;
  }
  if (!(m.total_weight > 0.0)) return m;
  // eq. (8): E_M = sum_b omega_b mu_b / sum omega, mu_b the plain mean of Q_b (eq. (2)).
  for (const SigmaSet& b : sets.sets()) {
    if (b.count == 0 || b.weight == 0.0) continue;
    const double w = b.weight / (m.total_weight * b.count);
    for (int i = 0; i < b.count; ++i) m.E_M.noalias() += w * scale.cwiseProduct(sets.point(b, i));
  }
  // eq. (9): Cov_M = sum_b omega_b S(Q_b, E_M) / sum omega, S(Q, mu) of eq. (4) taken about
  // the mixture mean, not mu_b: it includes the spread of the behaviors' means.
  for (const SigmaSet& b : sets.sets()) {
    if (b.count == 0 || b.weight == 0.0) continue;
    const double w = b.weight / (m.total_weight * b.count);
    for (int i = 0; i < b.count; ++i) {
      const Motion d = scale.cwiseProduct(sets.point(b, i)) - m.E_M;
      m.Cov_M.noalias() += w * d * d.transpose();
    }
  }
  m.S = m.Cov_M + m.E_M * m.E_M.transpose();  // eq. (14)
  return m;
}

DofAxisTracker::DofAxisTracker(int dof_count, const ContinuitySettings& settings)
    : m_(std::clamp(dof_count, 1, kMaxSuggestedDofs)), settings_(settings) {}

int DofAxisTracker::leading_slot() const {
  for (int j = 0; j < m_; ++j) {
    if (slots_[j].rank == 0) return j;
  }
  return 0;
}

void DofAxisTracker::update(const MotionCov& S, const Motion& E_M, const Motion& scale) {
  // eq. (14): D = the m leading eigenvectors of S. Eigen sorts eigenvalues ascending.
  const Eigen::SelfAdjointEigenSolver<MotionCov> solver(S);
  const Motion lambda = solver.eigenvalues().cwiseMax(0.0);
  const MotionCov& V = solver.eigenvectors();
  const double null_below = kNullEigenvalueRatio * lambda[kMotionDim - 1];
  // Candidate r: the eigenvector of rank r. The first `determined` have meaning.
  int determined = 0;
  while (determined < m_ && lambda[kMotionDim - 1 - determined] > null_below &&
         lambda[kMotionDim - 1 - determined] > 0.0) {
    ++determined;
  }
  auto candidate = [&](int r) -> Motion { return V.col(kMotionDim - 1 - r); };

  std::array<SuggestedDof, kMaxSuggestedDofs> next{};
  if (!have_previous_) {
    for (int r = 0; r < m_; ++r) {
      next[r].metric_axis = signed_fresh(candidate(r), E_M);
      next[r].eigenvalue = lambda[kMotionDim - 1 - r];
      next[r].rank = r;
      next[r].is_new = true;
    }
  } else {
    // Assign the determined candidates to slots by the largest total |overlap| (the slots'
    // identity); m <= 4 makes trying all m! assignments cheap.
    std::array<int, kMaxSuggestedDofs> perm{0, 1, 2, 3};
    std::array<int, kMaxSuggestedDofs> best = perm;
    double best_score = -1.0;
    do {
      double score = 0.0;
      for (int r = 0; r < determined; ++r) {
        score += std::abs(slots_[perm[r]].metric_axis.dot(candidate(r)));
      }
      if (score > best_score + 1e-12) {
        best_score = score;
        best = perm;
      }
    } while (std::next_permutation(perm.begin(), perm.begin() + m_));

    for (int r = 0; r < determined; ++r) {
      const int j = best[r];
      const Motion d = candidate(r);
      const double overlap = slots_[j].metric_axis.dot(d);
      SuggestedDof& s = next[j];
      s.is_new = std::abs(overlap) < settings_.min_overlap;
      s.metric_axis = s.is_new ? signed_fresh(d, E_M) : (overlap < 0.0 ? Motion(-d) : d);
      s.eigenvalue = lambda[kMotionDim - 1 - r];
      s.rank = r;
    }
    // The rest lie in S's null space, where any direction is an eigenvector: continue last
    // tick's axis there (orthogonal to the axes placed so far) so it does not wander.
    std::array<bool, kMaxSuggestedDofs> placed{};
    for (int r = 0; r < determined; ++r) placed[best[r]] = true;
    int rank = determined;
    for (int j = 0; j < m_; ++j) {
      if (placed[j]) continue;
      auto orthogonal_to_placed = [&](Motion d) {
        for (int i = 0; i < m_; ++i) {
          if (placed[i]) d -= next[i].metric_axis.dot(d) * next[i].metric_axis;
        }
        return d;
      };
      Motion d = orthogonal_to_placed(slots_[j].metric_axis);
      bool is_new = d.norm() < settings_.min_overlap;
      for (int r = determined; d.norm() < 1e-3 && r < kMotionDim; ++r) {
        d = orthogonal_to_placed(V.col(kMotionDim - 1 - r));  // the rest of the null space
      }
      next[j].metric_axis = d.normalized();
      if (is_new) next[j].metric_axis = signed_fresh(next[j].metric_axis, E_M);
      next[j].eigenvalue = lambda[std::max(0, kMotionDim - 1 - rank)];
      next[j].rank = rank++;
      next[j].is_new = is_new;
      placed[j] = true;
    }
  }
  for (int j = 0; j < m_; ++j) {
    next[j].axis_E = next[j].metric_axis.cwiseQuotient(scale);  // d = W^-1 d~
  }
  slots_ = next;
  have_previous_ = true;
}

Motion DofSuggestion::motion(std::span<const double> c) const {
  Motion u = Motion::Zero();  // eq. (10) with u_0 = 0 (eq. (14)): c = 0 gives no motion
  const std::size_t n = std::min(c.size(), static_cast<std::size_t>(m));
  for (std::size_t j = 0; j < n; ++j) {
    if (!std::isfinite(c[j])) return Motion::Zero();
    u += c[j] * columns_E[j];
  }
  return u;
}

std::vector<std::unique_ptr<Behavior>> make_default_behaviors(const AdaptiveDofSettings& s) {
  std::vector<std::unique_ptr<Behavior>> b;
  b.push_back(std::make_unique<LookAroundBehavior>(s.look_around));
  b.push_back(std::make_unique<ForwardBehavior>(s.forward));
  b.push_back(std::make_unique<GraspBehavior>(s.grasp));
  b.push_back(std::make_unique<RotateUprightBehavior>(s.rotate_upright));
  b.push_back(std::make_unique<LiftoffBehavior>(s.liftoff));
  b.push_back(std::make_unique<ApproachHomeBehavior>(s.approach_home, s.approach_object));
  b.push_back(std::make_unique<ApproachObjectBehavior>(s.approach_object));
  return b;
}

HeuristicBehaviorMixture::HeuristicBehaviorMixture(const AdaptiveDofSettings& settings)
    : HeuristicBehaviorMixture(settings, make_default_behaviors(settings)) {}

HeuristicBehaviorMixture::HeuristicBehaviorMixture(const AdaptiveDofSettings& settings,
                                                   std::vector<std::unique_ptr<Behavior>> behaviors)
    : settings_(settings),
      scale_(metric_scale(settings.metric)),
      behaviors_(std::move(behaviors)),
      tracker_(settings.dof_count, settings.continuity) {
  suggestion_.m = tracker_.dof_count();
}

const DofSuggestion& HeuristicBehaviorMixture::update(const DofSituation& situation) {
  sets_.clear();
  for (const auto& b : behaviors_) b->evaluate(situation, sets_);  // Fig. 2: Z -> Q_b
  suggestion_.moments = mixture_moments(sets_, scale_);            // eqs. (8), (9), (14)
  tracker_.update(suggestion_.moments.S, suggestion_.moments.E_M, scale_);
  suggestion_.dofs = tracker_.axis_slots();
  for (int j = 0; j < suggestion_.m; ++j) suggestion_.columns_E[j] = suggestion_.dofs[j].axis_E;
  suggestion_.leading = tracker_.leading_slot();
  return suggestion_;
}

void HeuristicBehaviorMixture::reset() {
  tracker_.reset();
  suggestion_ = DofSuggestion{};
  suggestion_.m = tracker_.dof_count();
}

std::vector<BehaviorContribution> HeuristicBehaviorMixture::contributions() const {
  std::vector<BehaviorContribution> out;
  const double total = suggestion_.moments.total_weight;
  const double trace = suggestion_.moments.S.trace();
  for (const SigmaSet& b : sets_.sets()) {
    BehaviorContribution c;
    c.behavior = b.behavior;
    c.part = b.part;
    c.target_id = b.target_id;
    c.weight = b.weight;
    if (total > 0.0 && b.count > 0) {
      c.weight_share = b.weight / total;
      double sum_sq = 0.0;  // trace(S) = sum_b omega_b / |Q_b| sum_q |q~|^2 / sum omega
      for (int i = 0; i < b.count; ++i)
        sum_sq += scale_.cwiseProduct(sets_.point(b, i)).squaredNorm();
      if (trace > 0.0) c.trace_share = b.weight * sum_sq / (b.count * total * trace);
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace scs::adof
