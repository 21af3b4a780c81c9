#include "server/export/svg_canvas.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "server/export/export_tables.h"

namespace hevcal::exports::svg {
namespace {

// Viridis at 0, 1/8, ..., 1 (matplotlib's table, rounded).
constexpr std::array<std::array<int, 3>, 9> kViridis = {{{68, 1, 84},
                                                          {71, 44, 122},
                                                          {59, 81, 139},
                                                          {44, 113, 142},
                                                          {33, 144, 141},
                                                          {39, 173, 129},
                                                          {92, 200, 99},
                                                          {170, 220, 50},
                                                          {253, 231, 37}}};

std::string Hex(int r, int g, int b) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", r, g, b);
  return buf;
}

}  // namespace

const std::string& CategoryColour(size_t i) {
  static const std::array<std::string, 7> kColours = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                                      "#e69f00", "#56b4e9", "#000000"};
  return kColours[i % kColours.size()];
}

std::string SequentialColour(int g, int gears) {
  const double t = gears <= 1 ? 0.0 : std::clamp(static_cast<double>(g - 1) / (gears - 1), 0.0, 1.0);
  const double pos = t * (kViridis.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, kViridis.size() - 1);
  const double f = pos - static_cast<double>(lo);
  int c[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = static_cast<int>(std::lround(kViridis[lo][static_cast<size_t>(k)] * (1 - f) +
                                        kViridis[hi][static_cast<size_t>(k)] * f));
  }
  return Hex(c[0], c[1], c[2]);
}

std::vector<double> NiceTicks(double lo, double hi, int max_ticks) {
  if (!(hi > lo)) hi = lo + 1;
  max_ticks = std::max(max_ticks, 2);
  const double raw = (hi - lo) / (max_ticks - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag * 10;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    const double s = m * mag;
    if (std::ceil(hi / s - 1e-9) - std::floor(lo / s + 1e-9) + 1 <= max_ticks) {
      step = s;
      break;
    }
  }
  std::vector<double> ticks;
  const double first = std::floor(lo / step + 1e-9);
  const double last = std::ceil(hi / step - 1e-9);
  for (double i = first; i <= last + 1e-9; i += 1) ticks.push_back(i * step == 0 ? 0.0 : i * step);
  return ticks;
}

std::string TickLabel(double value, double step) {
  int decimals = 0;
  while (decimals < 6 && std::fabs(step * std::pow(10.0, decimals) - std::round(step * std::pow(10.0, decimals))) > 1e-6) {
    ++decimals;
  }
  return internal::FormatNumber(value, decimals);
}

std::string Num(double x) { return internal::FormatNumber(x, 2); }

namespace {
std::string Escape(std::string_view text) { return internal::XmlEscape(text); }
}  // namespace

Canvas::Canvas(int width_px, int height_px, std::string_view title, std::string_view desc) {
  out_ = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out_ += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + std::to_string(width_px) +
          "\" height=\"" + std::to_string(height_px) + "\" viewBox=\"0 0 " + std::to_string(width_px) + " " +
          std::to_string(height_px) +
          "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  out_ += "<title>" + Escape(title) + "</title>\n<desc>" + Escape(desc) + "</desc>\n";
  Rect(0, 0, width_px, height_px, "#ffffff");
}

void Canvas::Rect(double x, double y, double w, double h, std::string_view fill, std::string_view stroke,
                  double stroke_width, std::string_view extra) {
  out_ += "<rect x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" width=\"" + Num(w) + "\" height=\"" + Num(h) +
          "\" fill=\"" + std::string(fill) + "\"";
  if (stroke != "none") out_ += " stroke=\"" + std::string(stroke) + "\" stroke-width=\"" + Num(stroke_width) + "\"";
  if (!extra.empty()) out_ += " " + std::string(extra);
  out_ += "/>\n";
}

void Canvas::Circle(double cx, double cy, double r, std::string_view fill, double opacity,
                    std::string_view attributes) {
  out_ += "<circle cx=\"" + Num(cx) + "\" cy=\"" + Num(cy) + "\" r=\"" + Num(r) + "\" fill=\"" + std::string(fill) +
          "\" fill-opacity=\"" + Num(opacity) + "\" stroke=\"#ffffff\" stroke-width=\"1\"";
  if (!attributes.empty()) out_ += " " + std::string(attributes);
  out_ += "/>\n";
}

