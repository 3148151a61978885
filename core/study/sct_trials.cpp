#include "core/study/sct_trials.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "core/control/control_loop.h"
#include "core/sct/sct_controller.h"
#include "core/sct/sct_yaml.h"
#include "core/session/session.h"

namespace scs::study {
namespace {

struct TaskSetup {
  std::vector<std::string> templates;  // run in turn, the automaton on in each
  std::string random_object;           // placed at random (empty: none)
  Eigen::Vector2d object_half_range_m = Eigen::Vector2d::Zero();  // in x, y
  std::string judged_object;                                      // whose pose the report gives
};

TaskSetup setup_for(TrialTask task) {
  switch (task) {
    case TrialTask::kPour:
      // §V-B: the mug at random on a bounded surface. The bottle is grasped first (by the
      // grasp template, also autonomous): the paper starts with it in the hand.
      return {{"grasp", "pour"}, "mug", {0.05, 0.05}, "mug"};
    case TrialTask::kGraspRelease:
      return {{"pick-and-place"}, "bottle", {0.04, 0.04}, "bottle"};
    case TrialTask::kDrawer:
    case TrialTask::kFarDrawer:  // the same template: the kitchen's drawer is the far one
      return {{"drawer-open"}, "", {0, 0}, "drawer"};
    case TrialTask::kPickAndPlace:
      return {{"pick-and-place"}, "", {0, 0}, "bottle"};
  }
  return {};
}

// Bullet reports pairs a little apart too: a start closer than this counts as touching.
constexpr double kStartClearance_m = 0.002;
// Pick-and-place (§V-B: "lift it a few centimeters, move down, release it"): the template
// lifts by 4 cm by itself; a bottle that never rose by half that was never picked up.
constexpr double kMinLift_m = 0.02;

double tilt_rad(const Eigen::Isometry3d& X_WO) {
  return std::acos(std::clamp(X_WO.linear()(2, 2), -1.0, 1.0));
}

std::string newtons(double f_N) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << f_N << " N";
  return s.str();
}

bool visited(const SctTrialOutcome& o, const std::string& state) {
  return std::find(o.states_visited.begin(), o.states_visited.end(), state) !=
         o.states_visited.end();
}

std::string judge_pour(const SctTrialOutcome& o) {
  // "No significant collision with the mug": it stays where it was, upright. The content
  // is transferred if the bottle went through the pouring state over it.
  if ((o.X_WO_final.translation() - o.X_WO_start.translation()).norm() > 0.01) {
    return "mug pushed";
  }
  if (tilt_rad(o.X_WO_final) > 0.1) return "mug tipped";
  if (!visited(o, "rotate_tip")) return "never poured";
  if (o.grasped_object != "bottle") return "bottle dropped";
  return "";
}

std::string judge_pick_and_place(const SctTrialOutcome& o) {
  // Picked up (lifted), put down standing on the table, the hand open and away. Where it
  // stands is the automaton's choice (the template has no place target: its carry state
  // moves the bottle in x, y and z); the rows report the final pose.
  if (!o.grasped_object.empty()) return "bottle not released";
  if (o.max_lift_m < kMinLift_m) return "bottle never lifted";
  if (tilt_rad(o.X_WO_final) > 0.1) return "bottle not upright";
  if (std::abs(o.X_WO_final.translation().z() - o.X_WO_start.translation().z()) > 0.01) {
    return "bottle not on the table";
  }
  return "";
}

std::string judge_drawer(const SctTrialOutcome& o) {
  const double opened_m = (o.X_WO_start.translation() - o.X_WO_final.translation()).norm();
  if (opened_m < 0.10) return "drawer opened only " + std::to_string(opened_m) + " m";
  return "";
}

// The hand starts at a random point of the box, in its home orientation. A start where the
// arm would be in or touching an object (the box may overlap the bottle or reach the
// shelf) is drawn again: the experimenter would not start a trial there either, and the
// first motion would push on it. Returns the number of draws, 0 if none was clear.
int place_hand(ControlLoop& loop, const Eigen::AlignedBox3d& box, std::mt19937_64& rng,
               Eigen::Vector3d* p_WT_start) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Isometry3d X_WT_home = loop.tcp_pose();
  const auto touches_an_object = [&] {
    for (const ContactPoint& c : loop.sim().contacts()) {
      const bool robot_object =
          (c.link_a >= 0 && c.object_b >= 0) || (c.link_b >= 0 && c.object_a >= 0);
      if (robot_object && c.distance_m < kStartClearance_m) return true;
    }
    return false;
  };
  // The hand is placed by the arm alone: a base or torso solved freely would be teleported
  // (into the table) and the coupled torso joint left off its coupling.
  IkOptions ik_options;
  if (const WholeBodyIk* whole_body = loop.whole_body_ik()) {
    const std::vector<int> arm_q = whole_body->moved_q_indices(false);
    for (const int qi : loop.ik().chain_q_indices()) {
      if (std::find(arm_q.begin(), arm_q.end(), qi) == arm_q.end()) ik_options.held_q.push_back(qi);
    }
  }
  for (int attempt = 0; attempt < 20; ++attempt) {
    Eigen::Isometry3d X_WT_start = X_WT_home;
    for (int axis = 0; axis < 3; ++axis) {
      X_WT_start.translation()[axis] =
          box.min()[axis] + u(rng) * (box.max()[axis] - box.min()[axis]);
    }
    *p_WT_start = X_WT_start.translation();
    const IkResult ik = loop.ik().solve(X_WT_start, loop.home(), loop.home(), ik_options);
    if (!ik.converged) continue;
    loop.sim().set_joint_positions(ik.q);
    loop.reset_target_to_actual();
    (void)loop.tick(Command{});  // contacts of the new configuration
    if (!touches_an_object()) {
      loop.reset_target_to_actual();
      return attempt + 1;
    }
  }
  return 0;
}

