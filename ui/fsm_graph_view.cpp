#include "ui/fsm_graph_view.h"

#include <QEvent>
#include <QHelpEvent>
#include <QLineF>
#include <QMouseEvent>
#include <QPainter>
#include <QStringList>
#include <QToolTip>
#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <utility>

namespace scs::ui {

namespace {

constexpr double kMainStartMargin = 18.0;  // the initial state's entry arrow
constexpr double kMainEndMargin = 6.0;
constexpr double kCrossMargin = 26.0;  // arcs and self-loops beside the boxes
constexpr double kPadH = 10.0;         // text padding inside a box
constexpr double kPadV = 5.0;
constexpr double kLabelPad = 4.0;
constexpr double kArrowLength = 8.0;
constexpr double kArrowHalfWidth = 4.0;
constexpr double kArcBulge = 18.0;    // an arc's lane: this far beside the boxes it passes
constexpr double kParallelGap = 8.0;  // between transitions from one state to the same one
constexpr double kLoopReach = 20.0;
constexpr double kCornerRadius = 6.0;

QString number(double v) { return QString::number(v, 'g', 4); }

const char* metric_name(sct::MetricKind k) {
  switch (k) {
    case sct::MetricKind::kDistance:
      return "distance";
    case sct::MetricKind::kAxisDistance:
      return "axis distance";
    case sct::MetricKind::kAngle:
      return "angle";
    case sct::MetricKind::kForce:
      return "force";
    case sct::MetricKind::kGripper:
      return "grasped";
    case sct::MetricKind::kTime:
      return "time";
  }
  return "";
}

// SI and radians, as the engine reports them (the table shows the same numbers).
const char* metric_unit(sct::MetricKind k) {
  switch (k) {
    case sct::MetricKind::kDistance:
    case sct::MetricKind::kAxisDistance:
      return " m";
    case sct::MetricKind::kAngle:
      return " rad";
    case sct::MetricKind::kForce:
      return " N";
    case sct::MetricKind::kTime:
      return " s";
    case sct::MetricKind::kGripper:
      return "";
  }
  return "";
}

// A box in flow coordinates: `m` along the layers, `c` across them.
struct FlowBox {
  double m0 = 0, m1 = 0, c0 = 0, c1 = 0;
  [[nodiscard]] double mid_m() const { return 0.5 * (m0 + m1); }
  [[nodiscard]] double mid_c() const { return 0.5 * (c0 + c1); }
};

// Flow coordinates -> widget pixels.
struct FlowFrame {
  Qt::Orientation flow = Qt::Vertical;
  QPointF origin;
  [[nodiscard]] QPointF at(double m, double c) const {
    return flow == Qt::Vertical ? origin + QPointF(c, m) : origin + QPointF(m, c);
  }
  [[nodiscard]] QRectF rect(const FlowBox& b) const {
    return QRectF(at(b.m0, b.c0), at(b.m1, b.c1)).normalized();
  }
};

QPolygonF arrow_head(const QPointF& tip, const QPointF& from) {
  QPointF d = tip - from;
  const double len = std::hypot(d.x(), d.y());
  d = len > 1e-9 ? d / len : QPointF(0, 1);
  const QPointF base = tip - d * kArrowLength;
  const QPointF perp(-d.y(), d.x());
  return QPolygonF({tip, base + perp * kArrowHalfWidth, base - perp * kArrowHalfWidth});
}

// Through `points` with rounded corners.
QPainterPath rounded_path(const std::vector<QPointF>& points, double radius) {
  QPainterPath path(points.front());
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    const QPointF in = points[i] - points[i - 1];
    const QPointF out = points[i + 1] - points[i];
    const double len_in = std::hypot(in.x(), in.y());
    const double len_out = std::hypot(out.x(), out.y());
    const double r = std::min({radius, len_in / 2, len_out / 2});
    if (r < 0.5) {
      path.lineTo(points[i]);
      continue;
    }
    path.lineTo(points[i] - in / len_in * r);
    path.quadTo(points[i], points[i] + out / len_out * r);
  }
  path.lineTo(points.back());
  return path;
}

// Moves `r` inside `area` (top-left aligned if it is larger).
QRectF clamped(QRectF r, const QRectF& area) {
  if (r.right() > area.right()) r.moveRight(area.right());
  if (r.bottom() > area.bottom()) r.moveBottom(area.bottom());
  if (r.left() < area.left()) r.moveLeft(area.left());
  if (r.top() < area.top()) r.moveTop(area.top());
  return r;
}

// Breadth-first depth of every state from `initial` (transitions in template order);
// states the search does not reach get one more layer. Returns the layers, each in the
// order the search met its states.
std::vector<std::vector<int>> bfs_layers(const sct::Template& t, int initial) {
  const int n = static_cast<int>(t.states.size());
  std::vector<int> depth(static_cast<std::size_t>(n), -1);
  std::vector<int> order;
  std::deque<int> queue;
  if (initial >= 0 && initial < n) {
    depth[static_cast<std::size_t>(initial)] = 0;
    queue.push_back(initial);
  }
  while (!queue.empty()) {
    const int s = queue.front();
    queue.pop_front();
    order.push_back(s);
    for (const sct::Transition& tr : t.states[static_cast<std::size_t>(s)].transitions) {
      const int to = t.state_index(tr.to);
      if (to < 0 || depth[static_cast<std::size_t>(to)] >= 0) continue;
      depth[static_cast<std::size_t>(to)] = depth[static_cast<std::size_t>(s)] + 1;
      queue.push_back(to);
    }
  }
  int max_depth = -1;
  for (int d : depth) max_depth = std::max(max_depth, d);
  for (int s = 0; s < n; ++s) {
    if (depth[static_cast<std::size_t>(s)] < 0) {
      depth[static_cast<std::size_t>(s)] = max_depth + 1;
      order.push_back(s);
    }
  }
  std::vector<std::vector<int>> layers;
  for (int s : order) {
    const auto d = static_cast<std::size_t>(depth[static_cast<std::size_t>(s)]);
    if (layers.size() <= d) layers.resize(d + 1);
    layers[d].push_back(s);
  }
  return layers;
}

QString node_tooltip(const sct::Template& t, int s) {
  const sct::State& st = t.states[static_cast<std::size_t>(s)];
  QStringList lines;
  QString head = QString::fromStdString(st.name);
  if (st.name == t.initial) head += QStringLiteral(" (initial)");
  if (st.name == t.goal) head += QStringLiteral(" (goal)");
  lines << head;
  if (!st.description.empty()) lines << QString::fromStdString(st.description);
  QStringList constraints;
  for (const sct::ActiveConstraint& c : st.constraints) {
    constraints << QString::fromStdString(c.name);
  }
  lines << (constraints.isEmpty()
                ? QStringLiteral("No active constraints")
                : QStringLiteral("Constraints: %1").arg(constraints.join(QStringLiteral(", "))));
  lines << QStringLiteral("Transitions: %1").arg(st.transitions.size());
  return lines.join(QLatin1Char('\n'));
}

}  // namespace

