// The Task dock's state-machine graph: a box per state of a shipped template, an arrow per
// transition, the current state filled and its transitions labelled with the live metric.
// Geometry through FsmGraphView::graph_layout(); one test reads pixels of widget->grab().
#include <QColor>
#include <QImage>
#include <QPalette>
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/sct/sct_yaml.h"
#include "support/ui_fixture.h"
#include "ui/fsm_graph_view.h"

namespace scs::test {
namespace {

using ui::FsmEdge;
using ui::FsmEdgeShape;
using ui::FsmGraphView;
using ui::FsmLayout;
using ui::FsmNode;

sct::Template shipped(const std::string& name) {
  Expected<sct::Template> t = sct::resolve_template(name);
  if (!t.ok()) ADD_FAILURE() << t.error().str();
  return t.ok() ? t.value() : sct::Template{};
}

// The status TemplateCommandSource reports while `state` runs.
TaskStatus status_in(const sct::Template& t, const std::string& state,
                     std::vector<sct::TransitionStatus> transitions = {}) {
  TaskStatus s;
  s.template_name = t.name;
  for (const sct::State& st : t.states) s.states.push_back(st.name);
  s.current = t.state_index(state);
  s.goal = t.state_index(t.goal);
  s.goal_reached = s.current == s.goal;
  s.transitions = std::move(transitions);
  return s;
}

sct::TransitionStatus live(const std::string& to, double value, double threshold,
                           sct::Comparison when, bool fires = false) {
  sct::TransitionStatus ts;
  ts.to = to;
  ts.value = value;
  ts.threshold = threshold;
  ts.when = when;
  ts.fires = fires;
  return ts;
}

// Every shape of arrow: a branch (b, c in one layer), an edge within that layer, a
// self-loop, two transitions between the same states, a forward arc past a layer, a back
// arc over two layers, and a state nothing leads to.
sct::Template every_kind_of_edge() {
  sct::Template t;
  t.name = "shapes";
  t.initial = "a";
  t.goal = "d";
  const auto state = [&t](const std::string& name, std::vector<std::string> to) {
    sct::State s;
    s.name = name;
    for (const std::string& target : to) {
      sct::Transition tr;
      tr.to = target;
      s.transitions.push_back(tr);
    }
    t.states.push_back(s);
  };
  state("a", {"b", "b", "c", "d"});
  state("b", {"b", "c"});
  state("c", {"d"});
  state("d", {"a"});
  state("orphan", {"a"});
  return t;
}

class FsmGraphViewTest : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    view_ = std::make_unique<FsmGraphView>();
    view_->resize(280, 360);  // the Task dock's width in the default layout
  }
  void TearDown() override {
    view_.reset();
    UiTest::TearDown();
  }
  [[nodiscard]] const FsmLayout& graph() const { return view_->graph_layout(); }
  [[nodiscard]] const FsmNode& node(const char* name) const {
    const FsmNode* n = graph().node(QString::fromLatin1(name));
    if (n == nullptr) throw std::runtime_error(std::string("no node ") + name);
    return *n;
  }
  [[nodiscard]] const FsmEdge& edge(const char* from, const char* to) const {
    const FsmEdge* e = graph().edge(QString::fromLatin1(from), QString::fromLatin1(to));
    if (e == nullptr) throw std::runtime_error(std::string("no edge ") + from + " -> " + to);
    return *e;
  }
  // Whether p lies on r's border (within the antialiasing of a line).
  static bool on_border(const QRectF& r, const QPointF& p) {
    return r.adjusted(-1.5, -1.5, 1.5, 1.5).contains(p) &&
           !r.adjusted(1.5, 1.5, -1.5, -1.5).contains(p);
  }

  std::unique_ptr<FsmGraphView> view_;
};

