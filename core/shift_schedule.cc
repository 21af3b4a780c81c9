#include "core/shift_schedule.h"

#include <cmath>
#include <limits>
#include <utility>

#include "core/limits.h"

namespace hevcal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string P(std::string_view base, size_t a) { return std::string(base) + "/" + std::to_string(a); }
std::string P(std::string_view base, size_t a, size_t b) { return P(P(base, a), b); }

Status ValidateLines(std::string_view name, const std::vector<std::vector<std::vector<double>>>& lines,
                     const ShiftSchedule& s) {
  if (lines.size() != s.soc.size()) {
    return Status::FieldError(name, "has " + std::to_string(lines.size()) + " layers, soc_pct has " +
                                        std::to_string(s.soc.size()));
  }
  for (size_t l = 0; l < lines.size(); ++l) {
    if (lines[l].size() != static_cast<size_t>(s.gears - 1)) {
      return Status::FieldError(P(name, l), "has " + std::to_string(lines[l].size()) +
                                                " gear pairs, expected gears - 1 = " +
                                                std::to_string(s.gears - 1));
    }
    for (size_t k = 0; k < lines[l].size(); ++k) {
      if (lines[l][k].size() != s.app.size()) {
        return Status::FieldError(P(name, l, k), "has " + std::to_string(lines[l][k].size()) +
                                                     " values, app_pct has " + std::to_string(s.app.size()));
      }
      for (size_t j = 0; j < lines[l][k].size(); ++j) {
        const double v = lines[l][k][j];
        if (std::isinf(v)) return Status::FieldError(P(P(name, l, k), j), "not finite");
      }
    }
  }
  return Status::Ok();
}

Status ValidateGearMap(std::string_view name, const std::vector<std::vector<std::vector<int>>>& map,
                       const ShiftSchedule& s) {
  if (map.size() != s.soc.size()) {
    return Status::FieldError(name, "has " + std::to_string(map.size()) + " layers, soc_pct has " +
                                        std::to_string(s.soc.size()));
  }
  for (size_t l = 0; l < map.size(); ++l) {
    if (map[l].size() != s.app.size()) {
      return Status::FieldError(P(name, l), "has " + std::to_string(map[l].size()) + " rows, app_pct has " +
                                                std::to_string(s.app.size()));
    }
    for (size_t j = 0; j < map[l].size(); ++j) {
      if (map[l][j].size() != s.speed_mps.size()) {
        return Status::FieldError(P(name, l, j), "has " + std::to_string(map[l][j].size()) +
                                                     " values, speed_kph has " + std::to_string(s.speed_mps.size()));
      }
      for (size_t i = 0; i < map[l][j].size(); ++i) {
        const int g = map[l][j][i];
        if (g < 1 || g > s.gears) {
          return Status::FieldError(P(P(name, l, j), i),
                                    "gear " + std::to_string(g) + " is outside 1.." + std::to_string(s.gears));
        }
      }
    }
  }
  return Status::Ok();
}

}  // namespace

Status ValidateShiftSchedule(const ShiftSchedule& s) {
  if (s.gears < 1) return Status::FieldError("/gears", "must be >= 1");
  HEVCAL_RETURN_IF_ERROR(CheckLimit("/gears", &Limits::gears, s.gears));
  HEVCAL_RETURN_IF_ERROR(CheckScheduleSize(s.soc.size(), s.app.size(), s.speed_mps.size()));
  HEVCAL_ASSIGN_OR_RETURN(Axis app, Axis::Create("/app_pct", s.app));
  HEVCAL_RETURN_IF_ERROR(CheckRange("/app_pct", s.app, 0, 1));
  HEVCAL_ASSIGN_OR_RETURN(Axis speed, Axis::Create("/speed_kph", s.speed_mps));
  HEVCAL_RETURN_IF_ERROR(CheckRange("/speed_kph", s.speed_mps, 0, 200));
  HEVCAL_ASSIGN_OR_RETURN(Axis soc, Axis::Create("/soc_pct", s.soc));
  HEVCAL_RETURN_IF_ERROR(CheckRange("/soc_pct", s.soc, 0, 1));
  (void)app;
  (void)speed;
  (void)soc;
  if (!s.soc_dependent && s.soc.size() != 1) {
    return Status::FieldError("/soc_pct", "a SOC-independent schedule has exactly one layer");
  }
  HEVCAL_RETURN_IF_ERROR(ValidateGearMap("/gear_map", s.gear_map, s));
  HEVCAL_RETURN_IF_ERROR(ValidateLines("/upshift_kph", s.upshift_mps, s));
  HEVCAL_RETURN_IF_ERROR(ValidateLines("/downshift_kph", s.downshift_mps, s));
  if (s.raw) {
    HEVCAL_RETURN_IF_ERROR(ValidateGearMap("/raw/gear_map", s.raw->gear_map, s));
    HEVCAL_RETURN_IF_ERROR(ValidateLines("/raw/upshift_kph", s.raw->upshift_mps, s));
    HEVCAL_RETURN_IF_ERROR(ValidateLines("/raw/downshift_kph", s.raw->downshift_mps, s));
  }
  return Status::Ok();
}

Result<ShiftLookup> ShiftLookup::Create(ShiftSchedule schedule) {
  HEVCAL_RETURN_IF_ERROR(ValidateShiftSchedule(schedule));
  ShiftLookup l;
  HEVCAL_ASSIGN_OR_RETURN(l.app_axis_, Axis::Create("/app_pct", schedule.app));
  HEVCAL_ASSIGN_OR_RETURN(l.soc_axis_, Axis::Create("/soc_pct", schedule.soc));
  l.schedule_ = std::move(schedule);
  return l;
}