QString transition_value_text(const sct::TransitionStatus& t) { return number(t.value); }

QString transition_threshold_text(const sct::TransitionStatus& t) {
  const QString op =
      t.when == sct::Comparison::kBelow ? QStringLiteral("< ") : QStringLiteral("> ");
  return op + number(t.threshold);
}

QString transition_label(const sct::Transition& def, const sct::TransitionStatus& t) {
  return QStringLiteral("%1 %2 / %3%4")
      .arg(QLatin1String(metric_name(def.metric.kind)), transition_value_text(t),
           transition_threshold_text(t), QLatin1String(metric_unit(def.metric.kind)));
}

const FsmNode* FsmLayout::node(const QString& name) const {
  for (const FsmNode& n : nodes) {
    if (n.name == name) return &n;
  }
  return nullptr;
}

const FsmEdge* FsmLayout::edge(const QString& from, const QString& to) const {
  const FsmNode* a = node(from);
  const FsmNode* b = node(to);
  if (a == nullptr || b == nullptr) return nullptr;
  for (const FsmEdge& e : edges) {
    if (e.from == a->state && e.to == b->state) return &e;
  }
  return nullptr;
}

namespace {

// The states on a grid of layers (breadth-first depth) and slots, each in a box of its own
// cell, in flow coordinates.
struct Grid {
  std::vector<std::vector<int>> layers;
  std::vector<int> layer_of, slot_of;  // per state
  std::vector<FlowBox> boxes;          // per state
  double band = 0;                     // a layer's length along the flow
  double size_m = 0;                   // a box's length along the flow
  double gap = 0;                      // free space between two layers' boxes
  double cross_len = 0;