TEST_F(FsmGraphViewTest, EveryStateIsABoxInsideTheViewAndNoTwoOverlap) {
  ASSERT_GE(sct::shipped_template_names().size(), 4u);
  for (const QSize size : {QSize(280, 360), QSize(720, 200), QSize(160, 120)}) {
    view_->resize(size);
    for (const std::string& name : sct::shipped_template_names()) {
      SCOPED_TRACE(name + " at " + std::to_string(size.width()) + "x" +
                   std::to_string(size.height()));
      const sct::Template t = shipped(name);
      view_->set_template(t);
      view_->set_status(status_in(t, t.initial));
      ASSERT_EQ(graph().nodes.size(), t.states.size());
      for (std::size_t i = 0; i < t.states.size(); ++i) {
        const FsmNode* n = graph().node(QString::fromStdString(t.states[i].name));
        ASSERT_NE(n, nullptr) << t.states[i].name;
        EXPECT_EQ(n->state, static_cast<int>(i));
        EXPECT_GT(n->rect.width(), 1.0) << t.states[i].name;
        EXPECT_GT(n->rect.height(), 1.0) << t.states[i].name;
        EXPECT_TRUE(QRectF(view_->rect()).contains(n->rect)) << t.states[i].name;
        for (std::size_t j = 0; j < i; ++j) {
          EXPECT_FALSE(graph().nodes[i].rect.intersects(graph().nodes[j].rect))
              << t.states[i].name << " overlaps " << t.states[j].name;
        }
      }
      EXPECT_TRUE(node(t.initial.c_str()).initial);
      EXPECT_EQ(node(t.initial.c_str()).layer, 0);
    }
  }
}

TEST_F(FsmGraphViewTest, LayersGoDownATallViewAndAcrossAWideOne) {
  const sct::Template t = shipped("grasp");
  view_->set_template(t);
  // grasp is a chain: approach -> close -> lift -> lifted, close -> approach back.
  EXPECT_EQ(node("approach").layer, 0);
  EXPECT_EQ(node("close").layer, 1);
  EXPECT_EQ(node("lift").layer, 2);
  EXPECT_EQ(node("lifted").layer, 3);
  EXPECT_EQ(graph().flow, Qt::Vertical);
  EXPECT_LT(node("approach").rect.bottom(), node("close").rect.top());
  EXPECT_LT(node("lift").rect.bottom(), node("lifted").rect.top());

  view_->resize(720, 200);
  EXPECT_EQ(graph().flow, Qt::Horizontal);
  EXPECT_LT(node("approach").rect.right(), node("close").rect.left());
  EXPECT_LT(node("lift").rect.right(), node("lifted").rect.left());

  // Deterministic: the same template at the same size, the same boxes.
  const QRectF before = node("lift").rect;
  view_->set_template(t);
  EXPECT_EQ(node("lift").rect, before);
}

TEST_F(FsmGraphViewTest, EveryTransitionIsAnArrowFromItsStateToItsTarget) {
  for (const std::string& name : sct::shipped_template_names()) {
    SCOPED_TRACE(name);
    const sct::Template t = shipped(name);
    view_->set_template(t);
    std::size_t transitions = 0;
    for (const sct::State& s : t.states) transitions += s.transitions.size();
    ASSERT_EQ(graph().edges.size(), transitions);
    for (std::size_t s = 0; s < t.states.size(); ++s) {
      for (std::size_t k = 0; k < t.states[s].transitions.size(); ++k) {
        const std::string& to = t.states[s].transitions[k].to;
        SCOPED_TRACE(t.states[s].name + " -> " + to);
        const auto it =
            std::find_if(graph().edges.begin(), graph().edges.end(), [&](const FsmEdge& e) {
              return e.from == static_cast<int>(s) && e.transition == static_cast<int>(k);
            });
        ASSERT_NE(it, graph().edges.end());
        ASSERT_EQ(it->to, t.state_index(to));
        const QRectF& from_rect = graph().nodes[s].rect;
        const QRectF& to_rect = graph().nodes[static_cast<std::size_t>(it->to)].rect;
        EXPECT_TRUE(on_border(from_rect, it->path.pointAtPercent(0.0)));
        EXPECT_TRUE(on_border(to_rect, it->path.pointAtPercent(1.0)));
        ASSERT_EQ(it->arrow_head.size(), 3);
        EXPECT_EQ(it->arrow_head.front(), it->path.pointAtPercent(1.0)) << "the tip at the target";
      }
    }
  }

  // The way back is its own arrow: arcs out beside the boxes, not over the way forward.
  view_->set_template(shipped("grasp"));
  const FsmEdge& forward = edge("approach", "close");
  const FsmEdge& back = edge("close", "approach");
  EXPECT_EQ(forward.shape, FsmEdgeShape::kStraight);
  EXPECT_EQ(back.shape, FsmEdgeShape::kBackArc);
  const QPointF mid = back.path.pointAtPercent(0.5);
  EXPECT_LT(mid.x(), std::min(node("approach").rect.left(), node("close").rect.left()))
      << "the back arc swings out to the left of the chain";
  EXPECT_GE(mid.x(), 0.0);
}

