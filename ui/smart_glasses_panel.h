#pragma once
// The smart-glasses HUD (adaptive-dof §5, render/hud_overlay.h) as a small widget for a dock:
// feed it the tick's HudState through set_state() (render::hud_state() builds one from the
// DoF-mode controller); it repaints. The HUD keeps the glasses' 16:9 shape, centred and
// letterboxed in black, so it reads the same in any dock size.
#include <QRect>
#include <QSize>
#include <QWidget>

#include "render/hud_overlay.h"

namespace scs::ui {

class SmartGlassesPanel : public QWidget {
  Q_OBJECT

 public:
  explicit SmartGlassesPanel(QWidget* parent = nullptr);

  [[nodiscard]] const render::HudState& state() const { return state_; }
  // The rect paint_hud draws in (16:9, centred in the widget).
  [[nodiscard]] QRect hud_rect() const;
  [[nodiscard]] QSize sizeHint() const override { return {320, 180}; }
  [[nodiscard]] QSize minimumSizeHint() const override { return {160, 90}; }

 public Q_SLOTS:
  void set_state(const scs::render::HudState& state);

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  render::HudState state_;
};

}  // namespace scs::ui
