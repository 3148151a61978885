#include "render/hud_overlay.h"

#include <Eigen/Geometry>
#include <QFont>
#include <QFontMetricsF>
#include <QPainterPath>
#include <QPen>
#include <QPointF>
#include <QPolygonF>
#include <QRectF>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace scs::render {

namespace {

// The oblique "EE view": x right, y down, z (away from the viewer) up-right, shortened.
constexpr double kDepthScale = 0.55;
constexpr double kDepthAngleRad = 35.0 * std::numbers::pi / 180.0;
// A part shorter than this in the unit DoF is left out (as in the 3-D view's arrows).
constexpr double kMinPart = 0.2;

QPointF ee_view(const Eigen::Vector3d& p_E) {
  return {p_E.x() + kDepthScale * std::cos(kDepthAngleRad) * p_E.z(),
          p_E.y() - kDepthScale * std::sin(kDepthAngleRad) * p_E.z()};
}

double length(const QPointF& p) { return std::hypot(p.x(), p.y()); }

void draw_head(QPainter& p, const QPointF& tip, QPointF dir, double size, const QColor& c) {
  const double n = length(dir);
  if (n < 1e-9) return;
  dir /= n;
  const QPointF side(-dir.y(), dir.x());
  const QPointF base = tip - size * dir;
  QPolygonF head;
  head << tip << base + 0.55 * size * side << base - 0.55 * size * side;
  p.setPen(Qt::NoPen);
  p.setBrush(c);
  p.drawPolygon(head);
}

// One DoF (a unit Motion in E) around `centre`, `scale` pixels per unit.
void draw_dof(QPainter& p, const QPointF& centre, double scale, const adof::Motion& dof,
              const QColor& colour, double width) {
  if (!dof.allFinite() || dof.norm() < 1e-9) return;
  const adof::Motion d = dof.normalized();
  const double head = 3.2 * width;
  QPen pen(colour, width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin);

  const Eigen::Vector3d v = adof::translation_of(d);
  if (v.norm() >= kMinPart) {
    const QPointF dir = ee_view(v.normalized());
    const double share = std::max(0.5, v.norm());
    if (length(dir) < 0.2) {
      // Straight into the view: the "arrow seen from behind" ring with its tail cross.
      p.setPen(pen);
      p.setBrush(Qt::NoBrush);
      const double r = 0.25 * scale * share;
      p.drawEllipse(centre, r, r);
      p.drawLine(centre + QPointF(-0.6 * r, -0.6 * r), centre + QPointF(0.6 * r, 0.6 * r));
      p.drawLine(centre + QPointF(-0.6 * r, 0.6 * r), centre + QPointF(0.6 * r, -0.6 * r));
    } else {
      const QPointF tip = centre + scale * share * dir / length(dir) * std::min(1.0, length(dir));
      p.setPen(pen);
      p.drawLine(centre, tip - 0.8 * head * (tip - centre) / length(tip - centre));
      draw_head(p, tip, tip - centre, head, colour);
    }
  }

  const Eigen::Vector3d w = adof::rotation_of(d);
  if (w.norm() >= kMinPart) {
    const Eigen::Vector3d a = w.normalized();
    const Eigen::Vector3d t =
        std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d e1 = a.cross(t).normalized(), e2 = a.cross(e1);
    const double r = 0.6 * std::max(0.6, w.norm());
    // The axis, thin, so "about what" reads too.
    p.setPen(QPen(colour, std::max(1.0, 0.35 * width), Qt::DashLine));
    p.drawLine(centre - 0.9 * r * scale * ee_view(a), centre + 1.15 * r * scale * ee_view(a));
    // 3/4 of the circle about a, right-handed (e1 towards e2 = a x e1).
    constexpr int kSamples = 40;
    const double sweep = 1.5 * std::numbers::pi;
    QPolygonF arc;
    for (int i = 0; i <= kSamples; ++i) {
      const double th = sweep * i / kSamples;
      arc << centre + r * scale * ee_view(std::cos(th) * e1 + std::sin(th) * e2);
    }
    p.setPen(pen);
    p.setBrush(Qt::NoBrush);
    p.drawPolyline(arc.constData(), static_cast<int>(arc.size()) - 2);  // the head covers the end
    const Eigen::Vector3d tangent = -std::sin(sweep) * e1 + std::cos(sweep) * e2;
    draw_head(p, arc.back(), ee_view(tangent), head, colour);
  }

  if (std::abs(d[adof::kGripper]) >= kMinPart) {
    // A pinch: two heads closing on the centre along E's y (the fingers).
    const double gap = 0.18 * scale, reach = 0.8 * scale;
    p.setPen(pen);
    p.drawLine(centre + QPointF(0, -reach), centre + QPointF(0, -gap - head));
    p.drawLine(centre + QPointF(0, reach), centre + QPointF(0, gap + head));
    draw_head(p, centre + QPointF(0, -gap), QPointF(0, 1), head, colour);
    draw_head(p, centre + QPointF(0, gap), QPointF(0, -1), head, colour);
  }
}

void draw_dofs(QPainter& p, const QRect& region, const std::vector<adof::Motion>& dofs,
               const QColor& colour) {
  const QPointF centre = QRectF(region).center();
  const double scale = 0.48 * std::min(region.width(), region.height());
  const double width = std::max(2.0, 0.06 * std::min(region.width(), region.height()));
  for (std::size_t j = 0; j < dofs.size(); ++j) {
    // The second input's DoF a little thinner: which axis drives which arrow.
    draw_dof(p, centre, scale, dofs[j], colour, j == 0 ? width : 0.7 * width);
  }
}

QFont hud_font(const QPainter& p, double pixel_size, bool bold) {
  QFont f = p.font();
  f.setPixelSize(std::max(6, static_cast<int>(std::lround(pixel_size))));
  f.setBold(bold);
  return f;
}

void draw_gripper(QPainter& p, const QRect& r, double opening, bool holding) {
  const QRectF box = QRectF(r).adjusted(2, 2, -2, -2);
  const double w = std::max(1.5, 0.12 * box.width());
  const double gap = std::clamp(opening, 0.0, 1.0) * (box.width() - 2.0 * w);
  const double cx = box.center().x();
  p.setPen(Qt::NoPen);
  p.setBrush(kHudText);
  const double top = box.top() + 0.25 * box.height();
  // Palm, then two fingers `gap` apart.
  p.drawRect(QRectF(cx - 0.5 * gap - w, box.top(), gap + 2.0 * w, 0.25 * box.height()));
  p.drawRect(QRectF(cx - 0.5 * gap - w, top, w, box.bottom() - top));
  p.drawRect(QRectF(cx + 0.5 * gap, top, w, box.bottom() - top));
  if (holding) {
    const double rr = std::max(1.5, std::min(0.5 * gap, 0.3 * box.height()));
    p.drawEllipse(QPointF(cx, top + 0.55 * (box.bottom() - top)), rr, rr);
  }
}

// Adaptive arbitration: the goal as a swatch of its colour with its name beside it, across
// the centre and the side (the goal is all there is to read).
void paint_goal(QPainter& p, const HudLayout& l, const HudState& state) {
  const QRect area = l.centre.united(l.side);
  const int side = std::min(area.height(), area.width() / 3);
  const QRect swatch(area.left(), area.top() + (area.height() - side) / 2, side, side);
  p.setPen(QPen(kHudText, std::max(1.5, 0.02 * l.panel.height())));
  p.setBrush(state.goal_colour);
  p.drawRoundedRect(QRectF(swatch).adjusted(2, 2, -2, -2), 4, 4);
  p.setFont(hud_font(p, 0.3 * side, true));
  p.setPen(kHudText);
  p.drawText(area.adjusted(side + 8, 0, 0, 0), Qt::AlignLeft | Qt::AlignVCenter | Qt::TextWordWrap,
             state.goal);
}

}  // namespace