  [[nodiscard]] int layer(int s) const { return layer_of[static_cast<std::size_t>(s)]; }
  [[nodiscard]] int slot(int s) const { return slot_of[static_cast<std::size_t>(s)]; }
  [[nodiscard]] const FlowBox& box(int s) const { return boxes[static_cast<std::size_t>(s)]; }
  [[nodiscard]] bool last_in_layer(int s) const {
    return static_cast<std::size_t>(slot(s)) + 1 ==
           layers[static_cast<std::size_t>(layer(s))].size();
  }
  // Free space before layer l's boxes.
  [[nodiscard]] double gap_before(int l) const { return l == 0 ? kMainStartMargin + gap / 2 : gap; }
  // Lanes beside the boxes of layers l0..l1, for the arcs that span them.
  [[nodiscard]] double lane_before(int l0, int l1) const {
    double c = cross_len;
    for (std::size_t s = 0; s < boxes.size(); ++s) {
      if (layer_of[s] >= l0 && layer_of[s] <= l1) c = std::min(c, boxes[s].c0);
    }
    return c;
  }
  [[nodiscard]] double lane_after(int l0, int l1) const {
    double c = 0.0;
    for (std::size_t s = 0; s < boxes.size(); ++s) {
      if (layer_of[s] >= l0 && layer_of[s] <= l1) c = std::max(c, boxes[s].c1);
    }
    return c;
  }
};

Grid layered(const sct::Template& t, int initial) {
  Grid g;
  const std::size_t n = t.states.size();
  g.layers = bfs_layers(t, initial);
  g.layer_of.assign(n, 0);
  g.slot_of.assign(n, 0);
  for (std::size_t l = 0; l < g.layers.size(); ++l) {
    for (std::size_t i = 0; i < g.layers[l].size(); ++i) {
      g.layer_of[static_cast<std::size_t>(g.layers[l][i])] = static_cast<int>(l);
      g.slot_of[static_cast<std::size_t>(g.layers[l][i])] = static_cast<int>(i);
    }
  }
  return g;
}

// Each node gets a cell (its layer's band x its slot); the box stays strictly inside it,
// so boxes never overlap. Box sizes the names want; labels need a gap between layers
// about one line high. Returns the flow direction that fits best.
Qt::Orientation place_boxes(const sct::Template& t, const QRectF& area,
                            const QFontMetricsF& metrics, Grid& g) {
  std::size_t widest = 1;
  for (const auto& layer : g.layers) widest = std::max(widest, layer.size());
  double text_w = 0;
  for (const sct::State& s : t.states) {
    text_w = std::max(text_w, metrics.horizontalAdvance(QString::fromStdString(s.name)));
  }
  const double box_w = text_w + 2 * kPadH;
  const double box_h = metrics.height() + 2 * kPadV;
  const double label_h = metrics.height() + kLabelPad;
  const auto layer_count = static_cast<double>(g.layers.size());
  const auto slot_count = static_cast<double>(widest);
  const double main_margins = kMainStartMargin + kMainEndMargin;
  // How well each direction fits (>= 1: names and labels fit without squeezing).
  const double fit_tb =
      std::min((area.height() - main_margins) / layer_count / (box_h + label_h + 6),
               (area.width() - 2 * kCrossMargin) / slot_count / box_w);
  const double fit_lr =
      std::min((area.width() - main_margins) / layer_count / (box_w + 3 * kArrowLength),
               (area.height() - 2 * kCrossMargin) / slot_count / (box_h + label_h));
  const Qt::Orientation flow = fit_tb >= 1.0 || fit_tb >= fit_lr ? Qt::Vertical : Qt::Horizontal;
  const bool vertical = flow == Qt::Vertical;
  const double main_len = vertical ? area.height() : area.width();
  g.cross_len = vertical ? area.width() : area.height();
  g.band = std::max(1.0, (main_len - main_margins) / layer_count);
  g.size_m = vertical ? std::min(box_h, 0.6 * g.band) : std::min(box_w, 0.7 * g.band);
  g.gap = g.band - g.size_m;
  g.boxes.assign(t.states.size(), FlowBox{});
  for (std::size_t si = 0; si < t.states.size(); ++si) {
    const double in_layer =
        static_cast<double>(g.layers[static_cast<std::size_t>(g.layer_of[si])].size());
    const double cell = std::max(1.0, (g.cross_len - 2 * kCrossMargin) / in_layer);
    const double size_c = vertical ? std::min(box_w, 0.85 * cell) : std::min(box_h, 0.6 * cell);
    const double mid_m = kMainStartMargin + g.band * (g.layer_of[si] + 0.5);
    const double mid_c = kCrossMargin + cell * (g.slot_of[si] + 0.5);
    g.boxes[si] = {mid_m - g.size_m / 2, mid_m + g.size_m / 2, mid_c - size_c / 2,
                   mid_c + size_c / 2};
  }
  return flow;
}

// A self-loop: out of the box's far side into the margin, or, with a neighbour beside it,
// over the box's far end in the gap before its layer. Sets the path; returns the
// direction away from the box, where the label goes.
QPointF self_loop(const Grid& g, const FlowFrame& frame, int s, double spread, FsmEdge& e) {
  const FlowBox& a = g.box(s);
  const double w_a = a.c1 - a.c0;
  QPointF p0, p1, p2, p3, outward;
  if (g.last_in_layer(s)) {
    const double reach = std::min(kLoopReach + spread, g.cross_len - a.c1 - 2);
    const double q = (a.m1 - a.m0) / 4;
    p0 = {a.mid_m() - q, a.c1};
    p1 = {a.mid_m() - 2 * q, a.c1 + reach};
    p2 = {a.mid_m() + 2 * q, a.c1 + reach};
    p3 = {a.mid_m() + q, a.c1};
    outward = frame.at(0, 1) - frame.at(0, 0);
  } else {
    const double reach = std::min(kLoopReach + spread, 0.8 * g.gap_before(g.layer(s)));
    p0 = {a.m0, a.c1 - 0.35 * w_a};
    p1 = {a.m0 - reach, a.c1 - 0.45 * w_a};
    p2 = {a.m0 - reach, a.c1 - 0.05 * w_a};
    p3 = {a.m0, a.c1 - 0.15 * w_a};
    outward = frame.at(-1, 0) - frame.at(0, 0);
  }
  const auto at = [&frame](const QPointF& f) { return frame.at(f.x(), f.y()); };
  e.path.moveTo(at(p0));
  e.path.cubicTo(at(p1), at(p2), at(p3));
  e.arrow_head = arrow_head(at(p3), at(p2));
  e.shape = FsmEdgeShape::kSelfLoop;
  return outward;
}

// An arc back along a lane before every box of the layers it spans, so it crosses none;
// a box with a neighbour before it is left through the gap before its layer.
std::vector<QPointF> back_arc(const Grid& g, int s, int to, double spread) {
  const FlowBox& a = g.box(s);
  const FlowBox& b = g.box(to);
  const int la = g.layer(s), lb = g.layer(to);
  const double lane =
      std::max(2.0, g.lane_before(lb, la) - kArcBulge - spread - 4.0 * (la - lb - 1));
  std::vector<QPointF> route;
  if (g.slot(s) == 0) {
    route = {{a.mid_m(), a.c0}, {a.mid_m(), lane}};
  } else {
    const double exit = a.m0 - 0.3 * g.gap_before(la);
    const double c = a.mid_c() - 0.25 * (a.c1 - a.c0);
    route = {{a.m0, c}, {exit, c}, {exit, lane}};
  }
  if (g.slot(to) == 0) {
    route.insert(route.end(), {{b.mid_m(), lane}, {b.mid_m(), b.c0}});
  } else {
    const double entry = b.m1 + 0.3 * g.gap;
    const double c = b.mid_c() - 0.25 * (b.c1 - b.c0);
    route.insert(route.end(), {{entry, lane}, {entry, c}, {b.m1, c}});
  }
  return route;
}

// Forward past a layer: the same as back_arc on the far side.
std::vector<QPointF> forward_arc(const Grid& g, int s, int to, double spread) {
  const FlowBox& a = g.box(s);
  const FlowBox& b = g.box(to);
  const int la = g.layer(s), lb = g.layer(to);
  const double lane =
      std::min(g.cross_len - 2.0, g.lane_after(la, lb) + kArcBulge + spread + 4.0 * (lb - la - 1));
  std::vector<QPointF> route;
  if (g.last_in_layer(s)) {
    route = {{a.mid_m(), a.c1}, {a.mid_m(), lane}};
  } else {
    const double exit = a.m1 + 0.3 * g.gap;
    const double c = a.mid_c() + 0.25 * (a.c1 - a.c0);
    route = {{a.m1, c}, {exit, c}, {exit, lane}};
  }
  if (g.last_in_layer(to)) {
    route.insert(route.end(), {{b.mid_m(), lane}, {b.mid_m(), b.c1}});
  } else {
    const double entry = b.m0 - 0.3 * g.gap_before(lb);
    const double c = b.mid_c() + 0.25 * (b.c1 - b.c0);
    route.insert(route.end(), {{entry, lane}, {entry, c}, {b.m0, c}});
  }
  return route;
}

// The edge's shape and path from s to `to` (the nth such transition, spread apart).
// Returns the direction where a self-loop's label goes (zero for the others).
QPointF route_edge(const Grid& g, const FlowFrame& frame, int s, int to, int nth, FsmEdge& e) {
  const double spread = kParallelGap * nth;
  if (to == s) return self_loop(g, frame, s, spread, e);
  const FlowBox& a = g.box(s);
  const FlowBox& b = g.box(to);
  const int la = g.layer(s), lb = g.layer(to);
  const double w_a = a.c1 - a.c0;
  const double w_b = b.c1 - b.c0;
  std::vector<QPointF> route;  // flow coordinates: (m, c) as (x, y)
  if (lb == la + 1) {
    e.shape = FsmEdgeShape::kStraight;
    // Side by side, but on both boxes' borders still.
    const double shift = std::min(spread, std::max(0.0, 0.5 * std::min(w_a, w_b) - 2.0));
    route = {{a.m1, a.mid_c() + shift}, {b.m0, b.mid_c() + shift}};
  } else if (lb < la) {
    e.shape = FsmEdgeShape::kBackArc;
    route = back_arc(g, s, to, spread);
  } else if (lb > la) {
    e.shape = FsmEdgeShape::kForwardArc;
    route = forward_arc(g, s, to, spread);
  } else {
    // Within one layer: through the gap before it; the two ways at different depths.
    e.shape = FsmEdgeShape::kBackArc;
    const double dir = g.slot(to) > g.slot(s) ? 1.0 : -1.0;
    const double depth =
        std::min(0.9, (s < to ? 0.35 : 0.6) + spread / std::max(1.0, g.gap)) * g.gap_before(la);
    const double ca = a.mid_c() + dir * 0.25 * w_a;
    const double cb = b.mid_c() - dir * 0.25 * w_b;
    route = {{a.m0, ca}, {a.m0 - depth, ca}, {b.m0 - depth, cb}, {b.m0, cb}};
  }
  std::vector<QPointF> pixels;
  for (const QPointF& f : route) pixels.push_back(frame.at(f.x(), f.y()));
  e.path = rounded_path(pixels, kCornerRadius);
  e.arrow_head = arrow_head(pixels.back(), pixels[pixels.size() - 2]);
  return QPointF();
}

// A live label at the middle of the arrow (a loop's: beside it, along `outward`), or
// shifted across where that covers a box or another label.
QRectF place_label(const FsmEdge& e, const QPointF& outward, const QSizeF& size, bool vertical,
                   const QRectF& area, const std::vector<FsmNode>& nodes,
                   const std::vector<QRectF>& placed) {
  const QPointF mid = e.path.pointAtPercent(0.5) + QPointF(outward.x() * (size.width() / 2 + 2),
                                                           outward.y() * (size.height() / 2 + 2));
  const double step = vertical ? size.width() / 2 : size.height();
  QRectF best = clamped(QRectF(mid - QPointF(size.width(), size.height()) / 2, size), area);
  for (const double shift : {0.0, step, -step, 2 * step, -2 * step}) {
    const QPointF centre = mid + (vertical ? QPointF(shift, 0) : QPointF(0, shift));
    const QRectF r(centre - QPointF(size.width(), size.height()) / 2, size);
    if (!area.contains(r)) continue;
    const auto hits = [&r](const QRectF& o) { return o.intersects(r); };
    if (std::any_of(nodes.begin(), nodes.end(),
                    [&hits](const FsmNode& nd) { return hits(nd.rect); }) ||
        std::any_of(placed.begin(), placed.end(), hits)) {
      continue;
    }
    best = r;
    break;
  }
  return best;
}

void add_nodes(const sct::Template& t, const TaskStatus& status, const Grid& g,
               const FlowFrame& frame, int initial, FsmLayout& out) {
  const int n = static_cast<int>(t.states.size());
  const int goal = t.state_index(t.goal);
  const bool running = status.current >= 0 && status.current < n;
  out.highlighted = running ? status.current : -1;
  for (int s = 0; s < n; ++s) {
    FsmNode node;
    node.name = QString::fromStdString(t.states[static_cast<std::size_t>(s)].name);
    node.state = s;
    node.layer = g.layer(s);
    node.rect = frame.rect(g.box(s));
    node.initial = s == initial;
    node.goal = s == goal;
    node.current = s == out.highlighted;
    node.reached = node.current && node.goal && status.goal_reached;
    node.tooltip = node_tooltip(t, s);
    out.nodes.push_back(std::move(node));
  }
  const FlowBox& b = g.box(initial);
  const QPointF tip = frame.at(b.m0, b.mid_c());
  const QPointF tail = frame.at(b.m0 - kMainStartMargin + 3, b.mid_c());
  out.entry = QLineF(tail, tip);
  out.entry_head = arrow_head(tip, tail);
}

}  // namespace

