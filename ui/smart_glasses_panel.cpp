#include "ui/smart_glasses_panel.h"

#include <QPaintEvent>
#include <QPainter>
#include <QPalette>

namespace scs::ui {

SmartGlassesPanel::SmartGlassesPanel(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("smart_glasses_panel"));
  setAccessibleName(tr("Smart-glasses display"));
  setToolTip(
      tr("What the participant's smart glasses show: the controlled DoF in the centre, "
         "a new suggestion highlighted on the side, the mode list while a cardinal mode "
         "is driven"));
  setAutoFillBackground(false);
  setAttribute(Qt::WA_OpaquePaintEvent);  // paintEvent fills every pixel
}

QRect SmartGlassesPanel::hud_rect() const {
  const QRect r = rect();
  // The largest 16:9 rect that fits (the glasses' display, Google Glass 640x360).
  int w = r.width(), h = w * 9 / 16;
  if (h > r.height()) {
    h = r.height();
    w = h * 16 / 9;
  }
  return {r.left() + (r.width() - w) / 2, r.top() + (r.height() - h) / 2, w, h};
}

namespace {

bool same_hud(const render::HudState& a, const render::HudState& b) {
  return a.adaptive == b.adaptive && a.current_E == b.current_E && a.suggested_E == b.suggested_E &&
         a.modes == b.modes && a.active_mode == b.active_mode &&
         a.gripper_opening == b.gripper_opening && a.holding == b.holding &&
         a.mode_switches == b.mode_switches && a.selection_gestures == b.selection_gestures &&
         a.goal == b.goal && a.goal_colour == b.goal_colour;
}

}  // namespace

void SmartGlassesPanel::set_state(const scs::render::HudState& state) {
  // Repainted only when the picture changes: the window refreshes it at the input rate.
  if (same_hud(state, state_)) return;
  state_ = state;
  update();
}

void SmartGlassesPanel::paintEvent(QPaintEvent* /*event*/) {
  QPainter p(this);
  p.fillRect(rect(), render::kHudBackground);
  render::paint_hud(p, hud_rect(), state_);
}

}  // namespace scs::ui
