// The pictures and the oscillation measure of a run (analysis/io/svg_plot.hpp).
#include "analysis/io/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace mortise;

TEST(OscillationMeasure, IsZeroOnAStraightLineAndTheRmsOfTheRippleOtherwise) {
  std::vector<double> line, ripple;
  const double mean = 10.0, amplitude = 0.3;
  const double s[] = {0.0, 1.0, 0.0, -1.0};
  for (int k = 0; k < 41; ++k) {
    line.push_back(2.0 + 0.5 * k);
    ripple.push_back(mean + amplitude * s[k % 4]);
  }
  EXPECT_NEAR(oscillation_measure(line), 0.0, 1e-14);
  // The centred average of 5 values of a sequence of period 4 is mean - amplitude s_k / 5, so
  // y - average = 1.2 amplitude s_k, whose RMS is 1.2 amplitude / sqrt(2) (over whole periods).
  std::vector<double> periods(ripple.begin(), ripple.begin() + 4 * 9 + 4);
  EXPECT_NEAR(oscillation_measure(periods), 1.2 * amplitude / std::sqrt(2.0) / mean, 1e-12);
  EXPECT_TRUE(std::isnan(oscillation_measure({1.0, 2.0, 1.0, 2.0}))); // too short for a window
}

TEST(SvgChart, DrawsEverySeriesAndEscapesText) {
  Plot plot{"a <title> & more", "t", "R", {}};
  plot.series.push_back({"line", {{0, 0}, {1, 1}, {2, NAN}, {3, 2}}, true});
  plot.series.push_back({"dots", {{0, 1}, {1, 2}}, false});
  const std::string svg = svg_chart(plot);
  EXPECT_NE(svg.find("a &lt;title&gt; &amp; more"), std::string::npos);
  EXPECT_EQ(svg.find("<title>"), std::string::npos);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  std::size_t circles = 0;
  for (std::size_t at = svg.find("<circle"); at != std::string::npos;
       at = svg.find("<circle", at + 1))
    ++circles;
  EXPECT_EQ(circles, 2u);
  EXPECT_EQ(svg.find("nan"), std::string::npos); // non-finite points are skipped
  EXPECT_NE(svg.rfind("</svg>"), std::string::npos);
}

TEST(SvgChart, AScatterOfManyPointsDrawsOneDotPerHalfPixel) {
  // 100 000 points on a parabola (a pressure profile of every Gauss point of a fine mesh): the
  // picture needs a dot per half-pixel cell of the 540 x 320 pixel plot area, not per point.
  Plot plot{"profile", "r/a", "p/p0", {}};
  PlotSeries dots{"points", {}, false};
  for (int k = 0; k <= 100000; ++k) {
    const double x = 1e-5 * k;
    dots.points.push_back({x, 1 - x * x});
  }
  plot.series.push_back(dots);
  const std::string svg = svg_chart(plot);
  std::size_t circles = 0;
  for (std::size_t at = svg.find("<circle"); at != std::string::npos;
       at = svg.find("<circle", at + 1))
    ++circles;
  // The curve crosses about 2 (540 + 320) half-pixel cells: between one and two per column.
  EXPECT_GT(circles, 2u * 540 * 9 / 10);
  EXPECT_LT(circles, 2u * (540 + 320) + 10);
  EXPECT_LT(svg.size(), 200000u);
  // Both ends are drawn: the first point at the left edge of the data, the last at the right.
  // (x0 = -0.05 and x1 = 1.05 after the 5% margin: px(0) = 80 + 540 / 22, px(1) = 620 - 540 / 22.)
  const double left = 80 + 540.0 / 22, right = 620 - 540.0 / 22;
  auto has_dot_near = [&](double cx) {
    for (std::size_t at = svg.find("<circle cx=\""); at != std::string::npos;
         at = svg.find("<circle cx=\"", at + 1))
      if (std::abs(std::stod(svg.substr(at + 12)) - cx) <= 0.5)
        return true;
    return false;
  };
  EXPECT_TRUE(has_dot_near(left));
  EXPECT_TRUE(has_dot_near(right));
}
