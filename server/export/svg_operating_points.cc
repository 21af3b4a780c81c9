// OperatingPointsSvg (svg_plots.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include "server/export/svg_canvas.h"
#include "server/export/svg_plots.h"

namespace hevcal::exports {
namespace {

using svg::Canvas;
using svg::PlotArea;
using svg::Scale;

constexpr int kColourSteps = 10;
constexpr int kBinsX = 28;
constexpr int kBinsY = 24;

bool Increasing(const std::vector<double>& v) {
  if (v.size() < 2) return false;
  for (size_t i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1]) || !std::isfinite(v[i])) return false;
  }
  return std::isfinite(v.front());
}

// The cell edges around grid points: midpoints, the outer edges at the first/last point.
std::vector<double> Edges(const std::vector<double>& points) {
  std::vector<double> edges = {points.front()};
  for (size_t i = 1; i < points.size(); ++i) edges.push_back((points[i - 1] + points[i]) / 2);
  edges.push_back(points.back());
  return edges;
}

}  // namespace

Result<std::string> OperatingPointsSvg(const MapField& field, const std::vector<LimitCurve>& limits,
                                       const std::vector<OperatingPoint>& points, const OperatingPointsOptions& options) {
  if (options.width_px < 480 || options.height_px < 320) {
    return Status::InvalidArgument("the canvas must be at least 480 × 320 px");
  }
  if (!Increasing(field.speed_rpm)) return Status::FieldError("/speed_rpm", "must be at least 2 increasing numbers");
  if (!Increasing(field.torque_nm)) return Status::FieldError("/torque_nm", "must be at least 2 increasing numbers");
  if (field.value.size() != field.torque_nm.size()) {
    return Status::FieldError("/value", "must have one row per torque");
  }
  for (size_t j = 0; j < field.value.size(); ++j) {
    if (field.value[j].size() != field.speed_rpm.size()) {
      return Status::FieldError("/value/" + std::to_string(j), "must have one value per speed");
    }
  }
  double total = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    if (!(points[k].weight_s >= 0) || !std::isfinite(points[k].speed_rpm) || !std::isfinite(points[k].torque_nm)) {
      return Status::FieldError("/points/" + std::to_string(k), "needs a finite speed and torque and a weight >= 0");
    }
    total += points[k].weight_s;
  }

  double lo = INFINITY, hi = -INFINITY;
  for (const auto& row : field.value) {
    for (const double v : row) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  if (!std::isfinite(lo)) lo = hi = 0;

  Canvas canvas(options.width_px, options.height_px, options.title,
                "A map over speed and torque coloured by " + field.label +
                    " with its torque limits and a run's operating points: circle area is the share of time.");
  canvas.Text(options.width_px / 2.0, 26, options.title, 18, "middle", "bold");
  const PlotArea area{78, 48, options.width_px - 78.0 - 130, options.height_px - 48.0 - 62};
  const std::vector<double> x_ticks = svg::NiceTicks(field.speed_rpm.front(), field.speed_rpm.back(), 10);
  const std::vector<double> y_ticks = svg::NiceTicks(field.torque_nm.front(), field.torque_nm.back(), 8);
  const Scale x{x_ticks.front(), x_ticks.back(), area.left, area.right()};
  const Scale y{y_ticks.front(), y_ticks.back(), area.bottom(), area.top};
  const auto colour = [&](double v) {
    int step = hi > lo ? static_cast<int>(std::floor((v - lo) / (hi - lo) * kColourSteps)) : 0;
    step = std::clamp(step, 0, kColourSteps - 1);
    // Viridis: dark = low. For lower-is-better fields the best (low) value is the bright end.
    return svg::SequentialColour(field.lower_is_better ? kColourSteps - step : step + 1, kColourSteps);
  };

  const std::vector<double> xe = Edges(field.speed_rpm);
  const std::vector<double> ye = Edges(field.torque_nm);
  canvas.OpenGroup("class=\"field\"");
  for (size_t j = 0; j < field.torque_nm.size(); ++j) {
    for (size_t i = 0; i < field.speed_rpm.size(); ++i) {
      const double v = field.value[j][i];
      if (!std::isfinite(v)) continue;
      const double x0 = x(xe[i]), x1 = x(xe[i + 1]), y0 = y(ye[j + 1]), y1 = y(ye[j]);
      // A hair of overlap so that neighbouring cells leave no seams.
      canvas.Rect(x0, y0, x1 - x0 + 0.3, y1 - y0 + 0.3, colour(v));
    }
  }
  canvas.CloseGroup();
  svg::DrawAxes(canvas, area, x, x_ticks, y, y_ticks, "Speed (rpm)", "Torque (N·m)", true);

  for (size_t c = 0; c < limits.size(); ++c) {
    std::vector<std::pair<double, double>> line;
    for (size_t i = 0; i < limits[c].speed_rpm.size() && i < limits[c].torque_nm.size(); ++i) {
      line.emplace_back(x(limits[c].speed_rpm[i]), y(limits[c].torque_nm[i]));
    }
    canvas.Path({line}, svg::CategoryColour(c == 0 ? 1 : 0), 3, "", "class=\"limit\"");
  }

  // Operating points, binned over the map's range.
  const double sx = (field.speed_rpm.back() - field.speed_rpm.front()) / kBinsX;
  const double sy = (field.torque_nm.back() - field.torque_nm.front()) / kBinsY;
  struct Bin {
    double x = 0, y = 0, w = 0;
  };
  std::map<std::pair<int, int>, Bin> bins;
  for (const OperatingPoint& p : points) {
    const int i = std::clamp(static_cast<int>(std::floor((p.speed_rpm - field.speed_rpm.front()) / sx)), 0, kBinsX - 1);
    const int j = std::clamp(static_cast<int>(std::floor((p.torque_nm - field.torque_nm.front()) / sy)), 0, kBinsY - 1);
    Bin& b = bins[{i, j}];
    b.x += p.speed_rpm * p.weight_s;
    b.y += p.torque_nm * p.weight_s;
    b.w += p.weight_s;
  }
  double max_share = 0;
  for (const auto& [key, b] : bins) max_share = std::max(max_share, total > 0 ? b.w / total : 0);
  canvas.OpenGroup("class=\"points\"");
  for (const auto& [key, b] : bins) {
    if (!(b.w > 0) || !(total > 0)) continue;
    const double share = b.w / total;
    char attributes[64];
    std::snprintf(attributes, sizeof attributes, "class=\"point\" data-share-pct=\"%.3f\"", share * 100);
    canvas.Circle(x(b.x / b.w), y(b.y / b.w), 2.5 + 12 * std::sqrt(share / max_share), "#E4002B", 0.75, attributes);
  }
  canvas.CloseGroup();

  // Colour bar and legend on the right.
  const double bar_x = area.right() + 24;
  const double step_h = area.height * 0.6 / kColourSteps;
  canvas.Text(bar_x, area.top - 8, field.label, 13);
  for (int s = 0; s < kColourSteps; ++s) {
    const double v = lo + (hi - lo) * (s + 0.5) / kColourSteps;
    canvas.Rect(bar_x, area.top + area.height * 0.6 - (s + 1) * step_h, 18, step_h + 0.3, colour(v));
  }
  const double tick = hi > lo ? (hi - lo) : 1;
  canvas.Text(bar_x + 24, area.top + area.height * 0.6, svg::TickLabel(lo, tick / 10), 13);
  canvas.Text(bar_x + 24, area.top + 10, svg::TickLabel(hi, tick / 10), 13);
  double ly = area.top + area.height * 0.6 + 30;
  for (size_t c = 0; c < limits.size(); ++c, ly += 20) {
    canvas.Line(bar_x, ly - 4, bar_x + 22, ly - 4, svg::CategoryColour(c == 0 ? 1 : 0), 3);
    canvas.Text(bar_x + 28, ly, limits[c].name, 13);
  }
  canvas.Circle(bar_x + 11, ly - 4, 6, "#E4002B", 0.75);
  canvas.Text(bar_x + 28, ly, "time share", 13);
  return canvas.Finish();
}

}  // namespace hevcal::exports
