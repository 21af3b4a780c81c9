#include "server/codec/schedule_json.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/schedule_generator.h"
#include "core/units.h"
#include "server/codec/dp_json.h"
#include "server/codec/json_parse.h"
#include "server/codec/model_json.h"
#include "tests/testing/toy_vehicle.h"

namespace hevcal::codec {
namespace {

ShiftSchedule ToySchedule(bool soc_dependent) {
  auto v = Vehicle::Create(testing::ToyVehicleSpec({4.0, 2.8, 2.0, 1.4}));
  EXPECT_TRUE(v.ok());
  auto s = GenerateSchedule(*v, GenerationParams{}, soc_dependent);
  EXPECT_TRUE(s.ok());
  return std::move(s).value();
}

bool SameLines(const std::vector<std::vector<std::vector<double>>>& a,
               const std::vector<std::vector<std::vector<double>>>& b) {
  if (a.size() != b.size()) return false;
  for (size_t l = 0; l < a.size(); ++l) {
    if (a[l].size() != b[l].size()) return false;
    for (size_t k = 0; k < a[l].size(); ++k) {
      if (a[l][k].size() != b[l][k].size()) return false;
      for (size_t j = 0; j < a[l][k].size(); ++j) {
        const double x = a[l][k][j];
        const double y = b[l][k][j];
        if (std::isnan(x) != std::isnan(y)) return false;
        if (!std::isnan(x) && std::abs(x - y) > 1e-9) return false;
      }
    }
  }
  return true;
}

TEST(ScheduleJson, WritesTheContractFieldsAndReadsThemBack) {
  for (bool soc_dependent : {false, true}) {
    const ShiftSchedule s = ToySchedule(soc_dependent);
    const Json j = ScheduleToJson(s, GenerationParamsToJson(GenerationParams{}), Json{{"vehicle", "toy"}});
    EXPECT_EQ(j["kind"], "shift_schedule");
    EXPECT_EQ(j["soc_dependent"], soc_dependent);
    EXPECT_EQ(j["gears"], 4);
    EXPECT_EQ(j["app_pct"][3], 6);
    EXPECT_EQ(j["speed_kph"][1], 3.125);
    EXPECT_EQ(j["soc_pct"].size(), soc_dependent ? 7u : 1u);
    EXPECT_EQ(j["gear_map"][0].size(), 51u);
    EXPECT_EQ(j["upshift_kph"][0].size(), 3u);
    // A text round trip.
    auto doc = ScheduleDocumentFromJson(Json::parse(j.dump()));
    ASSERT_TRUE(doc.ok()) << doc.status().ToString();
    EXPECT_EQ(doc->schedule.gear_map, s.gear_map);
    EXPECT_EQ(doc->schedule.app, s.app);
    EXPECT_TRUE(SameLines(doc->schedule.upshift_mps, s.upshift_mps));
    EXPECT_TRUE(SameLines(doc->schedule.downshift_mps, s.downshift_mps));
    EXPECT_EQ(doc->source["vehicle"], "toy");
    EXPECT_EQ(doc->schedule.soc_dependent, soc_dependent);
  }
}

TEST(ScheduleJson, NeverShiftingIsNull) {
  ShiftSchedule s = ToySchedule(false);
  s.upshift_mps[0][2][50] = std::nan("");
  s.downshift_mps[0][2][50] = std::nan("");
  const Json j = ScheduleToJson(s);
  EXPECT_TRUE(j["upshift_kph"][0][2][50].is_null());
  auto back = ScheduleFromJson(j);
  ASSERT_TRUE(back.ok());
  EXPECT_TRUE(std::isnan(back->upshift_mps[0][2][50]));
}

TEST(ScheduleJson, RejectsBadSchedulesWithPointers) {
  const Json good = ScheduleToJson(ToySchedule(false));
  Json j = good;
  j.erase("gear_map");
  EXPECT_EQ(ScheduleFromJson(j).status().message(), "/gear_map: missing");
  j = good;
  j["gear_map"][0][4][7] = 9;
  EXPECT_EQ(ScheduleFromJson(j).status().message(), "/gear_map/0/4/7: gear 9 is outside 1..4");
  j = good;
  j["upshift_kph"][0][1][3] = "fast";
  EXPECT_EQ(ScheduleFromJson(j).status().Pointer(), "/upshift_kph/0/1/3");
  j = good;
  j["speed_kph"][5] = 1.0;
  EXPECT_EQ(ScheduleFromJson(j).status().message(), "/speed_kph: breakpoints must strictly increase at index 5");
  j = good;
  j["kind"] = "engine";
  EXPECT_EQ(ScheduleFromJson(j).status().Pointer(), "/kind");
  j = good;
  j["colour"] = "red";
  EXPECT_EQ(ScheduleFromJson(j).status().message(), "/colour: unknown field");
}

// A params key becomes part of an export label (gen_<path>): one that cannot be, or two
// paths that make the same label, would store a schedule no export writes. Every failing
// key is named at once; the generator's own params pass.
TEST(ScheduleJson, ParamsKeysMustBeExportLabelParts) {
  const Json generated = ScheduleToJson(ToySchedule(false), GenerationParamsToJson(GenerationParams{}));
  ASSERT_TRUE(ScheduleDocumentFromJson(generated).ok());
  Json j = generated;
  j["params"] = Json::parse(R"({"sp_pctso#_target_pct": 35, "a__b": 1, "shaping": {"gap_": true}, "x_y": 1,
                                "x": {"y": 2}, "note": "free text is not exported", "ok_1": 2})");
  const Status st = ScheduleDocumentFromJson(j).status();
  ASSERT_FALSE(st.ok());
  std::vector<std::string> pointers;
  for (const FieldIssue& issue : st.issues()) pointers.push_back(issue.pointer);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/params/a__b", "/params/shaping/gap_", "/params/sp_pctso#_target_pct",
                                                 "/params/x_y"}))
      << st.message();
  ASSERT_EQ(st.issues().size(), 4u);
  EXPECT_NE(st.issues()[2].reason.find("only letters, digits and '_'"), std::string::npos) << st.issues()[2].reason;
  EXPECT_NE(st.issues()[3].reason.find("x_y is another parameter's too"), std::string::npos) << st.issues()[3].reason;
  j["params"] = Json{{"k" + std::string(70, 'x'), 1}};
  EXPECT_EQ(ScheduleDocumentFromJson(j).status().Pointer(), "/params/k" + std::string(70, 'x'));
}

