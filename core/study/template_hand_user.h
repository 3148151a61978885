#pragma once
// The scripted participant for a Shared Control Template driven by hand (the automaton
// off): it knows where the task goes next — the automaton's background plan towards the
// current state's next transition (SctController::ghost_x(), Fig. 5's grey arrow), which
// is the motion of the template's input mappings that makes progress — and pushes the
// stick that way as a person does: it looks again only after a reaction time drawn from
// its participant model (core/study/participant_model.h: reaction_time_s), holds what it
// chose in between, and with the model's error_rate pushes a wrong direction for that while.
// It never presses the autonomy button. Deterministic for a seed.
#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "core/study/participant_model.h"

namespace scs::study {

class TemplateHandUser {
 public:
  TemplateHandUser(ParticipantModel profile, std::uint64_t seed);
  // The stick's x for this tick, from the direction the task needs as last seen.
  [[nodiscard]] Eigen::Vector3d x(double t_s, const Eigen::Vector3d& wanted_x);

 private:
  ParticipantModel profile_;
  std::mt19937_64 rng_;
  double look_again_s_ = 0.0;
  Eigen::Vector3d held_ = Eigen::Vector3d::Zero();
};

}  // namespace scs::study