FsmLayout compute_fsm_layout(const sct::Template& t, const TaskStatus& status, const QRectF& area,
                             const QFontMetricsF& metrics) {
  FsmLayout out;
  const int n = static_cast<int>(t.states.size());
  if (n == 0) return out;
  const int initial = std::max(0, t.state_index(t.initial));
  Grid g = layered(t, initial);
  out.flow = place_boxes(t, area, metrics, g);
  const FlowFrame frame{out.flow, area.topLeft()};
  add_nodes(t, status, g, frame, initial, out);

  const double label_h = metrics.height() + kLabelPad;
  std::map<std::pair<int, int>, int> seen;  // transitions from one state to the same target
  std::vector<QRectF> placed_labels;
  for (int s = 0; s < n; ++s) {
    const sct::State& st = t.states[static_cast<std::size_t>(s)];
    for (std::size_t k = 0; k < st.transitions.size(); ++k) {
      const int to = t.state_index(st.transitions[k].to);
      if (to < 0) continue;  // the loader refuses these; nothing to draw to
      FsmEdge e;
      e.from = s;
      e.to = to;
      e.transition = static_cast<int>(k);
      const QPointF outward = route_edge(g, frame, s, to, seen[{s, to}]++, e);
      // The current state's transitions carry their live metric; the status lists them
      // in template order (TransitionStatus k = transition k).
      if (s == out.highlighted && k < status.transitions.size() &&
          status.transitions[k].to == st.transitions[k].to) {
        const sct::TransitionStatus& ts = status.transitions[k];
        e.live = true;
        e.fires = ts.fires;
        e.label = transition_label(st.transitions[k], ts);
        const QSizeF size(metrics.horizontalAdvance(e.label) + 2 * kLabelPad, label_h);
        e.label_rect =
            place_label(e, outward, size, out.flow == Qt::Vertical, area, out.nodes, placed_labels);
        placed_labels.push_back(e.label_rect);
      }
      out.edges.push_back(std::move(e));
    }
  }
  return out;
}

