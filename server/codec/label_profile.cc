#include "server/codec/label_profile.h"

#include <cfloat>
#include <cmath>
#include <set>
#include <vector>

#include "server/codec/json_reader.h"

namespace hevcal::codec {
namespace {

// C99, C++17 (with the alternative tokens) and the ASAP2 keywords hevcal writes or that a
// parser would take for a keyword where an identifier is expected.
constexpr std::string_view kReserved[] = {
    // C99
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else", "enum", "extern",
    "float", "for", "goto", "if", "inline", "int", "long", "register", "restrict", "return", "short", "signed",
    "sizeof", "static", "struct", "switch", "typedef", "union", "unsigned", "void", "volatile", "while", "_Bool",
    "_Complex", "_Imaginary",
    // C++17 beyond C99
    "alignas", "alignof", "and", "and_eq", "asm", "bitand", "bitor", "bool", "catch", "char16_t", "char32_t",
    "class", "compl", "constexpr", "const_cast", "decltype", "delete", "dynamic_cast", "explicit", "export",
    "false", "friend", "mutable", "namespace", "new", "noexcept", "not", "not_eq", "nullptr", "operator", "or",
    "or_eq", "private", "protected", "public", "reinterpret_cast", "static_assert", "static_cast", "template",
    "this", "thread_local", "throw", "true", "try", "typeid", "typename", "using", "virtual", "wchar_t", "xor",
    "xor_eq",
    // ASAP2 keywords and enumerators a label could be mistaken for
    "ASAP2_VERSION", "PROJECT", "HEADER", "MODULE", "MOD_COMMON", "MOD_PAR", "CHARACTERISTIC", "AXIS_PTS",
    "AXIS_DESCR", "COMPU_METHOD", "RECORD_LAYOUT", "FUNCTION", "MEASUREMENT", "VALUE", "CURVE", "MAP", "CUBOID",
    "VAL_BLK", "ASCII", "STD_AXIS", "COM_AXIS", "FIX_AXIS", "RES_AXIS", "CURVE_AXIS", "IDENTICAL", "LINEAR",
    "RAT_FUNC", "FORM", "TAB_INTP", "TAB_NOINTP", "TAB_VERB", "NO_COMPU_METHOD", "NO_INPUT_QUANTITY", "UBYTE",
    "SBYTE", "UWORD", "SWORD", "ULONG", "SLONG", "A_UINT64", "A_INT64", "FLOAT16_IEEE", "FLOAT32_IEEE",
    "FLOAT64_IEEE", "ROW_DIR", "COLUMN_DIR", "DIRECT", "INDEX_INCR", "INDEX_DECR", "MSB_FIRST", "MSB_LAST",
    "AXIS_PTS_REF", "FNC_VALUES", "AXIS_PTS_X", "AXIS_PTS_Y", "DEF_CHARACTERISTIC", "FORMAT", "PHYS_UNIT",
    "COEFFS_LINEAR", "BYTE_ORDER", "END", "KONSERVIERUNG_FORMAT", "FUNKTIONEN", "FESTWERT", "KENNLINIE",
    "KENNFELD"};

bool IsLetter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// A unit or long name: printable ASCII without '"' (DCM, A2L and C strings take it as is).
std::optional<std::string> TextProblem(std::string_view text, size_t max_length) {
  if (text.size() > max_length) return "longer than " + std::to_string(max_length) + " characters";
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) return std::string("not printable ASCII");
    if (c == '"' || c == '\\') return std::string("must not contain '\"' or '\\'");
  }
  return std::nullopt;
}

Status ValidateEncoding(const Encoding& e, const std::string& where) {
  if (!std::isfinite(e.conversion.factor) || e.conversion.factor == 0) {
    return Status::FieldError(where + "/conversion/factor", "must be finite and not 0");
  }
  if (!std::isfinite(e.conversion.offset)) return Status::FieldError(where + "/conversion/offset", "not finite");
  if (auto problem = TextProblem(e.unit, 32)) return Status::FieldError(where + "/conversion/unit", *problem);
  return Status::Ok();
}

Status ValidateLabel(std::string_view label, const std::string& where) {
  if (auto problem = LabelProblem(label)) return Status::FieldError(where, "'" + std::string(label) + "' " + *problem);
  return Status::Ok();
}

Status ValidateAddress(const std::optional<std::uint64_t>& address, const std::string& where) {
  if (address && *address > 0xFFFFFFFFull) return Status::FieldError(where, "must fit 32 bits (0..0xFFFFFFFF)");
  return Status::Ok();
}