double ShiftLookup::Lookup(const std::vector<std::vector<std::vector<double>>>& lines, int k, double app,
                           double soc) const {
  const Axis::Cell ca = app_axis_.Locate(app);
  const Axis::Cell cs = soc_axis_.Locate(soc);
  auto at = [&](int layer, int row) {
    const double v = lines[static_cast<size_t>(layer)][static_cast<size_t>(k - 1)][static_cast<size_t>(row)];
    return std::isnan(v) ? kInf : v;
  };
  auto in_layer = [&](int layer) {
    const double a = at(layer, ca.lo);
    const double b = at(layer, ca.hi);
    if (ca.frac == 0.0) return a;
    if (ca.frac == 1.0) return b;
    if (std::isinf(a) || std::isinf(b)) return kInf;
    return a + ca.frac * (b - a);
  };
  const double a = in_layer(cs.lo);
  if (cs.frac == 0.0) return a;
  const double b = in_layer(cs.hi);
  if (cs.frac == 1.0) return b;
  if (std::isinf(a) || std::isinf(b)) return kInf;
  return a + cs.frac * (b - a);
}

int ShiftLookup::MapGear(double app, double v, double soc) const {
  auto nearest = [](const std::vector<double>& axis, double x) {
    size_t best = 0;
    for (size_t i = 1; i < axis.size(); ++i) {
      if (std::abs(axis[i] - x) < std::abs(axis[best] - x)) best = i;
    }
    return best;
  };
  return schedule_.gear_map[nearest(schedule_.soc, soc)][nearest(schedule_.app, app)]
                           [nearest(schedule_.speed_mps, v)];
}

Status ValidateShiftLogicParams(const ShiftLogicParams& p) {
  Status status = CheckScalar("/min_time_in_gear_s", p.min_time_in_gear_s, 0, 3600);  // every bad one at once
  status.Update(CheckScalar("/kickdown_horizon_s", p.kickdown_horizon_s, 0, 3600));
  status.Update(CheckScalar("/upshift_torque_reserve", p.upshift_torque_reserve, 0, 10));
  return status;
}

std::vector<GearSpeedWindow> GearSpeedWindows(const Vehicle& vehicle) {
  std::vector<GearSpeedWindow> w(static_cast<size_t>(vehicle.gear_count()));
  for (int k = 1; k <= vehicle.gear_count(); ++k) {
    GearSpeedWindow& g = w[static_cast<size_t>(k - 1)];
    g.min_mps = k == 1 ? 0.0 : vehicle.SpeedAtEngineSpeed(vehicle.engine().min_radps(), k);
    g.max_mps = vehicle.SpeedAtEngineSpeed(vehicle.engine().max_radps(), k);
  }
  return w;
}

ShiftLogic::ShiftLogic(const ShiftLookup* lookup, ShiftLogicParams params, std::vector<GearSpeedWindow> windows,
                       int initial_gear)
    : lookup_(lookup), params_(params), windows_(std::move(windows)), gear_(initial_gear),
      time_in_gear_s_(kInf),
      held_gear_(initial_gear),
      held_time_in_gear_s_(kInf) {}

void ShiftLogic::Shift(int gear) {
  gear_ = gear;
  time_in_gear_s_ = 0.0;
}

void ShiftLogic::Hold() {
  gear_ = held_gear_;
  time_in_gear_s_ = held_time_in_gear_s_;
}

ShiftDecision ShiftLogic::Update(const ShiftInput& in) {
  time_in_gear_s_ += in.dt_s;
  held_gear_ = gear_;
  held_time_in_gear_s_ = time_in_gear_s_;
  ShiftDecision d;
  d.from = gear_;
  const int top = lookup_->gears();
  const double v = in.v_mps;
  auto window = [&](int k) { return windows_[static_cast<size_t>(k - 1)]; };
  const TorqueReach& reach = in.reach;
  const bool check = in.traction && reach.known;
  const double need = reach.demand_nm * (1.0 - 1e-9) - 1e-6;
  // In an under-speed gear the engine cannot run, so reach.current_nm is the motor's alone.
  const bool motor_suffices = check && reach.current_nm >= need;
  if (params_.first_gear_at_standstill && v <= 0.0 && !in.traction && gear_ > 1) {
    Shift(1);
  } else if (gear_ < top && v > window(gear_).max_mps) {
    Shift(gear_ + 1);
    d.forced = true;
  } else if (in.traction && gear_ > 1 && v < window(gear_).min_mps && !motor_suffices) {
    Shift(gear_ - 1);
    d.forced = true;
  } else if (time_in_gear_s_ >= params_.min_time_in_gear_s) {
    const bool short_of_torque = check && reach.current_nm < need;
    if (short_of_torque && gear_ > 1 && reach.lower_nm > reach.current_nm && v <= window(gear_ - 1).max_mps) {
      Shift(gear_ - 1);
    } else if (gear_ < top && !in.braking && v > lookup_->UpshiftSpeed(gear_, in.app, in.soc) &&
               v >= window(gear_ + 1).min_mps &&
               !(check && reach.higher_nm < need * (1.0 + params_.upshift_torque_reserve))) {
      Shift(gear_ + 1);
    } else if (gear_ > 1 && v < lookup_->DownshiftSpeed(gear_ - 1, in.app, in.soc) &&
               v <= window(gear_ - 1).max_mps) {
      Shift(gear_ - 1);
    }
  }
  d.gear = gear_;
  return d;
}

}  // namespace hevcal
