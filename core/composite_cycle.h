// Composite drive cycles (MODEL.md §5): named, weighted segments, each made of pieces of
// stored cycles, driven back to back; results are reported for the whole run and per
// segment, and combined with the segment weights.
//
// Built-in composites, resolved from stored cycles named `udds`, `hwfet` and `us06`:
// - `eec`, the EcoCAR 3 E&EC cycle of the paper: UDDS 505 (udds 0–505 s, 29 %), HWFET
//   (whole, 12 %), US06 City (us06 0–130 s then 495–600 s, 14 %) and US06 Highway
//   (us06 130–495 s, 45 %), driven in that order: 1870 s, 35.17 km. The US06 splits fall
//   in zero-speed dwells (../shared/data/cycles/us06_phases.csv).
// - `eec2`, two passes of `eec` (the paper's runs): 3740 s; each segment collects its
//   pieces from both passes.
// Pieces join end to start (DriveCycle::Concat): a piece's first point falls on the
// previous piece's last time and is dropped, so durations add up.
//
// Value types and pure functions; thread-safe.
#ifndef HEVCAL_CORE_COMPOSITE_CYCLE_H_
#define HEVCAL_CORE_COMPOSITE_CYCLE_H_

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/drive_cycle.h"
#include "core/simulator.h"
#include "core/status.h"

namespace hevcal {

struct CyclePiece {
  std::string cycle;     // a stored cycle's name
  double start_s = 0.0;  // on that cycle's time axis
  double end_s = 0.0;    // +∞ = to its end
};

struct CompositeSegment {
  std::string name;
  double weight = 0.0;   // fractions; the weights of a composite sum to 1
  std::vector<CyclePiece> pieces;
};

// The driving order is the segments' pieces, segment by segment, repeated `passes` times.
struct CompositeCycle {
  std::string name;
  std::vector<CompositeSegment> segments;
  int passes = 1;
};

// "eec" or "eec2"; nullopt for any other name.
std::optional<CompositeCycle> BuiltInComposite(std::string_view name);
CompositeCycle EecComposite(int passes);

Status ValidateComposite(const CompositeCycle& c);

// A composite laid out on one timeline: the driven trace and which part of it belongs to
// which segment.
struct ResolvedComposite {
  DriveCycle cycle;
  std::vector<SegmentSpan> spans;       // sorted; SegmentSpan::segment indexes names/weights
  std::vector<std::string> segment_names;
  std::vector<double> weights;
};

using CycleLookup = std::function<Result<DriveCycle>(const std::string& name)>;
Result<ResolvedComposite> ResolveComposite(const CompositeCycle& c, const CycleLookup& lookup);

// A drive cycle ready to run, the one form the simulator's callers, the sweep, the DP and
// the optimizer take: a plain cycle (no segments), or a composite laid out on one timeline
// with its segments (SegmentSpan::segment indexes segment_names and weights).
struct ReadyCycle {
  std::string name;
  DriveCycle cycle;
  std::vector<SegmentSpan> segments;       // composites: the segment spans ...
  std::vector<std::string> segment_names;  // ... their names ...
  std::vector<double> weights;             // ... and weights (fractions; empty for a plain cycle)
};
// A plain cycle under its own name.
ReadyCycle PlainReadyCycle(DriveCycle cycle);
// A resolved composite under `name`.
ReadyCycle CompositeReadyCycle(std::string name, ResolvedComposite laid_out);

}  // namespace hevcal

#endif  // HEVCAL_CORE_COMPOSITE_CYCLE_H_
