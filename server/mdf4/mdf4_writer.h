// A writer for ASAM MDF 4.10 files (.mf4) of one time-sampled table: what INCA, CANape and
// asammdf open directly.
//
// Layout: ID ("4.10", program "hevcal"), HD (start time; optional comment as MD), one FH
// (an MD <FHcomment> naming the tool), one DG with one CG (acquisition name), a time
// master channel (cn_type 2, sync type time, FLOAT64 LE, unit "s") and one FLOAT64 LE
// channel per column, each with a TX name, a TX unit and, when given, a TX comment; no
// conversions. Records are [time][column 1]...[column n] (8 bytes each, no invalidation
// bytes; a NaN value stays NaN). The data is one DT block, or with `compress` an HL block
// (zip type 1) whose DL lists DZ blocks of at most records_per_dz records, each
// transposition + deflate (zip parameter = record size). Blocks are 8-byte aligned.
//
// Free function; thread-safe.
#ifndef HEVCAL_SERVER_MDF4_MDF4_WRITER_H_
#define HEVCAL_SERVER_MDF4_MDF4_WRITER_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/status.h"

namespace hevcal::mdf4 {

struct WriteChannel {
  std::string name;
  std::string unit;
  std::string comment;
  std::vector<double> values;  // one per time sample
};

struct WriteOptions {
  bool compress = false;              // HL + DL + DZ (transposition + deflate)
  uint64_t records_per_dz = 65536;    // records per DZ block when compressing
  std::string master_name = "time";
  std::string acquisition_name;       // the CG's name (e.g. "run 12 time series")
  std::string comment;                // the HD comment
  uint64_t start_time_ns = 0;         // hd_start_time_ns (UTC, ns since 1970)
};

// kInvalidArgument when a column's length differs from time_s's, a name is empty or
// repeated, or a time is not finite.
Result<std::string> WriteMdf4(std::span<const double> time_s, std::span<const WriteChannel> channels,
                              const WriteOptions& options = {});

}  // namespace hevcal::mdf4

#endif  // HEVCAL_SERVER_MDF4_MDF4_WRITER_H_