// Peaks over 10 ms windows: a 1 ms impulse is Bullet's, not a force a sensor would read.
class WindowPeak {
 public:
  void add(double value) {
    sum_ += value;
    if (++n_ == 10) {
      peak_ = std::max(peak_, sum_ / 10.0);
      sum_ = 0.0;
      n_ = 0;
    }
  }
  [[nodiscard]] double peak() const { return peak_; }

 private:
  double sum_ = 0.0, peak_ = 0.0;
  int n_ = 0;
};

}  // namespace

std::string judge_trial(const SctTrialOutcome& outcome, const SctTrialOptions& options) {
  if (!outcome.goal_reached) return "goal not reached";
  std::string failure;
  switch (outcome.task) {
    case TrialTask::kPour:
      failure = judge_pour(outcome);
      break;
    case TrialTask::kGraspRelease:
    case TrialTask::kPickAndPlace:
      failure = judge_pick_and_place(outcome);
      break;
    case TrialTask::kDrawer:
    case TrialTask::kFarDrawer:
      failure = judge_drawer(outcome);
      break;
  }
  if (failure.empty() && outcome.max_contact_force_N > options.max_contact_force_N) {
    failure = "contact force " + newtons(outcome.max_contact_force_N) + " over " +
              newtons(options.max_contact_force_N);
  }
  return failure;
}

const char* to_string(TrialTask task) {
  switch (task) {
    case TrialTask::kPour:
      return "pour";
    case TrialTask::kGraspRelease:
      return "grasp-release";
    case TrialTask::kDrawer:
      return "drawer";
    case TrialTask::kPickAndPlace:
      return "pick-and-place";
    case TrialTask::kFarDrawer:
      return "far-drawer";
  }
  return "?";
}

const char* default_scene(TrialTask task) {
  return task == TrialTask::kFarDrawer ? "kitchen" : "table";
}

double default_timeout_s(TrialTask task) { return task == TrialTask::kFarDrawer ? 120.0 : 60.0; }

std::optional<TrialTask> trial_task_from_name(std::string_view name) {
  for (TrialTask t : {TrialTask::kPour, TrialTask::kGraspRelease, TrialTask::kDrawer,
                      TrialTask::kPickAndPlace, TrialTask::kFarDrawer}) {
    if (name == to_string(t)) return t;
  }
  return std::nullopt;
}

