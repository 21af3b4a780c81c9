#include "server/codec/validation_json.h"

#include <cmath>
#include <string>

#include "core/units.h"
#include "server/codec/json_reader.h"
#include "server/codec/model_json.h"
#include "server/codec/run_json.h"

namespace hevcal::codec {
namespace {

Json Num(double x) {
  if (!std::isfinite(x)) return nullptr;
  return RoundSignificant(x);
}

}  // namespace

Result<ValidationParams> ValidationParamsFromJson(const Json& j) {
  ObjectReader r(j, "");
  ValidationParams p;
  if (const Json* list = r.Raw("checklist")) {
    if (!list->is_array()) {
      r.Fail("checklist", "expected an array, got " + JsonTypeName(*list));
    } else {
      p.checklist.clear();
      for (size_t i = 0; i < list->size() && r.ok(); ++i) {
        ObjectReader c((*list)[i], r.PointerTo("checklist") + "/" + std::to_string(i));
        ValidationCase vc;
        vc.cycle = c.String("cycle");
        if (auto soc = c.OptNumber("initial_soc_pct")) vc.initial_soc = units::PctToFraction(*soc);
        r.FailStatus(c.Finish());
        p.checklist.push_back(std::move(vc));
      }
    }
  }
  if (auto cs = r.OptNumber("charge_sustaining_pct")) p.charge_sustaining_fraction = units::PctToFraction(*cs);
  p.max_hunting_per_100km = r.NumberOr("max_hunting_per_100km", p.max_hunting_per_100km);
  p.max_energy_balance_error_pct = r.NumberOr("max_energy_balance_error_pct", p.max_energy_balance_error_pct);
  p.compute_dp_gap = r.BoolOr("gap_to_dp", p.compute_dp_gap);
  r.Object("trace_tolerance", false, [&](ObjectReader& o) {
    TraceToleranceParams& t = p.metrics.trace_tolerance;
    if (auto mph = o.OptNumber("speed_tolerance_mph")) {
      if (!(*mph >= 0 && *mph <= 100)) o.Fail("speed_tolerance_mph", "must be from 0 to 100");
      t.speed_tolerance_mps = units::MphToMps(*mph);
    }
    t.time_window_s = o.NumberOr("time_window_s", t.time_window_s);
    t.max_excursion_s = o.NumberOr("max_excursion_s", t.max_excursion_s);
    if (!(t.time_window_s >= 0 && t.time_window_s <= 60)) o.Fail("time_window_s", "must be from 0 to 60");
    if (!(t.max_excursion_s > 0 && t.max_excursion_s <= 3600)) o.Fail("max_excursion_s", "must be > 0 and <= 3600");
  });
  HEVCAL_RETURN_IF_ERROR(r.Finish());
  HEVCAL_RETURN_IF_ERROR(ValidateValidationParams(p));
  return p;
}

Json ValidationParamsToJson(const ValidationParams& p) {
  Json list = Json::array();
  for (const ValidationCase& c : p.checklist) {
    Json e = {{"cycle", c.cycle}};
    if (c.initial_soc) e["initial_soc_pct"] = RoundSignificant(units::FractionToPct(*c.initial_soc));
    list.push_back(std::move(e));
  }
  const TraceToleranceParams& t = p.metrics.trace_tolerance;
  return {{"checklist", list},
          {"charge_sustaining_pct", RoundSignificant(units::FractionToPct(p.charge_sustaining_fraction))},
          {"max_hunting_per_100km", p.max_hunting_per_100km},
          {"max_energy_balance_error_pct", p.max_energy_balance_error_pct},
          {"gap_to_dp", p.compute_dp_gap},
          {"trace_tolerance",
           {{"speed_tolerance_mph", RoundSignificant(units::MpsToMph(t.speed_tolerance_mps))},
            {"time_window_s", t.time_window_s},
            {"max_excursion_s", t.max_excursion_s}}}};
}

Json ValidationReportToJson(const ValidationReport& r) {
  Json cases = Json::array();
  for (const ValidationCaseResult& c : r.cases) {
    Json checks = Json::array();
    for (const ValidationCheck& k : c.checks) {
      checks.push_back({{"name", k.name},
                        {"gated", k.gated},
                        {"passed", k.passed},
                        {"measured", Num(k.measured)},
                        {"threshold", Num(k.threshold)},
                        {"unit", k.unit},
                        {"detail", k.detail}});
    }
    Json e = {{"cycle", c.cycle},
              {"initial_soc_pct", Num(units::FractionToPct(c.initial_soc))},
              {"passed", c.passed},
              {"checks", std::move(checks)},
              {"summary", SummaryToJson(c.summary)}};
    if (c.dp_fuel_g) e["dp_fuel_g"] = Num(*c.dp_fuel_g);
    if (c.gap_to_dp_pct) e["gap_to_dp_pct"] = Num(*c.gap_to_dp_pct);
    cases.push_back(std::move(e));
  }
  return {{"passed", r.passed}, {"failures", r.failures}, {"cases", std::move(cases)}};
}

}  // namespace hevcal::codec
