#include "server/mdf4/mdf4_writer.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "server/mdf4/mdf4_format.h"

namespace hevcal::mdf4 {
namespace {

using namespace format;  // NOLINT(google-build-using-namespace): the format's own constants

std::string EscapeXml(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Appends blocks at 8-byte aligned offsets; links are patched once their targets exist.
class Builder {
 public:
  Builder() { out_.reserve(4096); }

  // Appends a block; returns its offset. `links` holds the link values known now (0 for
  // those patched later with SetLink).
  uint64_t Add(std::string_view id, const std::vector<uint64_t>& links, std::string_view data) {
    Align();
    const uint64_t at = out_.size();
    const uint64_t length = kBlockHeaderSize + 8 * links.size() + data.size();
    out_ += "##";
    out_ += id;
    PutU32(&out_, 0);
    PutU64(&out_, length);
    PutU64(&out_, links.size());
    for (uint64_t l : links) PutU64(&out_, l);
    out_.append(data);
    return at;
  }
  void SetLink(uint64_t block, int index, uint64_t target) {
    SetU64(&out_, block + kBlockHeaderSize + 8 * static_cast<uint64_t>(index), target);
  }
  // A TX block (zero-terminated UTF-8, padded to 8 bytes); 0 for an empty text.
  uint64_t Text(std::string_view text, bool empty_is_nil = true) {
    if (text.empty() && empty_is_nil) return 0;
    std::string data(text);
    data.push_back('\0');
    while (data.size() % 8 != 0) data.push_back('\0');
    return Add("TX", {}, data);
  }
  uint64_t Markup(std::string_view xml) {
    std::string data(xml);
    data.push_back('\0');
    while (data.size() % 8 != 0) data.push_back('\0');
    return Add("MD", {}, data);
  }
  std::string& bytes() { return out_; }

 private:
  void Align() {
    while (out_.size() % 8 != 0) out_.push_back('\0');
  }
  std::string out_;
};

std::string IdBlock() {
  std::string id = "MDF     4.10    hevcal  ";
  id.append(4, '\0');        // id_reserved1
  PutU16(&id, 410);          // id_ver
  id.append(30, '\0');       // id_reserved2
  PutU16(&id, 0);            // id_unfin_flags
  PutU16(&id, 0);            // id_custom_unfin_flags
  return id;
}

std::string ChannelData(uint8_t type, uint8_t sync, uint32_t byte_offset) {
  std::string d;
  PutU8(&d, type);
  PutU8(&d, sync);
  PutU8(&d, kFloatLe);
  PutU8(&d, 0);             // bit offset
  PutU32(&d, byte_offset);
  PutU32(&d, 64);           // bit count
  PutU32(&d, 0);            // flags
  PutU32(&d, 0);            // invalidation bit position
  PutU8(&d, 0);             // precision
  PutU8(&d, 0);             // reserved
  PutU16(&d, 0);            // attachment count
  for (int i = 0; i < 6; ++i) PutF64(&d, 0.0);  // value range and limits (flags say unused)
  return d;
}

}  // namespace

Result<std::string> WriteMdf4(std::span<const double> time_s, std::span<const WriteChannel> channels,
                              const WriteOptions& options) {
  const size_t n = time_s.size();
  std::set<std::string> names{options.master_name};
  if (options.master_name.empty()) return Status::InvalidArgument("MDF4 writer: the master channel needs a name");
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(time_s[i])) {
      return Status::InvalidArgument("MDF4 writer: time sample " + std::to_string(i) + " is not finite");
    }
  }
  for (size_t c = 0; c < channels.size(); ++c) {
    const WriteChannel& ch = channels[c];
    if (ch.name.empty()) return Status::InvalidArgument("MDF4 writer: channel " + std::to_string(c) + " has no name");
    if (!names.insert(ch.name).second) {
      return Status::InvalidArgument("MDF4 writer: channel name '" + ch.name + "' is used twice");
    }
    if (ch.values.size() != n) {
      return Status::InvalidArgument("MDF4 writer: channel '" + ch.name + "' has " + std::to_string(ch.values.size()) +
                                     " values for " + std::to_string(n) + " time samples");
    }
  }
  const uint64_t record_size = 8 * (channels.size() + 1);
  if (record_size > 0xffffffffu) return Status::InvalidArgument("MDF4 writer: too many channels");

  Builder b;
  b.bytes() = IdBlock();

  std::string hd;
  PutU64(&hd, options.start_time_ns);
  PutU16(&hd, 0);  // tz offset
  PutU16(&hd, 0);  // dst offset
  PutU8(&hd, 0);   // time flags: local time offsets not valid, UTC
  PutU8(&hd, 0);   // time class
  PutU8(&hd, 0);   // flags
  PutU8(&hd, 0);   // reserved
  PutF64(&hd, 0);  // start angle
  PutF64(&hd, 0);  // start distance
  const uint64_t hd_at = b.Add("HD", {0, 0, 0, 0, 0, 0}, hd);

