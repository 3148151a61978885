// The reproduction report's statistics and figures: the Mann-Whitney U test the sct
// paper's Table I uses, and a figure's SVG that draws every box and bar it is given.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/batch/report_figure.h"
#include "core/batch/reproduce_report.h"

namespace scs::batch {
namespace {

using ::testing::HasSubstr;

TEST(ReproduceReport, MannWhitneyGivesTheNormalApproximationsTwoSidedP) {
  // Fully separated samples of 5: U = 0, z = (12.5 - 0.5) / sqrt(25 * 11 / 12) = 2.5067,
  // p = erfc(z / sqrt 2) = 0.01219 (scipy.stats.mannwhitneyu, asymptotic, continuity).
  EXPECT_NEAR(mann_whitney_p({1, 2, 3, 4, 5}, {6, 7, 8, 9, 10}), 0.01219, 5e-5);
  EXPECT_NEAR(mann_whitney_p({6, 7, 8, 9, 10}, {1, 2, 3, 4, 5}), 0.01219, 5e-5);
  // Interleaved: U = 6 of mean 8, sd sqrt(12): z = 0.4330, p = 0.6650.
  EXPECT_NEAR(mann_whitney_p({1, 3, 5, 7}, {2, 4, 6, 8}), 0.6650, 5e-4);
  EXPECT_DOUBLE_EQ(mann_whitney_p({2, 2, 2}, {2, 2, 2}), 1.0);  // all tied
  EXPECT_TRUE(std::isnan(mann_whitney_p({}, {1.0})));
}

TEST(ReproduceReport, AFigureDrawsEachBoxAndBarWithItsLabels) {
  study::BoxStats box = study::box_stats({1, 2, 3, 4, 100});
  Figure f{"Fig. 5 <time>",
           "time (s)",
           {"direct", "ours"},
           {{"beginner", {}}, {"expert", {}}},
           std::nullopt};
  f.series[0].cells = {{box, std::nullopt}, {std::nullopt, 5.0, 1.0}};
  f.series[1].cells = {{}, {std::nullopt, 3.0}};
  const std::string svg = figure_svg(f);
  EXPECT_THAT(svg, HasSubstr(">Fig. 5 &lt;time&gt;</text>"));
  EXPECT_THAT(svg, HasSubstr(">direct</text>"));
  EXPECT_THAT(svg, HasSubstr(">expert</text>"));
  // A box, its outlier, two bars and two legend swatches: six rects beside the background.
  std::size_t rects = 0;
  for (std::size_t at = svg.find("<rect"); at != std::string::npos;
       at = svg.find("<rect", at + 1)) {
    ++rects;
  }
  EXPECT_EQ(rects, 7u);
}

}  // namespace
}  // namespace scs::batch
