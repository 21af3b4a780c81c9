// Round trip (issue 14): a simulated run exported as CSV and as MDF4, read back as a
// measured run, gives the simulation's own metrics within 0.1 % and a simulation-vs-
// measurement difference of about zero; and the measured-run file errors name the channel
// and the line or block.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/run_comparison.h"
#include "core/units.h"
#include "server/codec/run_json.h"
#include "server/codec/timeseries_mdf4.h"
#include "server/mdf4/mdf4_writer.h"
#include "server/testcell/testrun.h"
#include "tests/sim/sim_fixture.h"

namespace hevcal::testcell {
namespace {

using ::testing::HasSubstr;

struct Fixture {
  Calibration calibration;
  TestRunCycle cycle;
  SimulationResult sim;
};

const Fixture& Eec() {
  static const Fixture kFixture = [] {
    Fixture f;
    f.calibration = hevcal::testing::GeneratedCalibration(false);
    const ResolvedComposite eec = hevcal::testing::SharedComposite("eec");
    f.cycle = {"eec", eec.cycle, eec.spans, eec.segment_names, eec.weights};
    SimulationOptions o;
    o.initial_soc = 0.35;
    o.segments = eec.spans;
    o.record_timeseries = true;
    auto r = hevcal::testing::MakeSimulator(f.calibration).Run(eec.cycle, o);
    if (!r.ok()) throw std::runtime_error(r.status().ToString());
    f.sim = std::move(r).value();
    return f;
  }();
  return kFixture;
}

TestRunInputs Inputs() {
  TestRunInputs in;
  in.vehicle = hevcal::testing::DemoVehicle();
  in.calibration = Eec().calibration;
  in.cycle = Eec().cycle;
  return in;
}

void ExpectWithin(double measured, double simulated, double rel, const std::string& what) {
  if (std::abs(simulated) < 1e-9) {
    EXPECT_NEAR(measured, simulated, 1e-9) << what;
  } else {
    EXPECT_NEAR(measured, simulated, rel * std::abs(simulated)) << what;
  }
}

void ExpectSimulationsOwnMetrics(const TestRunReport& r) {
  const RunSummary& s = Eec().sim.summary;
  const RunSummary& m = r.measured.summary;
  EXPECT_TRUE(r.measured.soc_logged);
  for (const char* name :
       {"initial_soc_pct", "final_soc_pct", "fuel_g", "fuel_l", "distance_km", "target_distance_km",
        "engine_on_distance_km", "duration_s", "engine_on_time_s", "engine_fuel_economy_mpg", "engine_efficiency_pct",
        "motor_discharge_efficiency_pct", "motor_charge_efficiency_pct", "ec_ess_wh_per_km", "ec_fuel_wh_per_km",
        "ec_fuel_corrected_wh_per_km", "vehicle_fuel_economy_mpgge", "vehicle_efficiency_pct", "shifts",
        "shifts_per_km", "engine_starts", "fuel_energy_kwh", "engine_work_kwh", "battery_net_energy_kwh",
        "positive_wheel_work_kwh"}) {
    const MetricField* f = FindMetricField(name);
    ASSERT_NE(f, nullptr) << name;
    ExpectWithin(f->value(m), f->value(s), 1e-3, name);
  }
  ASSERT_EQ(r.measured.segment_summaries.size(), Eec().sim.segment_summaries.size());
  for (size_t k = 0; k < r.measured.segment_summaries.size(); ++k) {
    ExpectWithin(r.measured.segment_summaries[k].fuel_g, Eec().sim.segment_summaries[k].fuel_g, 1e-3, "segment fuel");
    ExpectWithin(r.measured.segment_summaries[k].distance_m, Eec().sim.segment_summaries[k].distance_m, 1e-3,
                 "segment distance");
  }
  // The driven speed is the cycle's: J2951 at zero and no trace misses.
  EXPECT_EQ(m.trace_miss_steps, 0);
  EXPECT_NEAR(m.j2951_rmsse_mps, 0.0, 1e-3);
  EXPECT_NEAR(m.j2951_er_pct, 0.0, 0.05);
  // Simulation against this "measurement": about zero everywhere.
  ASSERT_TRUE(r.comparison.has_value());
  const RunDifference& d = r.comparison->whole;
  EXPECT_NEAR(d.fuel_diff_pct, 0.0, 0.1);
  EXPECT_NEAR(d.soc_rmse, 0.0, 1e-4);
  EXPECT_NEAR(d.speed_rmse_mps, 0.0, 1e-3);
  EXPECT_NEAR(d.gear_agreement, 1.0, 1e-9);
  EXPECT_EQ(d.shift_count_diff, 0.0);
  EXPECT_NEAR(d.engine_on_time_diff_s, 0.0, 1e-6);
  ASSERT_EQ(r.comparison->segments.size(), 4u);
  for (const RunDifference& seg : r.comparison->segments) {
    EXPECT_NEAR(seg.fuel_diff_pct, 0.0, 0.1);
    EXPECT_NEAR(seg.gear_agreement, 1.0, 1e-9);
  }
}

TEST(TestRunRoundTrip, CsvExportReadBackGivesTheSimulationsMetrics) {
  const std::string csv = codec::TimeSeriesToCsv(Eec().sim.timeseries);
  auto r = EvaluateTestRun(csv, Inputs());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->decoded.format, "csv");
  ExpectSimulationsOwnMetrics(*r);
  // Every signal came from the guessed hevcal column names.
  EXPECT_EQ(r->decoded.used.size(), 12u);  // time + 11 signals (no modal emissions)
}

TEST(TestRunRoundTrip, Mdf4ExportReadBackGivesTheSimulationsMetrics) {
  auto mf4 = codec::TimeSeriesToMdf4(Eec().sim.timeseries);
  ASSERT_TRUE(mf4.ok()) << mf4.status().ToString();
  auto r = EvaluateTestRun(*mf4, Inputs());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->decoded.format, "mf4");
  ExpectSimulationsOwnMetrics(*r);
}

