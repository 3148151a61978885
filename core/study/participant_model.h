#pragma once
// The synthetic participants of the headless studies as one family of models
// (docs/synthetic-participants.md): how quickly a participant reacts, how often they get
// it wrong, which axis they prefer, when they press the autonomy button and how they
// switch modes on the Shelf task. Every scripted user takes its parameters from one:
//   core/study/arbitration_study.h   the reach task's presses (reaction, error, axis);
//   core/study/template_hand_user.h  a template by hand (reaction, error);
//   core/study/direct_scripted_user.h the direct scheme (reaction, error, misjudgement);
//   core/study/condition_trial.cpp   the autonomy button's press (autonomy_button);
//   core/study/dof_scripted_user.h   the Shelf task (the `shelf` section: each seed draws
//                                    one participant from its ranges).
// Models are YAML files read as strictly as the protocols (every mistake
// `file:line:col: message (key.path)`); the presets `beginner` and `expert` ship as
// assets/participants/*.yaml and equal builtin_participant(), today's numbers.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"

namespace scs::study {

// A closed range [min, max] a quantity is drawn from uniformly (min == max: fixed).
struct UniformRange {
  double min = 0.0, max = 0.0;
  bool operator==(const UniformRange&) const = default;
};

// A reaction (a press after the previous one, a look after the last): with probability
// fast_probability within the fast range, else within the slow one, uniform in each.
struct ReactionTimeModel {
  double fast_probability = 0.9;
  UniformRange fast_s{0.02, 0.08};
  UniformRange slow_s{0.12, 0.35};
  // One draw from `rng`: the fast range or the slow one.
  [[nodiscard]] const UniformRange& pick(std::mt19937_64& rng) const;
  // Two draws from `rng`: the range (pick), then where in it.
  [[nodiscard]] double draw(std::mt19937_64& rng) const;
  bool operator==(const ReactionTimeModel&) const = default;
};

// Which of the correct presses a participant makes on the reach task.
enum class AxisPreference { kBest, kAnyHelpful };
[[nodiscard]] const char* axis_preference_name(AxisPreference a);

// The Shelf task's participant (classic modes, adaptive DoF): each seed draws one from the
// ranges (draw_dof_user). The mode-switching strategy: drive the controlled DoF while it
// helps (points within acos(helps_cos) of what is left and does more than helps_min_m),
// accept a shown suggestion pointing within acos(accept_cos) that helps accept_ratio times
// as much, else press "next mode".
struct ShelfParticipant {
  UniformRange press_interval_s{0.25, 0.4};  // the fastest presses follow this far apart
  double press_reaction_max_s = 0.3;         // each press U(0, this) after it is wanted
  double approach_height_jitter_m = 0.02;    // approach heights: ± this, uniform
  UniformRange helps_cos{0.2, 0.4};
  double helps_min_m = 0.004;  // in the mixture's metric
  UniformRange accept_cos{0.6, 0.8};
  UniformRange accept_ratio{1.5, 2.5};
  bool operator==(const ShelfParticipant&) const = default;
};

struct ParticipantModel {
  std::string name;  // the group a study log records; part of a batch run's key
  std::string description;
  // The press users (reach, template by hand, direct): each press or look after this.
  ReactionTimeModel reaction_time_s;
  double error_rate = 0.05;  // a press (look) is wrong with this probability
  AxisPreference axis_preference = AxisPreference::kBest;
  // After a template starts, the participant presses the autonomy button after this.
  UniformRange autonomy_press_delay_s{0.12, 0.35};
  double direct_misjudge_max_rad = 0.8;  // a wrong look of the direct user is off by up to this
  ShelfParticipant shelf;
  bool operator==(const ParticipantModel&) const = default;
};

// Today's two presets, the reference the shipped files equal: "beginner" or "expert".
[[nodiscard]] ParticipantModel builtin_participant(bool beginner);

[[nodiscard]] Expected<ParticipantModel> load_participant_string(const std::string& yaml,
                                                                 const std::string& source_name);
[[nodiscard]] Expected<ParticipantModel> load_participant_file(const std::string& path);

// assets/participants and the names of the presets there ("beginner", "expert").
[[nodiscard]] std::string participants_dir();
[[nodiscard]] std::vector<std::string> participant_preset_names();
// A participant file is named by a path (it has a '/' or ends in ".yaml"), a preset by its
// name.
[[nodiscard]] bool names_participant_file(const std::string& name_or_path);
// A preset by name (its shipped file), or the file at a path.
[[nodiscard]] Expected<ParticipantModel> resolve_participant(const std::string& name_or_path);

}  // namespace scs::study