std::optional<TrialTask> trial_task_for_template(std::string_view template_name,
                                                 std::string_view scene) {
  if (template_name == "pour") return TrialTask::kPour;
  if (template_name == "pick-and-place") return TrialTask::kGraspRelease;
  if (template_name == "drawer-open") {
    return scene == "kitchen" ? TrialTask::kFarDrawer : TrialTask::kDrawer;
  }
  return std::nullopt;
}

int SctTrialsReport::successes() const {
  return static_cast<int>(
      std::count_if(rows.begin(), rows.end(), [](const SctTrialResult& r) { return r.success; }));
}

namespace {

// One trial at a time on one headless Session: the scene afresh for each, the templates
// of the task in turn (the session's template sequence), the automaton on in each.
struct TrialRun {
  Session& session;
  const Scene& scene;
  const SctTrialOptions& options;
  const TaskSetup& setup;
  const SchemeSettings& settings;
  const TrialTickObserver& observer;

  Expected<SctTrialResult> run(int i) const {
    // Trial i's own stream: rerunning one trial alone reproduces it.
    std::mt19937_64 rng(options.seed * 1000003ULL + static_cast<std::uint64_t>(i));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    SctTrialResult row;
    row.index = i;

    auto trial_scene_ptr = std::make_shared<Scene>(scene);
    Scene& trial_scene = *trial_scene_ptr;
    if (!setup.random_object.empty()) {
      SceneObject& o =
          trial_scene
              .objects[static_cast<std::size_t>(trial_scene.object_index(setup.random_object))];
      o.X_WO.translation().x() += setup.object_half_range_m.x() * u(rng);
      o.X_WO.translation().y() += setup.object_half_range_m.y() * u(rng);
    }
    SctTrialOutcome outcome;
    outcome.task = options.task;
    outcome.X_WO_start = trial_scene.find(setup.judged_object)->X_WO;
    row.p_WO_target = outcome.X_WO_start.translation();

    ControlLoopOptions loop_options;
    loop_options.ik.seed = options.seed + static_cast<std::uint64_t>(i);
    loop_options.whole_body = options.whole_body;
    session.set_loop_options(loop_options);
    if (Expected<void> ok =
            session.set_scene(std::shared_ptr<const Scene>(trial_scene_ptr), scene.name);
        !ok) {
      return ok.error();
    }
    if (Expected<void> ok = session.start_trial({SchemeKind::kTemplate, "", {}}, settings); !ok) {
      return ok.error();
    }
    ControlLoop& loop = *session.loop();

    const Eigen::Vector3d p_home = loop.tcp_pose().translation();
    const Eigen::AlignedBox3d box = options.start_box_W.value_or(Eigen::AlignedBox3d(
        p_home - Eigen::Vector3d(0.08, 0.08, 0.04), p_home + Eigen::Vector3d(0.08, 0.08, 0.04)));
    row.start_draws = place_hand(loop, box, rng, &row.p_WT_start);
    if (row.start_draws == 0) {
      row.failure = "no start in the box clear of objects and within reach";
      return row;
    }
    const int judged = loop.sim().object_index(setup.judged_object);

    WindowPeak contact, grip;
    const long long max_ticks = std::llround(options.timeout_s / loop.sim().dt_s());
    long long tick = 0;
    outcome.goal_reached = true;
    for (std::size_t k = 0; k < settings.templates.size() && row.failure.empty(); ++k) {
      Expected<bool> started = session.next_template();
      if (!started) return started.error();
      SctController& sct = *session.trial().sct;
      sct.set_autonomy(true);
      outcome.states_visited.push_back(sct.engine().templ().states[sct.engine().state()].name);
      bool reached = false;
      while (tick < max_ticks) {
        const Command command = sct.next_command(tick, loop.sim().time_s(), loop);
        if (sct.last().entered) {
          outcome.states_visited.push_back(sct.engine().templ().states[sct.last().state].name);
        }
        const SampleRecord sample = session.tick_with(command);
        ++tick;
        if (observer) observer(i, loop, sample);
        for (const SimEvent& e : sample.events) {
          if (e.kind == SimEvent::Kind::kStateRestored)
            row.failure = "physics blew up: " + e.message;
        }
        contact.add(
            std::max(loop.sim().contact_force_W().norm(), loop.sim().body_contact_force_N()));
        grip.add(loop.sim().grip_force_N());
        outcome.max_lift_m =
            std::max(outcome.max_lift_m, loop.sim().object_pose(judged).translation().z() -
                                             outcome.X_WO_start.translation().z());
        if (!row.failure.empty()) break;
        if (sct.last().goal_reached) {
          reached = true;
          break;
        }
      }
      row.final_state =
          sct.engine().templ().name + "/" + sct.engine().templ().states[sct.engine().state()].name;
      if (!reached) outcome.goal_reached = false;
      if (!reached && row.failure.empty()) row.failure = "timeout in " + row.final_state;
    }
    row.time_s = loop.sim().time_s();
    row.max_contact_force_N = contact.peak();
    row.max_grip_force_N = grip.peak();
    outcome.max_contact_force_N = row.max_contact_force_N;
    outcome.grasped_object = loop.sim().grasped_object_name();
    outcome.X_WO_final = loop.sim().object_pose(judged);
    row.p_WO_final = outcome.X_WO_final.translation();
    row.object_tilt_final_rad = tilt_rad(outcome.X_WO_final);
    if (row.failure.empty()) row.failure = judge_trial(outcome, options);
    row.success = row.failure.empty();
    return row;
  }
};

}  // namespace

