// A minimal SVG 1.1 writer for the server-side plots (svg_plots.h): elements appended in
// order, text escaped, coordinates with two decimals in a locale-independent format, so
// the same calls give the same bytes. Also the shared plot vocabulary: "nice" axis ticks,
// linear scales and the colour-blind-safe palettes.
//
// Thread-compatible.
#ifndef HEVCAL_SERVER_EXPORT_SVG_CANVAS_H_
#define HEVCAL_SERVER_EXPORT_SVG_CANVAS_H_

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hevcal::exports::svg {

// Okabe–Ito colours without the yellow (too pale on white): blue, vermillion, bluish
// green, reddish purple, orange, sky blue, black. Index modulo the size.
const std::string& CategoryColour(size_t i);
// The gear colour of gear `g` of `gears` (1-based): viridis, dark (low gears) to
// yellow (high gears), sampled evenly; perceptually uniform and colour-blind-safe.
std::string SequentialColour(int g, int gears);

// Ticks at 1, 2 or 5 × 10^n covering [lo, hi] with at most `max_ticks` ticks; the first
// tick ≤ lo and the last ≥ hi (use them as the axis range).
std::vector<double> NiceTicks(double lo, double hi, int max_ticks);
// A tick label: as few decimals as the step needs.
std::string TickLabel(double value, double step);

// Maps [d0, d1] onto [r0, r1] linearly.
struct Scale {
  double d0 = 0, d1 = 1, r0 = 0, r1 = 1;
  double operator()(double x) const { return d1 == d0 ? r0 : r0 + (x - d0) * (r1 - r0) / (d1 - d0); }
};

std::string Num(double x);  // two decimals, trailing zeros removed

class Canvas {
 public:
  // `title` and `desc` become the document's <title> and <desc> (screen readers, tooltips).
  Canvas(int width_px, int height_px, std::string_view title, std::string_view desc);

  void Rect(double x, double y, double w, double h, std::string_view fill, std::string_view stroke = "none",
            double stroke_width = 0, std::string_view extra_attributes = "");
  void Line(double x1, double y1, double x2, double y2, std::string_view stroke, double width,
            std::string_view dash = "");
  // `attributes` is appended verbatim (class, data-*), already escaped by the caller.
  void Circle(double cx, double cy, double r, std::string_view fill, double opacity, std::string_view attributes = "");
  // A polyline as a <path>; each inner vector is one sub-path (a break between them).
  // `attributes` is appended verbatim (class, data-*), already escaped by the caller.
  void Path(const std::vector<std::vector<std::pair<double, double>>>& parts, std::string_view stroke, double width,
            std::string_view dash, std::string_view attributes);
  // anchor: "start" | "middle" | "end"; rotate_deg around (x, y).
  void Text(double x, double y, std::string_view text, double size_px, std::string_view anchor = "start",
            std::string_view weight = "normal", double rotate_deg = 0, std::string_view fill = "#222222");
  void OpenGroup(std::string_view attributes);
  void CloseGroup();

  // The document; the canvas is spent afterwards.
  std::string Finish();

 private:
  std::string out_;
};

// A plot's data rectangle in canvas pixels.
struct PlotArea {
  double left = 0, top = 0, width = 0, height = 0;
  double right() const { return left + width; }
  double bottom() const { return top + height; }
};

// Light grid lines at the ticks, the frame, tick marks and labels (13 px), and the axis
// titles (14 px; the y title rotated). x tick labels only when `x_tick_labels`.
void DrawAxes(Canvas& canvas, const PlotArea& area, const Scale& x, const std::vector<double>& x_ticks,
              const Scale& y, const std::vector<double>& y_ticks, std::string_view x_title,
              std::string_view y_title, bool x_tick_labels);

}  // namespace hevcal::exports::svg

#endif  // HEVCAL_SERVER_EXPORT_SVG_CANVAS_H_
