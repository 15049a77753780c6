// A small SVG line chart: shaded bands, lines, axes with round ticks, a legend. Enough for the
// study's CA and SSE curves, with no plotting library to install.
#pragma once

#include <string>
#include <vector>

namespace bionic::study {

class SvgChart {
 public:
  SvgChart(std::string title, std::string x_label, std::string y_label);

  void SetYRange(double lo, double hi);  // default: from the data
  void Band(const std::vector<double>& x, const std::vector<double>& lo,
            const std::vector<double>& hi, const std::string& color, double opacity,
            const std::string& label);
  void Line(const std::vector<double>& x, const std::vector<double>& y, const std::string& color,
            const std::string& label, bool dashed = false);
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

// Colours for up to eight series, distinguishable in print.
const std::string& SeriesColour(size_t index);

}  // namespace bionic::study
