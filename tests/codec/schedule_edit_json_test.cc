// The edit request codec (server/codec/schedule_edit_json.h) on the demo vehicle's
// generated 3-D schedule: JSON in grid values to core edits, every bad field at its pointer,
// the applied-edits record, and the shaping check naming the pair and APP on the demo
// vehicle (core/schedule_edit.h).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/schedule_edit.h"
#include "core/units.h"
#include "server/codec/model_json.h"
#include "server/codec/schedule_edit_json.h"
#include "tests/sim/sim_fixture.h"

namespace hevcal::codec {
namespace {

using Json = nlohmann::json;

const ShiftSchedule& DemoSchedule() {
  static const ShiftSchedule kSchedule = [] {
    auto s = GenerateSchedule(*testing::DemoVehicle(), GenerationParams{}, /*soc_dependent=*/true);
    if (!s.ok()) throw std::runtime_error(s.status().ToString());
    return std::move(s).value();
  }();
  return kSchedule;
}

TEST(EditRequestJson, ReadsGridValuesIntoIndices) {
  const ShiftSchedule& s = DemoSchedule();
  const Json body = {{"note", "n"},
                     {"edits",
                      {{{"kind", "shift_point"}, {"soc_pct", 35}, {"direction", "down"}, {"pair", "3-2"},
                        {"app_pct", 40}, {"speed_kph", nullptr}},
                       {{"kind", "gear_cells"}, {"soc_pct", 30}, {"app_pct", {39, 44.5}}, {"speed_kph", 50},
                        {"gear", 4}}}}};
  auto r = EditRequestFromJson(body, s);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->note, "n");
  ASSERT_EQ(r->edits.size(), 2u);
  const ScheduleEdit& p = r->edits[0];
  EXPECT_EQ(p.kind, ScheduleEdit::Kind::kShiftPoint);
  EXPECT_EQ(p.layer, 3u);
  EXPECT_FALSE(p.upshift);
  EXPECT_EQ(p.pair, 2);
  EXPECT_EQ(p.app, 20u);
  EXPECT_TRUE(std::isnan(p.speed_mps));
  const ScheduleEdit& c = r->edits[1];
  EXPECT_EQ(c.layer, 0u);
  EXPECT_EQ(c.app_first, 20u);  // 40 %
  EXPECT_EQ(c.app_last, 22u);   // 44 %
  EXPECT_EQ(c.speed_first, 16u);  // 50 km/h
  EXPECT_EQ(c.speed_last, 16u);
  EXPECT_EQ(c.gear, 4);
}

TEST(EditRequestJson, NamesEveryBadFieldOfEveryEdit) {
  const ShiftSchedule& s = DemoSchedule();
  const Json body = {{"edits",
                      {{{"kind", "shift_point"}, {"soc_pct", 35}, {"direction", "up"}, {"pair", "3-2"},
                        {"app_pct", 40}, {"speed_kph", "fast"}},
                       {{"kind", "gear_cells"}, {"soc_pct", 35}, {"app_pct", {200, 300}}, {"speed_kph", "x"},
                        {"gear", 2}, {"colour", "red"}},
                       "nope"}},
                     {"extra", 1}};
  auto r = EditRequestFromJson(body, s);
  ASSERT_FALSE(r.ok());
  std::vector<std::string> pointers;
  for (const FieldIssue& issue : r.status().issues()) pointers.push_back(issue.pointer);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/extra", "/edits/0/pair", "/edits/0/speed_kph", "/edits/1/app_pct",
                                                "/edits/1/speed_kph", "/edits/1/colour", "/edits/2"}))
      << r.status().ToString();
  EXPECT_EQ(EditRequestFromJson(Json{{"edits", Json::array()}}, s).status().Pointer(), "/edits");
}

