// A reader for ASAM MDF 4.0–4.2 measurement files (.mf4) as INCA, CANape, asammdf and
// test-cell automation write them, written from the published block layouts.
//
// What is read:
// - ID (versions 4.00–4.2x; MDF 3 is refused), HD, the DG list, each DG's CG, each CG's CN
//   list with their TX names, units (TX, or the <TX> text of an MD block, from the CN or
//   else its CC), comments (TX or MD) and SI source names. FH, AT, EV, CH and SR blocks
//   are skipped.
// - Sorted data groups: one channel group per data group; a record-ID prefix
//   (dg_rec_id_size 1, 2, 4 or 8) is skipped. Record layout:
//   [record ID][cg_data_bytes][cg_inval_bytes].
// - Data as one DT, a DL chain of DT/DZ blocks, an HL + DL chain of DZ blocks, or one DZ
//   (zip_type 0 = deflate, 1 = transposition + deflate; zlib or raw deflate streams).
// - Values: unsigned and signed integers of 1–64 bits at any bit offset (little- and
//   big-endian: the bytes that hold the value read as one integer in the channel's byte
//   order, shifted right by cn_bit_offset and masked to cn_bit_count); IEEE floats of
//   16, 32 and 64 bits (either byte order). The invalidation bit (cn_flags bit 1) and
//   "all values invalid" (bit 0) mark samples invalid.
// - Conversions: none/identity (0), linear (1: y = P2·x + P1), rational (2), value to value
//   with (4) and without (5, nearest key) interpolation, value range to value (6).
// - The time master of each group: cn_type 2 (master) or 3 (virtual master: the record
//   index through the conversion) with cn_sync_type 1 (time), in seconds. cn_type 6
//   (virtual data) channels are the record index through their conversion.
//
// What is refused, naming the block type and file offset:
// - Whole file (an error from ParseMdf4): not MDF, MDF 3, an unfinished file other than
//   stale cycle counters (then the counts come from the data size), a block that lies
//   outside the file or is not the type its link promises, a link loop, data shorter than
//   the cycle count says, decoded data larger than ReadOptions::max_decoded_bytes, and a
//   file in which no group could be read (the first reason is given).
// - One group or one channel (listed in File::unsupported; ParseMdf4 still succeeds and
//   File::Find names the reason when such a channel is asked for): unsorted data groups
//   (several CGs, or a VLSD CG), remote masters, masters that are not time, VLSD and
//   synchronization channels, structures and arrays (cn_composition), strings, byte
//   arrays, MIME and CANopen types, other conversions (algebraic, text), DV/DI/RD/SD data
//   in a data group's data link.
//
// Safe on any input: every offset and length is checked against the file; no allocation is
// larger than the file or max_decoded_bytes; lists are walked with a visited set.
//
// Free functions and value types; thread-safe.
#ifndef HEVCAL_SERVER_MDF4_MDF4_READER_H_
#define HEVCAL_SERVER_MDF4_MDF4_READER_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace hevcal::mdf4 {

struct ReadOptions {
  // Largest total of record bytes decoded from DZ blocks or concatenated from DL lists.
  uint64_t max_decoded_bytes = uint64_t{1} << 30;
};

struct Channel {
  std::string name;
  std::string unit;
  std::string comment;
  std::string source;              // the SI block's name, if any
  uint64_t block_offset = 0;       // its CNBLOCK
  std::vector<double> values;      // physical values, one per record
  std::vector<uint8_t> invalid;    // 1 = the sample is invalid; empty when all are valid
  bool valid(size_t i) const { return invalid.empty() || invalid[i] == 0; }
};

struct ChannelGroup {
  int data_group = 0;              // 0-based position in the DG list
  uint64_t dg_offset = 0;
  uint64_t cg_offset = 0;
  std::string acquisition_name;
  std::string master_name;         // the time master's name ("time", "t")
  std::vector<double> time_s;      // the master's values, one per record
  std::vector<Channel> channels;   // every decoded channel but the master
};

// A group or a channel that was not decoded, and why.
struct Unsupported {
  std::string channel;             // empty for a whole group
  std::string block;               // "DGBLOCK", "CGBLOCK", "CNBLOCK", "CCBLOCK", ...
  uint64_t offset = 0;
  std::string reason;
  // "CNBLOCK at 0x1a0 (channel 'x'): VLSD channels (cn_type 1) are not supported"
  std::string Message() const;
};

struct File {
  int version = 0;                 // id_ver, e.g. 410
  std::string program;             // id_prog, trimmed
  uint64_t start_time_ns = 0;      // hd_start_time_ns
  std::vector<ChannelGroup> groups;
  std::vector<Unsupported> unsupported;

  struct Found {
    const ChannelGroup* group = nullptr;
    const Channel* channel = nullptr;  // nullptr when the name is the group's master
  };
  // The channel named `name`: exact match first, then case-insensitive, then the part
  // before a '\' (INCA's "nmot\ETKC:1"); the first match in file order. kNotFound names
  // the reason when the channel exists but was not decoded, or lists a few channel names.
  Result<Found> Find(std::string_view name) const;
};

// True when `bytes` starts with an MDF identification block ("MDF     ", or "UnFinMF " for a
// file its writer did not finalize).
bool LooksLikeMdf(std::string_view bytes);

Result<File> ParseMdf4(std::string_view bytes, const ReadOptions& options = {});

}  // namespace hevcal::mdf4

#endif  // HEVCAL_SERVER_MDF4_MDF4_READER_H_
