// A drive cycle: a speed trace over time (MODEL.md §5).
//
// Validated by Create(): at least two points, finite, time strictly increasing, speed ≥ 0.
// The trace is piecewise linear between its points.
//
// An optional road grade (rise over run, |grade| ≤ 0.6, one per point) is carried with the
// trace so that imported cycles (FASTSim's cycGrade) keep it in their stored document;
// MODEL.md §5 simulates on the flat, so the simulator and the DP ignore it.
//
// Immutable after Create(); safe to share across threads.
#ifndef HEVCAL_CORE_DRIVE_CYCLE_H_
#define HEVCAL_CORE_DRIVE_CYCLE_H_

#include <string>
#include <vector>

#include "core/status.h"

namespace hevcal {

class DriveCycle {
 public:
  static Result<DriveCycle> Create(std::string name, std::vector<double> time_s,
                                   std::vector<double> speed_mps, std::vector<double> grade = {});
  DriveCycle() = default;

  const std::string& name() const { return name_; }
  const std::vector<double>& time_s() const { return time_s_; }
  const std::vector<double>& speed_mps() const { return speed_mps_; }
  // Empty when the cycle has no grade.
  const std::vector<double>& grade() const { return grade_; }
  int size() const { return static_cast<int>(time_s_.size()); }
  double duration_s() const { return time_s_.back() - time_s_.front(); }
  // Trapezoidal integral of speed over time (m).
  double distance_m() const;
  double max_speed_mps() const;
  // Speed at time t (linear between points, clamped at the ends).
  double SpeedAt(double t) const;
  // The part of the trace with start_s ≤ t ≤ end_s, re-timed to start at 0; the ends are
  // interpolated when they fall between points (the grade likewise).
  Result<DriveCycle> Slice(double start_s, double end_s, std::string name) const;
  // This trace followed by `next`, joined end to start: `next`'s first point falls on this
  // trace's last time and is dropped (the joint keeps this trace's last speed), so the
  // durations add up. Traces of the E&EC composite all join at standstill. When only one
  // of the two has a grade, the other's is taken as 0.
  DriveCycle Concat(const DriveCycle& next, std::string name) const;

 private:
  std::string name_;
  std::vector<double> time_s_;
  std::vector<double> speed_mps_;
  std::vector<double> grade_;
};

}  // namespace hevcal

#endif  // HEVCAL_CORE_DRIVE_CYCLE_H_