TEST(ScheduleJson, KeepsTheRawScheduleBesideTheShapedOneAndReadsOldDocuments) {
  const ShiftSchedule s = ToySchedule(true);
  ASSERT_TRUE(s.raw.has_value());
  const Json j = ScheduleToJson(s);
  ASSERT_TRUE(j.contains("raw"));
  EXPECT_EQ(j["raw"].size(), 3u);
  EXPECT_EQ(j["raw"]["gear_map"].size(), 7u);
  auto back = ScheduleFromJson(Json::parse(j.dump()));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_TRUE(back->raw.has_value());
  EXPECT_EQ(back->raw->gear_map, s.raw->gear_map);
  EXPECT_TRUE(SameLines(back->raw->upshift_mps, s.raw->upshift_mps));
  EXPECT_TRUE(SameLines(back->raw->downshift_mps, s.raw->downshift_mps));
  // A document written before "raw" existed reads as it did.
  Json old = j;
  old.erase("raw");
  auto plain = ScheduleFromJson(old);
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(plain->raw.has_value());
  EXPECT_FALSE(ScheduleToJson(*plain).contains("raw"));
  // A raw schedule is checked like the schedule, under /raw.
  Json bad = j;
  bad["raw"].erase("downshift_kph");
  EXPECT_EQ(ScheduleFromJson(bad).status().message(), "/raw/downshift_kph: missing");
  bad = j;
  bad["raw"]["gear_map"][2][4][7] = 9;
  EXPECT_EQ(ScheduleFromJson(bad).status().message(), "/raw/gear_map/2/4/7: gear 9 is outside 1..4");
  bad = j;
  bad["raw"]["upshift_kph"].erase(1);
  EXPECT_EQ(ScheduleFromJson(bad).status().Pointer(), "/raw/upshift_kph");
  bad = j;
  bad["raw"]["notes"] = "x";
  EXPECT_EQ(ScheduleFromJson(bad).status().message(), "/raw/notes: unknown field");
}