// --- FsmGraphView ---------------------------------------------------------------------------

FsmGraphView::FsmGraphView(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("task.graph"));
  setAccessibleName(tr("State machine"));
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setAttribute(Qt::WA_OpaquePaintEvent);  // paintEvent fills every pixel
}

QSize FsmGraphView::sizeHint() const { return {260, 260}; }

QSize FsmGraphView::minimumSizeHint() const { return {160, 120}; }

void FsmGraphView::set_template(const sct::Template& t) {
  template_ = t;
  selected_ = -1;
  relayout();
}

void FsmGraphView::clear() {
  template_.reset();
  status_ = TaskStatus{};
  selected_ = -1;
  relayout();
}

void FsmGraphView::set_selected_state(int state) {
  const int n = template_ ? static_cast<int>(template_->states.size()) : 0;
  const int s = state >= 0 && state < n ? state : -1;
  if (s == selected_) return;
  selected_ = s;
  relayout();
}

int FsmGraphView::state_at(const QPointF& p) const {
  for (const FsmNode& node : graph_layout().nodes) {
    if (node.rect.contains(p)) return node.state;
  }
  return -1;
}

void FsmGraphView::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton) return QWidget::mousePressEvent(e);
  set_selected_state(state_at(e->position()));
  Q_EMIT state_selected(selected_);
}