TEST_F(FsmGraphViewTest, SelfLoopsParallelAndBackArcsAreDistinctAndVisible) {
  const sct::Template t = every_kind_of_edge();
  view_->set_template(t);
  ASSERT_EQ(graph().nodes.size(), 5u);
  ASSERT_EQ(graph().edges.size(), 9u);
  EXPECT_EQ(node("a").layer, 0);
  EXPECT_EQ(node("b").layer, 1);
  EXPECT_EQ(node("c").layer, 1);
  EXPECT_EQ(node("d").layer, 1) << "a -> d directly";
  EXPECT_EQ(node("orphan").layer, 2) << "unreached: a last layer";

  // Visible: past its ends, no arrow runs through a box (boxes are drawn over arrows).
  const QRectF area(view_->rect());
  for (const FsmEdge& e : graph().edges) {
    for (double f = 0.1; f < 0.95; f += 0.05) {
      const QPointF p = e.path.pointAtPercent(f);
      EXPECT_TRUE(area.contains(p)) << e.from << " -> " << e.to << " at " << f;
      for (const FsmNode& n : graph().nodes) {
        EXPECT_FALSE(n.rect.adjusted(1, 1, -1, -1).contains(p))
            << e.from << " -> " << e.to << " at " << f << " runs through " << n.name.toStdString();
      }
    }
  }
  const FsmEdge& loop = edge("b", "b");
  EXPECT_EQ(loop.shape, FsmEdgeShape::kSelfLoop);
  EXPECT_TRUE(on_border(node("b").rect, loop.path.pointAtPercent(0.0)));
  EXPECT_TRUE(on_border(node("b").rect, loop.path.pointAtPercent(1.0)));
  EXPECT_NE(loop.path.pointAtPercent(0.0), loop.path.pointAtPercent(1.0));

  // a -> b twice: two arrows side by side.
  std::vector<const FsmEdge*> a_to_b;
  for (const FsmEdge& e : graph().edges) {
    if (e.from == 0 && e.to == 1) a_to_b.push_back(&e);
  }
  ASSERT_EQ(a_to_b.size(), 2u);
  EXPECT_GT(
      QLineF(a_to_b[0]->path.pointAtPercent(0.5), a_to_b[1]->path.pointAtPercent(0.5)).length(),
      4.0);
  EXPECT_EQ(edge("b", "c").shape, FsmEdgeShape::kBackArc) << "within one layer";
  EXPECT_EQ(edge("d", "a").shape, FsmEdgeShape::kBackArc);
  EXPECT_EQ(edge("orphan", "a").shape, FsmEdgeShape::kBackArc);
}

TEST_F(FsmGraphViewTest, TheCurrentStateIsHighlightedAndFollowsTheStatus) {
  const sct::Template t = shipped("grasp");
  view_->set_template(t);
  EXPECT_EQ(graph().highlighted, -1) << "no status yet: nothing runs";

  view_->set_status(status_in(t, "approach"));
  EXPECT_EQ(graph().highlighted, t.state_index("approach"));
  for (const FsmNode& n : graph().nodes) {
    EXPECT_EQ(n.current, n.name == QStringLiteral("approach")) << n.name.toStdString();
    EXPECT_EQ(n.goal, n.name == QStringLiteral("lifted")) << n.name.toStdString();
    EXPECT_FALSE(n.reached);
  }
  EXPECT_TRUE(view_->accessibleDescription().contains(QStringLiteral("approach (current)")))
      << view_->accessibleDescription().toStdString();

  view_->set_status(status_in(t, "close"));
  EXPECT_EQ(graph().highlighted, t.state_index("close"));
  EXPECT_TRUE(node("close").current);
  EXPECT_FALSE(node("approach").current);

  view_->set_status(status_in(t, "lifted"));
  EXPECT_TRUE(node("lifted").current);
  EXPECT_TRUE(node("lifted").reached);

  TaskStatus failed = status_in(t, "approach");
  failed.current = -1;
  failed.error = "no bottle in this scene";
  view_->set_status(failed);
  EXPECT_EQ(graph().highlighted, -1);
  EXPECT_EQ(graph().nodes.size(), 4u) << "the machine stays on view";

  view_->clear();
  EXPECT_FALSE(view_->has_template());
  EXPECT_TRUE(graph().nodes.empty());
}