TEST(GenerationParamsJson, ShapingParamsRoundTripAndDefaultToOn) {
  GenerationParams p;
  p.shaping.enabled = false;
  p.shaping.monotone_in_app = false;
  p.shaping.ordered_pairs = false;
  p.shaping.min_gap_mps = units::KphToMps(8);
  p.shaping.max_island_cells = 0;
  const Json j = GenerationParamsToJson(p);
  EXPECT_EQ(j["shaping"], (Json{{"enabled", false}, {"monotone_in_app", false}, {"ordered_pairs", false},
                                {"min_gap_kph", 8}, {"max_island_cells", 0}}));
  auto back = GenerationParamsFromJson(Json::parse(j.dump()));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_FALSE(back->shaping.enabled);
  EXPECT_FALSE(back->shaping.monotone_in_app);
  EXPECT_FALSE(back->shaping.ordered_pairs);
  EXPECT_EQ(back->shaping.min_gap_mps, p.shaping.min_gap_mps);
  EXPECT_EQ(back->shaping.max_island_cells, 0);
  // Params written before shaping existed (no "shaping") read with shaping on.
  Json old = j;
  old.erase("shaping");
  auto on = GenerationParamsFromJson(old);
  ASSERT_TRUE(on.ok());
  EXPECT_TRUE(on->shaping.enabled);
  EXPECT_EQ(on->shaping.min_gap_mps, GenerationParams{}.hysteresis_mps);
  EXPECT_EQ(on->shaping.max_island_cells, 4);
  EXPECT_EQ(GenerationParamsFromJson(Json{{"shaping", {{"gap", 5}}}}).status().message(), "/shaping/gap: unknown field");
  EXPECT_EQ(GenerationParamsFromJson(Json{{"shaping", {{"min_gap_kph", -1}}}}).status().Pointer(),
            "/shaping/min_gap_kph");
  EXPECT_EQ(GenerationParamsFromJson(Json{{"shaping", {{"max_island_cells", 1.5}}}}).status().Pointer(),
            "/shaping/max_island_cells");
}

// A target without layers gets the default layers around it (a 3-D schedule generated for
// a 55 % target had its layers at 30–40 %, where that battery never runs); given layers
// stay, in either order of the fields.
TEST(GenerationParamsJson, ATargetWithoutLayersGetsTheDefaultLayersAroundIt) {
  auto moved = GenerationParamsFromJson(Json{{"soc_target_pct", 55}});
  ASSERT_TRUE(moved.ok()) << moved.status().ToString();
  EXPECT_EQ(moved->soc_layers, SocLayersAround(0.55));
  auto given = GenerationParamsFromJson(Json{{"soc_pct", {50, 60}}, {"soc_target_pct", 55}});
  ASSERT_TRUE(given.ok()) << given.status().ToString();
  EXPECT_EQ(given->soc_layers, (std::vector<double>{0.50, 0.60}));
  auto neither = GenerationParamsFromJson(Json::object());
  ASSERT_TRUE(neither.ok());
  EXPECT_EQ(neither->soc_layers, GenerationParams{}.soc_layers);
}

// The same for the schedule a dp job derives: soc_dependent without soc_pct takes the
// layers around its soc_target_pct.
TEST(DpOptionsJson, ASocDependentScheduleWithoutLayersTakesThemAroundItsTarget) {
  const Vehicle v = Vehicle::Create(testing::ToyVehicleSpec()).value();
  auto o = DpOptionsFromJson(Json{{"schedule", {{"soc_dependent", true}, {"soc_target_pct", 50}}}}, v);
  ASSERT_TRUE(o.ok()) << o.status().ToString();
  EXPECT_EQ(o->schedule.soc_layers, SocLayersAround(0.50));
  auto d = DpOptionsFromJson(Json{{"schedule", {{"soc_dependent", true}}}}, v);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d->schedule.soc_layers, GenerationParams{}.soc_layers);
}

TEST(GenerationParamsJson, RoundTripsToTheSameDoubles) {
  GenerationParams p;
  p.hysteresis_mps = units::KphToMps(7.5);
  p.soc_layers = {0.25, 0.35, 0.45};
  auto back = GenerationParamsFromJson(Json::parse(GenerationParamsToJson(p).dump()));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->app, p.app);
  EXPECT_EQ(back->speed_mps, p.speed_mps);
  EXPECT_EQ(back->soc_layers, p.soc_layers);
  EXPECT_EQ(back->hysteresis_mps, p.hysteresis_mps);
  EXPECT_EQ(back->soc_target, p.soc_target);
  EXPECT_EQ(back->soc_sigma, p.soc_sigma);
  // An empty object is the defaults.
  auto defaults = GenerationParamsFromJson(Json::object());
  ASSERT_TRUE(defaults.ok());
  EXPECT_EQ(defaults->app, GenerationParams{}.app);
}