  if (!options.comment.empty()) {
    b.SetLink(hd_at, 5, b.Markup("<HDcomment><TX>" + EscapeXml(options.comment) + "</TX></HDcomment>"));
  }
  const uint64_t fh_md = b.Markup(
      "<FHcomment><TX>written by hevcal</TX><tool_id>hevcal</tool_id><tool_vendor>hevcal</tool_vendor>"
      "<tool_version>0.1</tool_version></FHcomment>");
  std::string fh;
  PutU64(&fh, options.start_time_ns);
  PutU16(&fh, 0);
  PutU16(&fh, 0);
  PutU8(&fh, 0);
  fh.append(3, '\0');
  b.SetLink(hd_at, 1, b.Add("FH", {0, fh_md}, fh));

  std::string dg;
  PutU8(&dg, 0);  // no record ID
  dg.append(7, '\0');
  const uint64_t dg_at = b.Add("DG", {0, 0, 0, 0}, dg);
  b.SetLink(hd_at, 0, dg_at);

  std::string cg;
  PutU64(&cg, 0);                // record ID
  PutU64(&cg, n);                // cycle count
  PutU16(&cg, 0);                // flags
  PutU16(&cg, 0);                // path separator
  PutU32(&cg, 0);                // reserved
  PutU32(&cg, static_cast<uint32_t>(record_size));
  PutU32(&cg, 0);                // invalidation bytes
  const uint64_t cg_acq = b.Text(options.acquisition_name);
  const uint64_t cg_at = b.Add("CG", {0, 0, cg_acq, 0, 0, 0}, cg);
  b.SetLink(dg_at, 1, cg_at);

  uint64_t previous = 0;
  auto add_channel = [&](const std::string& name, const std::string& unit, const std::string& comment, uint8_t type,
                         uint8_t sync, uint32_t byte_offset) {
    const uint64_t tx_name = b.Text(name);
    const uint64_t tx_unit = b.Text(unit, /*empty_is_nil=*/false);
    const uint64_t tx_comment = b.Text(comment);
    const uint64_t at = b.Add("CN", {0, 0, tx_name, 0, 0, 0, tx_unit, tx_comment}, ChannelData(type, sync, byte_offset));
    if (previous == 0) {
      b.SetLink(cg_at, 1, at);
    } else {
      b.SetLink(previous, 0, at);
    }
    previous = at;
  };
  add_channel(options.master_name, "s", "", kCnMaster, kSyncTime, 0);
  for (size_t c = 0; c < channels.size(); ++c) {
    add_channel(channels[c].name, channels[c].unit, channels[c].comment, kCnFixedLength, 0,
                static_cast<uint32_t>(8 * (c + 1)));
  }

  std::string records;
  records.reserve(static_cast<size_t>(record_size * n));
  for (size_t i = 0; i < n; ++i) {
    PutF64(&records, time_s[i]);
    for (const WriteChannel& ch : channels) PutF64(&records, ch.values[i]);
  }

  if (records.empty()) return std::move(b.bytes());  // no records: dg_data stays NIL
  if (!options.compress) {
    b.SetLink(dg_at, 2, b.Add("DT", {}, records));
    return std::move(b.bytes());
  }
  const uint64_t per_block = std::max<uint64_t>(1, options.records_per_dz) * record_size;
  std::vector<uint64_t> dz_blocks;
  std::vector<uint64_t> offsets;
  for (uint64_t at = 0; at < records.size(); at += per_block) {
    const std::string_view chunk = std::string_view(records).substr(static_cast<size_t>(at), static_cast<size_t>(per_block));
    HEVCAL_ASSIGN_OR_RETURN(const std::string zipped, Deflate(Transpose(chunk, static_cast<uint32_t>(record_size))));
    std::string dz = "DT";
    PutU8(&dz, kZipTransposeDeflate);
    PutU8(&dz, 0);
    PutU32(&dz, static_cast<uint32_t>(record_size));
    PutU64(&dz, chunk.size());
    PutU64(&dz, zipped.size());
    dz += zipped;
    dz_blocks.push_back(b.Add("DZ", {}, dz));
    offsets.push_back(at);
  }
  std::string dl;
  PutU8(&dl, 0);  // flags: offsets listed
  dl.append(3, '\0');
  PutU32(&dl, static_cast<uint32_t>(dz_blocks.size()));
  for (uint64_t o : offsets) PutU64(&dl, o);
  std::vector<uint64_t> dl_links{0};
  dl_links.insert(dl_links.end(), dz_blocks.begin(), dz_blocks.end());
  const uint64_t dl_at = b.Add("DL", dl_links, dl);
  std::string hl;
  PutU16(&hl, 0);
  PutU8(&hl, kZipTransposeDeflate);
  hl.append(5, '\0');
  b.SetLink(dg_at, 2, b.Add("HL", {dl_at}, hl));
  return std::move(b.bytes());
}

}  // namespace hevcal::mdf4