TEST(TestRunRoundTrip, ReportJsonHasTheSummaryKeysAndTheTable) {
  auto r = EvaluateTestRun(codec::TimeSeriesToCsv(Eec().sim.timeseries), Inputs());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const Json j = TestRunReportToJson(*r, Inputs());
  const Json sim = codec::SummaryToJson(Eec().sim.summary);
  for (auto it = sim.begin(); it != sim.end(); ++it) EXPECT_TRUE(j["measured"].contains(it.key())) << it.key();
  EXPECT_TRUE(j["measured"]["energy_balance_error_pct"].is_null());
  EXPECT_EQ(j["measured"]["soc_source"], "logged");
  EXPECT_EQ(j["measured"]["segments"].size(), 4u);
  EXPECT_TRUE(j["measured"].contains("weighted"));
  EXPECT_EQ(j["comparison"]["segments"][0]["name"], Eec().cycle.segment_names[0]);
  EXPECT_EQ(j["table"]["columns"].size(), 2u);
  bool found = false;
  for (const Json& row : j["table"]["rows"]) {
    if (row["name"] == "fuel_g") {
      found = true;
      EXPECT_NEAR(row["diff_pct"][1].get<double>(), 0.0, 0.1);
    }
  }
  EXPECT_TRUE(found);
}

TEST(TestRunRoundTrip, ChannelsAtAnotherRateAndInOtherUnitsAreResampled) {
  // 10 Hz CSV in mph, kg/h and rad/s, logged from t = 5 s: the metrics stay within 0.5 %.
  const auto& rows = Eec().sim.timeseries;
  std::string csv = "Time [s];Speed [mph];Fuel [kg/h];EngSpd [rad/s];EngTrq [Nm];SOC [%];Gear\n";
  for (size_t i = 0; i + 1 < rows.size(); ++i) {
    for (int k = 0; k < 10; ++k) {
      const double f = k / 10.0;
      const TimeSeriesRow& a = rows[i];
      const TimeSeriesRow& b = rows[i + 1];
      const double t = a.time_s + f * (b.time_s - a.time_s);
      // Step quantities hold over the step ending at b; states are values at the sample.
      const TimeSeriesRow& step = k == 0 ? a : b;
      char line[256];
      std::snprintf(line, sizeof line, "%.3f;%.6f;%.6f;%.6f;%.6f;%.6f;%d\n", 5.0 + t,
                    units::MpsToMph(a.speed_mps + f * (b.speed_mps - a.speed_mps)), step.fuel_gps * 3.6,
                    step.engine_speed_radps, step.engine_torque_nm, 100.0 * (a.soc + f * (b.soc - a.soc)), step.gear);
      std::string l(line);
      for (char& c : l) {
        if (c == '.') c = ',';
      }
      csv += l;
    }
  }
  {
    const TimeSeriesRow& last = rows.back();
    char line[256];
    std::snprintf(line, sizeof line, "%.3f;%.6f;%.6f;%.6f;%.6f;%.6f;%d\n", 5.0 + last.time_s,
                  units::MpsToMph(last.speed_mps), last.fuel_gps * 3.6, last.engine_speed_radps, last.engine_torque_nm,
                  100.0 * last.soc, last.gear);
    std::string l(line);
    for (char& c : l) {
      if (c == '.') c = ',';
    }
    csv += l;
  }
  TestRunInputs in = Inputs();
  auto meta = TestRunMetaFromJson(Json::parse(R"({"channels":{"engine_speed":"EngSpd","engine_torque":"EngTrq"}})"));
  ASSERT_TRUE(meta.ok()) << meta.status().ToString();
  in.meta = *meta;
  auto r = EvaluateTestRun(csv, in);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->measured.time_offset_s, 5.0);
  const RunSummary& s = Eec().sim.summary;
  const RunSummary& m = r->measured.summary;
  ExpectWithin(m.fuel_g, s.fuel_g, 5e-3, "fuel");
  ExpectWithin(m.distance_m, s.distance_m, 5e-3, "distance");
  ExpectWithin(m.engine_efficiency, s.engine_efficiency, 5e-3, "engine efficiency");
  ExpectWithin(m.final_soc, s.final_soc, 1e-3, "final SOC");
  EXPECT_EQ(m.shifts, s.shifts);
  EXPECT_NEAR(r->comparison->whole.gear_agreement, 1.0, 1e-3);
}

