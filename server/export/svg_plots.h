// Server-side SVG plots for reports and the browser (issue 5), no external dependency:
//   ShiftLinesSvg  the shift lines of every gear pair over APP × speed (x speed in kph,
//                  y APP in %): upshift solid, downshift dashed, one colour per pair, each
//                  pair labelled at its upshift line, ticked axes with units, a title with
//                  the calibration's name, version and SOC, and a legend.
//   GearMapSvg     the gear map as a heat map over the same axes, with a gear legend.
//   TracesSvg      a run's signals over time in stacked panels sharing the time axis.
//   OperatingPointsSvg  where a run drove the engine or motor: the map as a heat map
//                  with its torque limits and the run's time-weighted operating points.
// Colours are colour-blind-safe (Okabe–Ito for pairs and traces, viridis for gears);
// fonts 13–18 px on a 960 px wide canvas, readable printed at A4 width.
//
// SOC: a 2-D schedule has one layer, used whatever soc_pct says. In a 3-D schedule the
// shift lines are interpolated linearly in SOC between the two neighbouring layers and
// clamped at the outer layers, exactly as the controller reads them at run time
// (ShiftLookup); the gear map, whose cells are discrete gears, shows the nearest layer. The
// title says which. Without soc_pct the middle layer is drawn (the 35 % target layer of the
// default 30..40 % layers).
//
// Output is deterministic (same input, same bytes). In ShiftLinesSvg every pair k→k+1
// has exactly one <path class="upshift" data-pair="k-k+1"> and one
// <path class="downshift" data-pair="k-k+1">; a shift that never happens on part of the
// grid leaves a gap in its path.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_EXPORT_SVG_PLOTS_H_
#define HEVCAL_SERVER_EXPORT_SVG_PLOTS_H_

#include <optional>
#include <string>
#include <vector>

#include "core/shift_schedule.h"
#include "core/status.h"

namespace hevcal::exports {

struct SchedulePlotOptions {
  std::string calibration_name;   // for the title; may be empty
  int version = 0;                // for the title; 0 = not shown
  std::optional<double> soc_pct;  // 0..100; default: the middle layer
  int width_px = 960;             // at least 480
  int height_px = 640;            // at least 320
};

// InvalidArgument for an invalid schedule, a schedule with fewer than 2 gears, a soc_pct
// outside 0..100 or a canvas too small.
Result<std::string> ShiftLinesSvg(const ShiftSchedule& schedule, const SchedulePlotOptions& options);
Result<std::string> GearMapSvg(const ShiftSchedule& schedule, const SchedulePlotOptions& options);

// One signal of a run, sampled at the plot's time points. NaN leaves a gap.
struct TraceSignal {
  std::string name;            // legend text: "target speed", "speed", "gear", "SOC"
  std::string unit;            // "kph", "-", "%", "N·m"; signals with equal units share a panel
  std::vector<double> values;  // one per time point
  bool step = false;           // draw as a staircase (a gear)
};

struct TracePlotOptions {
  std::string title;           // "p3-demo v3 on UDDS, initial SOC 35 %"
  int width_px = 960;          // at least 480
  int panel_height_px = 170;   // at least 80
};

// Panels in the order their unit first appears in `signals`, each with its own y axis
// (label "name [unit]", or the unit when several signals share it) and a legend when it
// holds more than one signal; one time axis (s) at the bottom. Long runs are reduced per
// pixel column to the first, minimum, maximum and last sample, so the SVG stays small and
// the envelope exact. InvalidArgument when time_s is empty, not non-decreasing or not
// finite, when a signal's length differs from time_s, or when there is no signal.
Result<std::string> TracesSvg(const std::vector<double>& time_s, const std::vector<TraceSignal>& signals,
                              const TracePlotOptions& options);

// A scalar field over speed × torque (an engine's efficiency or BSFC, a motor's
// efficiency), NaN where the machine cannot run (beyond its torque limits).
struct MapField {
  std::vector<double> speed_rpm;              // x, increasing
  std::vector<double> torque_nm;              // y, increasing
  std::vector<std::vector<double>> value;     // [torque][speed]
  std::string label;                          // colour-bar title: "efficiency %", "BSFC g/kWh"
  bool lower_is_better = false;               // BSFC: the dark end of the scale is the low value
};
struct LimitCurve {
  std::string name;  // "WOT torque"
  std::vector<double> speed_rpm, torque_nm;
};
struct OperatingPoint {
  double speed_rpm = 0, torque_nm = 0, weight_s = 0;  // weight: the time step spent there
};
struct OperatingPointsOptions {
  std::string title;
  int width_px = 960;   // at least 480
  int height_px = 640;  // at least 320
};

// The field as a heat map (cells between the grid points, viridis in ten steps with a
// colour bar), the limit curves as lines, and the operating points binned on a 28 × 24
// grid as circles at each bin's time-weighted mean, area ∝ the bin's share of the total
// weight; every <circle class="point"> carries data-share-pct. InvalidArgument for a field
// whose shape differs from its axes, axes shorter than 2 or not increasing, negative
// weights, or a canvas too small.
Result<std::string> OperatingPointsSvg(const MapField& field, const std::vector<LimitCurve>& limits,
                                       const std::vector<OperatingPoint>& points, const OperatingPointsOptions& options);

}  // namespace hevcal::exports

#endif  // HEVCAL_SERVER_EXPORT_SVG_PLOTS_H_