TEST(ScheduleEditOnTheDemoVehicle, ARefusedUpshiftNamesItsPairAndAppAndAnAppliedOneIsRecorded) {
  const ShiftSchedule& s = DemoSchedule();
  const Vehicle& v = *testing::DemoVehicle();
  const size_t layer = 3;
  const size_t j = 20;  // 40 % APP
  const double below = units::MpsToKph(s.upshift_mps[layer][1][j - 1]);
  auto request = EditRequestFromJson(
      {{"edits",
        {{{"kind", "shift_point"}, {"soc_pct", 35}, {"direction", "up"}, {"pair", "2-3"}, {"app_pct", 40},
          {"speed_kph", below - 3}}}}},
      s);
  ASSERT_TRUE(request.ok()) << request.status().ToString();
  auto refused = ApplyScheduleEdits(s, request->edits, &v, GenerationParams{}.shaping);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().Pointer(), "/edits/0/speed_kph");
  bool named = false;
  for (const FieldIssue& issue : refused.status().issues()) {
    if (issue.reason.find("upshift 2→3 at 40 % APP would fall below the 38 % APP point (" + FormatNumber(below) +
                          " km/h)") != std::string::npos) {
      named = true;
    }
  }
  EXPECT_TRUE(named) << refused.status().ToString();

  // The highest upshift that happens at 100 % APP made never: the gear below it would
  // over-rev at the top of the grid, which the check names (the demo vehicle's engine).
  size_t top = s.upshift_mps[layer].size();
  while (top > 0 && std::isnan(s.upshift_mps[layer][top - 1][50])) --top;
  ASSERT_GT(top, 0u);
  const std::string pair = std::to_string(top) + "-" + std::to_string(top + 1);
  auto never = EditRequestFromJson({{"edits",
                                     {{{"kind", "shift_point"}, {"soc_pct", 35}, {"direction", "up"}, {"pair", pair},
                                       {"app_pct", 100}, {"speed_kph", nullptr}}}}},
                                   s);
  ASSERT_TRUE(never.ok());
  const Status over = ApplyScheduleEdits(s, never->edits, &v, GenerationParams{}.shaping).status();
  EXPECT_EQ(over.Pointer(), "/edits/0/speed_kph");
  EXPECT_NE(over.Reason().find("gear " + std::to_string(top) + " at 100 % APP"), std::string::npos) << over.ToString();
  EXPECT_NE(over.Reason().find("rpm, outside its speed range"), std::string::npos) << over.ToString();

  // The cell where 2nd gear starts in a row set to 1st: recorded with its old gear and the
  // 1→2 lines that followed it one grid step up.
  const auto& map = s.gear_map[layer];
  size_t row = 0, c = 0;
  for (size_t jj = 1; jj + 1 < s.app.size() && row == 0; ++jj) {
    size_t cc = 0;
    while (cc < map[jj].size() && map[jj][cc] < 2) ++cc;
    if (cc + 1 >= map[jj].size() || map[jj][cc] != 2 || map[jj][cc + 1] != 2) continue;
    const double next = s.upshift_mps[layer][0][jj + 1];
    if (!std::isnan(next) && next < s.speed_mps[cc + 1]) continue;
    row = jj;
    c = cc;
  }
  ASSERT_GT(row, 0u);
  const double app_pct = RoundSignificant(units::FractionToPct(s.app[row]));
  const double speed_kph = RoundSignificant(units::MpsToKph(s.speed_mps[c]));
  auto cells = EditRequestFromJson({{"edits",
                                     {{{"kind", "gear_cells"}, {"soc_pct", 35}, {"app_pct", {app_pct, app_pct}},
                                       {"speed_kph", {speed_kph, speed_kph}}, {"gear", 1}}}}},
                                   s);
  ASSERT_TRUE(cells.ok()) << cells.status().ToString();
  auto applied = ApplyScheduleEdits(s, cells->edits, &v, GenerationParams{}.shaping);
  ASSERT_TRUE(applied.ok()) << applied.status().ToString();
  const Json record = AppliedEditsToJson(cells->edits, applied->applied, s);
  ASSERT_EQ(record.size(), 1u);
  EXPECT_EQ(record[0]["kind"], "gear_cells");
  EXPECT_EQ(record[0]["app_pct"], Json::array({app_pct, app_pct}));
  EXPECT_EQ(record[0]["speed_kph"], Json::array({speed_kph, speed_kph}));
  EXPECT_EQ(record[0]["old_gears"], Json::array({Json::array({2})}));
  EXPECT_EQ(record[0]["gear_cells_changed"], 1);
  ASSERT_EQ(record[0]["lines_changed"].size(), 2u);
  EXPECT_EQ(record[0]["lines_changed"][0]["direction"], "up");
  EXPECT_EQ(record[0]["lines_changed"][0]["pair"], "1-2");
  EXPECT_EQ(record[0]["lines_changed"][0]["speed_kph"], RoundSignificant(units::MpsToKph(s.speed_mps[c + 1])));
  EXPECT_EQ(record[0]["lines_changed"][1]["direction"], "down");
  EXPECT_EQ(record[0]["lines_changed"][1]["pair"], "2-1");
}

}  // namespace
}  // namespace hevcal::codec