TEST(TestRunRoundTrip, BadFilesNameTheChannelAndTheLineOrBlock) {
  TestRunInputs in = Inputs();
  auto message = [&](const std::string& bytes, const std::string& meta_json = "{}") {
    auto meta = TestRunMetaFromJson(Json::parse(meta_json));
    if (!meta.ok()) return meta.status().message();
    in.meta = *meta;
    auto r = EvaluateTestRun(bytes, in);
    return r.ok() ? std::string("ok") : r.status().message();
  };
  const std::string header = "time_s,speed_kph,fuel_gps,soc_pct\n";
  std::string good = header;
  for (int t = 0; t <= 1870; ++t) good += std::to_string(t) + ",10,0.5,35\n";
  EXPECT_EQ(message(header + "0,10,0.5,35\n1,10,0.5,35\n1,10,0.5,35\n"),
            "line 4, channel 'time_s' (time): 1 does not increase (the line before has 1)");
  std::string bad_soc = good;
  bad_soc.replace(bad_soc.find("\n3,10,0.5,35\n"), 13, "\n3,10,0.5,350\n");
  EXPECT_EQ(message(bad_soc), "line 5, channel 'soc_pct' (soc): 350 % is outside -5 to 105 % (check the unit)");
  std::string text_cell = good;
  text_cell.replace(text_cell.find("\n7,10,0.5,35\n"), 13, "\n7,ten,0.5,35\n");
  EXPECT_EQ(message(text_cell), "line 9, speed_kph: not a number ('ten')");
  EXPECT_EQ(message(good, R"({"channels":{"speed":"VehSpd"}})"),
            "/channels/speed: no column named 'VehSpd' (columns: time_s, speed_kph, fuel_gps, soc_pct)");
  EXPECT_EQ(message(good, R"({"units":{"fuel_rate":"rpm"}})"),
            "/units/fuel_rate: unit 'rpm' measures angular speed, not mass flow or volume flow");
  EXPECT_EQ(message(good, R"({"channels":{"sped":"x"}})"),
            "/channels/sped: unknown signal (known: time, speed, app, gear, engine_speed, engine_torque, fuel_rate, "
            "motor_speed, motor_torque, battery_current, battery_voltage, soc, hc, co, co2)");
  std::string kmh_as_fuel = "time_s,speed_kph,fuel [km/h],soc_pct\n";
  for (int t = 0; t <= 1870; ++t) kmh_as_fuel += std::to_string(t) + ",10,0.5,35\n";
  EXPECT_EQ(message(kmh_as_fuel),
            "channel 'fuel' (fuel_rate): unit 'km/h' measures speed, not mass flow or volume flow");
  std::string unitless = "time,vspd,fuel_gps\n";
  for (int t = 0; t <= 1870; ++t) unitless += std::to_string(t) + ",10,0.5\n";
  EXPECT_EQ(message(unitless), "channel 'vspd' (speed): no unit in the file or the name; give units.speed (e.g. \"m/s\")");
  // The measurement ends long before the cycle.
  std::string shortrun = header;
  for (int t = 0; t <= 100; ++t) shortrun += std::to_string(t) + ",10,0.5,35\n";
  EXPECT_THAT(message(shortrun), HasSubstr("/channels/speed: channel 'speed_kph' covers 100 s of the cycle's 1870 s"));

  // MDF4: a time master that runs backwards names its record and data group.
  std::vector<double> t(1871);
  for (size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i);
  t[500] = 498.5;
  const std::vector<mdf4::WriteChannel> channels{{"VehSpd", "km/h", "", std::vector<double>(t.size(), 10.0)}};
  auto mf4 = mdf4::WriteMdf4(t, channels);
  ASSERT_TRUE(mf4.ok());
  EXPECT_THAT(message(*mf4, R"({"channels":{"speed":"VehSpd"}})"),
              HasSubstr("record 500 of DGBLOCK at 0x"));
  EXPECT_THAT(message(*mf4, R"({"channels":{"speed":"VehSpd"}})"), HasSubstr("time master 'time' does not increase"));
  // SOC neither logged nor given: the simulation needs an initial SOC.
  std::string no_soc = "time_s,speed_kph,fuel_gps\n";
  for (int s = 0; s <= 1870; ++s) no_soc += std::to_string(s) + ",10,0.5\n";
  EXPECT_EQ(message(no_soc),
            "/initial_soc_pct: needed for the simulation: the file logs no SOC (map channels.soc or give "
            "initial_soc_pct)");
}

}  // namespace
}  // namespace hevcal::testcell
