// A small SVG chart writer for the experiment figures (no plotting library on the target
// machines): an x-y plot with lines, points and error bars, and a grouped bar chart, each with
// axes, ticks, a title and a legend. Output is a complete, well-formed SVG document.
#pragma once

#include <string>
#include <vector>

namespace vergence::experiment {

struct PlotPoint {
  double x = 0, y = 0;
  double error = 0;  // half the error bar, in y units; 0: no bar
};

struct PlotSeries {
  std::string name;
  std::string colour;  // any SVG colour
  std::vector<PlotPoint> points;
  bool line = false;  // join the points
  bool dashed = false;
  bool markers = true;
};

struct Axis {
  std::string label;
  double min = 0, max = 1;
  double tick = 0.2;
};

struct XyPlot {
  std::string title;
  Axis x, y;
  std::vector<PlotSeries> series;
  int width = 720, height = 520;
};

std::string xyPlotSvg(const XyPlot& plot);

struct BarGroup {
  std::string label;           // under the group
  std::vector<double> values;  // one per bar series; negative: no bar
};

struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> bar_names;  // the legend, one per bar in each group
  std::vector<std::string> bar_colours;
  std::vector<BarGroup> groups;
  int width = 720, height = 460;
};

std::string barChartSvg(const BarChart& chart);

// Text made safe for XML character data and attributes.
std::string xmlEscape(const std::string& text);

}  // namespace vergence::experiment
