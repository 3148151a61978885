#pragma once
// A Shared Control Template as the runner's command source: the SctController is built
// lazily on the sim thread for the loop it ticks (and again after a runner reset, which
// builds a new ControlLoop). If the template cannot run in this scene the robot holds
// still and status() says why. Qt-free; status() may be read from any thread.
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/common/overlay_shape.h"
#include "core/control/command_source.h"
#include "core/control/sct_controller.h"
#include "core/input/input_pipeline.h"
#include "core/sct/sct_engine.h"
#include "core/sct/sct_template.h"

namespace scs {

struct TaskStatus {
  std::string template_name;
  std::vector<std::string> states;
  int current = -1;  // index into states; -1 = not running (yet)
  int goal = -1;
  bool goal_reached = false;
  bool user_silenced = false;  // an automatic motion runs (alignment): input is ignored
  std::vector<sct::TransitionStatus> transitions;  // of the current state
  // The current state's active constraints at H_t, in W (sct/manifold_cues.h): what the
  // viewport draws as the manifold. Empty while not running.
  std::vector<OverlayShape> cues;
  std::string error;       // the controller could not be created
  std::int64_t ticks = 0;  // ticks run with this template
};

class TemplateCommandSource final : public CommandSource {
 public:
  TemplateCommandSource(sct::Template t, std::shared_ptr<InputPipeline> pipeline);

  [[nodiscard]] Command next_command(std::int64_t tick, double t_s,
                                     const ControlLoop& loop) override;
  void idle(double t_s) override;

  [[nodiscard]] TaskStatus status() const;
  [[nodiscard]] const sct::Template& definition() const { return template_def_; }

 private:
  sct::Template template_def_;
  std::shared_ptr<InputPipeline> pipeline_;
  // Sim thread only.
  std::unique_ptr<SctController> controller_;
  const ControlLoop* loop_ = nullptr;  // the loop controller_ (or error) was made for
  std::string error_;
  double last_sim_t_s_ = 0.0;  // a step back in time is a reset too (address reuse)

  mutable std::mutex mutex_;
  TaskStatus status_;  // guarded by mutex_
};

}  // namespace scs