void FsmGraphView::mouseDoubleClickEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton) return QWidget::mouseDoubleClickEvent(e);
  const int s = state_at(e->position());
  if (s >= 0) Q_EMIT state_activated(s);
}

void FsmGraphView::set_status(const TaskStatus& status) {
  status_ = status;
  relayout();
}

FsmLayout FsmGraphView::compute() const {
  if (!template_) return {};
  FsmLayout layout = compute_fsm_layout(*template_, status_, QRectF(rect()), QFontMetricsF(font()));
  for (FsmNode& node : layout.nodes) node.selected = node.state == selected_;
  return layout;
}

const FsmLayout& FsmGraphView::graph_layout() const {
  if (laid_out_at_ != size()) {
    layout_ = compute();
    laid_out_at_ = size();
  }
  return layout_;
}

void FsmGraphView::relayout() {
  layout_ = compute();
  laid_out_at_ = size();
  // What a screen reader says instead of the picture.
  QStringList states;
  for (const FsmNode& node : layout_.nodes) {
    QString s = node.name;
    if (node.current) s += QStringLiteral(" (%1)").arg(tr("current"));
    if (node.selected) s += QStringLiteral(" (%1)").arg(tr("selected"));
    if (node.goal) {
      s += QStringLiteral(" (%1)").arg(node.reached ? tr("goal reached") : tr("goal"));
    }
    states << s;
  }
  const QString description = states.isEmpty()
                                  ? tr("No template")
                                  : tr("States: %1").arg(states.join(QStringLiteral(", ")));
  if (description != description_) {
    description_ = description;
    setAccessibleDescription(description_);
  }
  update();
}

