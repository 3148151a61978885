#pragma once
// A participant driving the direct scheme (the stick's deflection is the TCP's velocity,
// core/control/teleop.h) through the reach-and-grasp task: it looks at the hand and the
// goal cube and sets the stick in proportion to what is left, full deflection from
// kFullDeflection_m on, and holds it there until its next look, which comes after a
// reaction time of its participant model (core/study/participant_model.h: fast or slow, as
// the arbitration users press). With the model's error_rate a look misjudges the direction
// (the wanted motion turned by up to its direct_misjudge_max_rad about a random axis): the
// next look corrects it. It goes above the cube first, lined up, then down onto it; there it lets
// go of the stick and closes the hand; when no grasp comes within grasp_wait_s it opens
// again and looks anew. Deterministic for a seed.
#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "core/input/input_mapper.h"
#include "core/study/participant_model.h"

namespace scs::study {

class DirectScriptedUser {
 public:
  static constexpr double kFullDeflection_m = 0.1;  // the stick's gain: full speed from here
  static constexpr double kAbove_m = 0.08;          // the approach height over the cube
  static constexpr double kLinedUp_m = 0.01;        // over the cube within this: go down
  static constexpr double kAt_m = 0.008;            // at the cube within this: close

  DirectScriptedUser(ParticipantModel profile, std::uint64_t seed, double grasp_wait_s = 1.5);
  // The stick and buttons at t_s for the hand's TCP at p_WT and the cube's centre at p_WG.
  [[nodiscard]] InputCommand act(double t_s, const Eigen::Vector3d& p_WT,
                                 const Eigen::Vector3d& p_WG);
  // A new goal (a fresh scene): the next look comes at once, from above.
  void next_goal();
  [[nodiscard]] int looks() const { return looks_; }

 private:
  // The stick it sets now, and how long until its next look.
  struct Look {
    Eigen::Vector3d x;
    double delay_s;
  };
  [[nodiscard]] Look look(const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_WG);

  ParticipantModel profile_;
  double grasp_wait_s_;
  std::mt19937_64 rng_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();  // the stick as last set
  double next_look_s_ = 0.0;
  bool descending_ = false;      // lined up over the cube, going down
  double closing_since_s_ = -1;  // at the cube, holding "close" since
  int looks_ = 0;
};

}  // namespace scs::study