TEST(GenerationParamsJson, StepsBuildGrids) {
  auto p = GenerationParamsFromJson(Json{{"app_step_pct", 0.2}, {"speed_step_kph", 0.3125}});
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(p->app.size(), 501u);
  EXPECT_EQ(p->speed_mps.size(), 421u);
  EXPECT_DOUBLE_EQ(p->app.back(), 1.0);
}

TEST(GenerationParamsJson, RejectsUnknownAndBadFields) {
  EXPECT_EQ(GenerationParamsFromJson(Json{{"hysteresis", 5}}).status().message(), "/hysteresis: unknown field");
  EXPECT_EQ(GenerationParamsFromJson(Json{{"app_pct", {0, 50, 40}}}).status().message(),
            "/app_pct: breakpoints must strictly increase at index 2");
  EXPECT_EQ(GenerationParamsFromJson(Json{{"soc_sigma_pct", 0}}).status().Pointer(), "/soc_sigma_pct");
  EXPECT_EQ(GenerationParamsFromJson(Json{{"weight_efficiency", "high"}}).status().message(),
            "/weight_efficiency: expected a number, got a string");
  EXPECT_EQ(GenerationParamsFromJson(Json{{"app_pct", {0, 100}}, {"app_step_pct", 2}}).status().Pointer(),
            "/app_step_pct");
}

TEST(ParseJson, NamesTheFieldWhereTheTextBreaks) {
  EXPECT_EQ(ParseJson(R"({"a": {"b": [1, 2, NaN]}})").status().Pointer(), "/a/b/2");
  EXPECT_EQ(ParseJson(R"({"mass_kg": 1e999})").status().Pointer(), "/mass_kg");
  EXPECT_NE(ParseJson(R"({"mass_kg": 1e999})").status().Reason().find("not finite"), std::string::npos);
  EXPECT_EQ(ParseJson(R"([{"x": 1}, {"y": tru}])").status().Pointer(), "/1/y");
  EXPECT_EQ(ParseJson("").status().Pointer(), "/");
  auto ok = ParseJson(R"({"a": [1, 2]})");
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ((*ok)["a"][1], 2);
}

TEST(ParseJson, IsStrictAboutKeysNumbersAndDepth) {
  const auto twice = ParseJson(R"({"engine": {"name": "a", "speed_rpm": [1], "name": "b"}})");
  EXPECT_EQ(twice.status().Pointer(), "/engine/name");
  EXPECT_NE(twice.status().Reason().find("duplicate key \"name\""), std::string::npos) << twice.status().message();
  // Pointers stay right inside nested arrays and objects.
  EXPECT_EQ(ParseJson(R"({"a": [[1], [2, {"b": 1e309}]]})").status().Pointer(), "/a/1/1/b");
  EXPECT_EQ(ParseJson(R"({"x": )" + std::string(400, '9') + "}").status().Pointer(), "/x");
  EXPECT_EQ(ParseJson("[" + std::string(400, '9') + "]").status().Pointer(), "/0");
  EXPECT_EQ(ParseJson(R"({"a": {"b": 1}, "c": [tru]})").status().Pointer(), "/c/0");
  const std::string deep = std::string(kMaxJsonDepth + 1, '[') + std::string(kMaxJsonDepth + 1, ']');
  EXPECT_NE(ParseJson(deep).status().message().find("nested deeper"), std::string::npos);
  const std::string allowed = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_TRUE(ParseJson(allowed).ok());
  // Keys may repeat in different objects.
  const auto fine = ParseJson(R"([{"a": 1}, {"a": 2, "b": {"a": 3}}])");
  ASSERT_TRUE(fine.ok());
  EXPECT_EQ((*fine)[1]["b"]["a"], 3);
  EXPECT_FALSE(ParseJson("{\"a\": \"\xff\"}").ok());
}

}  // namespace
}  // namespace hevcal::codec
