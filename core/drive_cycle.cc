#include "core/drive_cycle.h"

#include <algorithm>
#include <cmath>

#include "core/limits.h"

namespace hevcal {

Result<DriveCycle> DriveCycle::Create(std::string name, std::vector<double> time_s,
                                      std::vector<double> speed_mps, std::vector<double> grade) {
  if (time_s.size() < 2) return Status::FieldError("/time_s", "needs at least 2 points");
  HEVCAL_RETURN_IF_ERROR(CheckLimit("/time_s", &Limits::cycle_points, static_cast<double>(time_s.size())));
  if (speed_mps.size() != time_s.size()) {
    return Status::FieldError("/speed_mps", "has " + std::to_string(speed_mps.size()) +
                                                " values, time_s has " + std::to_string(time_s.size()));
  }
  for (size_t i = 0; i < time_s.size(); ++i) {
    if (!std::isfinite(time_s[i])) return Status::FieldError("/time_s/" + std::to_string(i), "not finite");
    if (i > 0 && !(time_s[i] > time_s[i - 1])) {
      return Status::FieldError("/time_s", "must strictly increase at index " + std::to_string(i));
    }
    if (!std::isfinite(speed_mps[i])) {
      return Status::FieldError("/speed_mps/" + std::to_string(i), "not finite");
    }
    if (speed_mps[i] < 0) return Status::FieldError("/speed_mps/" + std::to_string(i), "must be >= 0");
    if (speed_mps[i] > 150) {
      return Status::FieldError("/speed_mps/" + std::to_string(i), "above 150 m/s (check the unit)");
    }
  }
  if (!grade.empty()) {
    if (grade.size() != time_s.size()) {
      return Status::FieldError("/grade_pct", "has " + std::to_string(grade.size()) + " values, time_s has " +
                                                  std::to_string(time_s.size()));
    }
    for (size_t i = 0; i < grade.size(); ++i) {
      if (!std::isfinite(grade[i]) || std::abs(grade[i]) > 0.6) {
        return Status::FieldError("/grade_pct/" + std::to_string(i), "must be a finite grade within ±60 %");
      }
    }
  }
  HEVCAL_RETURN_IF_ERROR(CheckLimit("/time_s", &Limits::cycle_duration_s, time_s.back() - time_s.front()));
  DriveCycle c;
  c.name_ = std::move(name);
  c.time_s_ = std::move(time_s);
  c.speed_mps_ = std::move(speed_mps);
  c.grade_ = std::move(grade);
  return c;
}

double DriveCycle::distance_m() const {
  double d = 0;
  for (size_t i = 1; i < time_s_.size(); ++i) {
    d += 0.5 * (speed_mps_[i] + speed_mps_[i - 1]) * (time_s_[i] - time_s_[i - 1]);
  }
  return d;
}

double DriveCycle::max_speed_mps() const { return *std::max_element(speed_mps_.begin(), speed_mps_.end()); }

namespace {

// y(t) on the trace's time axis, linear between points and clamped at the ends.
double Interpolate(const std::vector<double>& t_s, const std::vector<double>& y, double t) {
  if (t <= t_s.front()) return y.front();
  if (t >= t_s.back()) return y.back();
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  const size_t i = static_cast<size_t>(it - t_s.begin());
  const double f = (t - t_s[i - 1]) / (t_s[i] - t_s[i - 1]);
  return y[i - 1] + f * (y[i] - y[i - 1]);
}

}  // namespace

double DriveCycle::SpeedAt(double t) const { return Interpolate(time_s_, speed_mps_, t); }

Result<DriveCycle> DriveCycle::Slice(double start_s, double end_s, std::string name) const {
  if (!(end_s > start_s)) return Status::InvalidArgument("slice end must be after its start");
  std::vector<double> t;
  std::vector<double> v;
  std::vector<double> g;
  const bool graded = !grade_.empty();
  t.push_back(0.0);
  v.push_back(SpeedAt(start_s));
  if (graded) g.push_back(Interpolate(time_s_, grade_, start_s));
  for (size_t i = 0; i < time_s_.size(); ++i) {
    if (time_s_[i] > start_s && time_s_[i] < end_s) {
      t.push_back(time_s_[i] - start_s);
      v.push_back(speed_mps_[i]);
      if (graded) g.push_back(grade_[i]);
    }
  }
  t.push_back(end_s - start_s);
  v.push_back(SpeedAt(end_s));
  if (graded) g.push_back(Interpolate(time_s_, grade_, end_s));
  return Create(std::move(name), std::move(t), std::move(v), std::move(g));
}

DriveCycle DriveCycle::Concat(const DriveCycle& next, std::string name) const {
  DriveCycle c;
  c.name_ = std::move(name);
  c.time_s_ = time_s_;
  c.speed_mps_ = speed_mps_;
  const bool graded = !grade_.empty() || !next.grade_.empty();
  if (graded) c.grade_ = grade_.empty() ? std::vector<double>(time_s_.size(), 0.0) : grade_;
  const double offset = time_s_.back() - next.time_s_.front();
  for (size_t i = 1; i < next.time_s_.size(); ++i) {
    c.time_s_.push_back(next.time_s_[i] + offset);
    c.speed_mps_.push_back(next.speed_mps_[i]);
    if (graded) c.grade_.push_back(next.grade_.empty() ? 0.0 : next.grade_[i]);
  }
  return c;
}

}  // namespace hevcal
