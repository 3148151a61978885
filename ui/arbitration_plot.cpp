#include "ui/arbitration_plot.h"

#include <QFontMetrics>
#include <QPaintEvent>
#include <QPainter>
#include <QPen>
#include <QPolygonF>
#include <algorithm>
#include <utility>

namespace scs::ui {

namespace {

const QColor kGridColour(0, 0, 0, 28);

}  // namespace

ArbitrationPlot::ArbitrationPlot(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("arbitration.plot"));
  setAccessibleName(tr("Arbitration factor and expertise over steps"));
  setToolTip(
      tr("β: how much of the blend is the user's action (1 = the user alone). e_x: the "
         "expertise factor from the action's correctness and response time (Algorithm 1)."));
  setAttribute(Qt::WA_OpaquePaintEvent);  // paintEvent fills every pixel
}

void ArbitrationPlot::set_series(std::vector<ArbitrationSeriesPoint> series, const QString& title) {
  series_ = std::move(series);
  title_ = title;
  update();
}

void ArbitrationPlot::set_message(const QString& text) {
  message_ = text;
  update();
}

int ArbitrationPlot::x_max() const {
  int last = 0;
  for (const ArbitrationSeriesPoint& p : series_) last = std::max(last, p.step);
  if (last <= kMinSteps) return kMinSteps;
  return (last + 4) / 5 * 5;  // the next multiple of 5: the axis grows in steps of five
}

QRectF ArbitrationPlot::plot_rect() const {
  const QFontMetrics fm(font());
  const double left = fm.horizontalAdvance(QStringLiteral("0.75")) + 10;
  const double right = 10;
  const double top = fm.height() + 8;         // title and legend
  const double bottom = 2 * fm.height() + 4;  // step numbers and the axis name
  return {left, top, std::max(10.0, width() - left - right),
          std::max(10.0, height() - top - bottom)};
}

QPointF ArbitrationPlot::point_px(double step, double value) const {
  const QRectF r = plot_rect();
  const double span = std::max(1, x_max() - 1);
  const double x = r.left() + (step - 1.0) / span * r.width();
  const double y = r.bottom() - std::clamp(value, 0.0, 1.0) * r.height();
  return {x, y};
}

void ArbitrationPlot::paintEvent(QPaintEvent* /*event*/) {
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  const QFontMetrics fm = p.fontMetrics();
  const QColor text = palette().text().color();
  if (series_.empty()) {
    p.setPen(text);
    p.drawText(rect().adjusted(8, 8, -8, -8), Qt::AlignCenter | Qt::TextWordWrap,
               message_.isEmpty() ? tr("No steps yet.") : message_);
    return;
  }
  const QRectF r = plot_rect();
  // Grid at every quarter, labels at 0, 0.5, 1.
  for (int i = 0; i <= 4; ++i) {
    const double v = i / 4.0;
    const double y = point_px(1, v).y();
    p.setPen(QPen(kGridColour, 1));
    p.drawLine(QPointF(r.left(), y), QPointF(r.right(), y));
    if (i % 2 == 0) {
      p.setPen(text);
      p.drawText(QRectF(0, y - fm.height() / 2.0, r.left() - 4, fm.height()),
                 Qt::AlignRight | Qt::AlignVCenter, QString::number(v, 'g', 2));
    }
  }
  p.setPen(palette().mid().color());
  p.setBrush(Qt::NoBrush);
  p.drawRect(r);
  // Step numbers: the first, the middle and the last of the axis.
  p.setPen(text);
  const int last = x_max();
  for (const int step : {1, (last + 1) / 2, last}) {
    const double x = point_px(step, 0).x();
    p.drawText(QRectF(x - 30, r.bottom() + 2, 60, fm.height()), Qt::AlignHCenter | Qt::AlignTop,
               QString::number(step));
  }
  p.drawText(QRectF(r.left(), r.bottom() + 2 + fm.height(), r.width(), fm.height()),
             Qt::AlignHCenter | Qt::AlignTop, tr("step"));

  // A switch of the method between two steps: a dashed line and the new method's name.
  p.save();
  p.setClipRect(r.adjusted(0, 0, 1, 1));
  for (std::size_t i = 1; i < series_.size(); ++i) {
    if (series_[i].method == series_[i - 1].method) continue;
    const double x = (point_px(series_[i - 1].step, 0).x() + point_px(series_[i].step, 0).x()) / 2;
    p.setPen(QPen(palette().mid().color(), 1, Qt::DashLine));
    p.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
    p.setPen(palette().mid().color());
    p.drawText(QPointF(x + 3, r.bottom() - 4),
               QString::fromLatin1(arb::arbitration_method_name(series_[i].method)));
  }
  p.restore();

  p.setRenderHint(QPainter::Antialiasing);
  p.save();
  p.setClipRect(r.adjusted(-3, -3, 3, 3));
  // e_x first, wider and with larger square marks, beta over it: where the two coincide
  // (beta = e_x = 1, say) e_x shows as an orange rim around beta.
  struct Curve {
    QColor colour;
    double ArbitrationSeriesPoint::*value;
    double width;
    double mark;  // half size (px)
    bool square;
  };
  const Curve curves[] = {{expertise_colour(), &ArbitrationSeriesPoint::e_x, 4.0, 3.5, true},
                          {beta_colour(), &ArbitrationSeriesPoint::beta, 1.75, 2.5, false}};
  for (const Curve& c : curves) {
    QPolygonF line;
    line.reserve(static_cast<qsizetype>(series_.size()));
    for (const ArbitrationSeriesPoint& s : series_) line.append(point_px(s.step, s.*c.value));
    p.setPen(QPen(c.colour, c.width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    p.setBrush(Qt::NoBrush);
    p.drawPolyline(line);
    p.setPen(Qt::NoPen);
    p.setBrush(c.colour);
    for (const QPointF& q : line) {
      if (c.square) {
        p.drawRect(QRectF(q.x() - c.mark, q.y() - c.mark, 2 * c.mark, 2 * c.mark));
      } else {
        p.drawEllipse(q, c.mark, c.mark);
      }
    }
  }
  p.restore();

  // Title top-left, legend top-right (a line sample and the name, in the curve's colour).
  p.setRenderHint(QPainter::Antialiasing, false);
  p.setPen(text);
  p.drawText(QRectF(r.left(), 2, r.width(), fm.height()), Qt::AlignLeft | Qt::AlignTop, title_);
  double x = r.right();
  const std::pair<QColor, QString> legend[] = {{expertise_colour(), QStringLiteral("e_x")},
                                               {beta_colour(), QStringLiteral("β")}};
  for (const auto& [colour, name] : legend) {
    x -= fm.horizontalAdvance(name);
    p.setPen(colour);
    p.drawText(QPointF(x, 2 + fm.ascent()), name);
    x -= 16;
    p.setPen(QPen(colour, 2.0));
    p.drawLine(QPointF(x, 2 + fm.height() / 2.0), QPointF(x + 12, 2 + fm.height() / 2.0));
    x -= 10;
  }
}

}  // namespace scs::ui
