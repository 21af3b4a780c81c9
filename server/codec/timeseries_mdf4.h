// A simulated run's time series as an ASAM MDF 4.10 file (server/mdf4/mdf4_writer.h), for
// INCA, CANape and asammdf users: the time master (s) and one FLOAT64 channel per column
// of the CSV form (server/codec/run_json.h TimeSeriesSignals(): the same names, their
// units as the channels' units), plus "mode" as a number (0 stop, 1 ev, 2 engine,
// 3 assist, 4 charge, 5 regen, 6 brake; the channel comment lists them). The data is
// transposition + deflate compressed (DZ blocks) unless options say otherwise.
//
// Free function; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_TIMESERIES_MDF4_H_
#define HEVCAL_SERVER_CODEC_TIMESERIES_MDF4_H_

#include <cstdint>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "core/simulator.h"
#include "core/status.h"

namespace hevcal::codec {

using Json = nlohmann::json;

struct TimeSeriesMdf4Options {
  bool compress = true;
  std::string acquisition_name = "hevcal time series";  // the channel group's name
  std::string comment;          // the file's HD comment ("run 12: eec2, ux-3d v1, 35 %")
  uint64_t start_time_ns = 0;   // UTC, ns since 1970
};

Result<std::string> TimeSeriesToMdf4(std::span<const TimeSeriesRow> rows, const TimeSeriesMdf4Options& options = {});

// The same from the column JSON (run_json.h TimeSeriesColumnsJson(): {"signals":
// [{"name","unit"}], "data": [[...]]}, time_s first; "mode" names become their numbers,
// booleans 0/1, null NaN), as stored runs keep their time series; the channels follow the
// signals' order. kDataLoss when the JSON is not of that shape.
Result<std::string> TimeSeriesColumnsToMdf4(const Json& series, const TimeSeriesMdf4Options& options = {});

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_TIMESERIES_MDF4_H_
