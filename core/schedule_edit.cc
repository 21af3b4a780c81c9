#include "core/schedule_edit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "core/units.h"

namespace hevcal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMaxSpeedMps = 500.0 / 3.6;

using Of = SchedulePoint::Of;
using Lines = std::vector<std::vector<double>>;  // [pair][app]

std::string Kmh(double v) { return std::isnan(v) ? std::string("never") : FormatNumber(units::MpsToKph(v)) + " km/h"; }

bool SameValue(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// The edit request's field of edit i.
std::string Field(size_t i, std::string_view name) { return "/edits/" + std::to_string(i) + "/" + std::string(name); }

// Words for the values of one schedule.
class Words {
 public:
  explicit Words(const ShiftSchedule& s) : s_(s) {}
  std::string App(size_t j) const { return FormatNumber(units::FractionToPct(s_.app[j])) + " % APP"; }
  // "upshift 2→3" / "downshift 3→2" for pair index k (0-based).
  static std::string Line(bool up, size_t k) {
    return up ? "upshift " + std::to_string(k + 1) + "→" + std::to_string(k + 2)
              : "downshift " + std::to_string(k + 2) + "→" + std::to_string(k + 1);
  }
  double Value(const SchedulePoint& p) const {
    if (p.of == Of::kGearMap) return s_.gear_map[p.layer][p.a][p.b];
    return (p.of == Of::kUpshift ? s_.upshift_mps : s_.downshift_mps)[p.layer][p.a][p.b];
  }
  std::string Cell(const SchedulePoint& p) const {
    return "gear " + std::to_string(s_.gear_map[p.layer][p.a][p.b]) + " at " + App(p.a) + ", " + Kmh(s_.speed_mps[p.b]);
  }
  std::string PointName(const SchedulePoint& p) const { return Line(p.of == Of::kUpshift, p.a) + " at " + App(p.b); }

 private:
  const ShiftSchedule& s_;
};

// The reason of a violation as the edit of point `edited` caused it.
std::string EditReason(const ShapingViolation& v, const SchedulePoint& edited, const Words& w,
                       const ShapingParams& shaping) {
  using Kind = ShapingViolation::Kind;
  const SchedulePoint& first = v.points.front();
  switch (v.kind) {
    case Kind::kCellEngineSpeed:
      return w.Cell(first) + " would turn the engine at " + FormatNumber(v.engine_rpm) + " rpm, outside its speed range";
    case Kind::kLineEngineSpeed:
      return w.PointName(first) + " (" + Kmh(w.Value(first)) + ") would take the engine to " +
             FormatNumber(v.engine_rpm) + " rpm in gear " + std::to_string(first.a + 1) + " or " +
             std::to_string(first.a + 2) + ", outside its speed range";
    case Kind::kIsland:
      return w.Cell(first) + " would be an island of at most " + std::to_string(shaping.max_island_cells) +
             " cells inside gear " + std::to_string(v.island_of);
    case Kind::kFallsInApp: {
      const SchedulePoint& lower = v.points[1];  // the APP below
      if (edited == lower) {
        return w.PointName(lower) + " would rise above the " + w.App(first.b) + " point (" + Kmh(w.Value(first)) +
               "): " + Kmh(w.Value(lower));
      }
      return w.PointName(first) + " would fall below the " + w.App(lower.b) + " point (" + Kmh(w.Value(lower)) +
             "): " + Kmh(w.Value(first));
    }
    case Kind::kPairsOutOfOrder: {
      const SchedulePoint& below = v.points[1];  // the pair below
      const bool up = first.of == Of::kUpshift;
      if (edited == below) {
        return w.PointName(below) + " would come above " + Words::Line(up, first.a) + " (" + Kmh(w.Value(first)) +
               "): " + Kmh(w.Value(below));
      }
      return w.PointName(first) + " would come below " + Words::Line(up, below.a) + " (" + Kmh(w.Value(below)) +
             "): " + Kmh(w.Value(first));
    }
    case Kind::kNeverMismatch:
    case Kind::kGapTooSmall: {
      const SchedulePoint& dn = v.points[0];
      const SchedulePoint& up = v.points[1];
      const bool edited_up = edited == up;
      const SchedulePoint& self = edited_up ? up : dn;
      const SchedulePoint& other = edited_up ? dn : up;
      const std::string head = w.PointName(self) + " (" + Kmh(w.Value(self)) + ")";
      const std::string other_name = Words::Line(other.of == Of::kUpshift, other.a) + " (" + Kmh(w.Value(other)) + ")";
      if (v.kind == Kind::kNeverMismatch) {
        return head + " would not match " + other_name + ": both or neither must be never";
      }
      const double gap = w.Value(up) - w.Value(dn);
      return head + " would be only " + FormatNumber(units::MpsToKph(gap)) + " km/h " + (edited_up ? "above " : "below ") +
             other_name + "; the minimum gap is " + FormatNumber(units::MpsToKph(shaping.min_gap_mps)) + " km/h";
    }
  }
  return v.message;
}

// Applies edits in order and remembers which edit changed which value.
class Editor {
 public:
  Editor(const ShiftSchedule& base, const ShapingParams& shaping) : s_(base), shaping_(shaping) {}

  Status Check(size_t i, const ScheduleEdit& e) const {
    Status status;
    if (e.layer >= s_.soc.size()) status.Update(Status::FieldError(Field(i, "soc_pct"), "no such SOC layer"));
    const size_t n_app = s_.app.size();
    const size_t n_speed = s_.speed_mps.size();
    if (e.kind == ScheduleEdit::Kind::kShiftPoint) {
      if (e.pair < 1 || e.pair >= s_.gears) {
        status.Update(Status::FieldError(Field(i, "pair"), "the schedule's pairs are 1-2 .. " +
                                                               std::to_string(s_.gears - 1) + "-" +
                                                               std::to_string(s_.gears)));
      }
      if (e.app >= n_app) status.Update(Status::FieldError(Field(i, "app_pct"), "not on the schedule's APP grid"));
      if (!std::isnan(e.speed_mps) && !(e.speed_mps >= 0 && e.speed_mps <= kMaxSpeedMps)) {
        status.Update(Status::FieldError(Field(i, "speed_kph"), "must be from 0 to 500 km/h, or null (never)"));
      }
    } else {
      if (e.app_first > e.app_last || e.app_last >= n_app) {
        status.Update(Status::FieldError(Field(i, "app_pct"), "not a range of the schedule's APP grid"));
      }
      if (e.speed_first > e.speed_last || e.speed_last >= n_speed) {
        status.Update(Status::FieldError(Field(i, "speed_kph"), "not a range of the schedule's speed grid"));
      }
      if (e.gear < 1 || e.gear > s_.gears) {
        status.Update(Status::FieldError(Field(i, "gear"), "must be from 1 to " + std::to_string(s_.gears)));
      }
    }
    return status;
  }

  // Applies edit i (already checked); issues that refuse it by themselves go to *status.
  AppliedEdit Apply(size_t i, const ScheduleEdit& e, Status* status) {
    AppliedEdit out;
    if (e.kind == ScheduleEdit::Kind::kShiftPoint) {
      const size_t k = static_cast<size_t>(e.pair - 1);
      Lines& lines = (e.upshift ? s_.upshift_mps : s_.downshift_mps)[e.layer];
      out.old_speed_mps = lines[k][e.app];
      if (e.upshift) {
        MoveUpshift(i, e.layer, k, e.app, e.speed_mps, &out);
      } else {
        Set(i, {Of::kDownshift, e.layer, k, e.app}, e.speed_mps, nullptr);
      }
      return out;
    }
    auto& map = s_.gear_map[e.layer];
    for (size_t j = e.app_first; j <= e.app_last; ++j) {
      const std::vector<int> before = map[j];
      out.old_gears.emplace_back(before.begin() + static_cast<std::ptrdiff_t>(e.speed_first),
                                 before.begin() + static_cast<std::ptrdiff_t>(e.speed_last) + 1);
      for (size_t c = e.speed_first; c <= e.speed_last; ++c) {
        if (map[j][c] == e.gear) continue;
        map[j][c] = e.gear;
        Touch(i, {Of::kGearMap, e.layer, j, c});
        ++out.cells_changed;
      }
      bool monotone = true;
      for (size_t c = 1; c < map[j].size() && monotone; ++c) {
        if (map[j][c] < map[j][c - 1]) {
          status->Update(Status::FieldError(
              Field(i, "gear"), "the gear map row at " + Words(s_).App(j) + " would fall from gear " +
                                    std::to_string(map[j][c - 1]) + " at " + Kmh(s_.speed_mps[c - 1]) + " to gear " +
                                    std::to_string(map[j][c]) + " at " + Kmh(s_.speed_mps[c]) +
                                    " (a row's gear may not fall as the speed rises)"));
          monotone = false;
        }
      }
      if (monotone) FollowRow(i, e.layer, j, before, map[j], &out);
    }
    return out;
  }

  // The issues of every violation that involves a changed value.
  Status Violations(const Vehicle* vehicle, const std::vector<ScheduleEdit>& edits) const {
    const Words words(s_);
    std::set<std::pair<std::string, std::string>> seen;
    std::vector<FieldIssue> issues;
    for (const ShapingViolation& v : FindShapingViolations(s_, vehicle, shaping_)) {
      for (const SchedulePoint& p : v.points) {
        const auto it = changed_by_.find(p);
        if (it == changed_by_.end()) continue;
        const size_t i = it->second;
        const bool cells = edits[i].kind == ScheduleEdit::Kind::kGearCells;
        FieldIssue issue{Field(i, cells ? "gear" : "speed_kph"), EditReason(v, p, words, shaping_)};
        if (seen.insert({issue.pointer, issue.reason}).second) issues.push_back(std::move(issue));
      }
    }
    if (issues.empty()) return Status::Ok();
    return Status::FieldErrors(std::move(issues));
  }

  ShiftSchedule Take() && { return std::move(s_); }

 private:
  // The value is the last edit's that changed it.
  void Touch(size_t edit, const SchedulePoint& p) { changed_by_[p] = edit; }

  // Sets a line value; a consequence (change != nullptr) is recorded there.
  void Set(size_t edit, const SchedulePoint& p, double value, AppliedEdit* change) {
    double& x = (p.of == Of::kUpshift ? s_.upshift_mps : s_.downshift_mps)[p.layer][p.a][p.b];
    if (SameValue(x, value)) return;
    if (change != nullptr) change->lines.push_back({p.of == Of::kUpshift, p.a, p.b, x, value});
    x = value;
    Touch(edit, p);
  }

  // UP_k(APP_j) := value, the row's cells recounted, the downshift's never-ness following.
  void MoveUpshift(size_t edit, size_t layer, size_t k, size_t j, double value, AppliedEdit* out) {
    const double old = s_.upshift_mps[layer][k][j];
    Set(edit, {Of::kUpshift, layer, k, j}, value, nullptr);
    std::vector<int>& row = s_.gear_map[layer][j];
    const int gears = s_.gears;
    for (size_t c = 0; c < row.size(); ++c) {
      const double v = s_.speed_mps[c];
      const bool before = !std::isnan(old) && old <= v;
      const bool after = !std::isnan(value) && value <= v;
      if (before == after) continue;
      const int g = std::clamp(row[c] + (after ? 1 : -1), 1, gears);
      if (g == row[c]) continue;
      row[c] = g;
      Touch(edit, {Of::kGearMap, layer, j, c});
      ++out->cells_changed;
    }
    const double dn = s_.downshift_mps[layer][k][j];
    if (std::isnan(value) && !std::isnan(dn)) {
      Set(edit, {Of::kDownshift, layer, k, j}, kNaN, out);
    } else if (!std::isnan(value) && std::isnan(dn)) {
      Set(edit, {Of::kDownshift, layer, k, j}, value - shaping_.min_gap_mps, out);
    }
  }

  // The lines of row j after its cells changed from `before` to `after` (non-decreasing).
  void FollowRow(size_t edit, size_t layer, size_t j, const std::vector<int>& before, const std::vector<int>& after,
                 AppliedEdit* out) {
    auto crossing = [](const std::vector<int>& row, int gear) {
      size_t c = 0;
      while (c < row.size() && row[c] < gear) ++c;
      return c;
    };
    // The first index from which a (possibly not monotone) old row stays ≥ gear.
    auto old_crossing = [](const std::vector<int>& row, int gear) {
      size_t c = row.size();
      while (c > 0 && row[c - 1] >= gear) --c;
      return c;
    };
    for (size_t k = 0; k + 1 < static_cast<size_t>(s_.gears); ++k) {
      const int upper = static_cast<int>(k) + 2;
      const size_t was = old_crossing(before, upper);
      const size_t now = crossing(after, upper);
      if (was == now) continue;
      const double old_up = s_.upshift_mps[layer][k][j];
      const double old_dn = s_.downshift_mps[layer][k][j];
      const double up = now == after.size() ? kNaN : s_.speed_mps[now];
      double dn = kNaN;
      if (!std::isnan(up)) {
        dn = !std::isnan(old_up) && !std::isnan(old_dn) ? up - (old_up - old_dn) : up - shaping_.min_gap_mps;
      }
      Set(edit, {Of::kUpshift, layer, k, j}, up, out);
      Set(edit, {Of::kDownshift, layer, k, j}, dn, out);
    }
  }

  ShiftSchedule s_;
  const ShapingParams& shaping_;
  std::map<SchedulePoint, size_t> changed_by_;  // which edit set each changed value
};

}  // namespace

Result<EditedSchedule> ApplyScheduleEdits(const ShiftSchedule& base, const std::vector<ScheduleEdit>& edits,
                                          const Vehicle* vehicle, const ShapingParams& shaping) {
  if (edits.empty()) return Status::FieldError("/edits", "no edits");
  if (vehicle != nullptr && vehicle->gear_count() != base.gears) {
    return Status::FieldError("/gears", "the schedule has " + std::to_string(base.gears) + " gears, the vehicle " +
                                            std::to_string(vehicle->gear_count()));
  }
  Editor editor(base, shaping);
  Status status;
  for (size_t i = 0; i < edits.size(); ++i) status.Update(editor.Check(i, edits[i]));
  HEVCAL_RETURN_IF_ERROR(status);
  EditedSchedule out;
  for (size_t i = 0; i < edits.size(); ++i) out.applied.push_back(editor.Apply(i, edits[i], &status));
  status.Update(editor.Violations(vehicle, edits));
  HEVCAL_RETURN_IF_ERROR(status);
  out.schedule = std::move(editor).Take();
  return out;
}

}  // namespace hevcal
