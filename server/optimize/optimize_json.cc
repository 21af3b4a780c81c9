#include "server/optimize/optimize_json.h"

#include "core/units.h"
#include "server/codec/json_reader.h"
#include "server/codec/model_json.h"
#include "server/codec/schedule_json.h"

namespace hevcal::optimize {
namespace {

using codec::ObjectReader;
using codec::RoundSignificant;

Json EvaluationToJson(const Evaluation& e, const std::vector<RunFigures>* runs) {
  Json j = {{"objective", RoundSignificant(e.objective)},
            {"soc_corrected_fuel_g", RoundSignificant(e.corrected_fuel_g)},
            {"max_abs_soc_change_pct", RoundSignificant(units::FractionToPct(e.max_abs_soc_change))},
            {"feasible", e.feasible}};
  if (runs != nullptr) j["runs"] = RunFiguresToJson(*runs);
  return j;
}

}  // namespace

Status OptimizeOptionsFromJson(const Json& j, OptimizeSpec* spec, const std::string& pointer) {
  if (!j.is_object()) {
    return Status::FieldError(pointer.empty() ? "/" : pointer, "expected an object, got " + codec::JsonTypeName(j));
  }
  ObjectReader r(j, pointer);
  spec->algorithm = r.StringOr("algorithm", spec->algorithm);
  spec->max_evaluations = r.OptInteger("max_evaluations").value_or(spec->max_evaluations);
  if (auto v = r.OptNumber("max_abs_soc_change_pct")) spec->max_abs_soc_change = units::PctToFraction(*v);
  spec->soc_dependent = r.BoolOr("soc_dependent", spec->soc_dependent);
  spec->soc_penalty_g_per_pct = r.NumberOr("soc_penalty_g_per_pct", spec->soc_penalty_g_per_pct);
  spec->miss_penalty_g_per_s = r.NumberOr("miss_penalty_g_per_s", spec->miss_penalty_g_per_s);
  spec->initial_step = r.NumberOr("initial_step", spec->initial_step);
  spec->xtol_rel = r.NumberOr("xtol_rel", spec->xtol_rel);
  spec->threads = r.OptInteger("threads").value_or(spec->threads);
  if (const Json* k = r.Raw("k_exp_values")) {
    if (!k->is_array()) {
      r.Fail("k_exp_values", "expected an array of odd integers, got " + codec::JsonTypeName(*k));
    } else {
      spec->k_exp_values.clear();
      for (size_t i = 0; i < k->size(); ++i) {
        if (!(*k)[i].is_number_integer() || (*k)[i].get<std::int64_t>() < -1000 || (*k)[i].get<std::int64_t>() > 1000) {
          r.Fail("k_exp_values", "/" + std::to_string(i) + " is not an integer");
          break;
        }
        spec->k_exp_values.push_back((*k)[i].get<int>());
      }
    }
  }
  if (const Json* params = r.Raw("parameters")) {
    if (!params->is_object()) {
      r.Fail("parameters", "expected an object, got " + codec::JsonTypeName(*params));
    } else {
      for (const auto& [name, body] : params->items()) {
        OptimizeParameter* target = nullptr;
        for (OptimizeParameter& p : spec->parameters) {
          if (p.name == name) target = &p;
        }
        const std::string at = r.PointerTo("parameters") + "/" + codec::PointerEscape(name);
        if (target == nullptr) return Status::FieldError(at, "unknown parameter");
        if (!body.is_object()) return Status::FieldError(at, "expected an object, got " + codec::JsonTypeName(body));
        ObjectReader pr(body, at);
        target->enabled = pr.BoolOr("enabled", target->enabled);
        target->lo = pr.NumberOr("lo", target->lo);
        target->hi = pr.NumberOr("hi", target->hi);
        target->log_scale = pr.BoolOr("log_scale", target->log_scale);
        HEVCAL_RETURN_IF_ERROR(pr.Finish());
      }
    }
  }
  return r.Finish();
}

Json OptimizeOptionsToJson(const OptimizeSpec& spec) {
  Json params = Json::object();
  for (const OptimizeParameter& p : spec.parameters) {
    params[p.name] = {{"enabled", p.enabled}, {"lo", p.lo}, {"hi", p.hi}, {"log_scale", p.log_scale}};
  }
  return {{"algorithm", spec.algorithm},
          {"max_evaluations", spec.max_evaluations},
          {"max_abs_soc_change_pct", RoundSignificant(units::FractionToPct(spec.max_abs_soc_change))},
          {"k_exp_values", spec.k_exp_values},
          {"soc_dependent", spec.soc_dependent},
          {"soc_penalty_g_per_pct", spec.soc_penalty_g_per_pct},
          {"miss_penalty_g_per_s", spec.miss_penalty_g_per_s},
          {"initial_step", spec.initial_step},
          {"xtol_rel", spec.xtol_rel},
          {"threads", spec.threads},
          {"parameters", params}};
}

Json RunFiguresToJson(const std::vector<RunFigures>& runs) {
  Json a = Json::array();
  for (const RunFigures& f : runs) {
    a.push_back({{"cycle", f.cycle},
                 {"initial_soc_pct", RoundSignificant(units::FractionToPct(f.initial_soc))},
                 {"fuel_g", RoundSignificant(f.fuel_g)},
                 {"final_soc_pct", RoundSignificant(units::FractionToPct(f.final_soc))},
                 {"soc_corrected_fuel_g", RoundSignificant(f.corrected_fuel_g)},
                 {"vehicle_fuel_economy_mpgge", RoundSignificant(f.mpgge)},
                 {"trace_miss_time_s", RoundSignificant(f.trace_miss_time_s)}});
  }
  return a;
}

Json OptimizeReportToJson(const OptimizeResult& r, const OptimizeSpec& spec) {
  Json params = Json::array();
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    const OptimizeParameter& p = spec.parameters[i];
    params.push_back({{"name", p.name},
                      {"enabled", p.enabled},
                      {"lo", p.lo},
                      {"hi", p.hi},
                      {"log_scale", p.log_scale},
                      {"start", RoundSignificant(r.start_evaluation.values.at(i))},
                      {"best", RoundSignificant(r.best_evaluation.values.at(i))}});
  }
  Json history = Json::array();
  for (const Evaluation& e : r.history) {
    Json values = Json::object();
    for (size_t i = 0; i < spec.parameters.size() && i < e.values.size(); ++i) {
      values[spec.parameters[i].name] = RoundSignificant(e.values[i]);
    }
    Json h = EvaluationToJson(e, nullptr);
    h["index"] = e.index;
    h["k_exp"] = e.k_exp;
    h["values"] = values;
    history.push_back(h);
  }
  const double start = r.start_evaluation.corrected_fuel_g;
  return {{"kind", "optimize_report"},
          {"algorithm", spec.algorithm},
          {"evaluations", r.evaluations},
          {"elapsed_s", RoundSignificant(r.elapsed_s, 4)},
          {"search_results", r.search_results},
          {"max_abs_soc_change_pct", RoundSignificant(units::FractionToPct(spec.max_abs_soc_change))},
          {"soc_dependent", spec.soc_dependent},
          {"parameters", params},
          {"k_exp", {{"start", r.start_evaluation.k_exp}, {"best", r.best_evaluation.k_exp}}},
          {"start", EvaluationToJson(r.start_evaluation, &r.start_runs)},
          {"best", EvaluationToJson(r.best_evaluation, &r.best_runs)},
          {"improvement_pct", RoundSignificant(start > 0 ? (start - r.best_evaluation.corrected_fuel_g) / start * 100.0 : 0.0)},
          {"history", history}};
}

