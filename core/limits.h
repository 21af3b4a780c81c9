// The limits on what one request may ask of the service: sizes of the documents it stores
// and the work of the jobs it starts. One definition (HEVCAL_LIMITS below: name, default,
// unit, meaning) is read by everyone who needs a limit: core validation (axes, tables,
// cycles, schedules, DP), the codecs (early aborts while parsing), the job requests, the
// config file (its "limits" object overrides the defaults; ApplyLimitsJson in
// server/config.h) and the README's limits table (`hevcal limits --markdown` prints it; a
// test checks that README.md holds exactly that text).
//
// A request over a limit is refused before the work or the allocation it would take: sizes
// with kResourceExhausted (HTTP 413), parameters with kInvalidArgument (400), both naming
// the limit, its value and the field ("/time_s: 150000 points is over the limit
// cycle_points = 100000").
//
// ActiveLimits() is what the process applies: the defaults until SetActiveLimits() is
// called, which `hevcal serve` (and the other commands) do once at start-up, before any
// other thread reads them. Thread-safe for readers after that; SetActiveLimits() is not
// safe to call while other threads read (tests use ScopedLimits on one thread).
#ifndef HEVCAL_CORE_LIMITS_H_
#define HEVCAL_CORE_LIMITS_H_

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/status.h"

namespace hevcal {

// X(name, default, unit, meaning)
#define HEVCAL_LIMITS(X)                                                                          \
  X(axis_points, 1001, "points",                                                                  \
    "breakpoints of one table axis: map axes (speed_rpm, torque_nm, soc_pct) and schedule grids " \
    "(app_pct, speed_kph)")                                                                       \
  X(table_cells, 262144, "cells", "values of one 2-D map table (fuel_gps, efficiency): rows × columns") \
  X(soc_layers, 101, "layers", "SOC layers of a 3-D shift schedule (soc_pct of the schedule or its params)") \
  X(schedule_cells, 1000000, "cells", "gear-map cells of one shift schedule: SOC layers × APP points × speed points") \
  X(gears, 32, "gears", "gears of one vehicle (gear_ratios) or shift schedule (gears)")           \
  X(cycle_points, 100000, "points", "points of one drive cycle (time_s)")                         \
  X(cycle_duration_s, 86400, "s", "duration of one drive cycle (last time_s − first)")            \
  X(sweep_columns, 20000, "columns", "calibrations × cycles × initial SOCs of one sweep job")      \
  X(dp_soc_points, 20001, "points", "SOC grid points of one DP run (soc_window_pct / soc_step_pct)") \
  X(dp_memory_mib, 2048, "MiB",                                                                   \
    "estimated memory of one DP run: value function, candidates and boundaries (core/dp.h)")      \
  X(dp_evaluations_millions, 50000, "millions",                                                   \
    "estimated work of one DP run: candidate × SOC-point evaluations of the backward pass")       \
  X(optimizer_evaluations, 10000, "evaluations", "max_evaluations of one optimize job or command; restarts × max_evaluations of a calibrate one") \
  X(job_threads, 64, "threads", "threads one job or command may ask for (DP params, optimize options, calibrate and compare requests)") \
  X(document_bytes, 16777216, "bytes",                                                            \
    "canonical size of one stored document (map, vehicle, cycle, calibration), also one a job stores")

struct Limits {
#define HEVCAL_LIMIT_FIELD_(name, default_value, unit, meaning) std::int64_t name = default_value;
  HEVCAL_LIMITS(HEVCAL_LIMIT_FIELD_)
#undef HEVCAL_LIMIT_FIELD_
};

// One row of the table: the definition and where its value lives in Limits.
struct LimitInfo {
  std::string_view name;
  std::int64_t default_value;
  std::string_view unit;
  std::string_view meaning;
  std::int64_t Limits::*field;
};
std::span<const LimitInfo> LimitTable();
const LimitInfo* FindLimit(std::string_view name);

const Limits& ActiveLimits();
void SetActiveLimits(const Limits& limits);

// Every limit > 0; kInvalidArgument naming the field otherwise ("/limits/cycle_points").
Status ValidateLimits(const Limits& limits);

// The README table: | limit | default | unit | meaning |, one row per limit.
std::string LimitsMarkdownTable();

// The refusal of a size over a limit: kResourceExhausted with the field issue at `pointer`,
// "<pointer>: <value> <unit> is over the limit <name> = <limit>", then " (<note>)" when a
// note says what was counted.
Status OverLimit(std::string_view pointer, std::string_view limit_name, double value, std::string_view note = {});
// The refusal of a parameter over a limit: kInvalidArgument at `pointer`, "<pointer>:
// <what> must be from <lo> to <limit> (the limit <name>)".
Status ParameterOverLimit(std::string_view pointer, std::string_view limit_name, std::int64_t lo,
                          std::string_view what = "");
// OK when value ≤ the limit's active value; else OverLimit().
Status CheckLimit(std::string_view pointer, std::int64_t Limits::*field, double value, std::string_view note = {});

// The SOC layers and gear-map cells of a schedule against soc_layers and schedule_cells
// (at /soc_pct).
Status CheckScheduleSize(std::size_t soc_layers, std::size_t app_points, std::size_t speed_points);

// Sets the active limits for the lifetime of the object and restores the previous ones
// (tests). Thread-compatible.
class ScopedLimits {
 public:
  explicit ScopedLimits(const Limits& limits) : saved_(ActiveLimits()) { SetActiveLimits(limits); }
  ~ScopedLimits() { SetActiveLimits(saved_); }
  ScopedLimits(const ScopedLimits&) = delete;
  ScopedLimits& operator=(const ScopedLimits&) = delete;

 private:
  Limits saved_;
};

}  // namespace hevcal

#endif  // HEVCAL_CORE_LIMITS_H_