void Canvas::Line(double x1, double y1, double x2, double y2, std::string_view stroke, double width,
                  std::string_view dash) {
  out_ += "<line x1=\"" + Num(x1) + "\" y1=\"" + Num(y1) + "\" x2=\"" + Num(x2) + "\" y2=\"" + Num(y2) +
          "\" stroke=\"" + std::string(stroke) + "\" stroke-width=\"" + Num(width) + "\"";
  if (!dash.empty()) out_ += " stroke-dasharray=\"" + std::string(dash) + "\"";
  out_ += "/>\n";
}

void Canvas::Path(const std::vector<std::vector<std::pair<double, double>>>& parts, std::string_view stroke,
                  double width, std::string_view dash, std::string_view attributes) {
  std::string d;
  for (const auto& part : parts) {
    for (size_t i = 0; i < part.size(); ++i) {
      d += (d.empty() ? "" : " ") + std::string(i == 0 ? "M" : "L") + Num(part[i].first) + " " + Num(part[i].second);
    }
  }
  out_ += "<path d=\"" + d + "\" fill=\"none\" stroke=\"" + std::string(stroke) + "\" stroke-width=\"" + Num(width) +
          "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  if (!dash.empty()) out_ += " stroke-dasharray=\"" + std::string(dash) + "\"";
  if (!attributes.empty()) out_ += " " + std::string(attributes);
  out_ += "/>\n";
}

void Canvas::Text(double x, double y, std::string_view text, double size_px, std::string_view anchor,
                  std::string_view weight, double rotate_deg, std::string_view fill) {
  out_ += "<text x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" font-size=\"" + Num(size_px) + "\" fill=\"" +
          std::string(fill) + "\"";
  if (anchor != "start") out_ += " text-anchor=\"" + std::string(anchor) + "\"";
  if (weight != "normal") out_ += " font-weight=\"" + std::string(weight) + "\"";
  if (rotate_deg != 0) out_ += " transform=\"rotate(" + Num(rotate_deg) + " " + Num(x) + " " + Num(y) + ")\"";
  out_ += ">" + Escape(text) + "</text>\n";
}

void Canvas::OpenGroup(std::string_view attributes) { out_ += "<g " + std::string(attributes) + ">\n"; }
void Canvas::CloseGroup() { out_ += "</g>\n"; }

std::string Canvas::Finish() {
  out_ += "</svg>\n";
  return std::move(out_);
}

void DrawAxes(Canvas& canvas, const PlotArea& area, const Scale& x, const std::vector<double>& x_ticks,
              const Scale& y, const std::vector<double>& y_ticks, std::string_view x_title,
              std::string_view y_title, bool x_tick_labels) {
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1;
  canvas.OpenGroup("class=\"axes\"");
  for (double t : x_ticks) {
    const double px = x(t);
    canvas.Line(px, area.top, px, area.bottom(), "#e3e3e3", 1);
    canvas.Line(px, area.bottom(), px, area.bottom() + 5, "#444444", 1);
    if (x_tick_labels) canvas.Text(px, area.bottom() + 20, TickLabel(t, x_step), 13, "middle");
  }
  for (double t : y_ticks) {
    const double py = y(t);
    canvas.Line(area.left, py, area.right(), py, "#e3e3e3", 1);
    canvas.Line(area.left - 5, py, area.left, py, "#444444", 1);
    canvas.Text(area.left - 8, py + 4.5, TickLabel(t, y_step), 13, "end");
  }
  canvas.Rect(area.left, area.top, area.width, area.height, "none", "#444444", 1);
  if (!x_title.empty()) canvas.Text(area.left + area.width / 2, area.bottom() + 42, x_title, 14, "middle");
  if (!y_title.empty()) {
    const double ty = area.top + area.height / 2;
    canvas.Text(area.left - 52, ty, y_title, 14, "middle", "normal", -90);
  }
  canvas.CloseGroup();
}

}  // namespace hevcal::exports::svg
