#include "server/codec/label_profile_json.h"

#include <charconv>
#include <cstdio>

#include "server/codec/json_reader.h"

namespace hevcal::codec {
namespace {

void ReadAddress(ObjectReader& r, const std::string& key, std::optional<std::uint64_t>& out) {
  const Json* j = r.Raw(key);
  if (j == nullptr) return;
  if (j->is_null()) {
    out.reset();
    return;
  }
  if (j->is_number_unsigned() || (j->is_number_integer() && j->get<long long>() >= 0)) {
    out = j->get<std::uint64_t>();
    return;
  }
  if (j->is_string()) {
    const std::string text = j->get<std::string>();
    std::uint64_t value = 0;
    if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
      const char* begin = text.data() + 2;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(begin, end, value, 16);
      if (ec == std::errc() && ptr == end) {
        out = value;
        return;
      }
    }
  }
  r.Fail(key, "expected an address: \"0x\" and hex digits, or an integer >= 0");
}

void ReadEncoding(ObjectReader& r, Encoding& e) {
  if (r.Has("type")) {
    const std::string name = r.String("type");
    if (const auto type = ParseEcuType(name)) {
      e.type = *type;
    } else if (r.ok()) {
      r.Fail("type", "'" + name + "' is not one of UBYTE, SBYTE, UWORD, SWORD, ULONG, SLONG, FLOAT32_IEEE, FLOAT64_IEEE");
    }
  }
  const Json* conversion = r.Raw("conversion");
  if (conversion == nullptr) return;
  if (conversion->is_string()) {
    if (conversion->get<std::string>() == "identity") {
      e.conversion = {};
    } else {
      r.Fail("conversion", "expected \"identity\" or {\"factor\", \"offset\", \"unit\"}");
    }
    return;
  }
  r.Object("conversion", false, [&](ObjectReader& c) {
    e.conversion.factor = c.NumberOr("factor", 1.0);
    e.conversion.offset = c.NumberOr("offset", 0.0);
    e.unit = c.StringOr("unit", e.unit);
  });
}

Json AddressJson(const std::optional<std::uint64_t>& address) {
  if (!address) return nullptr;
  char buf[32];
  std::snprintf(buf, sizeof(buf), "0x%08llX", static_cast<unsigned long long>(*address));
  return buf;
}

Json EncodingJson(const Encoding& e) {
  return {{"type", EcuTypeName(e.type)},
          {"conversion", {{"factor", e.conversion.factor}, {"offset", e.conversion.offset}, {"unit", e.unit}}}};
}

Json AxisJson(const AxisProfile& a) {
  Json j = EncodingJson(a.encoding);
  j["shared"] = a.shared;
  j["label"] = a.label;
  j["long_name"] = a.long_name;
  j["address"] = AddressJson(a.address);
  return j;
}

Json TableJson(const TableProfile& t) {
  Json j = EncodingJson(t.encoding);
  j["label"] = t.label;
  j["long_name"] = t.long_name;
  j["address"] = AddressJson(t.address);
  return j;
}

}  // namespace

