// ASAM MDF 4.x on-disk facts shared by the reader (mdf4_reader.h) and the writer
// (mdf4_writer.h): block identifiers, the fixed parts of the blocks hevcal reads and writes,
// little-endian field access, and the DZ block's two codings (deflate; transposition +
// deflate). Internal to server/mdf4/.
//
// Every MDF4 block after the 64-byte identification block starts with a 24-byte header:
//   char id[4] ("##DG"), 4 reserved bytes, UINT64 length (the whole block), UINT64 link count
// followed by `link count` INT64 file offsets (0 = NIL) and the block's data section. All
// block fields are little-endian; only channel values may be big-endian.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_MDF4_MDF4_FORMAT_H_
#define HEVCAL_SERVER_MDF4_MDF4_FORMAT_H_

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "core/status.h"

namespace hevcal::mdf4::format {

inline constexpr size_t kIdBlockSize = 64;
inline constexpr size_t kBlockHeaderSize = 24;

// Fixed link counts and data-section sizes (MDF 4.1; 4.2 adds optional trailing links).
inline constexpr uint64_t kHdLinks = 6;    // dg_first, fh_first, ch_first, at_first, ev_first, md_comment
inline constexpr uint64_t kHdData = 32;
inline constexpr uint64_t kFhLinks = 2;    // fh_next, md_comment
inline constexpr uint64_t kFhData = 16;
inline constexpr uint64_t kDgLinks = 4;    // dg_next, cg_first, data, md_comment
inline constexpr uint64_t kDgData = 8;     // rec_id_size + 7 reserved
inline constexpr uint64_t kCgLinks = 6;    // cg_next, cn_first, tx_acq_name, si_acq_source, sr_first, md_comment
inline constexpr uint64_t kCgData = 32;
inline constexpr uint64_t kCnLinks = 8;    // cn_next, composition, tx_name, si_source, cc, data, md_unit, md_comment
inline constexpr uint64_t kCnData = 72;
inline constexpr uint64_t kCcLinks = 4;    // tx_name, md_unit, md_comment, cc_inverse (+ cc_ref[])
inline constexpr uint64_t kCcFixedData = 24;  // type, precision, flags, ref_count, val_count, phy range
inline constexpr uint64_t kHlData = 8;     // flags u16, zip_type u8, 5 reserved
inline constexpr uint64_t kDzFixedData = 24;  // org_block_type[2], zip_type, reserved, zip_parameter u32, org_len, data_len

// cn_type
inline constexpr uint8_t kCnFixedLength = 0;
inline constexpr uint8_t kCnVlsd = 1;
inline constexpr uint8_t kCnMaster = 2;
inline constexpr uint8_t kCnVirtualMaster = 3;
inline constexpr uint8_t kCnSync = 4;
inline constexpr uint8_t kCnMaxLength = 5;
inline constexpr uint8_t kCnVirtualData = 6;
// cn_sync_type
inline constexpr uint8_t kSyncTime = 1;
// cn_data_type
inline constexpr uint8_t kUintLe = 0;
inline constexpr uint8_t kUintBe = 1;
inline constexpr uint8_t kIntLe = 2;
inline constexpr uint8_t kIntBe = 3;
inline constexpr uint8_t kFloatLe = 4;
inline constexpr uint8_t kFloatBe = 5;
// cn_flags
inline constexpr uint32_t kCnAllInvalid = 1u << 0;
inline constexpr uint32_t kCnInvalBitValid = 1u << 1;
// cg_flags
inline constexpr uint16_t kCgVlsd = 1u << 0;
inline constexpr uint16_t kCgRemoteMaster = 1u << 3;  // MDF 4.2
// cc_type
inline constexpr uint8_t kCcIdentity = 0;
inline constexpr uint8_t kCcLinear = 1;
inline constexpr uint8_t kCcRational = 2;
inline constexpr uint8_t kCcTableInterp = 4;
inline constexpr uint8_t kCcTable = 5;
inline constexpr uint8_t kCcRangeTable = 6;
// dz_zip_type
inline constexpr uint8_t kZipDeflate = 0;
inline constexpr uint8_t kZipTransposeDeflate = 1;
// id_unfin_flags bits the reader can live with: 0 = cycle counters of CG/CA not updated,
// 1 = SR cycle counters not updated.
inline constexpr uint16_t kUnfinCycleCounters = 1u << 0;
inline constexpr uint16_t kUnfinSrCounters = 1u << 1;

inline uint64_t U64(const char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}
inline uint32_t U32(const char* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}
inline uint16_t U16(const char* p) {
  return static_cast<uint16_t>(static_cast<unsigned char>(p[0]) | (static_cast<unsigned char>(p[1]) << 8));
}
inline uint8_t U8(const char* p) { return static_cast<uint8_t>(*p); }
inline int16_t I16(const char* p) { return static_cast<int16_t>(U16(p)); }
inline double F64(const char* p) {
  const uint64_t bits = U64(p);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

inline void PutU8(std::string* out, uint8_t v) { out->push_back(static_cast<char>(v)); }
inline void PutU16(std::string* out, uint16_t v) {
  for (int i = 0; i < 2; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
inline void PutU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
inline void PutU64(std::string* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
inline void PutF64(std::string* out, double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  PutU64(out, bits);
}
inline void SetU64(std::string* out, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) (*out)[at + static_cast<size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
}

// "0x1a8": how block offsets appear in messages.
std::string Hex(uint64_t offset);

// zlib (RFC 1950) or, failing that, raw deflate (RFC 1951) data to exactly `expected_bytes`
// bytes; an error when the data is corrupt or inflates to another size.
Result<std::string> Inflate(std::string_view compressed, uint64_t expected_bytes);
// zlib (RFC 1950) at the default level.
Result<std::string> Deflate(std::string_view data);

// DZ zip_type 1: the first (size / columns) · columns bytes read as rows of `columns`
// bytes, stored column by column; the remaining size % columns bytes follow unchanged.
std::string Transpose(std::string_view data, uint32_t columns);
std::string Untranspose(std::string_view data, uint32_t columns);

}  // namespace hevcal::mdf4::format

#endif  // HEVCAL_SERVER_MDF4_MDF4_FORMAT_H_