void FsmGraphView::changeEvent(QEvent* e) {
  QWidget::changeEvent(e);
  if (e->type() == QEvent::FontChange) relayout();
  if (e->type() == QEvent::PaletteChange) update();
}

bool FsmGraphView::event(QEvent* e) {
  if (e->type() == QEvent::ToolTip) {
    const auto* help = static_cast<QHelpEvent*>(e);
    for (const FsmNode& node : graph_layout().nodes) {
      if (node.rect.contains(help->pos())) {
        QToolTip::showText(help->globalPos(), node.tooltip, this, node.rect.toAlignedRect());
        return true;
      }
    }
    QToolTip::hideText();
    e->ignore();
    return true;
  }
  return QWidget::event(e);
}

void FsmGraphView::paintEvent(QPaintEvent* /*e*/) {
  const FsmLayout& layout = graph_layout();
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  if (!template_) {
    p.setPen(palette().color(QPalette::PlaceholderText));
    p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, tr("No template: direct teleoperation"));
    return;
  }
  p.setRenderHint(QPainter::Antialiasing);
  const QColor ink = palette().color(QPalette::Text);
  const QColor highlight = palette().color(QPalette::Highlight);
  const QColor reached(46, 160, 67);  // green: the goal is reached

  const auto draw_arrow = [&p](const QPainterPath& path, const QPolygonF& head, const QColor& color,
                               double width) {
    p.setPen(QPen(color, width));
    p.setBrush(Qt::NoBrush);
    p.drawPath(path);
    p.setPen(Qt::NoPen);
    p.setBrush(color);
    p.drawPolygon(head);
  };
  {
    QPainterPath entry;
    entry.moveTo(layout.entry.p1());
    entry.lineTo(layout.entry.p2());
    draw_arrow(entry, layout.entry_head, ink, 1.2);
    p.setBrush(ink);
    p.drawEllipse(layout.entry.p1(), 3.0, 3.0);
  }
  // Idle transitions first, so the live ones stay on top.
  for (const bool live : {false, true}) {
    for (const FsmEdge& e : layout.edges) {
      if (e.live != live) continue;
      QColor color = ink;
      if (!live) color.setAlpha(150);
      if (live) color = e.fires ? reached : highlight;
      draw_arrow(e.path, e.arrow_head, color, live ? 2.0 : 1.2);
    }
  }

  const double radius = 6.0;
  for (const FsmNode& node : layout.nodes) {
    const QColor fill = node.reached   ? reached
                        : node.current ? highlight
                                       : palette().color(QPalette::Button);
    p.setPen(QPen(ink, node.goal ? 2.5 : 1.0));
    p.setBrush(fill);
    p.drawRoundedRect(node.rect, radius, radius);
    if (node.goal) {
      // A double outline marks the goal, as accepting states are drawn.
      p.setPen(QPen(ink, 1.0));
      p.setBrush(Qt::NoBrush);
      p.drawRoundedRect(node.rect.adjusted(3, 3, -3, -3), radius - 2, radius - 2);
    }
    if (node.selected) {
      // A dashed ring outside the box: the state the Task dock's buttons act on.
      p.setPen(QPen(highlight, 2.0, Qt::DashLine));
      p.setBrush(Qt::NoBrush);
      p.drawRoundedRect(node.rect.adjusted(-4, -4, 4, 4), radius + 3, radius + 3);
    }
    p.setPen(node.current ? palette().color(QPalette::HighlightedText)
                          : palette().color(QPalette::ButtonText));
    const QString text =
        p.fontMetrics().elidedText(node.name, Qt::ElideRight, node.rect.toRect().width() - 6);
    p.drawText(node.rect, Qt::AlignCenter, text);
  }

  for (const FsmEdge& e : layout.edges) {
    if (e.label.isEmpty()) continue;
    p.setPen(QPen(e.fires ? reached : highlight, 1.0));
    p.setBrush(palette().color(QPalette::ToolTipBase));
    p.drawRoundedRect(e.label_rect, 3.0, 3.0);
    p.setPen(palette().color(QPalette::ToolTipText));
    p.drawText(e.label_rect, Qt::AlignCenter, e.label);
  }
}

}  // namespace scs::ui
