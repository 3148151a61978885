#pragma once
// The reach-and-grasp study of adaptive-arbitration-expertise §V, run headless with scripted
// users instead of participants: the same user stream under each arbitration method, for
// the metrics of Figs. 5-7 (completion time, steps, robot authority and intervention share).
//
// A scripted user sees the hand and the goal and presses one discrete action per step,
// after a response delay drawn from its profile (Alg. 1's tau); with its profile's
// probability the press is wrong (one that does not bring the hand closer). Its correct
// presses are the best axis (expert) or any axis that helps (beginner). Within the goal
// tolerance it closes the gripper; when that does not grasp, it opens and tries again.
//
// Two ways to run: through the whole pipeline (ArbitrationController on the control loop
// and the Bullet simulation, the integration test), or on the reach task's transition alone
// (kinematic: thousands of runs a second, for statistics over seeds).
// Deterministic given the seeds.
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/arbitration/adaptive_arbitration.h"
#include "core/arbitration/arbitration_controller.h"
#include "core/arbitration/reach_agent.h"
#include "core/common/diagnostic.h"
#include "core/robot/robot_registry.h"
#include "core/session/session.h"
#include "core/sim/scene.h"
#include "core/study/participant_model.h"

namespace scs::study {

// The reach task's participant: its reaction times, error rate and axis preference
// (core/study/participant_model.h): builtin_participant(true), builtin_participant(false).
// Presses wrong and slow actions often, picks any axis that helps.
[[nodiscard]] ParticipantModel beginner_profile();
// Quick, mostly right, the best axis.
[[nodiscard]] ParticipantModel expert_profile();

class ScriptedUser {
 public:
  ScriptedUser(ParticipantModel profile, const arb::ReachTask& task, std::uint64_t seed);
  struct Press {
    DiscreteAction action = DiscreteAction::kPlusX;
    double delay_s = 0.0;
  };
  // The next press for the hand at p_WS and the goal at p_WG.
  [[nodiscard]] Press next(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& p_WG);
  [[nodiscard]] const ParticipantModel& profile() const { return profile_; }

 private:
  ParticipantModel profile_;
  arb::ReachTask task_;
  arb::GreedyReachAgent best_;
  std::mt19937_64 rng_;
};

struct ArbitrationStudyOptions {
  arb::ArbitrationMethod method = arb::ArbitrationMethod::kAdaptive;
  ParticipantModel user = expert_profile();
  std::uint64_t user_seed = 1;
  arb::ArbitrationSettings settings;  // its seed shuffles the goals and seeds the annealer
  ArbitrationControllerOptions controller;
  int max_steps_per_trial = 400;
  double timeout_s = 300.0;  // simulated, per trial (one goal)
  // Simulated, for the whole run (every goal): a goal gets what the earlier ones left.
  // 0: no limit but the per-goal one.
  double run_timeout_s = 0.0;
  double grasp_wait_s = 1.5;  // at the goal, the user holds "close" this long for a grasp
  // Called after every control tick of the whole pipeline (a study log samples the run
  // through it); it only looks, so the run is the same with or without it.
  std::function<void(const SampleRecord&, const ControlLoop&, const ArbitrationController&)>
      on_tick;
  // Called before every tick of the whole pipeline with the user's input (a study log
  // records the trial's input through it).
  std::function<void(const InputCommand&)> on_user_input;
  // Asked after every tick: true ends the run there (an experimenter's abort).
  std::function<bool()> stop;
};

struct ArbitrationStudyResult {
  bool success = false;
  std::string failure;  // empty on success
  std::string method, user, agent;
  std::vector<ArbitrationTrial> trials;
  std::vector<ArbitrationStepRecord> steps;
  double time_s = 0.0;  // simulated
  // The maximum over the run of 10-tick means of the contact force (whole pipeline only).
  double peak_contact_force_10ms_N = 0.0;
  [[nodiscard]] int total_steps() const;
  [[nodiscard]] int total_intervened() const;
  // Fig. 7 over all steps of the run: the mean of 1 - beta, and the share with beta != 1.
  [[nodiscard]] double robot_authority() const;
  [[nodiscard]] double intervention_share() const;
  [[nodiscard]] double assisted_fraction() const;  // steps the assistance changed
  [[nodiscard]] double completion_time_s() const;  // sum over trials
};

// Fig. 7 split by Algorithm 1's level: the steps with one e_x and their 1 - beta, to see
// where the assistance goes (docs/arbitration.md).
struct ExpertiseLevelStats {
  double e_x = 1.0;
  int steps = 0;
  int intervened = 0;                // beta != 1
  double robot_authority_sum = 0.0;  // sum of 1 - beta
};
// Adds `steps` to `levels` (one entry per e_x seen, highest first).
void add_by_expertise(const std::vector<ArbitrationStepRecord>& steps,
                      std::vector<ExpertiseLevelStats>& levels);

// The whole pipeline: table scene, robot, Bullet, ArbitrationController.
[[nodiscard]] Expected<ArbitrationStudyResult> run_arbitration_study(
    const Robot& robot, const Scene& scene, const ArbitrationStudyOptions& options,
    std::shared_ptr<const arb::ReachAgent> agent);
// On a headless session whose arbitration trial has started (Session::start_trial(): its
// method, settings, controller options and agent are the trial's; `options` gives the user,
// the limits and the callbacks). Each goal after the first on a fresh scene
// (Session::reset()).
[[nodiscard]] Expected<ArbitrationStudyResult> run_arbitration_study(
    Session& session, const ArbitrationStudyOptions& options);

// The kinematic runs' start and goals: the robot's home TCP and the goal objects' centres
// in the controller's (shuffled) order, from the same scene and robot.
struct KinematicReachSetup {
  Eigen::Vector3d p_WS0 = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> goals_W;
  std::vector<std::string> goal_names;
};
[[nodiscard]] Expected<KinematicReachSetup> kinematic_reach_setup(
    const Robot& robot, const Scene& scene, const ArbitrationStudyOptions& options);

// The reach task alone: from p_WS0 to each goal in turn (a trial ends when the goal is
// reached; the hand closes and opens instantly). Time = the user's delays + step_m /
// step_speed per step.
[[nodiscard]] ArbitrationStudyResult run_kinematic_arbitration_study(
    const std::vector<Eigen::Vector3d>& goals_W, const Eigen::Vector3d& p_WS0,
    const ArbitrationStudyOptions& options, const arb::ReachAgent& agent);

}  // namespace scs::study
