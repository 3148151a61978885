#pragma once
// Core snapshots -> render::FrameState: the one place the sim's types meet the
// renderer's, so neither layer knows the other.
#include "core/control/realtime_runner.h"
#include "core/sct/template_command_source.h"
#include "core/sim/scene.h"
#include "render/frame_state.h"

namespace scs::ui {

[[nodiscard]] render::FrameState frame_from_snapshot(const SimSnapshot& snapshot);
// A scene without a robot (none loaded yet): objects at the poses of the scene file.
[[nodiscard]] render::FrameState frame_from_scene(const Scene& scene);
// Whether two frames draw the same picture (everything but the sim time, which no frame
// shows): a still robot in a still scene needs no new frame.
[[nodiscard]] bool same_picture(const render::FrameState& a, const render::FrameState& b);
// The running template's manifold cues as the frame's overlay, and the automaton's command
// arrows as its automaton_arrows (none while it does not run).
void add_task_overlay(const TaskStatus& task, render::FrameState* frame);

}  // namespace scs::ui
