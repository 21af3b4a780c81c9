#include "server/codec/schedule_edit_json.h"

#include <cmath>
#include <optional>
#include <utility>

#include "core/units.h"
#include "server/codec/json_reader.h"
#include "server/codec/model_json.h"

namespace hevcal::codec {
namespace {

constexpr double kGridTolerance = 1e-6;

double Pct(double fraction) { return RoundSignificant(units::FractionToPct(fraction)); }
double Kph(double mps) { return RoundSignificant(units::MpsToKph(mps)); }
Json KphOrNull(double mps) { return std::isnan(mps) ? Json(nullptr) : Json(Kph(mps)); }

std::string GridList(const std::vector<double>& values, double (*external)(double)) {
  std::string out;
  for (size_t i = 0; i < values.size() && i < 3; ++i) out += (i ? ", " : "") + FormatNumber(external(values[i]));
  if (values.size() > 3) out += ", ... " + FormatNumber(external(values.back()));
  return out;
}
double PctOf(double f) { return units::FractionToPct(f); }
double KphOf(double v) { return units::MpsToKph(v); }

// The index of `value` (external units) on `grid` (SI, shown by `external`), or nullopt.
std::optional<size_t> GridIndex(const std::vector<double>& grid, double value, double (*external)(double)) {
  for (size_t i = 0; i < grid.size(); ++i) {
    if (std::abs(external(grid[i]) - value) <= kGridTolerance) return i;
  }
  return std::nullopt;
}

// [from, to] (or one number) as the first and last grid index within it.
std::optional<std::pair<size_t, size_t>> GridRange(ObjectReader& r, const std::string& key,
                                                   const std::vector<double>& grid, double (*external)(double),
                                                   const char* unit) {
  const Json* j = r.Raw(key);
  if (j == nullptr) {
    r.Fail(key, "missing");
    return std::nullopt;
  }
  double lo = 0;
  double hi = 0;
  if (j->is_number()) {
    lo = hi = j->get<double>();
  } else if (j->is_array() && j->size() == 2 && (*j)[0].is_number() && (*j)[1].is_number()) {
    lo = (*j)[0].get<double>();
    hi = (*j)[1].get<double>();
  } else {
    r.Fail(key, std::string("expected [from, to] in ") + unit + " (or one number), got " + JsonTypeName(*j));
    return std::nullopt;
  }
  if (!(lo <= hi)) {
    r.Fail(key, "from must not be above to");
    return std::nullopt;
  }
  std::optional<size_t> first;
  size_t last = 0;
  for (size_t i = 0; i < grid.size(); ++i) {
    const double x = external(grid[i]);
    if (x < lo - kGridTolerance || x > hi + kGridTolerance) continue;
    if (!first) first = i;
    last = i;
  }
  if (!first) {
    r.Fail(key, std::string("no grid point in [") + FormatNumber(lo) + ", " + FormatNumber(hi) + "] " + unit +
                    " (the grid: " + GridList(grid, external) + ")");
    return std::nullopt;
  }
  return std::make_pair(*first, last);
}

std::string PairName(bool up, int k) {
  return up ? std::to_string(k) + "-" + std::to_string(k + 1) : std::to_string(k + 1) + "-" + std::to_string(k);
}

// "2-3" in the direction's order → k (the lower gear), or 0.
int ParsePair(const std::string& text, bool up, int gears) {
  for (int k = 1; k < gears; ++k) {
    if (text == PairName(up, k)) return k;
  }
  return 0;
}

Result<ScheduleEdit> ReadEdit(const Json& j, const std::string& pointer, const ShiftSchedule& s) {
  if (!j.is_object()) return Status::FieldError(pointer, "expected an object, got " + JsonTypeName(j));
  ObjectReader r(j, pointer);
  ScheduleEdit e;
  const std::string kind = r.String("kind");
  if (const auto soc = r.OptNumber("soc_pct")) {
    const auto layer = GridIndex(s.soc, *soc, PctOf);
    if (layer) {
      e.layer = *layer;
    } else {
      r.Fail("soc_pct", "not a SOC layer of the schedule (" + GridList(s.soc, PctOf) + " %)");
    }
  } else if (!r.Has("soc_pct") && s.soc.size() > 1) {
    r.Fail("soc_pct", "required: the schedule has " + std::to_string(s.soc.size()) + " SOC layers (" +
                          GridList(s.soc, PctOf) + " %)");
  }
  if (kind == "shift_point") {
    e.kind = ScheduleEdit::Kind::kShiftPoint;
    const std::string direction = r.String("direction");
    const bool direction_given = j.contains("direction") && j["direction"].is_string();
    if (direction_given && direction != "up" && direction != "down") {
      r.Fail("direction", "must be \"up\" or \"down\", got \"" + direction + "\"");
    }
    e.upshift = direction != "down";
    const std::string pair = r.String("pair");
    if (j.contains("pair") && j["pair"].is_string()) {
      e.pair = ParsePair(pair, e.upshift, s.gears);
      if (e.pair == 0) {
        r.Fail("pair", "\"" + pair + "\" is not a pair of this " + std::to_string(s.gears) + "-speed schedule in the " +
                           (e.upshift ? "up" : "down") + " direction (e.g. \"" + PairName(e.upshift, 1) + "\")");
      }
    }
    if (const auto app = r.OptNumber("app_pct")) {
      const auto index = GridIndex(s.app, *app, PctOf);
      if (index) {
        e.app = *index;
      } else {
        r.Fail("app_pct", "not a point of the APP grid (" + GridList(s.app, PctOf) + " %)");
      }
    } else if (!r.Has("app_pct")) {
      r.Fail("app_pct", "missing");
    }
    const Json* speed = r.Raw("speed_kph");
    if (speed == nullptr) {
      r.Fail("speed_kph", "missing (null: never)");
    } else if (speed->is_null()) {
      e.speed_mps = std::nan("");
    } else if (speed->is_number()) {
      e.speed_mps = units::KphToMps(speed->get<double>());
    } else {
      r.Fail("speed_kph", "expected a number or null (never), got " + JsonTypeName(*speed));
    }
  } else if (kind == "gear_cells") {
    e.kind = ScheduleEdit::Kind::kGearCells;
    if (const auto app = GridRange(r, "app_pct", s.app, PctOf, "%")) std::tie(e.app_first, e.app_last) = *app;
    if (const auto speed = GridRange(r, "speed_kph", s.speed_mps, KphOf, "km/h")) {
      std::tie(e.speed_first, e.speed_last) = *speed;
    }
    e.gear = r.Integer("gear");
  } else if (j.contains("kind") && j["kind"].is_string()) {
    r.Fail("kind", "must be \"shift_point\" or \"gear_cells\", got \"" + kind + "\"");
  }
  HEVCAL_RETURN_IF_ERROR(r.Finish());
  return e;
}

}  // namespace

Result<EditRequest> EditRequestFromJson(const Json& j, const ShiftSchedule& schedule) {
  if (!j.is_object()) return Status::FieldError("/", "expected an object, got " + JsonTypeName(j));
  ObjectReader r(j, "");
  EditRequest out;
  out.note = r.StringOr("note", "");
  const Json* edits = r.Raw("edits");
  Status status;
  if (edits == nullptr) {
    r.Fail("edits", "missing");
  } else if (!edits->is_array() || edits->empty() || edits->size() > kMaxEdits) {
    r.Fail("edits", "expected an array of 1 to " + std::to_string(kMaxEdits) + " edits, got " +
                        (edits->is_array() ? std::to_string(edits->size()) + " edits" : JsonTypeName(*edits)));
  } else {
    for (size_t i = 0; i < edits->size(); ++i) {
      auto e = ReadEdit((*edits)[i], "/edits/" + std::to_string(i), schedule);
      if (e.ok()) {
        out.edits.push_back(*e);
      } else {
        status.Update(e.status());
      }
    }
  }
  Status finish = r.Finish();
  finish.Update(status);
  HEVCAL_RETURN_IF_ERROR(finish);
  return out;
}

Json AppliedEditsToJson(const std::vector<ScheduleEdit>& edits, const std::vector<AppliedEdit>& applied,
                        const ShiftSchedule& s) {
  Json out = Json::array();
  for (size_t i = 0; i < edits.size() && i < applied.size(); ++i) {
    const ScheduleEdit& e = edits[i];
    const AppliedEdit& a = applied[i];
    Json lines = Json::array();
    for (const LineChange& c : a.lines) {
      lines.push_back({{"direction", c.upshift ? "up" : "down"},
                       {"pair", PairName(c.upshift, static_cast<int>(c.pair_index) + 1)},
                       {"app_pct", Pct(s.app[c.app])},
                       {"old_speed_kph", KphOrNull(c.old_mps)},
                       {"speed_kph", KphOrNull(c.new_mps)}});
    }
    Json record;
    if (e.kind == ScheduleEdit::Kind::kShiftPoint) {
      record = {{"kind", "shift_point"},
                {"soc_pct", Pct(s.soc[e.layer])},
                {"direction", e.upshift ? "up" : "down"},
                {"pair", PairName(e.upshift, e.pair)},
                {"app_pct", Pct(s.app[e.app])},
                {"old_speed_kph", KphOrNull(a.old_speed_mps)},
                {"speed_kph", KphOrNull(e.speed_mps)}};
    } else {
      record = {{"kind", "gear_cells"},
                {"soc_pct", Pct(s.soc[e.layer])},
                {"app_pct", {Pct(s.app[e.app_first]), Pct(s.app[e.app_last])}},
                {"speed_kph", {Kph(s.speed_mps[e.speed_first]), Kph(s.speed_mps[e.speed_last])}},
                {"gear", e.gear},
                {"old_gears", a.old_gears}};
    }
    record["gear_cells_changed"] = a.cells_changed;
    record["lines_changed"] = std::move(lines);
    out.push_back(std::move(record));
  }
  return out;
}

Json EditRequestSchema() {
  const Json number = {{"type", "number"}};
  const Json range = {{"oneOf", {number, {{"type", "array"}, {"items", number}, {"minItems", 2}, {"maxItems", 2}}}}};
  const Json point = {
      {"type", "object"},
      {"additionalProperties", false},
      {"required", {"kind", "direction", "pair", "app_pct", "speed_kph"}},
      {"properties",
       {{"kind", {{"const", "shift_point"}}},
        {"soc_pct", {{"type", "number"}, {"description", "the SOC layer; required when the schedule has several"}}},
        {"direction", {{"enum", {"up", "down"}}}},
        {"pair", {{"type", "string"}, {"description", "in the direction's order: \"2-3\" up, \"3-2\" down"}}},
        {"app_pct", {{"type", "number"}, {"description", "a point of the APP grid"}}},
        {"speed_kph", {{"type", {"number", "null"}}, {"description", "the new speed; null = never"}}}}}};
  const Json cells = {
      {"type", "object"},
      {"additionalProperties", false},
      {"required", {"kind", "app_pct", "speed_kph", "gear"}},
      {"properties",
       {{"kind", {{"const", "gear_cells"}}},
        {"soc_pct", {{"type", "number"}}},
        {"app_pct", range},
        {"speed_kph", range},
        {"gear", {{"type", "integer"}, {"minimum", 1}}}}}};
  return {{"type", "object"},
          {"additionalProperties", false},
          {"required", {"edits"}},
          {"properties",
           {{"edits",
             {{"type", "array"}, {"minItems", 1}, {"maxItems", kMaxEdits}, {"items", {{"oneOf", {point, cells}}}}}},
            {"note", {{"type", "string"}}}}}};
}

}  // namespace hevcal::codec