HudState hud_state(const adof::DofModeController& controller, double gripper_opening,
                   bool holding) {
  HudState s;
  s.adaptive = controller.scheme() == adof::DofScheme::kAdaptive;
  for (const adof::Motion& col : controller.controlled().columns()) s.current_E.push_back(col);
  if (controller.suggestion_shown()) {
    for (const adof::Motion& col : controller.suggestion().columns()) {
      s.suggested_E.push_back(col);
    }
  }
  for (const adof::CardinalMode& m : controller.modes()) {
    s.modes << QString::fromStdString(m.name);
  }
  s.active_mode = controller.cardinal_index();
  s.gripper_opening = gripper_opening;
  s.holding = holding;
  s.mode_switches = controller.counters().mode_switches;
  s.selection_gestures = controller.counters().selection_gestures;
  return s;
}

HudState hud_state(const DofControlStatus& status) {
  if (!status.modes) return {};
  return hud_state(*status.modes, status.gripper_opening, status.holding);
}

HudState reach_hud_state(const std::string& goal, const Eigen::Vector4d& rgba,
                         double gripper_opening, bool holding) {
  HudState s;
  s.goal = QString::fromStdString(goal);
  s.goal_colour = QColor::fromRgbF(static_cast<float>(rgba[0]), static_cast<float>(rgba[1]),
                                   static_cast<float>(rgba[2]));
  s.gripper_opening = gripper_opening;
  s.holding = holding;
  return s;
}

HudLayout hud_layout(const QRect& panel) {
  HudLayout l;
  l.panel = panel;
  const int m = std::max(2, panel.height() / 25);
  const int top_h = std::max(10, panel.height() * 15 / 100);
  const int bottom_h = std::max(12, panel.height() * 18 / 100);
  const QRect inner = panel.adjusted(m, m, -m, -m);
  l.status = QRect(inner.left(), inner.top(), inner.width() / 2, top_h);
  l.counters = QRect(inner.left() + inner.width() / 2, inner.top(),
                     inner.width() - inner.width() / 2, top_h);
  const int mid_top = inner.top() + top_h + m;
  const int mid_h = inner.height() - top_h - bottom_h - 2 * m;
  const int centre_w = inner.width() * 62 / 100;
  l.centre = QRect(inner.left(), mid_top, centre_w, mid_h);
  l.side = QRect(inner.left() + centre_w + m, mid_top, inner.width() - centre_w - m, mid_h);
  const int grip_w = std::max(10, bottom_h);
  const int bottom_top = inner.bottom() - bottom_h + 1;
  l.gripper = QRect(inner.right() - grip_w + 1, bottom_top, grip_w, bottom_h);
  l.modes = QRect(inner.left(), bottom_top, inner.width() - grip_w - m, bottom_h);
  return l;
}