// Labels seen so far, with the pointer that made each.
class LabelSet {
 public:
  Status Add(const std::string& label, const std::string& where, const std::string& why = "") {
    const auto [it, inserted] = seen_.emplace(label, where);
    if (inserted) return Status::Ok();
    if (it->second == where) {
      return Status::FieldError(where, "'" + label + "' " + (why.empty() ? "repeats" : why));
    }
    return Status::FieldError(where, "'" + label + "' is also the label of " + it->second);
  }

 private:
  std::map<std::string, std::string> seen_;
};

Status ValidateTable(const TableProfile& t, const std::string& where, bool per_pair, bool per_layer) {
  const std::string unknown = UnknownPlaceholder(t.label);
  if (!unknown.empty()) {
    return Status::FieldError(where + "/label", "unknown placeholder " + unknown +
                                                    " (use {from}, {to}, {soc}, {layer})");
  }
  if (!UnknownPlaceholder(t.long_name).empty()) {
    return Status::FieldError(where + "/long_name", "unknown placeholder " + UnknownPlaceholder(t.long_name));
  }
  const bool has_pair = t.label.find("{from}") != std::string::npos || t.label.find("{to}") != std::string::npos;
  const bool has_layer = t.label.find("{soc}") != std::string::npos || t.label.find("{layer}") != std::string::npos;
  if (per_pair && !has_pair) {
    return Status::FieldError(where + "/label", "'" + t.label + "' repeats for every shift pair: add {from} or {to}");
  }
  if (!per_pair && has_pair) {
    return Status::FieldError(where + "/label", "the gear map has no shift pair: {from} and {to} do not apply");
  }
  if (per_layer && !has_layer) {
    return Status::FieldError(where + "/label",
                              "'" + t.label + "' repeats for every SOC layer: add {layer} or {soc}");
  }
  if (!per_layer && t.label.find("{soc}") != std::string::npos) {
    return Status::FieldError(where + "/label",
                              "map_per_line holds all SOC layers in one map per shift line: {soc} does not apply");
  }
  HEVCAL_RETURN_IF_ERROR(ValidateLabel(ExpandLabel(t.label, 1, 2, "35", "_Soc35"), where + "/label"));
  HEVCAL_RETURN_IF_ERROR(ValidateLabel(ExpandLabel(t.label, 1, 2, "35", ""), where + "/label"));
  if (auto problem = TextProblem(t.long_name, 200)) return Status::FieldError(where + "/long_name", *problem);
  HEVCAL_RETURN_IF_ERROR(ValidateEncoding(t.encoding, where));
  return ValidateAddress(t.address, where + "/address");
}

}  // namespace

std::optional<EcuType> ParseEcuType(std::string_view name) {
  for (EcuType t : {EcuType::kUbyte, EcuType::kSbyte, EcuType::kUword, EcuType::kSword, EcuType::kUlong,
                    EcuType::kSlong, EcuType::kFloat32, EcuType::kFloat64}) {
    if (EcuTypeName(t) == name) return t;
  }
  return std::nullopt;
}

std::string_view EcuTypeName(EcuType type) {
  switch (type) {
    case EcuType::kUbyte: return "UBYTE";
    case EcuType::kSbyte: return "SBYTE";
    case EcuType::kUword: return "UWORD";
    case EcuType::kSword: return "SWORD";
    case EcuType::kUlong: return "ULONG";
    case EcuType::kSlong: return "SLONG";
    case EcuType::kFloat32: return "FLOAT32_IEEE";
    case EcuType::kFloat64: return "FLOAT64_IEEE";
  }
  return "FLOAT64_IEEE";
}

std::string_view EcuTypeCName(EcuType type) {
  switch (type) {
    case EcuType::kUbyte: return "uint8_t";
    case EcuType::kSbyte: return "int8_t";
    case EcuType::kUword: return "uint16_t";
    case EcuType::kSword: return "int16_t";
    case EcuType::kUlong: return "uint32_t";
    case EcuType::kSlong: return "int32_t";
    case EcuType::kFloat32: return "float";
    case EcuType::kFloat64: return "double";
  }
  return "double";
}

int EcuTypeSize(EcuType type) {
  switch (type) {
    case EcuType::kUbyte:
    case EcuType::kSbyte: return 1;
    case EcuType::kUword:
    case EcuType::kSword: return 2;
    case EcuType::kUlong:
    case EcuType::kSlong:
    case EcuType::kFloat32: return 4;
    case EcuType::kFloat64: return 8;
  }
  return 8;
}

bool EcuTypeIsInteger(EcuType type) { return type != EcuType::kFloat32 && type != EcuType::kFloat64; }

