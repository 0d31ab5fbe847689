#pragma once
#include <string>
#include <vector>

namespace micpdem {

// Line and point plots as inline SVG (for the HTML report: no script, no network, no gnuplot).

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  std::string colour = "#1f77b4";
  bool points = false;   // markers instead of a line
  bool dashed = false;
  double opacity = 1;    // < 1 for laboratory data drawn under the model, so it does not hide it
  bool hollow = false;   // open markers
};

// A shaded band between two curves over the same x (a seed ensemble's min-max envelope), drawn
// under every series.
struct PlotBand {
  std::string label;
  std::vector<double> x, lower, upper;
  std::string colour = "#1f77b4";
};

struct SvgPlot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;  // drawn in order: the last on top
  std::vector<PlotBand> bands;
  double x_scale = 1, y_scale = 1;  // the axes show value x scale (e.g. 100 for percent)
  bool log_y = false;
  int width = 640, height = 400;
};

// The plot as an <svg> element; series without a finite point are left out. Empty when no
// series has one.
std::string svg_plot(const SvgPlot& plot);

// Text for HTML: & < > " escaped.
std::string html_escape(const std::string& text);

// "Nice" axis ticks between lo and hi (about `count` of them).
std::vector<double> nice_ticks(double lo, double hi, int count);

}  // namespace micpdem
