// Calibration and torque-split JSON: round trips, defaults, a schedule accepted as a
// calibration, and pointer errors.
#include "server/codec/calibration_json.h"

#include <cmath>

#include <gtest/gtest.h>

#include "server/codec/run_json.h"
#include "server/codec/schedule_json.h"

namespace hevcal::codec {
namespace {

ShiftSchedule TwoGear() {
  ShiftSchedule s;
  s.gears = 2;
  s.app = {0, 1};
  s.speed_mps = {0, 10, 20};
  s.soc = {0.35};
  s.gear_map = {{{1, 1, 2}, {1, 1, 2}}};
  s.upshift_mps = {{{8, 12}}};
  s.downshift_mps = {{{6, 10}}};
  return s;
}

TEST(CalibrationJson, RoundTripsEveryParameter) {
  Calibration c;
  c.name = "mine";
  c.schedule = TwoGear();
  c.shift_logic.min_time_in_gear_s = 1.5;
  c.shift_logic.kickdown_horizon_s = 4;
  c.shift_logic.first_gear_at_standstill = true;
  c.shift_logic.upshift_torque_reserve = 0.35;
  c.torque_split.soc_target = 0.4;
  c.torque_split.motor_torque_candidates = 21;
  c.torque_split.motor_torque_refinements = 3;
  c.torque_split.min_engine_state_s = 5;
  CostFunctionParams cf;
  cf.w1_ev_loss = 0.7;
  cf.cs_k_exp = 5;
  cf.trns_k_sat_nm = 30;
  cf.engine_off_cost = -0.1;
  c.torque_split.strategy = cf;
  const Json j = CalibrationToJson(c, {{"vehicle", {{"name", "v"}, {"version", 3}}}});
  EXPECT_EQ(j["kind"], "calibration");
  EXPECT_EQ(j["torque_split"]["strategy"], "cost_function");
  EXPECT_DOUBLE_EQ(j["torque_split"]["soc_target_pct"].get<double>(), 40.0);
  auto back = CalibrationDocumentFromJson(Json::parse(j.dump()));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  const Calibration& b = back->calibration;
  EXPECT_EQ(b.name, "mine");
  EXPECT_DOUBLE_EQ(b.shift_logic.min_time_in_gear_s, 1.5);
  EXPECT_DOUBLE_EQ(b.shift_logic.kickdown_horizon_s, 4.0);
  EXPECT_TRUE(b.shift_logic.first_gear_at_standstill);
  EXPECT_DOUBLE_EQ(b.shift_logic.upshift_torque_reserve, 0.35);
  EXPECT_DOUBLE_EQ(b.torque_split.soc_target, 0.4);
  EXPECT_EQ(b.torque_split.motor_torque_candidates, 21);
  EXPECT_EQ(b.torque_split.motor_torque_refinements, 3);
  const auto& bcf = std::get<CostFunctionParams>(b.torque_split.strategy);
  EXPECT_DOUBLE_EQ(bcf.w1_ev_loss, 0.7);
  EXPECT_EQ(bcf.cs_k_exp, 5);
  EXPECT_DOUBLE_EQ(bcf.engine_off_cost, -0.1);
  EXPECT_EQ(back->source["vehicle"]["version"], 3);
  EXPECT_EQ(b.schedule.gear_map, c.schedule.gear_map);

  c.torque_split.strategy = EcmsParams{2.9, 0.3, 0.45, 5};
  auto ecms = CalibrationDocumentFromJson(CalibrationToJson(c));
  ASSERT_TRUE(ecms.ok());
  const auto& e = std::get<EcmsParams>(ecms->calibration.torque_split.strategy);
  EXPECT_DOUBLE_EQ(e.equivalence_factor, 2.9);
  EXPECT_DOUBLE_EQ(e.soc_max, 0.45);
  EXPECT_EQ(e.penalty_exponent, 5);
}

TEST(CalibrationJson, RoundTripsTheAdaptiveEcms) {
  Calibration c;
  c.name = "aecms";
  c.schedule = TwoGear();
  AdaptiveEcmsParams a;
  a.equivalence_factor = 2.8;
  a.kp_per_pct = 0.7;
  a.kp_outside_band_per_pct = 3.5;
  a.feedback_band_pct = 0.4;
  a.k3_per_pct3 = 0.02;
  a.ki_per_pct_s = 0.0003;
  a.s_min = 0.5;
  a.s_max = 9;
  a.start_threshold_gps = 0.12;
  a.stop_threshold_gps = 0.03;
  a.min_engine_on_s = 6;
  a.min_engine_off_s = 1.5;
  a.kinetic_energy_share = 0.4;
  a.integral_band_pct = 2.5;
  c.torque_split.strategy = a;
  const Json j = CalibrationToJson(c);
  EXPECT_EQ(j["torque_split"]["strategy"], "adaptive_ecms");
  EXPECT_EQ(j["torque_split"]["adaptive_ecms"].size(), 14u);
  auto back = CalibrationDocumentFromJson(Json::parse(j.dump()));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  const auto& b = std::get<AdaptiveEcmsParams>(back->calibration.torque_split.strategy);
  EXPECT_DOUBLE_EQ(b.equivalence_factor, 2.8);
  EXPECT_DOUBLE_EQ(b.kp_per_pct, 0.7);
  EXPECT_DOUBLE_EQ(b.kp_outside_band_per_pct, 3.5);
  EXPECT_DOUBLE_EQ(b.feedback_band_pct, 0.4);
  EXPECT_DOUBLE_EQ(b.k3_per_pct3, 0.02);
  EXPECT_DOUBLE_EQ(b.ki_per_pct_s, 0.0003);
  EXPECT_DOUBLE_EQ(b.s_min, 0.5);
  EXPECT_DOUBLE_EQ(b.s_max, 9);
  EXPECT_DOUBLE_EQ(b.start_threshold_gps, 0.12);
  EXPECT_DOUBLE_EQ(b.stop_threshold_gps, 0.03);
  EXPECT_DOUBLE_EQ(b.min_engine_on_s, 6);
  EXPECT_DOUBLE_EQ(b.min_engine_off_s, 1.5);
  EXPECT_DOUBLE_EQ(b.kinetic_energy_share, 0.4);
  EXPECT_DOUBLE_EQ(b.integral_band_pct, 2.5);
  EXPECT_FALSE(b.shift_gate_margin_gps.has_value());  // no gate: not written, not read
  // The shift gate's margin is written only when there is a gate, and read back.
  a.shift_gate_margin_gps = 0.03;
  c.torque_split.strategy = a;
  const Json gated = CalibrationToJson(c);
  EXPECT_EQ(gated["torque_split"]["adaptive_ecms"].size(), 15u);
  auto gated_back = CalibrationDocumentFromJson(Json::parse(gated.dump()));
  ASSERT_TRUE(gated_back.ok()) << gated_back.status().ToString();
  const auto& g = std::get<AdaptiveEcmsParams>(gated_back->calibration.torque_split.strategy);
  ASSERT_TRUE(g.shift_gate_margin_gps.has_value());
  EXPECT_DOUBLE_EQ(*g.shift_gate_margin_gps, 0.03);
  EXPECT_EQ(TorqueSplitParamsFromJson(
                Json::parse(R"({"strategy": "adaptive_ecms", "adaptive_ecms": {"shift_gate_margin_gps": -1}})"))
                .status()
                .Pointer(),
            "/adaptive_ecms/shift_gate_margin_gps");
  // Omitted fields take the defaults; another strategy's object is refused; bad values
  // point into the object.
  auto defaults = TorqueSplitParamsFromJson(Json::parse(R"({"strategy": "adaptive_ecms"})"));
  ASSERT_TRUE(defaults.ok());
  EXPECT_DOUBLE_EQ(std::get<AdaptiveEcmsParams>(defaults->strategy).kp_per_pct, AdaptiveEcmsParams{}.kp_per_pct);
  EXPECT_EQ(TorqueSplitParamsFromJson(Json::parse(R"({"strategy": "adaptive_ecms", "ecms": {}})")).status().Pointer(),
            "/ecms");
  EXPECT_EQ(TorqueSplitParamsFromJson(Json::parse(R"({"strategy": "ecms", "adaptive_ecms": {}})")).status().Pointer(),
            "/adaptive_ecms");
  EXPECT_EQ(TorqueSplitParamsFromJson(
                Json::parse(R"({"strategy": "adaptive_ecms", "adaptive_ecms": {"s_min": 4, "s_max": 3}})"),
                "/torque_split")
                .status()
                .Pointer(),
            "/torque_split/adaptive_ecms/s_max");
}

// A document written before the adaptive ECMS existed (no strategy object at all, or the
// cost function's without engine_off_cost) reads as it did.
TEST(CalibrationJson, OlderDocumentsStayReadable) {
  const Json old = Json::parse(R"({"strategy": "cost_function", "soc_target_pct": 35,
      "motor_torque_candidates": 41, "min_engine_state_s": 3,
      "cost_function": {"w1_ev_loss": 1, "w2_ic_loss": 1, "w3_charge_sustaining": 2, "w4_transient": 0.05,
                        "cs_k_norm": 20, "cs_k_exp": 3, "trns_k_sat_nm": 50, "trns_k_norm_per_nm": 0.02}})");
  auto p = TorqueSplitParamsFromJson(old);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_DOUBLE_EQ(std::get<CostFunctionParams>(p->strategy).engine_off_cost, 0.0);
  auto e = TorqueSplitParamsFromJson(Json::parse(R"({"strategy": "ecms", "ecms": {"equivalence_factor": 3.75}})"));
  ASSERT_TRUE(e.ok());
  EXPECT_DOUBLE_EQ(std::get<EcmsParams>(e->strategy).equivalence_factor, 3.75);
  // An adaptive ECMS written before min_engine_off_s existed was held off for the torque
  // split's min_engine_state_s: it still is.
  auto a = TorqueSplitParamsFromJson(Json::parse(
      R"({"strategy": "adaptive_ecms", "min_engine_state_s": 4.5, "adaptive_ecms": {"min_engine_on_s": 5}})"));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_DOUBLE_EQ(std::get<AdaptiveEcmsParams>(a->strategy).min_engine_off_s, 4.5);
}

TEST(CalibrationJson, AScheduleIsACalibrationWithDefaults) {
  auto d = CalibrationDocumentFromJson(ScheduleToJson(TwoGear(), {{"weight_efficiency", 0.5}}, {{"generator", "x"}}));
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d->calibration.torque_split.motor_torque_candidates, 41);
  EXPECT_EQ(d->calibration.torque_split.motor_torque_refinements, 0);  // MODEL.md's evenly spaced set
  EXPECT_TRUE(std::holds_alternative<CostFunctionParams>(d->calibration.torque_split.strategy));
  EXPECT_EQ(d->source["generator"], "x");
  EXPECT_DOUBLE_EQ(d->schedule_params["weight_efficiency"].get<double>(), 0.5);
}

