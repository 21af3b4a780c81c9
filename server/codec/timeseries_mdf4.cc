#include "server/codec/timeseries_mdf4.h"

#include <cstddef>
#include <vector>

#include "server/codec/run_json.h"
#include "server/mdf4/mdf4_writer.h"

namespace hevcal::codec {

Result<std::string> TimeSeriesToMdf4(std::span<const TimeSeriesRow> rows, const TimeSeriesMdf4Options& options) {
  std::vector<double> time_s;
  time_s.reserve(rows.size());
  for (const TimeSeriesRow& r : rows) time_s.push_back(r.time_s);
  // Channel 0 of TimeSeriesValues() is time_s, the master; "-" (a count or a flag) has no unit.
  const std::span<const TimeSeriesSignal> signals = TimeSeriesSignals();
  std::vector<mdf4::WriteChannel> channels;
  for (std::size_t i = 1; i < kTimeSeriesNumericSignals; ++i) {
    const TimeSeriesSignal& s = signals[i];
    channels.push_back({std::string(s.name), s.unit == "-" ? "" : std::string(s.unit), "", {}});
    channels.back().values.reserve(rows.size());
  }
  for (const TimeSeriesRow& r : rows) {
    const auto values = TimeSeriesValues(r);
    for (std::size_t i = 1; i < values.size(); ++i) channels[i - 1].values.push_back(values[i]);
  }
  mdf4::WriteChannel mode{"mode", "", "", {}};
  for (int m = 0; m <= static_cast<int>(StepMode::kBrake); ++m) {
    mode.comment += (m ? ", " : "") + std::to_string(m) + " " + std::string(StepModeName(static_cast<StepMode>(m)));
  }
  for (const TimeSeriesRow& r : rows) mode.values.push_back(static_cast<double>(r.mode));
  channels.push_back(std::move(mode));
  mdf4::WriteOptions o;
  o.compress = options.compress;
  o.master_name = "time";
  o.acquisition_name = "hevcal time series";
  o.comment = options.comment;
  o.start_time_ns = options.start_time_ns;
  return mdf4::WriteMdf4(time_s, channels, o);
}

}  // namespace hevcal::codec
