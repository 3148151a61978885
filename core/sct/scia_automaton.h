#pragma once
// The SCIA automaton (sct-integrated-autonomy §IV, Algorithm 1): autonomy inside the
// template. It generates the command x that a user would give, and the SCT maps it through
// the same phi_s (same IMs, ACs, transitions), so the robot never leaves M(s).
//
// One tick (Alg. 1 lines 3-13), for the current state s, the previous target H_{t-1} and
// the transition k of s that is the next step of the plan to the goal:
//   x_i ~ vMF(mu, kappa), i = 1..n                          line 3, eq. (5)
//   H_i = phi_s(gamma x_i, H_{t-1})                          line 5, eq. (1)
//   L_i = D_s^{s+1}(H_i) = engine.loss(s, k, H_i, H_{t-1})   line 6, eq. (3)
//   (lines 5-6 for all n at once: SctEngine::phi_and_loss, bit for bit the same)
//   x*  = argmin_i L_i                                       line 8, eq. (4)
//   elite = the round(p_elite n) best                        line 9
//   kappa <- clip(kappa from the elite about the old mu)     lines 10, 12
//   mu    <- normalised sum of the elite (fallback: old mu)  line 11
//   issue gamma x*                                           line 13
//
// Decisions where the paper is open (docs/sct-engine.md "The automaton (Algorithm 1)"):
// - gamma = 0.5 by default (SciaOptions::gamma).
// - Initial mu ("the direction between the task frames", step zero): the direction in
//   input space that moves the end-effector towards the task target, -dL/dx at x = 0 by
//   central differences through phi_s. For a distance metric and a translating mapping
//   this is the unit vector from the hand towards the target frame, expressed in input
//   space. Force transitions: the input direction whose motion best follows the expected
//   motion. Where that is undefined (angle metric without a rotation in the mapping, gripper
//   and time metrics, a constraint blocking every axis): the previous mu, else +x3.
// - Resets of (mu, kappa) (footnote 7): on switching on, on task completion (goal state),
//   on every tick the user input is silenced (automatic motions), and on entering a new
//   state (the targeted transition changed, so the old direction means nothing for it).
// - Target transition: the one the plan stored at switch-on takes out of s. No replanning:
//   only if a transition the plan does not take leads to a state not on the plan is a new
//   plan made from there (counted in replans()).
// - No plan (the goal cannot be reached from s): status kNoPlan and a zero command.
// - A loss that is the same for every sample (a gripper or time transition) carries no
//   direction: zero command, (mu, kappa) kept. The robot waits for the event.
//
// Deterministic: one std::mt19937_64 seeded by SciaOptions::seed, two draws per sample, no
// allocation per tick after construction (the sample, loss and elite buffers are members).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <utility>
#include <vector>

#include "core/sct/sct_engine.h"
#include "core/sct/von_mises_fisher.h"

namespace scs::sct {

struct SciaOptions {
  int n_samples = 100;  // n, Alg. 1 input
  // Scale of the issued command (§IV-A.3, gamma in (0, 1]). The user's x is unit-bounded
  // per component and unscaled (the bindings hold the device gain); the templates' gains
  // are ~0.1 m/s at |x_i| = 1. 0.5 makes the automaton move at ~5 cm/s, the speed the
  // templates give the robot's own motions (AutoMotion::speed_m_s), half a key press. The
  // paper's 0.25 (Fig. 5) scales user and automaton alike, on an sEMG input.
  double gamma = 0.5;
  double p_elite = 0.2;                                 // Alg. 1 line 9, footnote 5
  double kappa_init = 3.0;                              // step zero, footnote 5
  double kappa_min = kKappaMin, kappa_max = kKappaMax;  // line 12
  std::uint64_t seed = 1;
  // Beyond the paper (issue 6, its future work): L_i += extra_loss_weight * extra_loss(H_i),
  // e.g. the robot's manipulability or joint-limit distance at the candidate TCP pose. Off
  // by default (weight 0 or no function): the paper's loss exactly.
  std::function<double(const Eigen::Isometry3d& X_WT)> extra_loss;
  double extra_loss_weight = 0.0;
  // Beyond the paper (issue 6): a memory of input directions the engine refused. The paper's
  // loss sees only phi_s, not the world: a tilt into the cabinet, or a pose the arm cannot
  // follow, scores as well as any other and the automaton pushes on forever (held back by
  // the engine's leash). With blocked_penalty > 0, each remembered direction b adds
  // blocked_penalty * max(0, x_i . b) to L_i for blocked_memory_ticks ticks after it was
  // last refused. The penalty dwarfs a tick's metric change (~1e-4), so blocked candidates
  // rank last and the elite turns away. 0: the paper's loss exactly.
  double blocked_penalty = 0.0;
  int blocked_memory_ticks = 3000;  // 3 s at the 1 kHz loop
};

enum class SciaStatus {
  kActive,       // Alg. 1 ran: x = gamma x*
  kNoDirection,  // the loss is the same for every sample: x = 0, waiting for the event
  kSilenced,     // an automatic motion runs: x = gamma mu (its direction is ignored)
  kGoalReached,  // task complete: x = 0
  kNoPlan,       // the goal cannot be reached from this state: x = 0
};

[[nodiscard]] const char* to_string(SciaStatus s);

// What one tick did, for the controller and the live plot.
struct SciaStep {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // the command to issue, gamma x*
  SciaStatus status = SciaStatus::kNoPlan;
  int state = -1;
  int transition = -1;  // k of `state` the loss measures (-1: none)
  double best_loss = 0.0;
  Eigen::Vector3d mu = Eigen::Vector3d::UnitZ();  // after the update (the next tick's)
  double kappa = 3.0;                             // after the update (the next tick's)
  double kappa_sampled = 3.0;                     // the kappa this tick's samples were drawn with
  int elite_count = 0;
  bool reset = false;  // (mu, kappa) were reset this tick
};

class SciaAutomaton {
 public:
  explicit SciaAutomaton(SciaOptions options = {});

