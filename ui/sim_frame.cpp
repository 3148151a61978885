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

namespace {

bool same_poses(const std::vector<Eigen::Isometry3d>& a, const std::vector<Eigen::Isometry3d>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].matrix() != b[i].matrix()) return false;
  }
  return true;
}

bool same_shapes(const std::vector<OverlayShape>& a, const std::vector<OverlayShape>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].kind != b[i].kind || a[i].X_WS.matrix() != b[i].X_WS.matrix() ||
        a[i].size != b[i].size || a[i].rgba != b[i].rgba) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool same_picture(const render::FrameState& a, const render::FrameState& b) {
  if (a.X_WT.matrix() != b.X_WT.matrix() ||
      a.X_WT_target.has_value() != b.X_WT_target.has_value()) {
    return false;
  }
  if (a.X_WT_target && a.X_WT_target->matrix() != b.X_WT_target->matrix()) return false;
  return same_poses(a.X_WL, b.X_WL) && same_poses(a.X_WO, b.X_WO) &&
         a.contact_points_W == b.contact_points_W && same_shapes(a.overlay, b.overlay) &&
         same_shapes(a.automaton_arrows, b.automaton_arrows) &&
         same_shapes(a.dof_arrows, b.dof_arrows);
}

void add_task_overlay(const TaskStatus& task, render::FrameState* frame) {
  frame->overlay.insert(frame->overlay.end(), task.cues.begin(), task.cues.end());
  frame->automaton_arrows.insert(frame->automaton_arrows.end(), task.arrows.begin(),
                                 task.arrows.end());
}

}  // namespace scs::ui