Result<LabelProfile> LabelProfileFromJson(const Json& j) {
  LabelProfile p = DefaultLabelProfile();
  p.description.clear();
  ObjectReader r(j, "");
  const std::string kind = r.String("kind");
  if (r.ok() && kind != "label_profile") r.Fail("kind", "expected \"label_profile\", got \"" + kind + "\"");
  p.name = r.StringOr("name", p.name);
  p.description = r.StringOr("description", p.description);
  if (r.Has("shift_line_layout")) {
    const std::string layout = r.String("shift_line_layout");
    if (layout == "curve_per_layer") {
      p.shift_line_layout = ShiftLineLayout::kCurvePerLayer;
    } else if (layout == "map_per_line") {
      p.shift_line_layout = ShiftLineLayout::kMapPerLine;
    } else if (r.ok()) {
      r.Fail("shift_line_layout", "expected \"curve_per_layer\" or \"map_per_line\"");
    }
  }
  p.never_shift_kph = r.NumberOr("never_shift_kph", p.never_shift_kph);
  if (r.Has("precision")) {
    const std::string precision = r.String("precision");
    if (precision == "default") {
      p.precision = Precision::kDefault;
    } else if (precision == "full") {
      p.precision = Precision::kFull;
    } else if (r.ok()) {
      r.Fail("precision", "expected \"default\" or \"full\"");
    }
  }
  r.Object("functions", false, [&](ObjectReader& f) {
    p.shift_function = f.StringOr("shift", p.shift_function);
    p.param_function = f.StringOr("params", p.param_function);
  });
  r.Object("memory", false, [&](ObjectReader& m) {
    ReadAddress(m, "base_address", p.base_address);
    if (m.Has("byte_order")) {
      const std::string order = m.String("byte_order");
      if (order == "little_endian") {
        p.byte_order = ByteOrder::kLittleEndian;
      } else if (order == "big_endian") {
        p.byte_order = ByteOrder::kBigEndian;
      } else if (m.ok()) {
        m.Fail("byte_order", "expected \"little_endian\" or \"big_endian\"");
      }
    }
  });
  p.c_prefix = r.StringOr("c_prefix", p.c_prefix);
  r.Object("axes", false, [&](ObjectReader& axes) {
    for (auto& [key, axis] : {std::pair<const char*, AxisProfile*>{"app", &p.app}, {"speed", &p.speed}, {"soc", &p.soc}}) {
      AxisProfile* target = axis;
      axes.Object(key, false, [&](ObjectReader& a) {
        target->shared = a.BoolOr("shared", target->shared);
        target->label = a.StringOr("label", target->label);
        target->long_name = a.StringOr("long_name", target->long_name);
        ReadEncoding(a, target->encoding);
        ReadAddress(a, "address", target->address);
      });
    }
  });
  r.Object("tables", false, [&](ObjectReader& tables) {
    for (auto& [key, table] : {std::pair<const char*, TableProfile*>{"gear_map", &p.gear_map},
                               {"upshift", &p.upshift}, {"downshift", &p.downshift}}) {
      TableProfile* target = table;
      tables.Object(key, false, [&](ObjectReader& t) {
        target->label = t.StringOr("label", target->label);
        target->long_name = t.StringOr("long_name", target->long_name);
        ReadEncoding(t, target->encoding);
        ReadAddress(t, "address", target->address);
      });
    }
  });
  r.Object("default_parameter", false, [&](ObjectReader& d) { ReadEncoding(d, p.default_parameter); });
  if (const Json* params = r.Raw("parameters"); params != nullptr) {
    if (!params->is_object()) {
      r.Fail("parameters", "expected an object of parameter entries, got " + JsonTypeName(*params));
    } else {
      for (const auto& [name, entry] : params->items()) {
        ParameterProfile param;
        param.encoding = p.default_parameter;
        ObjectReader e(entry, "/parameters/" + PointerEscape(name));
        param.label = e.StringOr("label", "");
        param.long_name = e.StringOr("long_name", "");
        ReadEncoding(e, param.encoding);
        ReadAddress(e, "address", param.address);
        r.FailStatus(e.Finish());
        p.parameters[name] = std::move(param);
      }
    }
  }
  if (r.Has("other_parameters")) {
    const std::string other = r.String("other_parameters");
    if (other == "include" || other == "omit") {
      p.omit_other_parameters = other == "omit";
    } else if (r.ok()) {
      r.Fail("other_parameters", "expected \"include\" or \"omit\"");
    }
  }
  HEVCAL_RETURN_IF_ERROR(r.Finish());
  HEVCAL_RETURN_IF_ERROR(ValidateLabelProfile(p));
  return p;
}

