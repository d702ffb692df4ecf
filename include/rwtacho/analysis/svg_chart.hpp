// A small chart writer for the HTML report: one inline SVG per chart (lines, steps, points,
// bars, error bars on linear or logarithmic axes, ticks, a legend). No script, no external
// resource: the SVG is text inside the page.
#pragma once

#include <string>
#include <vector>

namespace rwtacho::analysis {

struct ChartSeries {
  enum class Style { Line, Steps, Points, Bars };
  std::string name;
  Style style = Style::Line;
  std::string color = "#1f77b4";
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> err;  ///< optional, one standard error per point (drawn as error bars)
  bool dashed = false;
};

struct Chart {
  std::string title;
  std::string xLabel;
  std::string yLabel;
  std::vector<ChartSeries> series;
  bool logY = false;
  std::vector<std::string> categories;  ///< x tick labels at x = 0, 1, 2, ... (bar charts by step)
  int width = 760;
  int height = 300;
};

/// The chart as an <svg> element (role="img", with the title as its accessible name).
std::string renderSvg(const Chart& c);

/// Text made safe inside HTML/SVG (& < > " ').
std::string escapeXml(const std::string& s);

}  // namespace rwtacho::analysis
