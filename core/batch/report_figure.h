#pragma once
// The reproduction report's figures (core/batch/reproduce.h): grouped box plots (the
// papers' Figs. 5-7 style) and bar charts with error bars, written as SVG and as PNG from
// one layout. The PNG is drawn with OpenCV's imgproc and encoded with libpng.
#include <optional>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/study/results_query.h"

namespace scs::batch {

// One category's value in one series: a box, or a bar (value, and +-err when err > 0).
struct FigureCell {
  std::optional<study::BoxStats> box;
  std::optional<double> bar;
  double err = 0.0;
};

struct FigureSeries {
  std::string name;               // the legend's ("beginner", "expert", "ours", ...)
  std::vector<FigureCell> cells;  // one per category; a cell with neither is left empty
};

struct Figure {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;  // along x
  std::vector<FigureSeries> series;     // side by side within a category
  std::optional<double> y_max;          // the axis' top (100 for a percentage), else fitted
};

// The figure as an SVG document.
[[nodiscard]] std::string figure_svg(const Figure& figure);
// Writes `stem`.svg and `stem`.png; the error names the file that could not be written.
[[nodiscard]] Expected<void> write_figure(const Figure& figure, const std::string& stem);

}  // namespace scs::batch