Expected<SctTrialsReport> run_trials(const Robot& robot, const Scene& scene,
                                     const SctTrialOptions& options,
                                     const std::function<void(int, int)>& progress,
                                     const TrialTickObserver& observer) {
  const TaskSetup setup = setup_for(options.task);
  std::vector<sct::Template> templates;
  for (const std::string& name : setup.templates) {
    Expected<sct::Template> t = sct::resolve_template(name);
    if (!t) return t.error();
    templates.push_back(std::move(t.value()));
  }
  for (const std::string& name : {setup.random_object, setup.judged_object}) {
    if (!name.empty() && scene.find(name) == nullptr) {
      return Diagnostic{"", 0, 0,
                        "scene '" + scene.name + "' has no object '" + name + "' for the " +
                            to_string(options.task) + " task",
                        ""};
    }
  }
  SessionOptions headless;
  headless.driving = SessionOptions::Driving::kHeadless;
  Session session(std::make_shared<InputPipeline>(), headless);
  if (Expected<void> ok = session.set_robot(robot, robot.spec.id); !ok) return ok.error();
  SchemeSettings settings;
  settings.templates = std::move(templates);
  settings.sct.robot_aware_loss = options.manipulability;  // beyond the paper
  settings.sct.escape_blocked = options.escape_blocked;

  const TrialRun trial{session, scene, options, setup, settings, observer};
  SctTrialsReport report;
  report.task = options.task;
  for (int n = 0; n < options.trials; ++n) {
    Expected<SctTrialResult> row = trial.run(options.first_trial + n);
    if (!row) return row.error();
    report.rows.push_back(std::move(row.value()));
    if (progress) progress(n + 1, options.trials);
  }
  return report;
}

nlohmann::json trial_row_json(const SctTrialResult& row) {
  const auto xyz = [](const Eigen::Vector3d& p) { return nlohmann::json{p.x(), p.y(), p.z()}; };
  return {{"trial", row.index},
          {"start_xyz", xyz(row.p_WT_start)},
          {"start_draws", row.start_draws},
          {"object_xyz", xyz(row.p_WO_target)},
          {"object_final_xyz", xyz(row.p_WO_final)},
          {"object_final_tilt_rad", row.object_tilt_final_rad},
          {"final_state", row.final_state},
          {"max_contact_force_N", row.max_contact_force_N},
          {"max_grip_force_N", row.max_grip_force_N}};
}

}  // namespace scs::study
