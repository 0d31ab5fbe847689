#include "report/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace micpdem {

std::string html_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(count, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    step = f * magnitude;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

namespace {

std::string number_label(double v) {
  if (v == 0) return "0";
  const double a = std::abs(v);
  if (a >= 1e5 || a < 1e-3) return fmt::format("{:.2g}", v);
  return fmt::format("{:.4g}", v);
}

}  // namespace

std::string svg_plot(const SvgPlot& plot) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  const auto ty = [&](double y) { return plot.log_y ? std::log10(y) : y; };
  for (const PlotSeries& s : plot.series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      const double x = s.x[i] * plot.x_scale, y = s.y[i] * plot.y_scale;
      if (!std::isfinite(x) || !std::isfinite(y) || (plot.log_y && y <= 0)) continue;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, ty(y));
      y1 = std::max(y1, ty(y));
    }
  }
  for (const PlotBand& b : plot.bands) {
    for (std::size_t i = 0; i < std::min({b.x.size(), b.lower.size(), b.upper.size()}); ++i) {
      const double x = b.x[i] * plot.x_scale;
      for (double v : {b.lower[i] * plot.y_scale, b.upper[i] * plot.y_scale}) {
        if (!std::isfinite(x) || !std::isfinite(v) || (plot.log_y && v <= 0)) continue;
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, ty(v));
        y1 = std::max(y1, ty(v));
      }
    }
  }
  if (!std::isfinite(x0)) return "";
  if (x1 == x0) { x0 -= 0.5; x1 += 0.5; }
  if (y1 == y0) { y0 -= 0.5; y1 += 0.5; }
  if (!plot.log_y && y0 > 0 && y0 < 0.3 * y1) y0 = 0;  // from zero when it is nearly in view
  const double pad_y = 0.05 * (y1 - y0);
  y1 += pad_y;
  if (y0 != 0 || plot.log_y) y0 -= pad_y;
  const double left = 70, right = 20, top = 30, bottom = 50;
  const double w = plot.width - left - right, h = plot.height - top - bottom;
  const auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * w; };
  const auto py = [&](double y) { return top + h - (y - y0) / (y1 - y0) * h; };
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"{}\" height=\"{}\" "
      "viewBox=\"0 0 {} {}\" role=\"img\"><title>{}</title>"
      "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#fff\"/>",
      plot.width, plot.height, plot.width, plot.height, html_escape(plot.title), plot.width,
      plot.height);
  svg += fmt::format("<text x=\"{}\" y=\"18\" text-anchor=\"middle\" font-size=\"14\" "
                     "font-weight=\"bold\">{}</text>",
                     left + w / 2, html_escape(plot.title));
  for (double t : nice_ticks(x0, x1, 6)) {
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" "
                       "stroke=\"#ddd\"/><text x=\"{0:.1f}\" y=\"{3:.1f}\" font-size=\"11\" "
                       "text-anchor=\"middle\">{4}</text>",
                       px(t), top, top + h, top + h + 15, number_label(t));
  }
  for (double t : nice_ticks(y0, y1, 6)) {
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" "
                       "stroke=\"#ddd\"/><text x=\"{3:.1f}\" y=\"{4:.1f}\" font-size=\"11\" "
                       "text-anchor=\"end\">{5}</text>",
                       left, py(t), left + w, left - 5, py(t) + 4,
                       number_label(plot.log_y ? std::pow(10.0, t) : t));
  }
  svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" "
                     "stroke=\"#333\"/>",
                     left, top, w, h);
  svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">{}</text>",
                     left + w / 2, plot.height - 12, html_escape(plot.x_label));
  svg += fmt::format("<text transform=\"translate(16,{}) rotate(-90)\" text-anchor=\"middle\" "
                     "font-size=\"12\">{}</text>",
                     top + h / 2, html_escape(plot.y_label));
  int legend = 0;
  const auto legend_entry = [&](const std::string& label, const std::string& colour) {
    // The legend in the top right corner, on a white ground so that it stays readable.
    const double ly = top + 14 + 16 * legend++;
    return fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"16\" fill=\"#fff\" "
                       "fill-opacity=\"0.8\"/><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"14\" "
                       "height=\"4\" fill=\"{}\"/><text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" "
                       "text-anchor=\"end\">{}</text>",
                       left + w - 30 - 6.2 * static_cast<double>(label.size()), ly - 12,
                       28 + 6.2 * static_cast<double>(label.size()), left + w - 22, ly - 4,
                       colour, left + w - 28, ly, html_escape(label));
  };
  std::string legends;
  for (const PlotBand& b : plot.bands) {
    // The upper edge left to right, then the lower edge back: one closed polygon.
    std::string upper, lower;
    const std::size_t n = std::min({b.x.size(), b.lower.size(), b.upper.size()});
    for (std::size_t i = 0; i < n; ++i) {
      const double x = b.x[i] * plot.x_scale, lo = b.lower[i] * plot.y_scale,
                   hi = b.upper[i] * plot.y_scale;
      if (!std::isfinite(x) || !std::isfinite(lo) || !std::isfinite(hi)) continue;
      if (plot.log_y && (lo <= 0 || hi <= 0)) continue;
      upper += fmt::format("{}{:.1f},{:.1f}", upper.empty() ? "M" : " L", px(x), py(ty(hi)));
    }
    for (std::size_t j = n; j-- > 0;) {
      const double x = b.x[j] * plot.x_scale, lo = b.lower[j] * plot.y_scale,
                   hi = b.upper[j] * plot.y_scale;
      if (!std::isfinite(x) || !std::isfinite(lo) || !std::isfinite(hi)) continue;
      if (plot.log_y && (lo <= 0 || hi <= 0)) continue;
      lower += fmt::format(" L{:.1f},{:.1f}", px(x), py(ty(lo)));
    }
    if (upper.empty()) continue;
    svg += fmt::format("<path class=\"band\" d=\"{}{} Z\" fill=\"{}\" fill-opacity=\"0.25\" "
                       "stroke=\"none\"><title>{}</title></path>",
                       upper, lower, b.colour, html_escape(b.label));
    legends += legend_entry(b.label, b.colour);
  }
  for (const PlotSeries& s : plot.series) {
    std::string path;
    std::string marks;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      const double x = s.x[i] * plot.x_scale, y = s.y[i] * plot.y_scale;
      if (!std::isfinite(x) || !std::isfinite(y) || (plot.log_y && y <= 0)) continue;
      if (s.points) {
        marks += s.hollow ? fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"none\" "
                                        "stroke=\"{}\" stroke-width=\"1.5\"/>",
                                        px(x), py(ty(y)), s.colour)
                          : fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\" fill=\"{}\"/>",
                                        px(x), py(ty(y)), s.colour);
      } else {
        path += fmt::format("{}{:.1f},{:.1f}", path.empty() ? "M" : " L", px(x), py(ty(y)));
      }
    }
    if (path.empty() && marks.empty()) continue;
    const std::string group = s.opacity < 1 ? fmt::format("<g opacity=\"{:.2f}\">", s.opacity) : "<g>";
    svg += group;
    if (!path.empty()) {
      svg += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{}/>", path,
                         s.colour, s.dashed ? " stroke-dasharray=\"6,4\"" : "");
    }
    svg += marks + "</g>";
    legends += legend_entry(s.label, s.colour);
  }
  svg += legends;
  return svg + "</svg>";
}

}  // namespace micpdem
