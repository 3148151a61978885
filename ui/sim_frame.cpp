#include "ui/sim_frame.h"

namespace scs::ui {

render::FrameState frame_from_snapshot(const SimSnapshot& snapshot) {
  render::FrameState f;
  f.X_WL = snapshot.X_WL;
  f.X_WO = snapshot.X_WO;
  f.X_WT = snapshot.sample.X_WT;
  f.X_WT_target = snapshot.sample.X_WT_target;
  f.contact_points_W.reserve(snapshot.contacts.size());
  // The midpoint of the two witness points: on the surface for touching bodies.
  for (const ContactPoint& c : snapshot.contacts)
    f.contact_points_W.push_back(0.5 * (c.p_WA + c.p_WB));
  f.sim_time_s = snapshot.sample.t_s;
  return f;
}

render::FrameState frame_from_scene(const Scene& scene) {
  render::FrameState f;
  f.X_WO.reserve(scene.objects.size());
  for (const SceneObject& o : scene.objects) f.X_WO.push_back(o.X_WO);
  f.X_WT_target.reset();
  return f;
}

void add_task_overlay(const TaskStatus& task, render::FrameState* frame) {
  frame->overlay.insert(frame->overlay.end(), task.cues.begin(), task.cues.end());
  frame->automaton_arrows.insert(frame->automaton_arrows.end(), task.arrows.begin(),
                                 task.arrows.end());
}

}  // namespace scs::ui
