#include "core/battery.h"

#include <cmath>
#include <numeric>

namespace hevcal {
namespace {

double Mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

Result<BatteryModel> BatteryModel::Create(BatterySpec spec) {
  HEVCAL_ASSIGN_OR_RETURN(Axis soc, Axis::Create("/soc_pct", spec.soc));
  HEVCAL_RETURN_IF_ERROR(CheckRange("/soc_pct", spec.soc, 0, 1));
  HEVCAL_ASSIGN_OR_RETURN(Table1D ocv, Table1D::Create("/ocv_v", soc, spec.ocv_v));
  HEVCAL_RETURN_IF_ERROR(CheckRange("/ocv_v", spec.ocv_v, 0, 1e5, false, true));
  HEVCAL_ASSIGN_OR_RETURN(Table1D r_dis, Table1D::Create("/r_discharge_ohm", soc, spec.r_discharge_ohm));
  HEVCAL_RETURN_IF_ERROR(CheckRange("/r_discharge_ohm", spec.r_discharge_ohm, 0, 1e3, false, true));
  HEVCAL_ASSIGN_OR_RETURN(Table1D r_chg, Table1D::Create("/r_charge_ohm", soc, spec.r_charge_ohm));
  HEVCAL_RETURN_IF_ERROR(CheckRange("/r_charge_ohm", spec.r_charge_ohm, 0, 1e3, false, true));
  HEVCAL_RETURN_IF_ERROR(CheckPositive("/capacity_ah", spec.capacity_ah));
  HEVCAL_RETURN_IF_ERROR(CheckPositive("/nominal_v", spec.nominal_v));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/soc_min_pct", spec.soc_min, 0, 1));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/soc_max_pct", spec.soc_max, 0, 1));
  if (!(spec.soc_max > spec.soc_min)) return Status::FieldError("/soc_max_pct", "must be > soc_min_pct");
  HEVCAL_RETURN_IF_ERROR(CheckPositive("/max_discharge_a", spec.max_discharge_a));
  HEVCAL_RETURN_IF_ERROR(CheckPositive("/max_charge_a", spec.max_charge_a));

  BatteryModel b;
  b.capacity_as_ = spec.capacity_ah * 3600.0;
  b.mean_ocv_ = Mean(spec.ocv_v);
  b.mean_r_dis_ = Mean(spec.r_discharge_ohm);
  b.mean_r_chg_ = Mean(spec.r_charge_ohm);
  b.spec_ = std::move(spec);
  b.ocv_ = std::move(ocv);
  b.r_dis_ = std::move(r_dis);
  b.r_chg_ = std::move(r_chg);
  return b;
}

Status BatteryModel::CheckInWindow(double soc, std::string_view pointer) const {
  if (soc >= spec_.soc_min && soc <= spec_.soc_max) return Status::Ok();
  return Status::FieldError(pointer, "must lie within the battery's window " + FormatNumber(spec_.soc_min * 100) +
                                         ".." + FormatNumber(spec_.soc_max * 100) + " %");
}

Status BatteryModel::CheckStartSoc(double soc, std::string_view pointer) const {
  if (soc >= 0.0 && soc <= spec_.soc_max) return Status::Ok();
  return Status::FieldError(pointer, "must be from 0 to the battery's soc_max " + FormatNumber(spec_.soc_max * 100) +
                                         " % (below soc_min " + FormatNumber(spec_.soc_min * 100) +
                                         " % the run starts under the floor)");
}

std::optional<double> BatteryModel::CurrentForPower(double p_w, double soc) const {
  const double ocv = Ocv(soc);
  const double r = Resistance(soc, p_w);
  const double disc = ocv * ocv - 4.0 * r * p_w;
  if (disc < 0) return std::nullopt;
  // Numerically stable form of (OCV − sqrt(disc)) / (2R): 2P / (OCV + sqrt(disc)).
  return 2.0 * p_w / (ocv + std::sqrt(disc));
}

}  // namespace hevcal
