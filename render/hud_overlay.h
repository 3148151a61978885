#pragma once
// The smart-glasses HUD of adaptive DoF control (adaptive-dof-heuristic-behaviors §5, Fig. 1
// top right): a small monocular-glasses panel, high contrast (green and white on black),
// minimal. The DoF controlled now in the centre, the new suggestion highlighted on the side,
// DoFs as simplified 3-D arrows, the cardinal mode list while a cardinal mode is driven, the
// gripper state and the trial's counters. It must read at a glance.
//
// Arrows are drawn from the end-effector's perspective: a fixed oblique "EE view" looking
// along E's +z from behind the hand, E's x to the right, y down (a camera's convention, so
// the wrist camera's image and the arrows agree), z receding up-right at half length. A
// translation is a straight arrow; a rotation is a curved arrow (3/4 of a circle, right-
// handed) about its axis, with the axis drawn thin; the gripper part is a pinch (two
// heads closing along y). A DoF mixing parts shows each, scaled by its share.
//
// QPainter only (no widgets): ui/smart_glasses_panel.h puts it in a dock; the same function
// can paint into a QImage for a log or a screenshot.
#include <QColor>
#include <QPainter>
#include <QRect>
#include <QString>
#include <QStringList>
#include <vector>

#include "core/adaptive_dof/dof_command_source.h"
#include "core/adaptive_dof/dof_modes.h"
#include "core/adaptive_dof/motion.h"

namespace scs::render {

struct HudState {
  bool adaptive = false;                  // the adaptive scheme (else classic)
  std::vector<adof::Motion> current_E;    // the controlled DoF's columns (unit, in E)
  std::vector<adof::Motion> suggested_E;  // shown on the side; empty: no suggestion shown
  QStringList modes;                      // the cardinal modes' names
  int active_mode = -1;                   // driven cardinal mode; -1: the adaptive DoF
  double gripper_opening = 1.0;           // 0 closed .. 1 open
  bool holding = false;                   // an object between the fingers
  int mode_switches = 0;                  // this trial's counters (Figs. 6-7)
  int selection_gestures = 0;
  // Adaptive arbitration: the reach goal the system pursues now, in its scene colour, in
  // the centre (no DoFs, modes or counters then). Empty: a DoF scheme's HUD.
  QString goal;
  QColor goal_colour;
};

// What the lead's tick hands over: the controller's DoFs (the suggestion only when
// suggestion_shown()), mode list and counters, plus the gripper from the simulation.
[[nodiscard]] HudState hud_state(const adof::DofModeController& controller, double gripper_opening,
                                 bool holding);

// The HUD of a DoF-control status (what the Control Modes dock and the participant's
// glasses show alike); an empty HudState while it has no mode logic.
[[nodiscard]] HudState hud_state(const DofControlStatus& status);
// The HUD of adaptive arbitration: the goal (scene rgba) and the gripper.
[[nodiscard]] HudState reach_hud_state(const std::string& goal, const Eigen::Vector4d& rgba,
                                       double gripper_opening, bool holding);

// Where paint_hud draws, for a panel rect (tests read pixels in these).
struct HudLayout {
  QRect panel;
  QRect status;    // top left: "ADAPTIVE" / "FALLBACK" / "CLASSIC"
  QRect counters;  // top right: "sw 3  sel 5"
  QRect centre;    // the controlled DoF
  QRect side;      // the suggestion, framed and highlighted
  QRect modes;     // bottom: the cardinal mode list
  QRect gripper;   // bottom right: the fingers
};
[[nodiscard]] HudLayout hud_layout(const QRect& panel);

// The palette, so tests and docs name the same colours.
inline const QColor kHudBackground(0, 0, 0);
inline const QColor kHudCurrent(60, 255, 110);    // bright green
inline const QColor kHudSuggested(255, 214, 20);  // bright yellow: the highlight
inline const QColor kHudText(255, 255, 255);
inline const QColor kHudDim(70, 90, 75);  // the frame, axes: present, not loud

// The mode list's labels as drawn (empty while the adaptive DoF is driven).
[[nodiscard]] QStringList hud_mode_labels(const HudState& state);
// The status word as drawn: "ADAPTIVE", "FALLBACK", "CLASSIC" or "GOAL".
[[nodiscard]] QString hud_status_text(const HudState& state);

void paint_hud(QPainter& painter, const QRect& panel, const HudState& state);

}  // namespace scs::render