Json LabelProfileToJson(const LabelProfile& p) {
  Json params = Json::object();
  for (const auto& [name, param] : p.parameters) {
    Json e = EncodingJson(param.encoding);
    e["label"] = param.label;
    e["long_name"] = param.long_name;
    e["address"] = AddressJson(param.address);
    params[name] = std::move(e);
  }
  Json memory = {{"byte_order", p.byte_order == ByteOrder::kBigEndian ? "big_endian" : "little_endian"}};
  memory["base_address"] = AddressJson(p.base_address);
  return {{"kind", "label_profile"},
          {"name", p.name},
          {"description", p.description},
          {"shift_line_layout", p.shift_line_layout == ShiftLineLayout::kMapPerLine ? "map_per_line" : "curve_per_layer"},
          {"never_shift_kph", p.never_shift_kph},
          {"precision", p.precision == Precision::kFull ? "full" : "default"},
          {"functions", {{"shift", p.shift_function}, {"params", p.param_function}}},
          {"memory", memory},
          {"c_prefix", p.c_prefix},
          {"axes", {{"app", AxisJson(p.app)}, {"speed", AxisJson(p.speed)}, {"soc", AxisJson(p.soc)}}},
          {"tables",
           {{"gear_map", TableJson(p.gear_map)}, {"upshift", TableJson(p.upshift)}, {"downshift", TableJson(p.downshift)}}},
          {"parameters", params},
          {"default_parameter", EncodingJson(p.default_parameter)},
          {"other_parameters", p.omit_other_parameters ? "omit" : "include"}};
}

Json LabelProfileSchema() {
  Json types = Json::array();
  for (EcuType t : {EcuType::kUbyte, EcuType::kSbyte, EcuType::kUword, EcuType::kSword, EcuType::kUlong,
                    EcuType::kSlong, EcuType::kFloat32, EcuType::kFloat64}) {
    types.push_back(EcuTypeName(t));
  }
  const Json text = {{"type", "string"}};
  const Json address = {{"oneOf", {{{"type", "string"}, {"pattern", "^0[xX][0-9a-fA-F]+$"}},
                                   {{"type", "integer"}, {"minimum", 0}},
                                   {{"type", "null"}}}}};
  const Json conversion = {
      {"oneOf",
       {{{"const", "identity"}},
        {{"type", "object"},
         {"additionalProperties", false},
         {"properties", {{"factor", {{"type", "number"}}}, {"offset", {{"type", "number"}}}, {"unit", text}}}}}}};
  const auto with_encoding = [&](Json properties) {
    properties["type"] = {{"enum", types}};
    properties["conversion"] = conversion;
    return Json{{"type", "object"}, {"additionalProperties", false}, {"properties", std::move(properties)}};
  };
  const Json axis = with_encoding({{"shared", {{"type", "boolean"}}}, {"label", text}, {"long_name", text},
                                   {"address", address}});
  const Json table = with_encoding({{"label", text}, {"long_name", text}, {"address", address}});
  const Json parameter = with_encoding({{"label", text}, {"long_name", text}, {"address", address}});
  return {{"type", "object"},
          {"description",
           "A label profile (issue 15): ECU labels, data types, conversions, shared axes and the layout of 3-D "
           "shift lines of the dcm, cdfx, a2l, h/c and csv exports. Every field but kind is optional and "
           "defaults to the built-in profile's."},
          {"required", {"kind"}},
          {"additionalProperties", false},
          {"properties",
           {{"kind", {{"const", "label_profile"}}},
            {"name", text},
            {"description", text},
            {"shift_line_layout", {{"enum", {"curve_per_layer", "map_per_line"}}}},
            {"never_shift_kph", {{"type", "number"}}},
            {"precision", {{"enum", {"default", "full"}}}},
            {"functions",
             {{"type", "object"}, {"additionalProperties", false}, {"properties", {{"shift", text}, {"params", text}}}}},
            {"memory",
             {{"type", "object"},
              {"additionalProperties", false},
              {"properties",
               {{"base_address", address}, {"byte_order", {{"enum", {"little_endian", "big_endian"}}}}}}}},
            {"c_prefix", text},
            {"axes",
             {{"type", "object"},
              {"additionalProperties", false},
              {"properties", {{"app", axis}, {"speed", axis}, {"soc", axis}}}}},
            {"tables",
             {{"type", "object"},
              {"additionalProperties", false},
              {"properties", {{"gear_map", table}, {"upshift", table}, {"downshift", table}}}}},
            {"parameters", {{"type", "object"}, {"additionalProperties", parameter}}},
            {"default_parameter", with_encoding(Json::object())},
            {"other_parameters", {{"enum", {"include", "omit"}}}}}}};
}

}  // namespace hevcal::codec
