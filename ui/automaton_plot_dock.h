#pragma once
// The "Automaton" dock: the SCIA automaton's live plot for the running trial
// (sct-integrated-autonomy Fig. 5 centre). Four stacked strips over the last kWindowS
// seconds: the user's command x (components), the automaton's command (issued while it
// drives, the ghost's would-be x while the user does), kappa of the vMF (log scale, the
// clip range of Alg. 1 line 12) and the best loss L; shaded where the automaton drives.
//
// Reads TemplateCommandSource::samples_since() on a ~10 Hz timer (only the new samples) and
// turns the window into a model of polylines in unit strip coordinates, which the paint
// event maps to pixels: tests read model(), not pixels. Hand-painted (no QtCharts).
#include <QColor>
#include <QPolygonF>
#include <QSize>
#include <QString>
#include <QWidget>
#include <cstdint>
#include <deque>
#include <memory>
#include <utility>
#include <vector>

#include "core/sct/template_command_source.h"

class QPaintEvent;
class QTimer;

namespace scs::ui {

// One curve: points in its strip's unit square, x = 0 at the window's start and 1 at its
// end, y = 0 at the strip's bottom value and 1 at its top value.
struct PlotCurve {
  QString name;
  QColor colour;
  QPolygonF points;
};

struct PlotStrip {
  QString title;
  double y_bottom = 0.0, y_top = 1.0;  // the values at y = 0 and y = 1
  bool log_scale = false;              // y is log10 between y_bottom and y_top
  std::vector<PlotCurve> curves;
};

struct AutomatonPlotModel {
  double t_begin_s = 0.0;  // sim time at x = 0 (x = 1 is t_begin_s + kWindowS)
  std::vector<PlotStrip> strips;
  // Where the automaton drives, as [x_begin, x_end] intervals in unit x.
  std::vector<std::pair<double, double>> autonomy_spans;
};

class AutomatonPlotDock : public QWidget {
  Q_OBJECT

 public:
  static constexpr double kWindowS = 20.0;
  static constexpr int kRefreshIntervalMs = 100;
  enum StripIndex { kUserStrip = 0, kAutomatonStrip, kKappaStrip, kLossStrip, kStripCount };
  // Alg. 1 line 12 clips kappa to [0.1, 100]: the natural range of its log axis.
  static constexpr double kKappaBottom = 0.1, kKappaTop = 100.0;

  explicit AutomatonPlotDock(QWidget* parent = nullptr);

  // The template whose automaton is plotted (null: none). A new source clears the plot.
  void set_source(std::shared_ptr<const TemplateCommandSource> source);
  // Reads the new samples now (the timer does it ~10 times a second).
  void refresh();
  void clear();

  // The samples of the window (oldest first) and what is drawn of them.
  [[nodiscard]] const std::deque<AutomatonSample>& samples() const { return samples_; }
  [[nodiscard]] const AutomatonPlotModel& model() const { return model_; }
  [[nodiscard]] bool has_source() const { return source_ != nullptr; }

  [[nodiscard]] QSize sizeHint() const override { return {320, 360}; }
  [[nodiscard]] QSize minimumSizeHint() const override { return {160, 160}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  void rebuild_model();

  std::shared_ptr<const TemplateCommandSource> source_;
  std::deque<AutomatonSample> samples_;
  std::uint64_t last_seq_ = 0;
  AutomatonPlotModel model_;
  QTimer* timer_ = nullptr;
};

}  // namespace scs::ui
