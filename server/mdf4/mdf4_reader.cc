#include "server/mdf4/mdf4_reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <unordered_set>

#include "server/mdf4/mdf4_format.h"

namespace hevcal::mdf4 {
namespace {

using namespace format;  // NOLINT(google-build-using-namespace): the format's own constants

// Internal convention: a helper that meets a feature this reader does not implement sets
// `refusal_` and returns a Status with code kFailedPrecondition; the caller records it as an
// Unsupported entry and goes on. Any other error is a corrupt file and ends the parse.
constexpr StatusCode kRefused = StatusCode::kFailedPrecondition;

struct BlockView {
  uint64_t offset = 0;
  std::string id;            // "DG"
  uint64_t link_count = 0;
  const char* links = nullptr;
  std::string_view data;     // the data section
  uint64_t Link(uint64_t i) const { return i < link_count ? U64(links + 8 * i) : 0; }
  std::string Name() const { return id + "BLOCK at " + Hex(offset); }
};

struct Conversion {
  uint8_t type = kCcIdentity;
  std::vector<double> vals;

  double Apply(double x) const {
    switch (type) {
      case kCcLinear:
        return vals[1] * x + vals[0];
      case kCcRational:
        return (vals[0] * x * x + vals[1] * x + vals[2]) / (vals[3] * x * x + vals[4] * x + vals[5]);
      case kCcTableInterp:
      case kCcTable:
        return Table(x);
      case kCcRangeTable: {
        const size_t n = (vals.size() - 1) / 3;
        for (size_t i = 0; i < n; ++i) {
          const double lo = vals[3 * i];
          const double hi = vals[3 * i + 1];
          // Integer raw values: [lo, hi]; floating raw values would be [lo, hi) — the
          // closed interval is the common reading and differs only at the upper key.
          if (x >= lo && x <= hi) return vals[3 * i + 2];
        }
        return vals.back();
      }
      default:
        return x;
    }
  }