Status ApplyStartCalibration(const codec::CalibrationDocument& start, OptimizeSpec* spec) {
  spec->start = start.calibration;
  spec->soc_dependent = start.calibration.schedule.soc_dependent;
  if (start.schedule_params.is_object() && !start.schedule_params.empty()) {
    auto g = codec::GenerationParamsFromJson(start.schedule_params);
    if (!g.ok()) return g.status().Prefixed("/schedule/params");
    spec->generation = std::move(g).value();
  } else {
    spec->generation = GenerationParams{};
  }
  return Status::Ok();
}

Json OptimizedSource(const OptimizeResult& r, const OptimizeSpec& spec, const Json& start_source,
                     std::optional<double> dp_corrected_fuel_g) {
  Json cycles = Json::array();
  for (const ReadyCycle& c : spec.cycles) cycles.push_back(c.name);
  Json socs = Json::array();
  for (double s : spec.initial_socs) socs.push_back(RoundSignificant(units::FractionToPct(s)));
  Json j = {{"kind", "optimized"},
            {"from", start_source},
            {"algorithm", spec.algorithm},
            {"evaluations", r.evaluations},
            {"cycles", cycles},
            {"initial_soc_pct", socs},
            {"soc_corrected_fuel_g", RoundSignificant(r.best_evaluation.corrected_fuel_g)},
            {"start_soc_corrected_fuel_g", RoundSignificant(r.start_evaluation.corrected_fuel_g)},
            {"max_abs_soc_change_pct", RoundSignificant(units::FractionToPct(r.best_evaluation.max_abs_soc_change))},
            {"feasible", r.best_evaluation.feasible}};
  if (dp_corrected_fuel_g) {
    j["dp_soc_corrected_fuel_g"] = RoundSignificant(*dp_corrected_fuel_g);
    j["gap_to_dp_pct"] = RoundSignificant(GapToOptimumPct(r.best_evaluation.corrected_fuel_g, *dp_corrected_fuel_g));
    j["start_gap_to_dp_pct"] =
        RoundSignificant(GapToOptimumPct(r.start_evaluation.corrected_fuel_g, *dp_corrected_fuel_g));
  }
  return j;
}

Json OptimizeReportSchema() {
  const Json number{{"type", "number"}};
  const Json evaluation{{"type", "object"},
                        {"required", {"objective", "soc_corrected_fuel_g", "max_abs_soc_change_pct", "feasible"}},
                        {"properties",
                         {{"objective", number},
                          {"soc_corrected_fuel_g", number},
                          {"max_abs_soc_change_pct", number},
                          {"feasible", {{"type", "boolean"}}},
                          {"runs", {{"type", "array"}, {"items", {{"type", "object"}}}}}}}};
  return Json{{"type", "object"},
              {"required", {"kind", "algorithm", "evaluations", "parameters", "start", "best", "history"}},
              {"properties",
               {{"kind", {{"const", "optimize_report"}}},
                {"algorithm", {{"type", "string"}}},
                {"evaluations", {{"type", "integer"}}},
                {"elapsed_s", number},
                {"search_results", {{"type", "array"}}},
                {"max_abs_soc_change_pct", number},
                {"soc_dependent", {{"type", "boolean"}}},
                {"parameters", {{"type", "array"}, {"items", {{"type", "object"}}}}},
                {"k_exp", {{"type", "object"}}},
                {"start", evaluation},
                {"best", evaluation},
                {"improvement_pct", number},
                {"history", {{"type", "array"}, {"items", {{"type", "object"}}}}}}}};
}

}  // namespace hevcal::optimize
