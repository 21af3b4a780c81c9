#include "server/codec/timeseries_mdf4.h"

#include <vector>

#include "server/codec/run_json.h"
#include "server/mdf4/mdf4_writer.h"

namespace hevcal::codec {

Result<std::string> TimeSeriesToMdf4(std::span<const TimeSeriesRow> rows, const TimeSeriesMdf4Options& options) {
  std::vector<double> time_s;
  time_s.reserve(rows.size());
  for (const TimeSeriesRow& r : rows) time_s.push_back(r.time_s);
  std::vector<mdf4::WriteChannel> channels;
  for (const TimeSeriesColumn& c : TimeSeriesColumns()) {
    if (c.name == "time_s") continue;
    mdf4::WriteChannel ch{std::string(c.name), std::string(c.unit), "", {}};
    ch.values.reserve(rows.size());
    for (const TimeSeriesRow& r : rows) ch.values.push_back(c.value(r));
    channels.push_back(std::move(ch));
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
