// SVG x-y plots and bar charts, written by hand.
#include "vergence/experiment/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace vergence::experiment {

namespace {

constexpr double kLeft = 70, kRight = 20, kTop = 50, kBottom = 60;

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", v);
  return text;
}

std::string tickLabel(double v) {
  char text[32];
  std::snprintf(text, sizeof text, std::abs(v - std::round(v)) < 1e-9 ? "%.0f" : "%.2g", v);
  return text;
}

struct Frame {
  double width, height;
  double plotW() const { return width - kLeft - kRight; }
  double plotH() const { return height - kTop - kBottom; }
};

void header(std::ostringstream& out, int width, int height, const std::string& title) {
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << " " << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << width / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"14\"";
  // A long title (a run's whole label) is squeezed into the width rather than cut at both ends.
  const int room = width - 20;
  if (static_cast<int>(title.size()) * 7 > room) {
    out << " textLength=\"" << room << "\" lengthAdjust=\"spacingAndGlyphs\"";
  }
  out << ">" << xmlEscape(title) << "</text>\n";
}

void legend(std::ostringstream& out,
            const std::vector<std::pair<std::string, std::string>>& entries, double x, double y) {
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double row = y + 16.0 * static_cast<double>(i);
    out << "<rect x=\"" << num(x) << "\" y=\"" << num(row - 9)
        << "\" width=\"10\" height=\"10\" fill=\"" << xmlEscape(entries[i].second) << "\"/>"
        << "<text x=\"" << num(x + 16) << "\" y=\"" << num(row) << "\">"
        << xmlEscape(entries[i].first) << "</text>\n";
  }
}

}  // namespace

std::string xmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters are not allowed in XML 1.0.
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\n' || c == '\t') out += c;
    }
  }
  return out;
}

std::string xyPlotSvg(const XyPlot& plot) {
  const Frame f{static_cast<double>(plot.width), static_cast<double>(plot.height)};
  const double xspan = plot.x.max > plot.x.min ? plot.x.max - plot.x.min : 1;
  const double yspan = plot.y.max > plot.y.min ? plot.y.max - plot.y.min : 1;
  const auto px = [&](double x) { return kLeft + (x - plot.x.min) / xspan * f.plotW(); };
  const auto py = [&](double y) { return kTop + f.plotH() - (y - plot.y.min) / yspan * f.plotH(); };
  std::ostringstream out;
  header(out, plot.width, plot.height, plot.title);
  // Clip everything drawn in data space to the axes' box.
  out << "<defs><clipPath id=\"plot\"><rect x=\"" << num(kLeft) << "\" y=\"" << num(kTop)
      << "\" width=\"" << num(f.plotW()) << "\" height=\"" << num(f.plotH())
      << "\"/></clipPath></defs>\n";
  out << "<g stroke=\"#ddd\" stroke-width=\"1\">\n";
  const auto ticks = [](const Axis& a) {
    std::vector<double> t;
    if (!(a.tick > 0)) return t;
    for (double v = std::ceil(a.min / a.tick) * a.tick; v <= a.max + 1e-9 && t.size() < 200;
         v += a.tick)
      t.push_back(v);
    return t;
  };
  for (double v : ticks(plot.x))
    out << "<line x1=\"" << num(px(v)) << "\" y1=\"" << num(kTop) << "\" x2=\"" << num(px(v))
        << "\" y2=\"" << num(kTop + f.plotH()) << "\"/>\n";
  for (double v : ticks(plot.y))
    out << "<line x1=\"" << num(kLeft) << "\" y1=\"" << num(py(v)) << "\" x2=\""
        << num(kLeft + f.plotW()) << "\" y2=\"" << num(py(v)) << "\"/>\n";
  out << "</g>\n<g font-size=\"11\" fill=\"#333\">\n";
  for (double v : ticks(plot.x))
    out << "<text x=\"" << num(px(v)) << "\" y=\"" << num(kTop + f.plotH() + 16)
        << "\" text-anchor=\"middle\">" << tickLabel(v) << "</text>\n";
  for (double v : ticks(plot.y))
    out << "<text x=\"" << num(kLeft - 6) << "\" y=\"" << num(py(v) + 4)
        << "\" text-anchor=\"end\">" << tickLabel(v) << "</text>\n";
  out << "</g>\n";
  out << "<rect x=\"" << num(kLeft) << "\" y=\"" << num(kTop) << "\" width=\"" << num(f.plotW())
      << "\" height=\"" << num(f.plotH()) << "\" fill=\"none\" stroke=\"#333\"/>\n";
  out << "<text x=\"" << num(kLeft + f.plotW() / 2) << "\" y=\"" << num(f.height - 16)
      << "\" text-anchor=\"middle\">" << xmlEscape(plot.x.label) << "</text>\n";
  out << "<text transform=\"translate(18 " << num(kTop + f.plotH() / 2)
      << ") rotate(-90)\" text-anchor=\"middle\">" << xmlEscape(plot.y.label) << "</text>\n";
  out << "<g clip-path=\"url(#plot)\">\n";
  for (const PlotSeries& s : plot.series) {
    const std::string colour = xmlEscape(s.colour);
    if (s.line && s.points.size() > 1) {
      out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\""
          << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"";
      for (const PlotPoint& p : s.points) out << num(px(p.x)) << "," << num(py(p.y)) << " ";
      out << "\"/>\n";
    }
    for (const PlotPoint& p : s.points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      if (p.error > 0) {
        const double x = px(p.x);
        out << "<path stroke=\"" << colour << "\" fill=\"none\" d=\"M" << num(x) << " "
            << num(py(p.y - p.error)) << " V" << num(py(p.y + p.error)) << " M" << num(x - 4) << " "
            << num(py(p.y - p.error)) << " h8 M" << num(x - 4) << " " << num(py(p.y + p.error))
            << " h8\"/>\n";
      }
      if (s.markers)
        out << "<circle cx=\"" << num(px(p.x)) << "\" cy=\"" << num(py(p.y)) << "\" r=\"3\" fill=\""
            << colour << "\"/>\n";
    }
  }
  out << "</g>\n";
  std::vector<std::pair<std::string, std::string>> entries;
  for (const PlotSeries& s : plot.series) entries.emplace_back(s.name, s.colour);
  legend(out, entries, kLeft + 12, kTop + 18);
  out << "</svg>\n";
  return out.str();
}

