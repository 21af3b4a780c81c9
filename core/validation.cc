#include "core/validation.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "core/units.h"

namespace hevcal {
namespace {

std::string Pct(double fraction) { return FormatNumber(units::FractionToPct(fraction)) + " %"; }

// A cycle by name: a built-in composite resolved from stored cycles, else a stored one.
Result<ResolvedComposite> Resolve(const std::string& name, const CycleLookup& lookup) {
  if (const std::optional<CompositeCycle> c = BuiltInComposite(name)) return ResolveComposite(*c, lookup);
  HEVCAL_ASSIGN_OR_RETURN(DriveCycle cycle, lookup(name));
  ResolvedComposite r;
  r.cycle = std::move(cycle);
  return r;
}

// A gated check that passes when measured ≤ threshold; the caller adds the detail.
ValidationCheck AtMost(std::string name, std::string unit, double measured, double threshold) {
  ValidationCheck c;
  c.name = std::move(name);
  c.unit = std::move(unit);
  c.measured = measured;
  c.threshold = threshold;
  c.passed = measured <= threshold + 1e-12;
  return c;
}

ValidationCheck ChargeSustaining(const RunSummary& s, const Vehicle& veh, double target, const ValidationParams& p) {
  const BatteryModel& bat = veh.battery();
  const double wh_per_soc = bat.capacity_ah() * bat.nominal_v();
  const double nec_j = (s.final_soc - target) * wh_per_soc * units::kJoulesPerWh;
  const double measured = s.fuel_energy_j > 0 ? std::abs(nec_j) / s.fuel_energy_j * 100.0
                                             : (nec_j == 0 ? 0.0 : std::numeric_limits<double>::infinity());
  ValidationCheck c =
      AtMost("charge_sustaining", "% of fuel energy", measured, units::FractionToPct(p.charge_sustaining_fraction));
  const double tol_soc = p.charge_sustaining_fraction * s.fuel_energy_j / units::kJoulesPerWh / wh_per_soc;
  c.detail = "final SOC " + Pct(s.final_soc) + " against the target " + Pct(target) + ": " +
             FormatNumber(nec_j / units::kJoulesPerWh) + " Wh, " + FormatNumber(c.measured) +
             " % of the fuel energy (at most " + FormatNumber(c.threshold) + " %, i.e. within ±" + Pct(tol_soc) +
             " SOC)";
  return c;
}

ValidationCheck Trace(const RunSummary& s, const ValidationParams& p) {
  ValidationCheck c;
  c.name = "trace";
  c.unit = "s";
  c.measured = s.longest_trace_excursion_s;
  c.threshold = p.metrics.trace_tolerance.max_excursion_s;
  c.passed = s.valid;
  c.detail = s.valid ? "the driven speed stayed within the trace tolerance (longest excursion " +
                           FormatNumber(s.longest_trace_excursion_s) + " s)"
                     : s.invalid_reason;
  return c;
}

ValidationCheck Hunting(const RunSummary& s, const ValidationParams& p) {
  ValidationCheck c = AtMost("hunting", "1/100 km", s.hunting_per_100km, p.max_hunting_per_100km);
  c.detail = std::to_string(s.hunting_events) + " hunting event" + (s.hunting_events == 1 ? "" : "s") + " in " +
             FormatNumber(s.distance_m / 1000.0) + " km (" + FormatNumber(c.measured) + " per 100 km, at most " +
             FormatNumber(c.threshold) + ")";
  return c;
}

ValidationCheck EnergyBalance(const RunSummary& s, const ValidationParams& p) {
  ValidationCheck c =
      AtMost("energy_balance", "%", std::abs(s.energy_balance_error_pct), p.max_energy_balance_error_pct);
  c.detail = "energy balance closes within " + FormatNumber(s.energy_balance_error_pct) + " % (at most " +
             FormatNumber(c.threshold) + " %)";
  return c;
}

}  // namespace

std::vector<ValidationCase> DefaultChecklist() {
  return {{"eec2", 0.30}, {"eec2", 0.35}, {"eec2", 0.40}, {"udds", std::nullopt}, {"hwfet", std::nullopt},
          {"us06", std::nullopt}};
}

Status ValidateValidationParams(const ValidationParams& p) {
  if (p.checklist.empty()) return Status::FieldError("/checklist", "needs at least one case");
  for (size_t i = 0; i < p.checklist.size(); ++i) {
    const ValidationCase& c = p.checklist[i];
    const std::string at = "/checklist/" + std::to_string(i);
    if (c.cycle.empty()) return Status::FieldError(at + "/cycle", "must name a cycle");
    if (c.initial_soc) HEVCAL_RETURN_IF_ERROR(CheckScalar(at + "/initial_soc_pct", *c.initial_soc, 0, 1));
  }
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/charge_sustaining_pct", p.charge_sustaining_fraction, 0, 1));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/max_hunting_per_100km", p.max_hunting_per_100km, 0, 1e6));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/max_energy_balance_error_pct", p.max_energy_balance_error_pct, 0, 100));
  return Status::Ok();
}