  // Switched on (Alg. 1 "after an autonomy button press", step zero): the plan from the
  // engine's current state to the goal is stored, (mu, kappa) reset for that state.
  void start(const SctEngine& engine);
  // (mu, kappa) = (the initial direction for state s at H, kappa_init).
  void reset(const SctEngine& engine, int s, const Eigen::Isometry3d& H);

  // The engine refused the unit direction x (held back): remembered for
  // blocked_memory_ticks; kappa restarts at kappa_init so the samples spread to find a way
  // round. A direction within ~25 deg of a remembered one refreshes it. No effect with
  // blocked_penalty = 0.
  void block_direction(const Eigen::Vector3d& x);
  [[nodiscard]] int blocked_count() const { return static_cast<int>(blocked_.size()); }

  // Sets (mu, kappa) directly (kappa clipped): tests, a warm start.
  void set_distribution(const Eigen::Vector3d& mu, double kappa);

  // One tick for state s from H_{t-1} (pure in the engine: phi and loss only). Uses the
  // stored plan (start() first; a step before start() starts). s's automatic motion is
  // running when s is the engine's state and engine.silenced().
  SciaStep step(const SctEngine& engine, int s, const Eigen::Isometry3d& H_prev);
  // The engine's current state and target H_{t-1}.
  SciaStep step(const SctEngine& engine) { return step(engine, engine.state(), engine.pose()); }

  [[nodiscard]] const SciaOptions& options() const { return options_; }
  [[nodiscard]] const std::vector<std::pair<int, int>>& plan() const { return plan_; }
  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] int replans() const { return replans_; }
  [[nodiscard]] const Eigen::Vector3d& mu() const { return mu_; }
  [[nodiscard]] double kappa() const { return kappa_; }
  [[nodiscard]] const SciaStep& last() const { return last_; }
  // The last Alg. 1 tick's candidates (unit, before gamma), their losses, and the indices
  // of the elite, best first; for tests and plots.
  [[nodiscard]] std::span<const Eigen::Vector3d> samples() const { return samples_; }
  [[nodiscard]] std::span<const double> losses() const { return losses_; }
  [[nodiscard]] std::span<const int> elite() const {
    return std::span<const int>(order_).first(static_cast<std::size_t>(last_.elite_count));
  }

 private:
  [[nodiscard]] Eigen::Vector3d initial_mu(const SctEngine& engine, int s, int k,
                                           const Eigen::Isometry3d& H) const;
  // The transition of s the stored plan takes (replans if s is not on it); -1: no plan.
  int target_transition(const SctEngine& engine, int s);

  SciaOptions options_;
  std::mt19937_64 rng_;
  std::vector<std::pair<int, int>> plan_;
  bool started_ = false;
  int replans_ = 0;
  int last_state_ = -1;  // the state of the previous tick (a new one resets)
  Eigen::Vector3d mu_ = Eigen::Vector3d::UnitZ();  // +x3 until a task gives a direction
  double kappa_ = 3.0;
  SciaStep last_;
  struct Blocked {
    Eigen::Vector3d b;
    int ticks_left;
  };
  static constexpr std::size_t kMaxBlocked = 4;
  std::vector<Blocked> blocked_;  // reserved kMaxBlocked: no allocation per tick
  // Per-tick buffers, sized once (no allocation per tick).
  std::vector<Eigen::Vector3d> samples_;
  std::vector<double> losses_;
  std::vector<int> order_;
  std::vector<Eigen::Vector3d> elite_;
};

}  // namespace scs::sct
