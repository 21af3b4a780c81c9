// Driveability metrics of a gear and engine-state trace (issue 12's list): hunting events
// (A→B→A within a window), the shortest and median time in gear, engine starts per km and
// engine-on events shorter than a threshold. Written for measured runs (issue 14) and
// meant to be shared with the simulator: DriveabilityTracker takes one step at a time and
// allocates only the list of stint lengths.
//
// Conventions (the simulator's time-series convention: a sample carries the state of the
// step that ends at its time):
// - A gear change between samples i−1 and i happens at time t_{i−1} (the step's start).
//   Gear 0 (or any value outside 1..K, mapped to 0 by the caller) is "no gear" and is
//   skipped: 3 → 0 → 4 is one shift from 3 to 4.
// - Hunting: a shift B→A that comes within hunting_window_s of the shift A→B before it.
// - Time in gear: the time between two consecutive shifts (complete stints only; the
//   stints before the first and after the last shift are cut by the run's ends). NaN when
//   the run has fewer than two shifts.
// - Engine starts: off → on transitions (a run that begins with the engine on does not
//   count that as a start). An engine-on event runs from its start to the next stop;
//   events still running at the end are not counted as short.
//
// Value types; thread-compatible.
#ifndef HEVCAL_CORE_DRIVEABILITY_H_
#define HEVCAL_CORE_DRIVEABILITY_H_

#include <cstdint>
#include <span>
#include <vector>

namespace hevcal {

struct DriveabilityParams {
  double hunting_window_s = 3.0;    // A→B→A within this is a hunting event
  double short_engine_on_s = 5.0;   // engine-on events shorter than this are counted
};

struct DriveabilityMetrics {
  int shifts = 0;                   // gear steps (|Δgear| summed, as RunTotals counts them)
  int shift_events = 0;             // changes of gear, whatever their size
  int hunting_events = 0;
  double min_time_in_gear_s = 0.0;  // NaN with fewer than two shifts
  double median_time_in_gear_s = 0.0;
  int engine_starts = 0;
  double engine_starts_per_km = 0.0;
  int short_engine_on_events = 0;
};

class DriveabilityTracker {
 public:
  explicit DriveabilityTracker(const DriveabilityParams& params = {}) : params_(params) {}

  // The sample at time_s (strictly after the previous one). gear ≤ 0 = no gear.
  void Add(double time_s, int gear, bool engine_on);
  // distance_m: the run's driven distance (for engine starts per km).
  DriveabilityMetrics Finish(double distance_m) const;

 private:
  DriveabilityParams params_;
  bool first_ = true;
  double previous_time_s_ = 0.0;
  int gear_ = 0;                 // last valid gear (0 before the first)
  bool engine_on_ = false;
  double engine_on_since_s_ = 0.0;
  int last_from_ = 0;
  double last_shift_s_ = 0.0;
  bool any_shift_ = false;
  std::vector<double> stints_s_;
  DriveabilityMetrics m_;
};

DriveabilityMetrics ComputeDriveability(std::span<const double> time_s, std::span<const int> gear,
                                        std::span<const uint8_t> engine_on, double distance_m,
                                        const DriveabilityParams& params = {});

}  // namespace hevcal

#endif  // HEVCAL_CORE_DRIVEABILITY_H_