double EcuTypeMin(EcuType type) {
  switch (type) {
    case EcuType::kUbyte:
    case EcuType::kUword:
    case EcuType::kUlong: return 0;
    case EcuType::kSbyte: return -128;
    case EcuType::kSword: return -32768;
    case EcuType::kSlong: return -2147483648.0;
    case EcuType::kFloat32: return -FLT_MAX;
    case EcuType::kFloat64: return -DBL_MAX;
  }
  return -DBL_MAX;
}

double EcuTypeMax(EcuType type) {
  switch (type) {
    case EcuType::kUbyte: return 255;
    case EcuType::kSbyte: return 127;
    case EcuType::kUword: return 65535;
    case EcuType::kSword: return 32767;
    case EcuType::kUlong: return 4294967295.0;
    case EcuType::kSlong: return 2147483647.0;
    case EcuType::kFloat32: return FLT_MAX;
    case EcuType::kFloat64: return DBL_MAX;
  }
  return DBL_MAX;
}

const LabelProfile& DefaultLabelProfile() {
  static const LabelProfile kDefault = [] {
    LabelProfile p;
    p.description = "hevcal's own labels, inline axes and FLOAT64_IEEE physical values";
    p.app.encoding.unit = "%";
    p.speed.encoding.unit = "km/h";
    p.soc.encoding.unit = "%";
    p.gear_map.label = "GearMap{layer}";
    p.gear_map.encoding = {EcuType::kUbyte, {}, "-"};
    p.upshift.label = "ShftUp_{from}_{to}{layer}";
    p.upshift.encoding.unit = "km/h";
    p.downshift.label = "ShftDn_{from}_{to}{layer}";
    p.downshift.encoding.unit = "km/h";
    return p;
  }();
  return kDefault;
}

std::optional<std::string> LabelProblem(std::string_view label) {
  if (label.empty()) return std::string("is empty");
  if (label.size() > kMaxLabelLength) return "is longer than " + std::to_string(kMaxLabelLength) + " characters";
  if (!IsLetter(label[0])) return std::string("must start with a letter (C, ASAP2 and CDF SHORT-NAME rules)");
  for (char c : label) {
    if (!IsLetter(c) && !IsDigit(c) && c != '_') {
      return std::string("holds '") + c + "': a label has only letters, digits and '_'";
    }
  }
  if (label.find("__") != std::string_view::npos) return std::string("contains \"__\" (reserved in C and C++)");
  for (std::string_view word : kReserved) {
    if (label == word) return std::string("is a C, C++ or ASAP2 keyword");
  }
  return std::nullopt;
}

std::string ExpandLabel(std::string_view templ, int from, int to, std::string_view soc, std::string_view layer) {
  std::string out;
  for (size_t i = 0; i < templ.size();) {
    auto starts = [&](std::string_view token) { return templ.substr(i, token.size()) == token; };
    if (starts("{from}")) {
      out += std::to_string(from);
      i += 6;
    } else if (starts("{to}")) {
      out += std::to_string(to);
      i += 4;
    } else if (starts("{soc}")) {
      out += soc;
      i += 5;
    } else if (starts("{layer}")) {
      out += layer;
      i += 7;
    } else {
      out.push_back(templ[i]);
      ++i;
    }
  }
  return out;
}

std::string UnknownPlaceholder(std::string_view templ) {
  for (size_t i = 0; i < templ.size(); ++i) {
    if (templ[i] == '}') return "'}'";
    if (templ[i] != '{') continue;
    const size_t end = templ.find('}', i);
    if (end == std::string_view::npos) return "'{'";
    const std::string_view name = templ.substr(i, end - i + 1);
    if (name != "{from}" && name != "{to}" && name != "{soc}" && name != "{layer}") return std::string(name);
    i = end;
  }
  return "";
}

