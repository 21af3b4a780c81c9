#include "core/limits.h"

#include <cmath>

namespace hevcal {
namespace {

constexpr LimitInfo kTable[] = {
#define HEVCAL_LIMIT_ROW_(name, default_value, unit, meaning) {#name, default_value, unit, meaning, &Limits::name},
    HEVCAL_LIMITS(HEVCAL_LIMIT_ROW_)
#undef HEVCAL_LIMIT_ROW_
};

Limits& Active() {
  static Limits limits;
  return limits;
}

std::string_view NameOf(std::int64_t Limits::*field) {
  for (const LimitInfo& info : kTable) {
    if (info.field == field) return info.name;
  }
  return "?";
}

// Whole numbers in full ("16777216"), others as FormatNumber writes them.
std::string Format(double value) {
  if (value == std::floor(value) && std::fabs(value) < 9e15) return std::to_string(static_cast<std::int64_t>(value));
  return FormatNumber(value);
}

std::string WithUnit(double value, std::string_view unit) {
  std::string text = Format(value);
  if (!unit.empty()) {
    text += ' ';
    text += unit;
  }
  return text;
}

}  // namespace

std::span<const LimitInfo> LimitTable() { return kTable; }

const LimitInfo* FindLimit(std::string_view name) {
  for (const LimitInfo& info : kTable) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

const Limits& ActiveLimits() { return Active(); }

void SetActiveLimits(const Limits& limits) { Active() = limits; }

Status ValidateLimits(const Limits& limits) {
  for (const LimitInfo& info : kTable) {
    if (limits.*info.field <= 0) {
      return Status::FieldError("/limits/" + std::string(info.name), "must be > 0");
    }
  }
  return Status::Ok();
}

std::string LimitsMarkdownTable() {
  std::string out = "| limit | default | unit | meaning |\n|---|---|---|---|\n";
  for (const LimitInfo& info : kTable) {
    out += "| `";
    out += info.name;
    out += "` | ";
    out += std::to_string(info.default_value);
    out += " | ";
    out += info.unit;
    out += " | ";
    out += info.meaning;
    out += " |\n";
  }
  return out;
}

Status OverLimit(std::string_view pointer, std::string_view limit_name, double value, std::string_view note) {
  const LimitInfo* info = FindLimit(limit_name);
  const std::string_view unit = info != nullptr ? info->unit : std::string_view();
  const double limit = info != nullptr ? static_cast<double>(ActiveLimits().*(info->field)) : 0.0;
  std::string reason = WithUnit(value, unit);
  reason += " is over the limit ";
  reason += limit_name;
  reason += " = ";
  reason += Format(limit);
  if (!note.empty()) {
    reason += " (";
    reason += note;
    reason += ')';
  }
  return Status::FieldErrors({FieldIssue{std::string(pointer.empty() ? "/" : pointer), std::move(reason)}},
                             StatusCode::kResourceExhausted);
}

Status ParameterOverLimit(std::string_view pointer, std::string_view limit_name, std::int64_t lo,
                          std::string_view what) {
  const LimitInfo* info = FindLimit(limit_name);
  const std::int64_t limit = info != nullptr ? ActiveLimits().*(info->field) : 0;
  std::string reason;
  if (!what.empty()) {
    reason += what;
    reason += ' ';
  }
  reason += "must be from " + std::to_string(lo) + " to " + std::to_string(limit) + " (the limit ";
  reason += limit_name;
  reason += ')';
  return Status::FieldError(pointer, reason);
}

Status CheckLimit(std::string_view pointer, std::int64_t Limits::*field, double value, std::string_view note) {
  if (value <= static_cast<double>(ActiveLimits().*field)) return Status::Ok();
  return OverLimit(pointer, NameOf(field), value, note);
}

Status CheckScheduleSize(std::size_t soc_layers, std::size_t app_points, std::size_t speed_points) {
  HEVCAL_RETURN_IF_ERROR(CheckLimit("/soc_pct", &Limits::soc_layers, static_cast<double>(soc_layers)));
  const double cells = static_cast<double>(soc_layers) * static_cast<double>(app_points) * static_cast<double>(speed_points);
  return CheckLimit("/soc_pct", &Limits::schedule_cells, cells, "SOC layers × app_pct points × speed_kph points");
}

}  // namespace hevcal
