// Test helper: MDF 4.1 files assembled field by field from the ASAM MDF 4.1 block layouts
// (not with server/mdf4's writer), so that the reader is checked against the
// specification rather than against itself.
#ifndef HEVCAL_TESTS_MDF4_SPEC_BYTES_H_
#define HEVCAL_TESTS_MDF4_SPEC_BYTES_H_

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace hevcal::mdf4::testing {

// Little-endian field writers.
inline void Le(std::string* s, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
inline void Be(std::string* s, uint64_t v, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
inline uint64_t Bits(double d) {
  uint64_t b;
  std::memcpy(&b, &d, 8);
  return b;
}
inline uint32_t Bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}
inline void F64(std::string* s, double d) { Le(s, Bits(d), 8); }

class SpecFile {
 public:
  // The 64-byte IDBLOCK: id_file, id_vers, id_prog, 4 reserved, id_ver, 30 reserved,
  // id_unfin_flags, id_custom_unfin_flags.
  explicit SpecFile(std::string id_vers = "4.10    ", uint16_t id_ver = 410, std::string id_file = "MDF     ",
                    uint16_t unfin_flags = 0) {
    bytes = id_file + id_vers + "spectest";
    bytes.append(4, '\0');
    Le(&bytes, id_ver, 2);
    bytes.append(30, '\0');
    Le(&bytes, unfin_flags, 2);
    Le(&bytes, 0, 2);
  }

  // A block at the next 8-byte boundary: "##ID", 4 reserved, UINT64 length, UINT64 link
  // count, the links, the data. Returns its offset.
  uint64_t Block(const std::string& id, const std::vector<uint64_t>& links, const std::string& data) {
    while (bytes.size() % 8) bytes.push_back('\0');
    const uint64_t at = bytes.size();
    bytes += "##" + id;
    Le(&bytes, 0, 4);
    Le(&bytes, 24 + 8 * links.size() + data.size(), 8);
    Le(&bytes, links.size(), 8);
    for (uint64_t l : links) Le(&bytes, l, 8);
    bytes += data;
    return at;
  }
  void SetLink(uint64_t block, int index, uint64_t target) {
    for (int i = 0; i < 8; ++i) bytes[block + 24 + 8 * index + i] = static_cast<char>((target >> (8 * i)) & 0xff);
  }

  uint64_t Tx(const std::string& text) {
    std::string d = text;
    d.push_back('\0');
    return Block("TX", {}, d);
  }
  uint64_t Md(const std::string& xml) {
    std::string d = xml;
    d.push_back('\0');
    return Block("MD", {}, d);
  }
  // HD: dg_first, fh_first, ch_first, at_first, ev_first, md_comment; start time ns,
  // tz/dst offsets, time flags, time class, flags, reserved, start angle, start distance.
  uint64_t Hd(uint64_t start_ns = 0) {
    std::string d;
    Le(&d, start_ns, 8);
    Le(&d, 0, 2);
    Le(&d, 0, 2);
    Le(&d, 0, 1);
    Le(&d, 0, 1);
    Le(&d, 0, 1);
    Le(&d, 0, 1);
    F64(&d, 0);
    F64(&d, 0);
    return Block("HD", {0, 0, 0, 0, 0, 0}, d);
  }
  // DG: dg_next, cg_first, data, md_comment; rec_id_size, 7 reserved.
  uint64_t Dg(uint8_t rec_id_size = 0) {
    std::string d;
    Le(&d, rec_id_size, 1);
    d.append(7, '\0');
    return Block("DG", {0, 0, 0, 0}, d);
  }
  // CG: cg_next, cn_first, tx_acq_name, si_acq_source, sr_first, md_comment; record_id,
  // cycle_count, flags, path_separator, 4 reserved, data_bytes, inval_bytes.
  uint64_t Cg(uint64_t cycles, uint32_t data_bytes, uint32_t inval_bytes = 0, uint16_t flags = 0,
              uint64_t record_id = 0) {
    std::string d;
    Le(&d, record_id, 8);
    Le(&d, cycles, 8);
    Le(&d, flags, 2);
    Le(&d, 0, 2);
    Le(&d, 0, 4);
    Le(&d, data_bytes, 4);
    Le(&d, inval_bytes, 4);
    return Block("CG", {0, 0, 0, 0, 0, 0}, d);
  }
  struct Cn {
    std::string name;
    uint8_t type = 0;
    uint8_t sync = 0;
    uint8_t data_type = 0;
    uint8_t bit_offset = 0;
    uint32_t byte_offset = 0;
    uint32_t bit_count = 0;
    uint32_t flags = 0;
    uint32_t inval_pos = 0;
    uint64_t cc = 0;
    uint64_t unit = 0;      // a TX or MD block
    uint64_t comment = 0;
  };
  // CN: cn_next, composition, tx_name, si_source, cc_conversion, data, md_unit, md_comment;
  // type, sync, data type, bit offset, byte offset, bit count, flags, inval bit pos,
  // precision, reserved, attachment count, 6 REALs (ranges and limits).
  uint64_t AddCn(const Cn& c) {
    const uint64_t name = Tx(c.name);
    std::string d;
    Le(&d, c.type, 1);
    Le(&d, c.sync, 1);
    Le(&d, c.data_type, 1);
    Le(&d, c.bit_offset, 1);
    Le(&d, c.byte_offset, 4);
    Le(&d, c.bit_count, 4);
    Le(&d, c.flags, 4);
    Le(&d, c.inval_pos, 4);
    Le(&d, 0, 1);
    Le(&d, 0, 1);
    Le(&d, 0, 2);
    for (int i = 0; i < 6; ++i) F64(&d, 0);
    return Block("CN", {0, 0, name, 0, c.cc, 0, c.unit, c.comment}, d);
  }
  // CC: tx_name, md_unit, md_comment, cc_inverse; type, precision, flags, ref count, val
  // count, phy range min/max, values.
  uint64_t Cc(uint8_t type, const std::vector<double>& vals, uint64_t unit = 0) {
    std::string d;
    Le(&d, type, 1);
    Le(&d, 0, 1);
    Le(&d, 0, 2);
    Le(&d, 0, 2);
    Le(&d, vals.size(), 2);
    F64(&d, 0);
    F64(&d, 0);
    for (double v : vals) F64(&d, v);
    return Block("CC", {0, unit, 0, 0}, d);
  }
  // DZ: org block type, zip type, reserved, zip parameter, org data length, data length, data.
  uint64_t Dz(const std::string& original, uint8_t zip_type, uint32_t zip_parameter, bool raw_deflate = false) {
    std::string payload = original;
    if (zip_type == 1) payload = TransposeForTest(original, zip_parameter);
    const std::string zipped = raw_deflate ? RawDeflate(payload) : ZlibDeflate(payload);
    std::string d = "DT";
    Le(&d, zip_type, 1);
    Le(&d, 0, 1);
    Le(&d, zip_parameter, 4);
    Le(&d, original.size(), 8);
    Le(&d, zipped.size(), 8);
    d += zipped;
    return Block("DZ", {}, d);
  }
  // DL: dl_next, dl_data[n]; flags (0: offsets listed), 3 reserved, count, offsets.
  uint64_t Dl(const std::vector<uint64_t>& blocks, const std::vector<uint64_t>& offsets) {
    std::string d;
    Le(&d, 0, 1);
    d.append(3, '\0');
    Le(&d, blocks.size(), 4);
    for (uint64_t o : offsets) Le(&d, o, 8);
    std::vector<uint64_t> links{0};
    links.insert(links.end(), blocks.begin(), blocks.end());
    return Block("DL", links, d);
  }
  // HL: hl_dl_first; flags, zip type, 5 reserved.
  uint64_t Hl(uint64_t dl, uint8_t zip_type) {
    std::string d;
    Le(&d, 0, 2);
    Le(&d, zip_type, 1);
    d.append(5, '\0');
    return Block("HL", {dl}, d);
  }

  // Chains CN blocks into a CG's list.
  void Chain(uint64_t cg, const std::vector<uint64_t>& cns) {
    SetLink(cg, 1, cns.front());
    for (size_t i = 1; i < cns.size(); ++i) SetLink(cns[i - 1], 0, cns[i]);
  }

  static std::string TransposeForTest(const std::string& in, uint32_t columns) {
    const size_t rows = in.size() / columns;
    std::string out = in;
    for (size_t r = 0; r < rows; ++r) {
      for (size_t c = 0; c < columns; ++c) out[c * rows + r] = in[r * columns + c];
    }
    return out;
  }
  static std::string ZlibDeflate(const std::string& in) {
    uLongf size = compressBound(static_cast<uLong>(in.size()));
    std::string out(size, '\0');
    compress2(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(in.data()),
              static_cast<uLong>(in.size()), 9);
    out.resize(size);
    return out;
  }
  static std::string RawDeflate(const std::string& in) {
    z_stream s{};
    deflateInit2(&s, 9, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY);
    std::string out(deflateBound(&s, static_cast<uLong>(in.size())), '\0');
    s.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
    s.avail_in = static_cast<uInt>(in.size());
    s.next_out = reinterpret_cast<Bytef*>(out.data());
    s.avail_out = static_cast<uInt>(out.size());
    deflate(&s, Z_FINISH);
    out.resize(s.total_out);
    deflateEnd(&s);
    return out;
  }

  std::string bytes;
};

}  // namespace hevcal::mdf4::testing

#endif  // HEVCAL_TESTS_MDF4_SPEC_BYTES_H_
