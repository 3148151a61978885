#include "ui/automaton_plot_dock.h"

#include <QFontMetrics>
#include <QPaintEvent>
#include <QPainter>
#include <QPainterPath>
#include <QTimer>
#include <algorithm>
#include <array>
#include <cmath>

namespace scs::ui {

namespace {

// x1, x2, x3 in both command strips: the same axis reads the same colour.
const std::array<QColor, 3> kAxisColours = {QColor(0xd3, 0x2f, 0x2f), QColor(0x38, 0x8e, 0x3c),
                                            QColor(0x19, 0x76, 0xd2)};
const QColor kKappaColour(0x6a, 0x1b, 0x9a);
const QColor kLossColour(0xef, 0x6c, 0x00);
const QColor kAutonomyShade(0x19, 0x76, 0xd2, 40);

double unit_y(const PlotStrip& strip, double v) {
  double y = 0.0;
  if (strip.log_scale) {
    const double lo = std::log10(strip.y_bottom), hi = std::log10(strip.y_top);
    y = (std::log10(std::max(v, strip.y_bottom)) - lo) / (hi - lo);
  } else {
    y = (v - strip.y_bottom) / (strip.y_top - strip.y_bottom);
  }
  return std::clamp(y, 0.0, 1.0);  // out of range: drawn at the edge, never off the strip
}

QString value_text(double v) { return QString::number(v, 'g', 3); }

// At most four points per pixel column (the first, the lowest, the highest and the last,
// in time order; M4 aggregation): the same picture as every sample, but a 20 s window of
// 100 Hz samples (2000 points per curve) becomes a few per column to stroke.
QPolygonF decimated_to_pixels(const QPolygonF& px) {
  if (px.size() <= 4) return px;
  QPolygonF out;
  out.reserve(4 * static_cast<qsizetype>(std::ceil(px.back().x() - px.front().x()) + 2));
  const qsizetype n = px.size();
  qsizetype i = 0;
  while (i < n) {
    const double column = std::floor(px[i].x());
    qsizetype j = i, lo = i, hi = i;
    for (; j < n && std::floor(px[j].x()) == column; ++j) {
      if (px[j].y() < px[lo].y()) lo = j;
      if (px[j].y() > px[hi].y()) hi = j;
    }
    const qsizetype keep[4] = {i, std::min(lo, hi), std::max(lo, hi), j - 1};
    qsizetype last = -1;
    for (const qsizetype k : keep) {
      if (k != last) out.append(px[k]);
      last = k;
    }
    i = j;
  }
  return out;
}

}  // namespace

AutomatonPlotDock::AutomatonPlotDock(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("automaton.plot"));
  setAttribute(Qt::WA_OpaquePaintEvent);
  timer_ = new QTimer(this);
  timer_->setInterval(kRefreshIntervalMs);
  connect(timer_, &QTimer::timeout, this, &AutomatonPlotDock::refresh);
  timer_->start();
  rebuild_model();
}

void AutomatonPlotDock::set_source(std::shared_ptr<const TemplateCommandSource> source) {
  source_ = std::move(source);
  clear();
  refresh();
}

void AutomatonPlotDock::clear() {
  samples_.clear();
  last_seq_ = 0;
  rebuild_model();
  update();
}

void AutomatonPlotDock::refresh() {
  if (!source_) return;
  std::vector<AutomatonSample> fresh = source_->samples_since(last_seq_);
  if (fresh.empty()) return;
  // Time going back is a runner reset: a new trial, a new plot.
  if (!samples_.empty() && fresh.front().t_s < samples_.back().t_s) samples_.clear();
  for (AutomatonSample& s : fresh) samples_.push_back(std::move(s));
  last_seq_ = samples_.back().seq;
  // The sample exactly kWindowS old stays (sums of 0.001 s steps round either way).
  const double t_oldest = samples_.back().t_s - kWindowS - 1e-6;
  while (!samples_.empty() && samples_.front().t_s < t_oldest) samples_.pop_front();
  rebuild_model();
  update();
}