std::string barChartSvg(const BarChart& chart) {
  const Frame f{static_cast<double>(chart.width), static_cast<double>(chart.height)};
  double top = 0;
  for (const BarGroup& g : chart.groups) {
    for (double v : g.values) top = std::max(top, v);
  }
  top = top > 0 ? top * 1.15 : 1;
  const double magnitude = std::pow(10.0, std::floor(std::log10(top)));
  const double tick =
      top / magnitude > 5 ? 2 * magnitude : (top / magnitude > 2 ? magnitude : magnitude / 2);
  const auto py = [&](double v) { return kTop + f.plotH() - v / top * f.plotH(); };
  std::ostringstream out;
  header(out, chart.width, chart.height, chart.title);
  out << "<g stroke=\"#ddd\">\n";
  for (double v = 0; v <= top + 1e-12; v += tick)
    out << "<line x1=\"" << num(kLeft) << "\" y1=\"" << num(py(v)) << "\" x2=\""
        << num(kLeft + f.plotW()) << "\" y2=\"" << num(py(v)) << "\"/>\n";
  out << "</g>\n<g font-size=\"11\" fill=\"#333\">\n";
  for (double v = 0; v <= top + 1e-12; v += tick)
    out << "<text x=\"" << num(kLeft - 6) << "\" y=\"" << num(py(v) + 4)
        << "\" text-anchor=\"end\">" << tickLabel(v) << "</text>\n";
  out << "</g>\n";
  out << "<text transform=\"translate(18 " << num(kTop + f.plotH() / 2)
      << ") rotate(-90)\" text-anchor=\"middle\">" << xmlEscape(chart.y_label) << "</text>\n";
  const std::size_t groups = std::max<std::size_t>(1, chart.groups.size());
  const std::size_t bars = std::max<std::size_t>(1, chart.bar_names.size());
  const double group_w = f.plotW() / static_cast<double>(groups);
  const double bar_w = group_w * 0.8 / static_cast<double>(bars);
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    const double x0 = kLeft + group_w * static_cast<double>(g) + group_w * 0.1;
    const BarGroup& group = chart.groups[g];
    for (std::size_t b = 0; b < group.values.size() && b < bars; ++b) {
      const double v = group.values[b];
      if (!(v >= 0) || !std::isfinite(v)) continue;
      const double x = x0 + bar_w * static_cast<double>(b);
      const std::string colour =
          b < chart.bar_colours.size() ? xmlEscape(chart.bar_colours[b]) : "#888";
      out << "<rect x=\"" << num(x + 1) << "\" y=\"" << num(py(v)) << "\" width=\""
          << num(bar_w - 2) << "\" height=\"" << num(std::max(0.5, kTop + f.plotH() - py(v)))
          << "\" fill=\"" << colour << "\"/>\n";
      char value[32];
      std::snprintf(value, sizeof value, v < 0.1 ? "%.3f" : "%.2f", v);
      out << "<text x=\"" << num(x + bar_w / 2) << "\" y=\"" << num(py(v) - 4)
          << "\" text-anchor=\"middle\" font-size=\"10\">" << value << "</text>\n";
    }
    out << "<text x=\"" << num(x0 + group_w * 0.4) << "\" y=\"" << num(kTop + f.plotH() + 18)
        << "\" text-anchor=\"middle\" font-size=\"11\">" << xmlEscape(group.label) << "</text>\n";
  }
  out << "<line x1=\"" << num(kLeft) << "\" y1=\"" << num(kTop + f.plotH()) << "\" x2=\""
      << num(kLeft + f.plotW()) << "\" y2=\"" << num(kTop + f.plotH()) << "\" stroke=\"#333\"/>\n";
  std::vector<std::pair<std::string, std::string>> entries;
  for (std::size_t b = 0; b < chart.bar_names.size(); ++b) {
    entries.emplace_back(chart.bar_names[b],
                         b < chart.bar_colours.size() ? chart.bar_colours[b] : "#888");
  }
  // Right-aligned to the longest name (about 6.5 px a character at 12 px), inside the plot.
  std::size_t longest = 0;
  for (const auto& e : entries) longest = std::max(longest, e.first.size());
  const double legend_w = std::min(f.plotW() - 20, 16 + 6.5 * static_cast<double>(longest));
  legend(out, entries, kLeft + f.plotW() - legend_w, kTop + 14);
  out << "</svg>\n";
  return out.str();
}

}  // namespace vergence::experiment
