#include "core/driveability.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace hevcal {

void DriveabilityTracker::Add(double time_s, int gear, bool engine_on) {
  const double step_start_s = first_ ? time_s : previous_time_s_;
  if (first_) {
    first_ = false;
    engine_on_ = engine_on;
    engine_on_since_s_ = time_s;
  }
  previous_time_s_ = time_s;
  if (gear > 0) {
    if (gear_ > 0 && gear != gear_) {
      m_.shifts += std::abs(gear - gear_);
      ++m_.shift_events;
      if (any_shift_) {
        stints_s_.push_back(step_start_s - last_shift_s_);
        if (gear == last_from_ && step_start_s - last_shift_s_ <= params_.hunting_window_s) ++m_.hunting_events;
      }
      last_from_ = gear_;
      last_shift_s_ = step_start_s;
      any_shift_ = true;
    }
    gear_ = gear;
  }
  if (engine_on && !engine_on_) {
    ++m_.engine_starts;
    engine_on_since_s_ = step_start_s;
  } else if (!engine_on && engine_on_) {
    if (step_start_s - engine_on_since_s_ < params_.short_engine_on_s) ++m_.short_engine_on_events;
  }
  engine_on_ = engine_on;
}

DriveabilityMetrics DriveabilityTracker::Finish(double distance_m) const {
  DriveabilityMetrics m = m_;
  m.engine_starts_per_km = distance_m > 0 ? m.engine_starts / (distance_m / 1000.0) : 0.0;
  if (stints_s_.empty()) {
    m.min_time_in_gear_s = std::numeric_limits<double>::quiet_NaN();
    m.median_time_in_gear_s = std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  std::vector<double> s = stints_s_;
  std::sort(s.begin(), s.end());
  m.min_time_in_gear_s = s.front();
  const size_t n = s.size();
  m.median_time_in_gear_s = n % 2 == 1 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
  return m;
}

DriveabilityMetrics ComputeDriveability(std::span<const double> time_s, std::span<const int> gear,
                                        std::span<const uint8_t> engine_on, double distance_m,
                                        const DriveabilityParams& params) {
  DriveabilityTracker t(params);
  const size_t n = std::min({time_s.size(), gear.size(), engine_on.size()});
  for (size_t i = 0; i < n; ++i) t.Add(time_s[i], gear[i], engine_on[i] != 0);
  return t.Finish(distance_m);
}

}  // namespace hevcal