TEST(CalibrationJson, ErrorsCarryAbsolutePointers) {
  Json j = CalibrationToJson(Calibration{"c", TwoGear(), {}, {}});
  j["torque_split"]["cost_function"]["w9"] = 1;
  EXPECT_EQ(CalibrationDocumentFromJson(j).status().message(), "/torque_split/cost_function/w9: unknown field");
  j = CalibrationToJson(Calibration{"c", TwoGear(), {}, {}});
  j["torque_split"]["strategy"] = "greedy";
  EXPECT_EQ(CalibrationDocumentFromJson(j).status().Pointer(), "/torque_split/strategy");
  j["torque_split"]["strategy"] = "ecms";
  EXPECT_EQ(CalibrationDocumentFromJson(j).status().Pointer(), "/torque_split/cost_function");
  j = CalibrationToJson(Calibration{"c", TwoGear(), {}, {}});
  j["schedule"]["gears"] = 0;
  EXPECT_EQ(CalibrationDocumentFromJson(j).status().Pointer(), "/schedule/gears");
  j = CalibrationToJson(Calibration{"c", TwoGear(), {}, {}});
  j.erase("schedule");
  EXPECT_EQ(CalibrationDocumentFromJson(j).status().Pointer(), "/schedule");
  j = CalibrationToJson(Calibration{"c", TwoGear(), {}, {}});
  j["kind"] = "map";
  EXPECT_EQ(CalibrationDocumentFromJson(j).status().Pointer(), "/kind");
  j = CalibrationToJson(Calibration{"c", TwoGear(), {}, {}});
  j["shift_logic"]["upshift_torque_reserve"] = -1;
  EXPECT_EQ(CalibrationDocumentFromJson(j).status().Pointer(), "/shift_logic/upshift_torque_reserve");
  j["shift_logic"].erase("upshift_torque_reserve");
  j["shift_logic"]["kickdown"] = 1;
  EXPECT_EQ(CalibrationDocumentFromJson(j).status().message(), "/shift_logic/kickdown: unknown field");
  EXPECT_EQ(TorqueSplitParamsFromJson(Json::parse(R"({"soc_target_pct": 120})")).status().Pointer(), "/soc_target_pct");
}

