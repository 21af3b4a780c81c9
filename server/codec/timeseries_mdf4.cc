#include "server/codec/timeseries_mdf4.h"

#include <cstddef>
#include <limits>
#include <vector>

#include "server/codec/run_json.h"
#include "server/mdf4/mdf4_writer.h"

namespace hevcal::codec {
namespace {

std::string ModeComment() {
  std::string comment;
  for (int m = 0; m <= static_cast<int>(StepMode::kBrake); ++m) {
    if (m) comment += ", ";
    comment += std::to_string(m) + " " + std::string(StepModeName(static_cast<StepMode>(m)));
  }
  return comment;
}

// The number of a mode name ("ev" -> 1), or NaN for an unknown one.
double ModeNumber(const Json& name) {
  if (!name.is_string()) return std::numeric_limits<double>::quiet_NaN();
  for (int m = 0; m <= static_cast<int>(StepMode::kBrake); ++m) {
    if (StepModeName(static_cast<StepMode>(m)) == name.get<std::string>()) return m;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

Result<std::string> TimeSeriesColumnsToMdf4(const Json& series, const TimeSeriesMdf4Options& options) {
  const auto bad = [] { return Status::DataLoss("time series: expected {\"signals\": [...], \"data\": [[...], ...]}"); };
  if (!series.is_object() || !series.contains("signals") || !series.contains("data")) return bad();
  const Json& signals = series["signals"];
  const Json& data = series["data"];
  if (!signals.is_array() || !data.is_array() || signals.size() != data.size() || signals.empty()) return bad();
  std::vector<double> time_s;
  std::vector<mdf4::WriteChannel> channels;
  for (std::size_t i = 0; i < signals.size(); ++i) {
    if (!signals[i].is_object() || !signals[i].contains("name") || !data[i].is_array()) return bad();
    const std::string name = signals[i].value("name", "");
    const std::string unit = signals[i].value("unit", "");
    const bool mode = name == "mode";
    std::vector<double> values;
    values.reserve(data[i].size());
    for (const Json& v : data[i]) {
      if (mode) {
        values.push_back(ModeNumber(v));
      } else if (v.is_boolean()) {
        values.push_back(v.get<bool>() ? 1.0 : 0.0);
      } else {
        values.push_back(v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN());
      }
    }
    if (i == 0) {
      if (name != "time_s") return Status::DataLoss("time series: the first signal is '" + name + "', not time_s");
      time_s = std::move(values);
      continue;
    }
    // "-" (a count or a flag) has no unit.
    channels.push_back({name, unit == "-" ? "" : unit, mode ? ModeComment() : "", std::move(values)});
  }
  mdf4::WriteOptions o;
  o.compress = options.compress;
  o.master_name = "time";
  o.acquisition_name = options.acquisition_name;
  o.comment = options.comment;
  o.start_time_ns = options.start_time_ns;
  return mdf4::WriteMdf4(time_s, channels, o);
}

Result<std::string> TimeSeriesToMdf4(std::span<const TimeSeriesRow> rows, const TimeSeriesMdf4Options& options) {
  return TimeSeriesColumnsToMdf4(TimeSeriesColumnsJson(rows), options);
}

}  // namespace hevcal::codec