QStringList hud_mode_labels(const HudState& state) {
  if (state.active_mode < 0) return {};  // the adaptive DoF: no list to skim
  return state.modes;
}

QString hud_status_text(const HudState& state) {
  if (!state.goal.isEmpty()) return QStringLiteral("GOAL");
  if (!state.adaptive) return QStringLiteral("CLASSIC");
  return state.active_mode < 0 ? QStringLiteral("ADAPTIVE") : QStringLiteral("FALLBACK");
}

void paint_hud(QPainter& p, const QRect& panel, const HudState& state) {
  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setRenderHint(QPainter::TextAntialiasing, true);
  const HudLayout l = hud_layout(panel);
  p.fillRect(panel, kHudBackground);
  p.setPen(QPen(kHudDim, 1.0));
  p.setBrush(Qt::NoBrush);
  p.drawRoundedRect(QRectF(panel).adjusted(0.5, 0.5, -0.5, -0.5), 4, 4);

  // Top: the scheme, the counters.
  const double text_px = 0.8 * l.status.height();
  p.setFont(hud_font(p, text_px, true));
  p.setPen(kHudCurrent);
  p.drawText(l.status, Qt::AlignLeft | Qt::AlignVCenter, hud_status_text(state));
  if (!state.goal.isEmpty()) {
    paint_goal(p, l, state);
    draw_gripper(p, l.gripper, state.gripper_opening, state.holding);
    p.restore();
    return;
  }
  p.setFont(hud_font(p, 0.7 * l.counters.height(), false));
  p.setPen(kHudText);
  p.drawText(
      l.counters, Qt::AlignRight | Qt::AlignVCenter,
      QStringLiteral("sw %1  sel %2").arg(state.mode_switches).arg(state.selection_gestures));

  // Centre: the TCP mark, then the controlled DoF.
  const QPointF c = QRectF(l.centre).center();
  p.setPen(QPen(kHudDim, 1.0));
  p.setBrush(Qt::NoBrush);
  p.drawEllipse(c, 2.5, 2.5);
  draw_dofs(p, l.centre, state.current_E, kHudCurrent);

  // Side: the suggestion, framed in the highlight colour; nothing at all without one.
  if (!state.suggested_E.empty()) {
    p.setPen(QPen(kHudSuggested, std::max(1.5, 0.02 * panel.height())));
    p.setBrush(Qt::NoBrush);
    p.drawRoundedRect(QRectF(l.side).adjusted(1, 1, -1, -1), 4, 4);
    QRect arrows = l.side.adjusted(2, 2, -2, -2);
    draw_dofs(p, arrows, state.suggested_E, kHudSuggested);
    p.setFont(hud_font(p, 0.12 * l.side.height(), true));
    p.setPen(kHudSuggested);
    p.drawText(l.side.adjusted(4, 2, -4, -2), Qt::AlignTop | Qt::AlignHCenter,
               QStringLiteral("NEW"));
  }

  // Bottom: the mode list while a cardinal mode is driven, the active one inverted.
  const QStringList labels = hud_mode_labels(state);
  if (!labels.isEmpty()) {
    double px = 0.7 * l.modes.height();
    const double pad = 0.4 * px;
    double total = 0.0;
    // Shrink to fit the strip: every mode must be visible.
    for (int tries = 0; tries < 8; ++tries) {
      const QFontMetricsF fm(hud_font(p, px, true));
      total = 0.0;
      for (const QString& s : labels) total += fm.horizontalAdvance(s) + 2.0 * pad;
      if (total <= l.modes.width() || px <= 6.0) break;
      px *= 0.85;
    }
    p.setFont(hud_font(p, px, true));
    const QFontMetricsF fm(p.font());
    double x = l.modes.left();
    for (int i = 0; i < labels.size(); ++i) {
      const double w = fm.horizontalAdvance(labels[i]) + 2.0 * pad;
      const QRectF box(x, l.modes.top(), w, l.modes.height());
      if (i == state.active_mode) {
        p.setPen(Qt::NoPen);
        p.setBrush(kHudCurrent);
        p.drawRoundedRect(box, 3, 3);
        p.setPen(kHudBackground);
      } else {
        p.setPen(kHudText);
      }
      p.drawText(box, Qt::AlignCenter, labels[i]);
      x += w;
    }
  }
  draw_gripper(p, l.gripper, state.gripper_opening, state.holding);
  p.restore();
}

}  // namespace scs::render
