#include "core/input/input_pipeline.h"

#include <algorithm>

namespace scs {
namespace {

constexpr std::size_t kMaxQueued = 256;  // UI-bound queues, if the UI stops reading

}  // namespace

void InputPipeline::add_source(std::shared_ptr<InputSource> source) {
  const std::lock_guard lock(config_mutex_);
  sources_.push_back(std::move(source));
}

void InputPipeline::remove_source(const InputSource* source) {
  const std::lock_guard lock(config_mutex_);
  std::erase_if(sources_, [&](const auto& s) { return s.get() == source; });
}

void InputPipeline::set_bindings(std::vector<Bindings> bindings) {
  const std::lock_guard lock(config_mutex_);
  bindings_ = std::move(bindings);
  bindings_changed_ = true;
}

std::vector<Bindings> InputPipeline::bindings() const {
  const std::lock_guard lock(config_mutex_);
  return bindings_;
}

void InputPipeline::set_recorder(std::shared_ptr<InputRecorder> recorder) {
  const std::lock_guard lock(config_mutex_);
  recorder_ = std::move(recorder);
}

InputFrame InputPipeline::poll_sources(std::int64_t tick, double t_s) {
  std::vector<std::shared_ptr<InputSource>> sources;
  {
    const std::lock_guard lock(config_mutex_);
    sources = sources_;
  }
  InputFrame frame;
  frame.tick = tick;
  for (const auto& s : sources) s->poll(tick, t_s, frame);
  std::stable_sort(frame.devices.begin(), frame.devices.end(),
                   [](const DeviceState& a, const DeviceState& b) { return a.id < b.id; });
  return frame;
}

InputCommand InputPipeline::step(std::int64_t tick, double t_s) {
  std::shared_ptr<InputRecorder> recorder;
  {
    const std::lock_guard lock(config_mutex_);
    if (bindings_changed_ || mappers_.size() != bindings_.size()) {
      mappers_.clear();
      for (const Bindings& b : bindings_) mappers_.emplace_back(b);
      bindings_changed_ = false;
    }
    recorder = recorder_;
  }
  InputFrame frame = poll_sources(tick, t_s);
  frame.edges_reset = idle_since_step_;
  idle_since_step_ = false;
  idle_mappers_.clear();
  if (recorder) recorder->write(frame);

  std::vector<InputCommand> commands;
  commands.reserve(mappers_.size());
  for (InputMapper& m : mappers_) commands.push_back(m.apply(frame));
  InputCommand command = merge_commands(commands, tick);
  publish(frame, command, false);
  return command;
}

void InputPipeline::poll_idle(double t_s) {
  std::int64_t tick = 0;
  {
    const std::lock_guard lock(status_mutex_);
    tick = status_.frame.tick;
  }
  InputFrame frame = poll_sources(tick, t_s);
  if (!idle_since_step_) {
    // Copies carry the live edge state: the control that paused is still held, no press.
    idle_mappers_ = mappers_;
    idle_since_step_ = true;
  }
  std::vector<InputCommand> commands;
  for (InputMapper& m : idle_mappers_) commands.push_back(m.apply(frame));
  InputCommand command = merge_commands(commands, tick);
  publish(frame, command, true);
}

void InputPipeline::publish(const InputFrame& frame, const InputCommand& command, bool idle) {
  const std::lock_guard lock(status_mutex_);
  status_.frame = frame;
  status_.command = command;
  status_.bindings.clear();
  status_.active_devices.clear();
  for (const InputMapper& m : idle ? idle_mappers_ : mappers_) {
    status_.bindings.push_back(m.bindings().name);
    status_.active_devices.push_back(m.active_device());
  }
  if (!idle) ++status_.steps;
  for (const InputNotice& n : command.notices) notices_.push_back(n);
  for (int a = 0; a < kActionCount; ++a) {
    if (command.pressed[static_cast<std::size_t>(a)]) pressed_.push_back(static_cast<Action>(a));
  }
  while (notices_.size() > kMaxQueued) notices_.pop_front();
  while (pressed_.size() > kMaxQueued) pressed_.pop_front();
}

InputStatus InputPipeline::status() const {
  const std::lock_guard lock(status_mutex_);
  return status_;
}

std::vector<InputNotice> InputPipeline::take_notices() {
  const std::lock_guard lock(status_mutex_);
  std::vector<InputNotice> out(notices_.begin(), notices_.end());
  notices_.clear();
  return out;
}

std::vector<Action> InputPipeline::take_pressed_actions() {
  const std::lock_guard lock(status_mutex_);
  std::vector<Action> out(pressed_.begin(), pressed_.end());
  pressed_.clear();
  return out;
}

}  // namespace scs