void AutomatonPlotDock::rebuild_model() {
  AutomatonPlotModel m;
  // Fills from the left until the window is full, then scrolls.
  if (!samples_.empty()) {
    m.t_begin_s = std::max(samples_.front().t_s, samples_.back().t_s - kWindowS);
  }
  const auto unit_x = [&](double t_s) {
    return std::clamp((t_s - m.t_begin_s) / kWindowS, 0.0, 1.0);
  };

  m.strips.resize(kStripCount);
  PlotStrip& user = m.strips[kUserStrip];
  PlotStrip& automaton = m.strips[kAutomatonStrip];
  PlotStrip& kappa = m.strips[kKappaStrip];
  PlotStrip& loss = m.strips[kLossStrip];
  user.title = tr("User command x");
  automaton.title = tr("Automaton command γx*");
  // The user's x is unit-bounded per component (bindings), gamma x* within gamma <= 1.
  for (PlotStrip* s : {&user, &automaton}) {
    s->y_bottom = -1.0;
    s->y_top = 1.0;
    for (int i = 0; i < 3; ++i) {
      s->curves.push_back(
          {QStringLiteral("x%1").arg(i + 1), kAxisColours[static_cast<std::size_t>(i)], {}});
    }
  }
  kappa.title = tr("Concentration κ");
  kappa.log_scale = true;
  kappa.y_bottom = kKappaBottom;
  kappa.y_top = kKappaTop;
  kappa.curves.push_back({QStringLiteral("κ"), kKappaColour, {}});
  loss.title = tr("Best loss L");
  loss.curves.push_back({QStringLiteral("L"), kLossColour, {}});
  // The loss is metres, radians or a margin (negative past an above-threshold): its axis
  // follows the window's values, with 0 always on it.
  double lo = 0.0, hi = 0.0;
  for (const AutomatonSample& s : samples_) {
    lo = std::min(lo, s.loss);
    hi = std::max(hi, s.loss);
  }
  loss.y_bottom = lo;
  loss.y_top = hi > lo ? lo + 1.1 * (hi - lo) : lo + 1.0;

  for (PlotStrip& s : m.strips) {
    for (PlotCurve& c : s.curves) c.points.reserve(static_cast<qsizetype>(samples_.size()));
  }
  double span_begin = -1.0;
  for (const AutomatonSample& s : samples_) {
    const double x = unit_x(s.t_s);
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      user.curves[k].points.append(QPointF(x, unit_y(user, s.user_x[i])));
      automaton.curves[k].points.append(QPointF(x, unit_y(automaton, s.automaton_x[i])));
    }
    kappa.curves[0].points.append(QPointF(x, unit_y(kappa, s.kappa)));
    loss.curves[0].points.append(QPointF(x, unit_y(loss, s.loss)));
    if (s.autonomy_on && span_begin < 0.0) span_begin = x;
    if (!s.autonomy_on && span_begin >= 0.0) {
      m.autonomy_spans.emplace_back(span_begin, x);
      span_begin = -1.0;
    }
  }
  if (span_begin >= 0.0) m.autonomy_spans.emplace_back(span_begin, unit_x(samples_.back().t_s));
  model_ = std::move(m);
}