TEST(RunJson, SweepCsvAndTimeSeriesJsonCarryUnits) {
  SweepTable t;
  t.columns.resize(2);
  t.columns[0].calibration = "a";
  t.columns[0].cycle = "udds";
  t.columns[0].initial_soc = 0.35;
  t.columns[0].summary.fuel_g = 100;
  t.columns[1].calibration = "b";
  t.columns[1].cycle = "udds";
  t.columns[1].initial_soc = 0.35;
  t.columns[1].summary.fuel_g = 110;
  BuildSweepRows(&t);
  const std::string csv = SweepTableToCsv(t);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "metric,label,unit,a / udds / 35 %,b / udds / 35 %,a / udds / 35 % diff_pct,"
                                           "b / udds / 35 % diff_pct");
  EXPECT_NE(csv.find("\nfuel_g,Fuel,g,100,110,0,10\n"), std::string::npos);
  const Json j = SweepTableToJson(t);
  bool saw_null = false;
  for (const Json& row : j["rows"]) {
    if (row["name"] == "fuel_g") {
      EXPECT_DOUBLE_EQ(row["diff_pct"][1].get<double>(), 10.0);
    }
    saw_null |= row["diff_pct"][1].is_null();
  }
  EXPECT_FALSE(saw_null);  // 0 vs 0 is 0, not null
  // An invalid column: no differences, its reason in the JSON and the CSV.
  t.columns[1].summary.valid = false;
  t.columns[1].summary.invalid_reason = "left the trace, badly";
  BuildSweepRows(&t);
  const Json invalid = SweepTableToJson(t);
  EXPECT_FALSE(invalid["columns"][1]["valid"].get<bool>());
  EXPECT_EQ(invalid["columns"][1]["invalid_reason"], "left the trace, badly");
  EXPECT_TRUE(invalid["columns"][0]["valid"].get<bool>());
  EXPECT_FALSE(invalid["columns"][0].contains("invalid_reason"));
  for (const Json& row : invalid["rows"]) {
    EXPECT_TRUE(row["diff_pct"][1].is_null()) << row["name"];
    EXPECT_FALSE(row["diff_pct"][0].is_null()) << row["name"];
  }
  const std::string invalid_csv = SweepTableToCsv(t);
  EXPECT_NE(invalid_csv.find("\nfuel_g,Fuel,g,100,110,0,invalid\n"), std::string::npos) << invalid_csv;
  EXPECT_NE(invalid_csv.find("\ninvalid_reason,Why a run is invalid,,,\"left the trace, badly\",,\n"),
            std::string::npos)
      << invalid_csv;
  t.reference_column = 1;
  BuildSweepRows(&t);
  EXPECT_NE(SweepTableToCsv(t).find("\nfuel_g,Fuel,g,100,110,invalid reference,invalid\n"), std::string::npos);
  // The summary JSON says whether the run is valid and why not; time in gear without two
  // shifts is null.
  RunSummary sum;
  sum.shortest_time_in_gear_s = std::nan("");
  Json sj = SummaryToJson(sum);
  EXPECT_TRUE(sj["valid"].get<bool>());
  EXPECT_FALSE(sj.contains("invalid_reason"));
  EXPECT_TRUE(sj["shortest_time_in_gear_s"].is_null());
  EXPECT_TRUE(sj["hunting_events"].is_number_integer());
  sum.valid = false;
  sum.invalid_reason = "why";
  sj = SummaryToJson(sum);
  EXPECT_FALSE(sj["valid"].get<bool>());
  EXPECT_EQ(sj["invalid_reason"], "why");

  TimeSeriesRow r;
  r.speed_mps = 10;
  r.soc = 0.35;
  r.mode = StepMode::kRegen;
  const TimeSeriesRow rows[] = {r};
  const Json ts = TimeSeriesToJson(rows);
  EXPECT_DOUBLE_EQ(ts["speed_kph"][0].get<double>(), 36.0);
  EXPECT_DOUBLE_EQ(ts["soc_pct"][0].get<double>(), 35.0);
  EXPECT_EQ(ts["mode"][0], "regen");
}

}  // namespace
}  // namespace hevcal::codec
