// A small SVG line chart: shaded bands, lines, axes with round ticks, a legend. Enough for the
// study's CA and SSE curves, with no plotting library to install.
//
//   SvgChart chart("SSE by step", "cumulative steps (all agents)", "SSE");
//   chart.Band(x, p5, p95, "#1f77b4", 0.22, "5–95 %");
//   chart.Line(x, median, SeriesColour(0), "median");
//   BIONIC_RETURN_IF_ERROR(WriteFileAtomically(path, chart.Render()));
//
// Coordinates are in the data's own units; the chart maps them into a 640 × 400 px image. Series
// are drawn in the order they are added, later ones on top, and labelled ones are listed in the
// legend in that order.
#pragma once

#include <string>
#include <vector>

namespace bionic::study {

class SvgChart {
 public:
  // Plain text: <, > and & are escaped.
  SvgChart(std::string title, std::string x_label, std::string y_label);

  // Fixes the y axis at [lo, hi]; values beyond it are drawn at its edge. By default the axis
  // spans the data, from 0 or the lowest value if that is lower. The x axis spans the data.
  void SetYRange(double lo, double hi);
  // A shaded area between lo[i] and hi[i] at each x[i] (a percentile band). lo and hi have as
  // many values as x, which increases. `color` is any SVG colour, `opacity` in [0, 1]; an empty
  // `label` leaves it out of the legend.
  void Band(const std::vector<double>& x, const std::vector<double>& lo,
            const std::vector<double>& hi, const std::string& color, double opacity,
            const std::string& label);
  // A line through (x[i], y[i]); y has as many values as x. An empty `label` leaves it out of
  // the legend.
  void Line(const std::vector<double>& x, const std::vector<double>& y, const std::string& color,
            const std::string& label, bool dashed = false);
  // The whole chart as a standalone SVG document. A chart without data still renders, with
  // unit axes.
  std::string Render() const;

 private:
  struct Series {
    std::vector<double> x, y, y2;
    std::string color, label;
    double opacity = 1.0;
    bool band = false, dashed = false;
  };
  std::string title_, x_label_, y_label_;
  bool fixed_y_ = false;
  double y_lo_ = 0.0, y_hi_ = 1.0;
  std::vector<Series> series_;
};

// Colours for up to eight series, distinguishable in print (an SVG "#rrggbb"); from the ninth
// index on they repeat.
const std::string& SeriesColour(size_t index);

}  // namespace bionic::study