void AutomatonPlotDock::paintEvent(QPaintEvent* /*event*/) {
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  const QFontMetrics fm = p.fontMetrics();
  p.setPen(palette().text().color());
  if (!source_ || samples_.empty()) {
    p.drawText(rect().adjusted(8, 8, -8, -8), Qt::AlignCenter | Qt::TextWordWrap,
               source_ ? tr("Waiting for the automaton's first samples…")
                       : tr("No template: the automaton runs inside a Shared Control Template. "
                            "Choose one in the Task dock."));
    return;
  }
  p.setRenderHint(QPainter::Antialiasing);
  const int left = fm.horizontalAdvance(QStringLiteral("-0.000")) + 8;
  const int right = 8, top = 4, gap = 6, bottom = fm.height() + 4;
  const double strip_h =
      std::max(10.0, (height() - top - bottom - gap * (kStripCount - 1)) / double(kStripCount));
  const double w = std::max(10, width() - left - right);
  for (int i = 0; i < kStripCount; ++i) {
    const PlotStrip& strip = model_.strips[static_cast<std::size_t>(i)];
    const QRectF r(left, top + i * (strip_h + gap), w, strip_h);
    p.setPen(Qt::NoPen);
    for (const auto& [x0, x1] : model_.autonomy_spans) {
      p.fillRect(QRectF(r.left() + x0 * r.width(), r.top(), (x1 - x0) * r.width(), r.height()),
                 kAutonomyShade);
    }
    p.setPen(palette().mid().color());
    p.setBrush(Qt::NoBrush);
    p.drawRect(r);
    // Zero line of the linear strips (inside the range).
    if (!strip.log_scale && strip.y_bottom < 0.0 && strip.y_top > 0.0) {
      const double y0 = r.bottom() - unit_y(strip, 0.0) * r.height();
      p.drawLine(QPointF(r.left(), y0), QPointF(r.right(), y0));
    }
    p.setPen(palette().text().color());
    p.drawText(QRectF(0, r.top(), left - 4, fm.height()), Qt::AlignRight | Qt::AlignTop,
               value_text(strip.y_top));
    p.drawText(QRectF(0, r.bottom() - fm.height(), left - 4, fm.height()),
               Qt::AlignRight | Qt::AlignBottom, value_text(strip.y_bottom));
    p.save();
    p.setClipRect(r);
    for (const PlotCurve& c : strip.curves) {
      QPolygonF px;
      px.reserve(c.points.size());
      for (const QPointF& q : c.points) {
        px.append(QPointF(r.left() + q.x() * r.width(), r.bottom() - q.y() * r.height()));
      }
      // A cosmetic 1 px pen: Qt's raster engine draws it with its fast line rasteriser; a
      // wider one goes through the general stroker (a join per vertex, several times the
      // work per vertex).
      p.setPen(QPen(c.colour, 0));
      p.drawPolyline(decimated_to_pixels(px));
    }
    p.restore();
    // Title top-left, legend top-right (each curve's name in its colour).
    p.setPen(palette().text().color());
    p.drawText(r.adjusted(4, 2, -4, -2), Qt::AlignLeft | Qt::AlignTop, strip.title);
    double x = r.right() - 4;
    for (auto c = strip.curves.rbegin(); c != strip.curves.rend(); ++c) {
      x -= fm.horizontalAdvance(c->name);
      p.setPen(c->colour);
      p.drawText(QPointF(x, r.top() + 2 + fm.ascent()), c->name);
      x -= fm.horizontalAdvance(QLatin1Char(' '));
    }
  }
  // Time axis: the window's ends in sim seconds, and what the shading means.
  const double y = height() - bottom + 2;
  p.setPen(palette().text().color());
  p.drawText(QRectF(left, y, w, fm.height()), Qt::AlignLeft | Qt::AlignTop,
             tr("%1 s").arg(model_.t_begin_s, 0, 'f', 1));
  p.drawText(QRectF(left, y, w, fm.height()), Qt::AlignRight | Qt::AlignTop,
             tr("%1 s").arg(model_.t_begin_s + kWindowS, 0, 'f', 1));
  p.fillRect(QRectF(left + w / 2 - 60, y + 2, 10, fm.height() - 4), kAutonomyShade);
  p.drawText(QRectF(left + w / 2 - 46, y, 120, fm.height()), Qt::AlignLeft | Qt::AlignTop,
             tr("automaton driving"));
}

}  // namespace scs::ui
