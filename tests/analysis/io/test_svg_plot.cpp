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
  EXPECT_EQ(oscillation_measure({1.0, 2.0}), 0.0); // too short for a window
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