Result<ValidationReport> RunValidation(const Powertrain& powertrain, const Calibration& calibration,
                                       const ValidationParams& params, const CycleLookup& lookup) {
  HEVCAL_RETURN_IF_ERROR(ValidateValidationParams(params));
  HEVCAL_ASSIGN_OR_RETURN(Simulator sim, Simulator::Create(powertrain, calibration));
  const Vehicle& veh = powertrain.vehicle();
  const double target = calibration.torque_split.soc_target;
  ValidationReport report;
  for (size_t i = 0; i < params.checklist.size(); ++i) {
    const ValidationCase& vc = params.checklist[i];
    const std::string at = "/checklist/" + std::to_string(i);
    auto cycle = Resolve(vc.cycle, lookup);
    if (!cycle.ok()) return cycle.status().Prefixed(at + "/cycle");
    SimulationOptions o;
    o.initial_soc = vc.initial_soc.value_or(target);
    o.metrics = params.metrics;
    o.segments = cycle->spans;
    o.cancel = params.cancel;
    o.record_timeseries = params.record_timeseries;
    auto run = sim.Run(cycle->cycle, o);
    if (!run.ok()) return run.status().WithContext(vc.cycle + " from " + Pct(o.initial_soc));
    ValidationCaseResult r;
    r.cycle = vc.cycle;
    r.initial_soc = o.initial_soc;
    r.summary = run->summary;
    r.run = std::move(run).value();
    r.checks = {ChargeSustaining(r.summary, veh, target, params), Trace(r.summary, params),
                Hunting(r.summary, params), EnergyBalance(r.summary, params)};
    if (params.compute_dp_gap) {
      DpParams dp = params.dp;
      dp.initial_soc = o.initial_soc;
      dp.segments = cycle->spans;
      dp.metrics = params.metrics;
      dp.cancel = params.cancel;
      ValidationCheck c;
      c.name = "gap_to_dp";
      c.gated = false;
      c.unit = "%";
      auto opt = SolveDp(powertrain, cycle->cycle, dp);
      if (opt.ok()) {
        const double best = SocCorrectedFuelG(opt->run.summary, veh);
        r.dp_fuel_g = opt->run.summary.fuel_g;
        r.gap_to_dp_pct = GapToOptimumPct(SocCorrectedFuelG(r.summary, veh), best);
        c.measured = *r.gap_to_dp_pct;
        c.detail = "SOC-corrected fuel " + FormatNumber(SocCorrectedFuelG(r.summary, veh)) + " g against the optimum " +
                   FormatNumber(best) + " g (reported, not gated)";
      } else if (opt.status().code() == StatusCode::kCancelled) {
        return opt.status();
      } else {
        c.measured = std::numeric_limits<double>::quiet_NaN();
        c.detail = "no DP optimum: " + opt.status().message();
      }
      r.checks.push_back(std::move(c));
    }
    for (const ValidationCheck& c : r.checks) {
      if (c.gated && !c.passed) {
        r.passed = false;
        report.failures.push_back(vc.cycle + " from " + Pct(r.initial_soc) + ": " + c.name + ": " + c.detail);
      }
    }
    report.passed = report.passed && r.passed;
    report.cases.push_back(std::move(r));
  }
  return report;
}

}  // namespace hevcal
