#include "study/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace bionic::study {
namespace {

constexpr double kWidth = 640, kHeight = 400;
constexpr double kLeft = 70, kRight = 150, kTop = 40, kBottom = 55;

// Round tick spacing: 1, 2 or 5 × 10^k giving about `target` ticks.
double TickStep(double span, int target) {
  const double raw = span / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10.0 * magnitude;
}

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

}  // namespace

const std::string& SeriesColour(size_t index) {
  static const std::vector<std::string> colours = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                                   "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  return colours[index % colours.size()];
}

SvgChart::SvgChart(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

void SvgChart::SetYRange(double lo, double hi) {
  fixed_y_ = true;
  y_lo_ = lo;
  y_hi_ = hi;
}

void SvgChart::Band(const std::vector<double>& x, const std::vector<double>& lo,
                    const std::vector<double>& hi, const std::string& color, double opacity,
                    const std::string& label) {
  series_.push_back({x, lo, hi, color, label, opacity, true, false});
}

void SvgChart::Line(const std::vector<double>& x, const std::vector<double>& y,
                    const std::string& color, const std::string& label, bool dashed) {
  series_.push_back({x, y, {}, color, label, 1.0, false, dashed});
}

std::string SvgChart::Render() const {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  for (const Series& s : series_) {
    for (double v : s.x) {
      x_lo = std::min(x_lo, v);
      x_hi = std::max(x_hi, v);
    }
    for (double v : s.y) {
      y_lo = std::min(y_lo, v);
      y_hi = std::max(y_hi, v);
    }
    for (double v : s.y2) {
      y_lo = std::min(y_lo, v);
      y_hi = std::max(y_hi, v);
    }
  }
  if (!std::isfinite(x_lo)) x_lo = 0, x_hi = 1;
  if (fixed_y_) y_lo = y_lo_, y_hi = y_hi_;
  if (!std::isfinite(y_lo)) y_lo = 0, y_hi = 1;
  if (y_hi <= y_lo) y_hi = y_lo + 1;
  if (x_hi <= x_lo) x_hi = x_lo + 1;
  if (!fixed_y_) y_lo = std::min(0.0, y_lo);
  const double pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  auto sx = [&](double x) { return kLeft + (x - x_lo) / (x_hi - x_lo) * pw; };
  auto sy = [&](double y) {
    y = std::clamp(y, y_lo, y_hi);
    return kTop + ph - (y - y_lo) / (y_hi - y_lo) * ph;
  };

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << kLeft + pw / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">"
      << Escape(title_) << "</text>\n";
  // Axes and ticks.
  const double xs = TickStep(x_hi - x_lo, 8), ys = TickStep(y_hi - y_lo, 6);
  for (double t = std::ceil(x_lo / xs) * xs; t <= x_hi + 1e-9; t += xs) {
    svg << "<line x1=\"" << sx(t) << "\" y1=\"" << kTop << "\" x2=\"" << sx(t) << "\" y2=\""
        << kTop + ph << "\" stroke=\"#eee\"/>\n";
    svg << "<text x=\"" << sx(t) << "\" y=\"" << kTop + ph + 16 << "\" text-anchor=\"middle\">"
        << Number(t) << "</text>\n";
  }
  for (double t = std::ceil(y_lo / ys) * ys; t <= y_hi + 1e-9; t += ys) {
    svg << "<line x1=\"" << kLeft << "\" y1=\"" << sy(t) << "\" x2=\"" << kLeft + pw << "\" y2=\""
        << sy(t) << "\" stroke=\"#eee\"/>\n";
    svg << "<text x=\"" << kLeft - 6 << "\" y=\"" << sy(t) + 4 << "\" text-anchor=\"end\">"
        << Number(t) << "</text>\n";
  }
  svg << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << pw << "\" height=\"" << ph
      << "\" fill=\"none\" stroke=\"#444\"/>\n";
  svg << "<text x=\"" << kLeft + pw / 2 << "\" y=\"" << kHeight - 12 << "\" text-anchor=\"middle\">"
      << Escape(x_label_) << "</text>\n";
  svg << "<text transform=\"translate(18," << kTop + ph / 2
      << ") rotate(-90)\" text-anchor=\"middle\">" << Escape(y_label_) << "</text>\n";

  int legend_row = 0;
  for (const Series& s : series_) {
    if (s.x.empty()) continue;
    if (s.band) {
      svg << "<polygon fill=\"" << s.color << "\" fill-opacity=\"" << s.opacity
          << "\" stroke=\"none\" points=\"";
      for (size_t i = 0; i < s.x.size(); ++i) svg << sx(s.x[i]) << "," << sy(s.y2[i]) << " ";
      for (size_t i = s.x.size(); i-- > 0;) svg << sx(s.x[i]) << "," << sy(s.y[i]) << " ";
      svg << "\"/>\n";
    } else {
      svg << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"1.6\""
          << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << " points=\"";
      for (size_t i = 0; i < s.x.size(); ++i) svg << sx(s.x[i]) << "," << sy(s.y[i]) << " ";
      svg << "\"/>\n";
    }
    if (!s.label.empty()) {
      const double ly = kTop + 10 + 18 * legend_row++;
      const double lx = kLeft + pw + 12;
      if (s.band) {
        svg << "<rect x=\"" << lx << "\" y=\"" << ly - 7 << "\" width=\"18\" height=\"10\" fill=\""
            << s.color << "\" fill-opacity=\"" << s.opacity << "\"/>\n";
      } else {
        svg << "<line x1=\"" << lx << "\" y1=\"" << ly - 2 << "\" x2=\"" << lx + 18 << "\" y2=\""
            << ly - 2 << "\" stroke=\"" << s.color << "\" stroke-width=\"2\""
            << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n";
      }
      svg << "<text x=\"" << lx + 24 << "\" y=\"" << ly + 2 << "\">" << Escape(s.label)
          << "</text>\n";
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace bionic::study
