// High-voltage battery: OCV–R equivalent circuit and coulomb counting (MODEL.md §1).
//
// V = OCV(SOC) − I·R(SOC), terminal power P = V·I, so for a terminal power P (positive =
// discharge) I = (OCV − sqrt(OCV² − 4·R·P)) / (2R); a negative discriminant means the
// power is not available. R is the discharge resistance for P > 0 and the charge
// resistance otherwise. SOC by coulomb counting: dSOC = −I·dt / (3600·Ah). Coulombic
// efficiency is taken as 1 (the contract carries none).
//
// Immutable after Create(); safe to share across threads.
#ifndef HEVCAL_CORE_BATTERY_H_
#define HEVCAL_CORE_BATTERY_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "core/table.h"

namespace hevcal {

struct BatterySpec {
  std::string name;
  std::string description;
  std::vector<double> soc;              // JSON soc_pct, as fractions 0..1
  std::vector<double> ocv_v;
  std::vector<double> r_discharge_ohm;
  std::vector<double> r_charge_ohm;
  double capacity_ah = 0.0;
  double nominal_v = 0.0;
  double soc_min = 0.0;                 // JSON soc_min_pct
  double soc_max = 1.0;                 // JSON soc_max_pct
  double max_discharge_a = 0.0;         // > 0
  double max_charge_a = 0.0;            // > 0 (a magnitude)
};

class BatteryModel {
 public:
  static Result<BatteryModel> Create(BatterySpec spec);
  BatteryModel() = default;

  double Ocv(double soc) const { return ocv_.Eval(soc); }
  double RDischarge(double soc) const { return r_dis_.Eval(soc); }
  double RCharge(double soc) const { return r_chg_.Eval(soc); }
  double Resistance(double soc, double power_w) const { return power_w > 0 ? RDischarge(soc) : RCharge(soc); }

  // Battery current (A, positive = discharge) for terminal power p_w at soc; nullopt when
  // the power exceeds what the circuit can deliver (negative discriminant).
  std::optional<double> CurrentForPower(double p_w, double soc) const;
  // Terminal voltage at current i.
  double TerminalVoltage(double soc, double i) const { return Ocv(soc) - i * (i > 0 ? RDischarge(soc) : RCharge(soc)); }
  // SOC after drawing current i for dt seconds.
  double SocAfter(double soc, double i, double dt) const { return soc - i * dt / capacity_as_; }

  double capacity_ah() const { return spec_.capacity_ah; }
  double capacity_as() const { return capacity_as_; }
  double nominal_v() const { return spec_.nominal_v; }
  double soc_min() const { return spec_.soc_min; }
  double soc_max() const { return spec_.soc_max; }
  // OK when soc lies in [soc_min, soc_max]; else a field error at `pointer` naming the
  // window in percent ("must lie within the battery's window 20..80 %").
  Status CheckInWindow(double soc, std::string_view pointer) const;
  // The SOCs a run may start from: 0..soc_max. Below soc_min the run starts under the
  // floor, which forbids the motor to discharge (core/powertrain_step.h), so the
  // strategy charges back; a field error at `pointer` otherwise.
  Status CheckStartSoc(double soc, std::string_view pointer) const;
  double max_discharge_a() const { return spec_.max_discharge_a; }
  double max_charge_a() const { return spec_.max_charge_a; }
  // Means over the table's breakpoints (used by the offline PL_EV table, MODEL.md §4).
  double mean_ocv_v() const { return mean_ocv_; }
  double mean_r_discharge_ohm() const { return mean_r_dis_; }
  double mean_r_charge_ohm() const { return mean_r_chg_; }
  const BatterySpec& spec() const { return spec_; }

 private:
  BatterySpec spec_;
  Table1D ocv_;
  Table1D r_dis_;
  Table1D r_chg_;
  double capacity_as_ = 0.0;
  double mean_ocv_ = 0.0;
  double mean_r_dis_ = 0.0;
  double mean_r_chg_ = 0.0;
};

}  // namespace hevcal

#endif  // HEVCAL_CORE_BATTERY_H_