TEST_F(FsmGraphViewTest, TheCurrentStatesTransitionsCarryTheirLiveMetricAndThreshold) {
  const sct::Template t = shipped("grasp");
  view_->set_template(t);
  view_->set_status(
      status_in(t, "approach", {live("close", 0.3141, 0.012, sct::Comparison::kBelow)}));
  EXPECT_TRUE(edge("approach", "close").live);
  EXPECT_EQ(edge("approach", "close").label, QStringLiteral("distance 0.3141 / < 0.012 m"));
  for (const FsmEdge& e : graph().edges) {
    if (e.from == t.state_index("approach")) continue;
    EXPECT_FALSE(e.live) << e.from << " -> " << e.to;
    EXPECT_TRUE(e.label.isEmpty()) << e.label.toStdString();
  }

  // The next refresh: new numbers, and a condition that holds.
  view_->set_status(
      status_in(t, "approach", {live("close", 0.0105, 0.012, sct::Comparison::kBelow, true)}));
  EXPECT_EQ(edge("approach", "close").label, QStringLiteral("distance 0.0105 / < 0.012 m"));
  EXPECT_TRUE(edge("approach", "close").fires);

  // In close both ways out are labelled; the way in is not any more.
  view_->set_status(status_in(t, "close",
                              {live("lift", 0.0, 0.5, sct::Comparison::kAbove),
                               live("approach", 1.25, 3.0, sct::Comparison::kAbove)}));
  EXPECT_EQ(edge("close", "lift").label, QStringLiteral("grasped 0 / > 0.5"));
  EXPECT_EQ(edge("close", "approach").label, QStringLiteral("time 1.25 / > 3 s"));
  EXPECT_FALSE(edge("approach", "close").live);
  EXPECT_TRUE(edge("approach", "close").label.isEmpty());

  // Readable: inside the view, over no box and not over each other.
  const QRectF lift = edge("close", "lift").label_rect;
  const QRectF approach = edge("close", "approach").label_rect;
  EXPECT_FALSE(lift.intersects(approach));
  for (const QRectF& label : {lift, approach}) {
    EXPECT_TRUE(QRectF(view_->rect()).contains(label));
    for (const FsmNode& n : graph().nodes) {
      EXPECT_FALSE(label.intersects(n.rect)) << n.name.toStdString();
    }
  }

  // The same texts as the transition table's columns.
  const sct::TransitionStatus ts = live("tilt", 1.0472, 1.0472, sct::Comparison::kAbove);
  EXPECT_EQ(ui::transition_value_text(ts), QStringLiteral("1.047"));
  EXPECT_EQ(ui::transition_threshold_text(ts), QStringLiteral("> 1.047"));
}

TEST_F(FsmGraphViewTest, AStatusOfAnotherMachineLabelsNothing) {
  const sct::Template t = shipped("grasp");
  view_->set_template(t);
  // Transition 0 of approach goes to close, not lift: not this template's status.
  view_->set_status(status_in(t, "approach", {live("lift", 1.0, 0.5, sct::Comparison::kBelow)}));
  for (const FsmEdge& e : graph().edges) EXPECT_TRUE(e.label.isEmpty()) << e.label.toStdString();
  EXPECT_TRUE(node("approach").current);
}

TEST_F(FsmGraphViewTest, TheCurrentStateIsPaintedInItsOwnColour) {
  // Without a template the view still paints (its placeholder text).
  const QImage empty = view_->grab().toImage();
  EXPECT_FALSE(empty.isNull());

  const sct::Template t = shipped("grasp");
  view_->set_template(t);
  view_->set_status(status_in(t, "approach"));
  // Inside the box, left of the centred name, clear of the border.
  const auto colour_of = [this](const char* name) {
    const QImage image = view_->grab().toImage();
    const QRectF r = node(name).rect;
    const QPointF p(r.left() + 4.0, r.center().y());
    return image.pixelColor((p * image.devicePixelRatio()).toPoint());
  };
  const QColor highlight = view_->palette().color(QPalette::Highlight);
  EXPECT_EQ(colour_of("approach"), highlight);
  EXPECT_NE(colour_of("close"), highlight);
  EXPECT_NE(colour_of("approach"), colour_of("close"));

  view_->set_status(status_in(t, "close"));
  EXPECT_EQ(colour_of("close"), highlight);
  EXPECT_NE(colour_of("approach"), highlight);
  EXPECT_EQ(colour_of("approach"), colour_of("lift")) << "every other state alike";
}

TEST_F(FsmGraphViewTest, HasANameAndAMinimumSize) {
  EXPECT_FALSE(view_->accessibleName().isEmpty());
  EXPECT_GE(view_->minimumSizeHint().width(), 120);
  EXPECT_GE(view_->minimumSizeHint().height(), 100);
  view_->set_template(shipped("pour"));
  EXPECT_TRUE(view_->accessibleDescription().contains(QStringLiteral("done (goal)")))
      << view_->accessibleDescription().toStdString();
}

}  // namespace
}  // namespace scs::test
