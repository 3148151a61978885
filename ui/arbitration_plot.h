#pragma once
// The arbitration factor beta and the expertise factor e_x over the steps of a trial
// (adaptive-arbitration-expertise Fig. 4): y from 0 to 1, x = step (1-based), one point per
// step joined by lines, a legend. Hand-painted like the automaton plot (no QtCharts);
// point_px() is the mapping the paint event uses, so tests can sample the pixels under it.
#include <QColor>
#include <QPointF>
#include <QRectF>
#include <QSize>
#include <QString>
#include <QWidget>
#include <vector>

#include "core/arbitration/arbitration_command_source.h"

class QPaintEvent;

namespace scs::ui {

class ArbitrationPlot : public QWidget {
  Q_OBJECT

 public:
  // The palette of the automaton plot: beta blue, e_x orange.
  static QColor beta_colour() { return {0x19, 0x76, 0xd2}; }
  static QColor expertise_colour() { return {0xef, 0x6c, 0x00}; }
  // The x axis shows at least this many steps, so the first few do not fill the width.
  static constexpr int kMinSteps = 10;

  explicit ArbitrationPlot(QWidget* parent = nullptr);

  // The steps to draw (oldest first) and the title above them ("Trial 2: red cube").
  void set_series(std::vector<ArbitrationSeriesPoint> series, const QString& title = {});
  // Shown instead of the curves while there are no steps.
  void set_message(const QString& text);

  [[nodiscard]] const std::vector<ArbitrationSeriesPoint>& series() const { return series_; }
  [[nodiscard]] const QString& message() const { return message_; }
  // The last step on the x axis (at its right edge).
  [[nodiscard]] int x_max() const;
  // The data rectangle: step 1 at its left edge, x_max() at its right, y = 0 at its bottom.
  [[nodiscard]] QRectF plot_rect() const;
  [[nodiscard]] QPointF point_px(double step, double value) const;

  [[nodiscard]] QSize sizeHint() const override { return {320, 200}; }
  [[nodiscard]] QSize minimumSizeHint() const override { return {160, 120}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  std::vector<ArbitrationSeriesPoint> series_;
  QString title_;
  QString message_;
};

}  // namespace scs::ui