Status ValidateLabelProfile(const LabelProfile& p) {
  if (p.name.empty() || p.name.size() > 64) return Status::FieldError("/name", "must have 1 to 64 characters");
  for (char c : p.name) {
    if (!IsLetter(c) && !IsDigit(c) && c != '_' && c != '-' && c != '.') {
      return Status::FieldError("/name", "only letters, digits, '_', '-' and '.'");
    }
  }
  if (auto problem = TextProblem(p.description, 400)) return Status::FieldError("/description", *problem);
  if (!std::isfinite(p.never_shift_kph) || p.never_shift_kph <= 0) {
    return Status::FieldError("/never_shift_kph", "must be a finite speed > 0");
  }
  HEVCAL_RETURN_IF_ERROR(ValidateLabel(p.shift_function, "/functions/shift"));
  HEVCAL_RETURN_IF_ERROR(ValidateLabel(p.param_function, "/functions/params"));
  if (p.shift_function == p.param_function) {
    return Status::FieldError("/functions/params", "must differ from /functions/shift");
  }
  HEVCAL_RETURN_IF_ERROR(ValidateAddress(p.base_address, "/memory/base_address"));
  if (auto problem = LabelProblem(p.c_prefix)) return Status::FieldError("/c_prefix", "'" + p.c_prefix + "' " + *problem);
  if (p.c_prefix.size() > 32 || p.c_prefix.back() == '_') {
    return Status::FieldError("/c_prefix", "at most 32 characters, not ending in '_' (the exports add one)");
  }

  LabelSet labels;
  const std::pair<const AxisProfile*, const char*> axes[] = {{&p.app, "app"}, {&p.speed, "speed"}, {&p.soc, "soc"}};
  for (const auto& [axis, key] : axes) {
    const std::string where = std::string("/axes/") + key;
    if (axis->shared) {
      HEVCAL_RETURN_IF_ERROR(ValidateLabel(axis->label, where + "/label"));
      HEVCAL_RETURN_IF_ERROR(labels.Add(axis->label, where + "/label"));
    } else if (!axis->label.empty()) {
      return Status::FieldError(where + "/label", "only a shared axis has a label (set \"shared\": true)");
    } else if (axis->address) {
      return Status::FieldError(where + "/address", "only a shared axis is an object with an address");
    }
    if (auto problem = TextProblem(axis->long_name, 200)) return Status::FieldError(where + "/long_name", *problem);
    HEVCAL_RETURN_IF_ERROR(ValidateEncoding(axis->encoding, where));
    HEVCAL_RETURN_IF_ERROR(ValidateAddress(axis->address, where + "/address"));
  }
  // A map's two axes are both shared or both inline (DCM has no mixed map).
  if (p.app.shared != p.speed.shared) {
    return Status::FieldError("/axes/speed/shared", "the gear map's axes (app and speed) are both shared or both inline");
  }
  const bool map_per_line = p.shift_line_layout == ShiftLineLayout::kMapPerLine;
  if (map_per_line && p.soc.shared != p.app.shared) {
    return Status::FieldError("/axes/soc/shared",
                              "with map_per_line the shift maps' axes (app and soc) are both shared or both inline");
  }

  for (const auto& [name, param] : p.parameters) {
    const std::string where = "/parameters/" + PointerEscape(name);
    if (name.empty()) return Status::FieldError("/parameters", "a parameter name is empty");
    if (!param.label.empty()) {
      HEVCAL_RETURN_IF_ERROR(ValidateLabel(param.label, where + "/label"));
      HEVCAL_RETURN_IF_ERROR(labels.Add(param.label, where + "/label"));
    }
    if (auto problem = TextProblem(param.long_name, 200)) return Status::FieldError(where + "/long_name", *problem);
    HEVCAL_RETURN_IF_ERROR(ValidateEncoding(param.encoding, where));
    HEVCAL_RETURN_IF_ERROR(ValidateAddress(param.address, where + "/address"));
  }
  HEVCAL_RETURN_IF_ERROR(ValidateTable(p.gear_map, "/tables/gear_map", false, true));
  HEVCAL_RETURN_IF_ERROR(ValidateTable(p.upshift, "/tables/upshift", true, !map_per_line));
  HEVCAL_RETURN_IF_ERROR(ValidateTable(p.downshift, "/tables/downshift", true, !map_per_line));
  // The templates expanded for a probe schedule (5 gears, three SOC layers and a 2-D one)
  // must give distinct labels.
  for (const auto& [soc_texts, suffix] : {std::pair{std::vector<std::string>{"30", "35p5", "40"}, true},
                                          std::pair{std::vector<std::string>{"35"}, false}}) {
    LabelSet probe = labels;
    for (const std::string& soc : soc_texts) {
      const std::string layer = suffix ? "_Soc" + soc : "";
      HEVCAL_RETURN_IF_ERROR(probe.Add(ExpandLabel(p.gear_map.label, 0, 0, soc, layer), "/tables/gear_map/label",
                                       "repeats for different SOC layers"));
    }
    const std::vector<std::string> line_layers = map_per_line ? std::vector<std::string>{""} : soc_texts;
    for (const std::string& soc : line_layers) {
      const std::string layer = suffix && !map_per_line ? "_Soc" + soc : "";
      for (int k = 1; k < 5; ++k) {
        HEVCAL_RETURN_IF_ERROR(probe.Add(ExpandLabel(p.upshift.label, k, k + 1, soc, layer), "/tables/upshift/label",
                                         "repeats for different shift lines"));
        HEVCAL_RETURN_IF_ERROR(probe.Add(ExpandLabel(p.downshift.label, k + 1, k, soc, layer),
                                         "/tables/downshift/label", "repeats for different shift lines"));
      }
    }
  }

  return ValidateEncoding(p.default_parameter, "/default_parameter");
}

}  // namespace hevcal::codec