 private:
  double Table(double x) const {
    const size_t n = vals.size() / 2;
    auto key = [&](size_t i) { return vals[2 * i]; };
    auto val = [&](size_t i) { return vals[2 * i + 1]; };
    if (std::isnan(x)) return x;
    if (x <= key(0)) return val(0);
    if (x >= key(n - 1)) return val(n - 1);
    size_t lo = 0;
    size_t hi = n - 1;
    while (hi - lo > 1) {
      const size_t mid = (lo + hi) / 2;
      (key(mid) <= x ? lo : hi) = mid;
    }
    if (type == kCcTableInterp) {
      const double span = key(hi) - key(lo);
      return span > 0 ? val(lo) + (val(hi) - val(lo)) * (x - key(lo)) / span : val(lo);
    }
    return x - key(lo) <= key(hi) - x ? val(lo) : val(hi);  // nearest key; ties to the lower
  }
};

struct ChannelSpec {
  uint64_t offset = 0;
  std::string name;
  std::string unit;
  std::string comment;
  std::string source;
  uint8_t type = 0;
  uint8_t sync = 0;
  uint8_t data_type = 0;
  uint8_t bit_offset = 0;
  uint32_t byte_offset = 0;
  uint32_t bit_count = 0;
  uint32_t flags = 0;
  uint32_t inval_pos = 0;
  uint64_t composition = 0;
  uint64_t cc_link = 0;
  bool has_unit_link = false;      // cn_md_unit set: it overrides the conversion's unit
};

std::string Printable(std::string_view s) {
  std::string out;
  for (char c : s) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string Trim(std::string_view s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

std::string UnescapeXml(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    const size_t semi = s.find(';', i);
    if (semi == std::string_view::npos || semi - i > 8) {
      out += s[i];
      continue;
    }
    const std::string_view entity = s.substr(i + 1, semi - i - 1);
    if (entity == "amp") out += '&';
    else if (entity == "lt") out += '<';
    else if (entity == "gt") out += '>';
    else if (entity == "quot") out += '"';
    else if (entity == "apos") out += '\'';
    else {
      out += s.substr(i, semi - i + 1);
    }
    i = semi;
  }
  return out;
}

// The text an MD block's XML carries: its first <TX> element, else the text outside tags.
std::string XmlText(std::string_view xml) {
  const size_t open = xml.find("<TX>");
  if (open != std::string_view::npos) {
    const size_t close = xml.find("</TX>", open);
    if (close != std::string_view::npos) return Trim(UnescapeXml(xml.substr(open + 4, close - open - 4)));
  }
  std::string text;
  bool in_tag = false;
  for (char c : xml) {
    if (c == '<') in_tag = true;
    else if (c == '>') in_tag = false;
    else if (!in_tag) text += c;
  }
  return Trim(UnescapeXml(text));
}

double HalfToDouble(uint16_t h) {
  const int sign = (h >> 15) & 1;
  const int exp = (h >> 10) & 0x1f;
  const int frac = h & 0x3ff;
  double v;
  if (exp == 0) {
    v = std::ldexp(frac, -24);
  } else if (exp == 31) {
    v = frac == 0 ? INFINITY : NAN;
  } else {
    v = std::ldexp(frac + 1024, exp - 25);
  }
  return sign ? -v : v;
}

class Reader {
 public:
  Reader(std::string_view bytes, const ReadOptions& options) : bytes_(bytes), options_(options) {}

  Result<File> Run() {
    if (!LooksLikeMdf(bytes_)) {
      return Status::InvalidArgument("not an MDF file (it does not start with the identification 'MDF     ')");
    }
    if (bytes_.size() < kIdBlockSize) return Status::InvalidArgument("IDBLOCK: file shorter than 64 bytes");
    File file;
    file.version = U16(bytes_.data() + 28);
    file.program = Trim(Printable(bytes_.substr(16, 8)));
    const std::string version_text = Trim(Printable(bytes_.substr(8, 8)));
    if (file.version < 400 || file.version >= 500) {
      if (version_text.rfind("3.", 0) == 0 || (file.version >= 300 && file.version < 400)) {
        return Status::InvalidArgument("IDBLOCK: MDF " + version_text +
                                       " files are not supported (MDF 4.0-4.2 are; convert it, e.g. with asammdf)");
      }
      return Status::InvalidArgument("IDBLOCK: unsupported MDF version '" + version_text + "' (id_ver " +
                                     std::to_string(file.version) + ")");
    }
    const uint16_t unfinished = U16(bytes_.data() + 60);
    if (bytes_.substr(0, 8) == "UnFinMF " || unfinished != 0) {
      if ((unfinished & ~(kUnfinCycleCounters | kUnfinSrCounters)) != 0 || U16(bytes_.data() + 62) != 0) {
        return Status::InvalidArgument("IDBLOCK: the file is unfinished (id_unfin_flags " + Hex(unfinished) +
                                       "); finalize it with the tool that wrote it");
      }
      stale_counts_ = (unfinished & kUnfinCycleCounters) != 0;
    }
    HEVCAL_ASSIGN_OR_RETURN(const BlockView hd, Block(kIdBlockSize, "HD", "IDBLOCK's HD"));
    if (hd.data.size() >= 8) file.start_time_ns = U64(hd.data.data());

    std::unordered_set<uint64_t> seen;
    int index = 0;
    for (uint64_t dg_off = hd.Link(0); dg_off != 0; ++index) {
      if (!seen.insert(dg_off).second) return Loop("DG", dg_off);
      HEVCAL_ASSIGN_OR_RETURN(const BlockView dg, Block(dg_off, "DG", "DG list"));
      HEVCAL_RETURN_IF_ERROR(ReadDataGroup(dg, index, &file));
      dg_off = dg.Link(0);
    }
    if (file.groups.empty()) {
      if (!file.unsupported.empty()) return Status::InvalidArgument(file.unsupported.front().Message());
      return Status::InvalidArgument("HDBLOCK at 0x40: the file holds no channel groups");
    }
    return file;
  }

 private:
  static Status Loop(std::string_view id, uint64_t offset) {
    return Status::InvalidArgument(std::string(id) + "BLOCK at " + Hex(offset) + ": the block list loops back to it");
  }

  Status Refuse(std::string block, uint64_t offset, std::string reason) {
    refusal_ = Unsupported{"", std::move(block), offset, std::move(reason)};
    return Status(kRefused, refusal_->Message());
  }

  // The block at `offset`, which must be one of `ids` (e.g. "DT|DZ|DL"); `what` names the
  // link in messages.
  Result<BlockView> Block(uint64_t offset, std::string_view ids, std::string_view what) {
    if (offset < kIdBlockSize || offset > bytes_.size() || bytes_.size() - offset < kBlockHeaderSize) {
      return Status::InvalidArgument(std::string(what) + " link " + Hex(offset) + " points outside the file (" +
                                     std::to_string(bytes_.size()) + " bytes)");
    }
    const char* p = bytes_.data() + offset;
    BlockView b;
    b.offset = offset;
    if (p[0] != '#' || p[1] != '#') {
      return Status::InvalidArgument(std::string(what) + " link " + Hex(offset) + " does not point at a block ('" +
                                     Printable(std::string_view(p, 4)) + "')");
    }
    b.id = std::string(p + 2, 2);
    bool wanted = false;
    for (size_t at = 0; at + 2 <= ids.size(); at += 3) wanted = wanted || ids.substr(at, 2) == b.id;
    if (!wanted) {
      return Status::InvalidArgument(std::string(what) + " link " + Hex(offset) + " points at a ##" +
                                     Printable(b.id) + " block, expected ##" + std::string(ids));
    }
    const uint64_t length = U64(p + 8);
    b.link_count = U64(p + 16);
    if (length < kBlockHeaderSize || length > bytes_.size() - offset) {
      return Status::InvalidArgument(b.Name() + ": block length " + std::to_string(length) +
                                     " runs past the end of the file");
    }
    if (b.link_count > (length - kBlockHeaderSize) / 8) {
      return Status::InvalidArgument(b.Name() + ": " + std::to_string(b.link_count) + " links do not fit its length " +
                                     std::to_string(length));
    }
    b.links = p + kBlockHeaderSize;
    const uint64_t data_at = kBlockHeaderSize + 8 * b.link_count;
    b.data = std::string_view(p + data_at, length - data_at);
    return b;
  }

  Status NeedData(const BlockView& b, uint64_t bytes) {
    if (b.data.size() < bytes) {
      return Status::InvalidArgument(b.Name() + ": data section of " + std::to_string(b.data.size()) +
                                     " bytes, at least " + std::to_string(bytes) + " expected");
    }
    return Status::Ok();
  }

  // A TX or MD block's text ("" for NIL).
  Result<std::string> Text(uint64_t link, std::string_view what) {
    if (link == 0) return std::string();
    HEVCAL_ASSIGN_OR_RETURN(const BlockView b, Block(link, "TX|MD", what));
    std::string_view s = b.data;
    const size_t nul = s.find('\0');
    if (nul != std::string_view::npos) s = s.substr(0, nul);
    return b.id == "MD" ? XmlText(s) : Trim(s);
  }

  Result<ChannelSpec> ReadChannelBlock(uint64_t offset) {
    HEVCAL_ASSIGN_OR_RETURN(const BlockView cn, Block(offset, "CN", "CN list"));
    HEVCAL_RETURN_IF_ERROR(NeedData(cn, kCnData));
    ChannelSpec c;
    c.offset = offset;
    const char* d = cn.data.data();
    c.type = U8(d);
    c.sync = U8(d + 1);
    c.data_type = U8(d + 2);
    c.bit_offset = U8(d + 3);
    c.byte_offset = U32(d + 4);
    c.bit_count = U32(d + 8);
    c.flags = U32(d + 12);
    c.inval_pos = U32(d + 16);
    c.composition = cn.Link(1);
    c.cc_link = cn.Link(4);
    HEVCAL_ASSIGN_OR_RETURN(c.name, Text(cn.Link(2), cn.Name() + " cn_tx_name"));
    if (c.name.empty()) c.name = "(unnamed CN at " + Hex(offset) + ")";
    if (cn.Link(3) != 0) {
      HEVCAL_ASSIGN_OR_RETURN(const BlockView si, Block(cn.Link(3), "SI", cn.Name() + " cn_si_source"));
      HEVCAL_ASSIGN_OR_RETURN(c.source, Text(si.Link(0), si.Name() + " si_tx_name"));
    }
    c.has_unit_link = cn.Link(6) != 0;
    HEVCAL_ASSIGN_OR_RETURN(c.unit, Text(cn.Link(6), cn.Name() + " cn_md_unit"));
    HEVCAL_ASSIGN_OR_RETURN(c.comment, Text(cn.Link(7), cn.Name() + " cn_md_comment"));
    return c;
  }

  // The channel's conversion; sets `unit` from the CC when the CN has none.
  Result<Conversion> ReadConversion(uint64_t link, bool cn_has_unit, std::string* unit) {
    Conversion conv;
    if (link == 0) return conv;
    HEVCAL_ASSIGN_OR_RETURN(const BlockView cc, Block(link, "CC", "cn_cc_conversion"));
    HEVCAL_RETURN_IF_ERROR(NeedData(cc, kCcFixedData));
    const char* d = cc.data.data();
    conv.type = U8(d);
    const uint16_t val_count = U16(d + 6);
    HEVCAL_RETURN_IF_ERROR(NeedData(cc, kCcFixedData + 8ull * val_count));
    conv.vals.resize(val_count);
    for (uint16_t i = 0; i < val_count; ++i) conv.vals[i] = F64(d + kCcFixedData + 8ull * i);
    if (!cn_has_unit) {
      HEVCAL_ASSIGN_OR_RETURN(*unit, Text(cc.Link(1), cc.Name() + " cc_md_unit"));
    }
    auto refuse = [&](const std::string& why) { return Refuse("CC", link, why); };
    for (double v : conv.vals) {
      if (!std::isfinite(v)) return refuse("conversion parameter is not finite");
    }
    switch (conv.type) {
      case kCcIdentity:
        break;
      case kCcLinear:
        if (val_count < 2) return refuse("linear conversion with " + std::to_string(val_count) + " parameters (2 needed)");
        break;
      case kCcRational:
        if (val_count < 6) return refuse("rational conversion with " + std::to_string(val_count) + " parameters (6 needed)");
        break;
      case kCcTableInterp:
      case kCcTable: {
        if (val_count < 2 || val_count % 2 != 0) return refuse("value table with an odd or empty value list");
        for (size_t i = 2; i < conv.vals.size(); i += 2) {
          if (!(conv.vals[i] > conv.vals[i - 2])) return refuse("value table keys do not increase");
        }
        break;
      }
      case kCcRangeTable:
        if (val_count < 1 || val_count % 3 != 1) return refuse("value range table with " + std::to_string(val_count) + " values (3n+1 needed)");
        break;
      case 3:
        return refuse("algebraic (formula) conversions (cc_type 3) are not supported");
      default:
        return refuse("conversion type " + std::to_string(conv.type) +
                      " (to or from text) is not supported; hevcal reads identity, linear, rational and value tables");
    }
    return conv;
  }

  // The record bytes behind a data group's data link: one DT, a DL list of DT/DZ, an HL
  // with its DL list, or one DZ.
  Status GatherData(uint64_t link, std::string* owned, std::string_view* view) {
    *view = {};
    if (link == 0) return Status::Ok();
    HEVCAL_ASSIGN_OR_RETURN(const BlockView b, Block(link, "DT|DZ|DL|HL|DV|DI|LD|RD|SD", "dg_data"));
    if (b.id == "DT") {
      *view = b.data;
      return Status::Ok();
    }
    if (b.id == "DZ") {
      HEVCAL_RETURN_IF_ERROR(AppendDz(b, owned));
      *view = *owned;
      return Status::Ok();
    }
    if (b.id == "DL") {
      HEVCAL_RETURN_IF_ERROR(AppendList(link, owned));
      *view = *owned;
      return Status::Ok();
    }
    if (b.id == "HL") {
      HEVCAL_RETURN_IF_ERROR(NeedData(b, kHlData));
      if (b.Link(0) != 0) HEVCAL_RETURN_IF_ERROR(AppendList(b.Link(0), owned));
      *view = *owned;
      return Status::Ok();
    }
    if (b.id == "DV" || b.id == "DI" || b.id == "LD") {
      return Refuse(b.id, link, "column-oriented data (##" + b.id + ", MDF 4.2) is not supported");
    }
    return Refuse(b.id, link, "a ##" + b.id + " block is not record data");
  }

  Status Budget(const BlockView& b, uint64_t more) {
    if (more > options_.max_decoded_bytes || decoded_ > options_.max_decoded_bytes - more) {
      return Status::InvalidArgument(b.Name() + ": decoded data would exceed " +
                                     std::to_string(options_.max_decoded_bytes) + " bytes");
    }
    decoded_ += more;
    return Status::Ok();
  }

  Status AppendList(uint64_t first, std::string* out) {
    std::unordered_set<uint64_t> seen;
    for (uint64_t off = first; off != 0;) {
      if (!seen.insert(off).second) return Loop("DL", off);
      HEVCAL_ASSIGN_OR_RETURN(const BlockView dl, Block(off, "DL", "data list"));
      HEVCAL_RETURN_IF_ERROR(NeedData(dl, 8));
      const uint32_t count = U32(dl.data.data() + 4);
      if (count > dl.link_count - std::min<uint64_t>(dl.link_count, 1)) {
        return Status::InvalidArgument(dl.Name() + ": dl_count " + std::to_string(count) + " exceeds its " +
                                       std::to_string(dl.link_count) + " links");
      }
      for (uint32_t i = 1; i <= count; ++i) {
        const uint64_t child = dl.Link(i);
        if (child == 0) continue;
        HEVCAL_ASSIGN_OR_RETURN(const BlockView b, Block(child, "DT|DZ|DV|DI|RD|SD", dl.Name() + " dl_data[" + std::to_string(i - 1) + "]"));
        if (b.id == "DT") {
          HEVCAL_RETURN_IF_ERROR(Budget(b, b.data.size()));
          out->append(b.data);
        } else if (b.id == "DZ") {
          HEVCAL_RETURN_IF_ERROR(AppendDz(b, out));
        } else {
          return Refuse(b.id, child, "a ##" + b.id + " block in a data group's data list is not supported");
        }
      }
      off = dl.Link(0);
    }
    return Status::Ok();
  }

  Status AppendDz(const BlockView& dz, std::string* out) {
    HEVCAL_RETURN_IF_ERROR(NeedData(dz, kDzFixedData));
    const char* d = dz.data.data();
    const std::string org(d, 2);
    const uint8_t zip_type = U8(d + 2);
    const uint32_t zip_parameter = U32(d + 4);
    const uint64_t org_length = U64(d + 8);
    const uint64_t data_length = U64(d + 16);
    if (data_length > dz.data.size() - kDzFixedData) {
      return Status::InvalidArgument(dz.Name() + ": dz_data_length " + std::to_string(data_length) +
                                     " runs past the block");
    }
    if (org != "DT") {
      return Refuse("DZ", dz.offset, "compressed ##" + Printable(org) + " data in a data group is not supported");
    }
    if (zip_type != kZipDeflate && zip_type != kZipTransposeDeflate) {
      return Refuse("DZ", dz.offset, "zip type " + std::to_string(zip_type) +
                                         " is not supported (0 = deflate and 1 = transposition + deflate are)");
    }
    // Deflate expands at most ~1032:1; a larger claim is corrupt and must not be allocated.
    if (org_length > data_length * 1032 + 1024) {
      return Status::InvalidArgument(dz.Name() + ": dz_org_data_length " + std::to_string(org_length) +
                                     " is impossible for " + std::to_string(data_length) + " compressed bytes");
    }
    HEVCAL_RETURN_IF_ERROR(Budget(dz, org_length));
    auto inflated = Inflate(dz.data.substr(kDzFixedData, data_length), org_length);
    if (!inflated.ok()) return Status::InvalidArgument(dz.Name() + ": " + inflated.status().message());
    if (zip_type == kZipTransposeDeflate) {
      if (zip_parameter == 0) return Status::InvalidArgument(dz.Name() + ": transposition with 0 columns");
      out->append(Untranspose(*inflated, zip_parameter));
    } else {
      out->append(*inflated);
    }
    return Status::Ok();
  }

  // Records the group as unsupported, with an entry for each of its channels so that Find()
  // can say why a channel is missing.
  void RefuseGroup(File* file, const Unsupported& why, const std::vector<std::string>& channel_names) {
    file->unsupported.push_back(why);
    for (const std::string& name : channel_names) {
      Unsupported u = why;
      u.channel = name;
      file->unsupported.push_back(std::move(u));
    }
  }

  // Channel names of a CG's CN list, for messages about a refused group (best effort).
  std::vector<std::string> ChannelNames(uint64_t cg_off) {
    std::vector<std::string> names;
    auto cg = Block(cg_off, "CG", "dg_cg_first");
    if (!cg.ok()) return names;
    std::unordered_set<uint64_t> seen;
    for (uint64_t off = cg->Link(1); off != 0 && seen.insert(off).second;) {
      auto cn = ReadChannelBlock(off);
      if (!cn.ok()) break;
      names.push_back(cn->name);
      auto block = Block(off, "CN", "CN list");
      off = block.ok() ? block->Link(0) : 0;
    }
    return names;
  }

  Status ReadDataGroup(const BlockView& dg, int index, File* file) {
    HEVCAL_RETURN_IF_ERROR(NeedData(dg, 1));
    const uint8_t rec_id_size = U8(dg.data.data());
    std::vector<uint64_t> cgs;
    std::unordered_set<uint64_t> seen;
    for (uint64_t off = dg.Link(1); off != 0;) {
      if (!seen.insert(off).second) return Loop("CG", off);
      HEVCAL_ASSIGN_OR_RETURN(const BlockView cg, Block(off, "CG", dg.Name() + " CG list"));
      cgs.push_back(off);
      off = cg.Link(0);
    }
    if (cgs.empty()) return Status::Ok();
    if (cgs.size() > 1) {
      std::vector<std::string> names;
      for (uint64_t off : cgs) {
        for (std::string& n : ChannelNames(off)) names.push_back(std::move(n));
      }
      RefuseGroup(file,
                  {"", "DG", dg.offset,
                   "unsorted data group (" + std::to_string(cgs.size()) +
                       " channel groups share its records); sort the file first (e.g. asammdf or the MDF4 tools)"},
                  names);
      return Status::Ok();
    }
    if (rec_id_size != 0 && rec_id_size != 1 && rec_id_size != 2 && rec_id_size != 4 && rec_id_size != 8) {
      return Status::InvalidArgument(dg.Name() + ": dg_rec_id_size " + std::to_string(rec_id_size) +
                                     " (0, 1, 2, 4 or 8 expected)");
    }
    HEVCAL_ASSIGN_OR_RETURN(const BlockView cg, Block(cgs.front(), "CG", dg.Name() + " dg_cg_first"));
    HEVCAL_RETURN_IF_ERROR(NeedData(cg, kCgData));
    const char* d = cg.data.data();
    const uint64_t cycle_count = U64(d + 8);
    const uint16_t cg_flags = U16(d + 16);
    const uint32_t data_bytes = U32(d + 24);
    const uint32_t inval_bytes = U32(d + 28);
    if ((cg_flags & kCgVlsd) != 0) {
      RefuseGroup(file, {"", "CG", cg.offset, "VLSD channel group (variable-length signal data)"}, {});
      return Status::Ok();
    }
    if ((cg_flags & kCgRemoteMaster) != 0) {
      RefuseGroup(file, {"", "CG", cg.offset, "remote master (the time channel lives in another group)"},
                  ChannelNames(cg.offset));
      return Status::Ok();
    }

    ChannelGroup group;
    group.data_group = index;
    group.dg_offset = dg.offset;
    group.cg_offset = cg.offset;
    HEVCAL_ASSIGN_OR_RETURN(group.acquisition_name, Text(cg.Link(2), cg.Name() + " cg_tx_acq_name"));

    std::vector<ChannelSpec> specs;
    std::unordered_set<uint64_t> seen_cn;
    for (uint64_t off = cg.Link(1); off != 0;) {
      if (!seen_cn.insert(off).second) return Loop("CN", off);
      HEVCAL_ASSIGN_OR_RETURN(ChannelSpec spec, ReadChannelBlock(off));
      specs.push_back(std::move(spec));
      HEVCAL_ASSIGN_OR_RETURN(const BlockView cn, Block(off, "CN", "CN list"));
      off = cn.Link(0);
    }
    int master = -1;
    for (size_t i = 0; i < specs.size() && master < 0; ++i) {
      if (specs[i].type == kCnMaster || specs[i].type == kCnVirtualMaster) master = static_cast<int>(i);
    }
    std::vector<std::string> names;
    for (const ChannelSpec& s : specs) names.push_back(s.name);
    if (master < 0) {
      RefuseGroup(file, {"", "CG", cg.offset, "no master (time) channel in the group"}, names);
      return Status::Ok();
    }
    if (specs[static_cast<size_t>(master)].sync != kSyncTime) {
      RefuseGroup(file,
                  {"", "CN", specs[static_cast<size_t>(master)].offset,
                   "the master channel '" + specs[static_cast<size_t>(master)].name + "' has sync type " +
                       std::to_string(specs[static_cast<size_t>(master)].sync) + " (1 = time is needed)"},
                  names);
      return Status::Ok();
    }

    const uint64_t record_size = uint64_t{rec_id_size} + data_bytes + inval_bytes;
    std::string owned;
    std::string_view records;
    {
      Status s = GatherData(dg.Link(2), &owned, &records);
      if (!s.ok()) {
        if (s.code() != kRefused) return s;
        RefuseGroup(file, *refusal_, names);
        return Status::Ok();
      }
    }
    uint64_t n = cycle_count;
    if (record_size == 0) {
      // Only virtual channels: the count alone says how many records there are.
      if (n > options_.max_decoded_bytes / 8) {
        return Status::InvalidArgument(cg.Name() + ": " + std::to_string(n) + " virtual records are too many");
      }
    } else if (stale_counts_) {
      n = records.size() / record_size;
    } else if (n > records.size() / record_size) {
      return Status::InvalidArgument(dg.Name() + ": its data holds " + std::to_string(records.size() / record_size) +
                                     " records of " + std::to_string(record_size) + " bytes, " + cg.Name() +
                                     " says " + std::to_string(n));
    }

    for (size_t i = 0; i < specs.size(); ++i) {
      ChannelSpec& spec = specs[i];
      auto conv = ReadConversion(spec.cc_link, spec.has_unit_link, &spec.unit);
      if (!conv.ok()) {
        if (conv.status().code() != kRefused) return conv.status();
        if (static_cast<int>(i) == master) {
          RefuseGroup(file, *refusal_, names);
          return Status::Ok();
        }
        Unsupported u = *refusal_;
        u.channel = spec.name;
        file->unsupported.push_back(std::move(u));
        continue;
      }
      Channel channel;
      std::string why = Decode(spec, *conv, records, n, rec_id_size, data_bytes, inval_bytes, &channel);
      if (!why.empty()) {
        if (static_cast<int>(i) == master) {
          RefuseGroup(file, {"", "CN", spec.offset, why}, names);
          return Status::Ok();
        }
        file->unsupported.push_back({spec.name, "CN", spec.offset, why});
        continue;
      }
      if (static_cast<int>(i) == master) {
        group.master_name = spec.name;
        group.time_s = std::move(channel.values);
      } else {
        group.channels.push_back(std::move(channel));
      }
    }
    file->groups.push_back(std::move(group));
    return Status::Ok();
  }

  // Decodes one channel's n values; returns why it cannot be, or "".
  std::string Decode(const ChannelSpec& s, const Conversion& conv, std::string_view records, uint64_t n,
                     uint8_t rec_id_size, uint32_t data_bytes, uint32_t inval_bytes, Channel* out) {
    out->name = s.name;
    out->unit = s.unit;
    out->comment = s.comment;
    out->source = s.source;
    out->block_offset = s.offset;
    if (s.composition != 0) return "structures and arrays (cn_composition) are not supported";
    switch (s.type) {
      case kCnVlsd:
        return "VLSD channels (cn_type 1, variable-length signal data) are not supported";
      case kCnSync:
        return "synchronization channels (cn_type 4) are not supported";
      case kCnFixedLength:
      case kCnMaster:
      case kCnVirtualMaster:
      case kCnMaxLength:
      case kCnVirtualData:
        break;
      default:
        return "channel type " + std::to_string(s.type) + " is not supported";
    }
    const uint64_t record_size = uint64_t{rec_id_size} + data_bytes + inval_bytes;
    out->values.resize(static_cast<size_t>(n));
    if (s.type == kCnVirtualMaster || s.type == kCnVirtualData) {
      for (uint64_t r = 0; r < n; ++r) out->values[r] = conv.Apply(static_cast<double>(r));
    } else {
      if (s.data_type > kFloatBe) {
        static const char* const kNames[] = {"a string (SBC)", "a string (UTF-8)", "a string (UTF-16 LE)",
                                             "a string (UTF-16 BE)", "a byte array", "a MIME sample",
                                             "a MIME stream", "a CANopen date", "a CANopen time"};
        const int k = s.data_type - 6;
        return std::string("data type ") + std::to_string(s.data_type) + " (" +
               (k >= 0 && k < 9 ? kNames[k] : "complex or unknown") + ") is not numeric";
      }
      const bool is_float = s.data_type == kFloatLe || s.data_type == kFloatBe;
      const bool big = s.data_type == kUintBe || s.data_type == kIntBe || s.data_type == kFloatBe;
      const bool is_signed = s.data_type == kIntLe || s.data_type == kIntBe;
      if (is_float) {
        if (s.bit_count != 16 && s.bit_count != 32 && s.bit_count != 64) {
          return "a float of " + std::to_string(s.bit_count) + " bits (16, 32 or 64 expected)";
        }
        if (s.bit_offset != 0) return "a float at bit offset " + std::to_string(s.bit_offset);
      } else if (s.bit_count < 1 || s.bit_count > 64 || s.bit_offset > 7 || s.bit_offset + s.bit_count > 64) {
        return "an integer of " + std::to_string(s.bit_count) + " bits at bit offset " + std::to_string(s.bit_offset) +
               " (1-64 bits within 8 bytes expected)";
      }
      const uint32_t nbytes = (s.bit_offset + s.bit_count + 7) / 8;
      if (uint64_t{s.byte_offset} + nbytes > data_bytes) {
        return "bytes " + std::to_string(s.byte_offset) + "-" + std::to_string(s.byte_offset + nbytes - 1) +
               " lie outside the record's " + std::to_string(data_bytes) + " data bytes";
      }
      const uint64_t mask = s.bit_count >= 64 ? ~uint64_t{0} : (uint64_t{1} << s.bit_count) - 1;
      for (uint64_t r = 0; r < n; ++r) {
        const unsigned char* p =
            reinterpret_cast<const unsigned char*>(records.data() + r * record_size + rec_id_size + s.byte_offset);
        uint64_t raw = 0;
        if (big) {
          for (uint32_t k = 0; k < nbytes; ++k) raw = (raw << 8) | p[k];
        } else {
          for (uint32_t k = nbytes; k-- > 0;) raw = (raw << 8) | p[k];
        }
        raw = (raw >> s.bit_offset) & mask;
        double x;
        if (is_float) {
          if (s.bit_count == 64) {
            std::memcpy(&x, &raw, sizeof x);
          } else if (s.bit_count == 32) {
            const uint32_t bits = static_cast<uint32_t>(raw);
            float f;
            std::memcpy(&f, &bits, sizeof f);
            x = f;
          } else {
            x = HalfToDouble(static_cast<uint16_t>(raw));
          }
        } else if (is_signed) {
          if (s.bit_count < 64 && ((raw >> (s.bit_count - 1)) & 1) != 0) raw |= ~mask;
          x = static_cast<double>(static_cast<int64_t>(raw));
        } else {
          x = static_cast<double>(raw);
        }
        out->values[r] = conv.type == kCcIdentity ? x : conv.Apply(x);
      }
    }
    if ((s.flags & kCnAllInvalid) != 0) {
      out->invalid.assign(static_cast<size_t>(n), 1);
    } else if ((s.flags & kCnInvalBitValid) != 0) {
      if (s.inval_pos / 8 >= inval_bytes) {
        return "invalidation bit " + std::to_string(s.inval_pos) + " lies outside the record's " +
               std::to_string(inval_bytes) + " invalidation bytes";
      }
      out->invalid.assign(static_cast<size_t>(n), 0);
      const uint64_t at = uint64_t{rec_id_size} + data_bytes + s.inval_pos / 8;
      const unsigned bit = s.inval_pos % 8;
      bool any = false;
      for (uint64_t r = 0; r < n; ++r) {
        const uint8_t v = (static_cast<unsigned char>(records[r * record_size + at]) >> bit) & 1u;
        out->invalid[r] = v;
        any = any || v != 0;
      }
      if (!any) out->invalid.clear();
    }
    return "";
  }

  std::string_view bytes_;
  ReadOptions options_;
  uint64_t decoded_ = 0;
  bool stale_counts_ = false;
  std::optional<Unsupported> refusal_;
};

bool NameMatches(std::string_view name, std::string_view wanted, int pass) {
  if (pass == 0) return name == wanted;
  if (pass == 1) return Lower(name) == Lower(wanted);
  const size_t backslash = name.find('\\');
  return backslash != std::string_view::npos && Lower(name.substr(0, backslash)) == Lower(wanted);
}

}  // namespace

std::string Unsupported::Message() const {
  std::string m = block + "BLOCK at " + format::Hex(offset);
  if (!channel.empty()) m += " (channel '" + channel + "')";
  return m + ": " + reason;
}

bool LooksLikeMdf(std::string_view bytes) {
  return bytes.size() >= 8 && (bytes.substr(0, 8) == "MDF     " || bytes.substr(0, 8) == "UnFinMF ");
}

Result<File::Found> File::Find(std::string_view name) const {
  for (int pass = 0; pass < 3; ++pass) {
    for (const ChannelGroup& g : groups) {
      if (NameMatches(g.master_name, name, pass)) return Found{&g, nullptr};
      for (const Channel& c : g.channels) {
        if (NameMatches(c.name, name, pass)) return Found{&g, &c};
      }
    }
  }
  for (int pass = 0; pass < 3; ++pass) {
    for (const Unsupported& u : unsupported) {
      if (!u.channel.empty() && NameMatches(u.channel, name, pass)) return Status::NotFound(u.Message());
    }
  }
  std::string known;
  size_t count = 0;
  for (const ChannelGroup& g : groups) {
    for (const Channel& c : g.channels) {
      if (count < 8) known += (count ? ", " : "") + c.name;
      ++count;
    }
  }
  if (count > 8) known += ", ... (" + std::to_string(count) + " in all)";
  return Status::NotFound("no channel named '" + std::string(name) + "' (channels: " + known + ")");
}

Result<File> ParseMdf4(std::string_view bytes, const ReadOptions& options) {
  Reader reader(bytes, options);
  return reader.Run();
}

}  // namespace hevcal::mdf4
