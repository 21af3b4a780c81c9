// Label profiles: the JSON codec (defaults, every field, canonical round trip) and the
// validation errors with their JSON pointers (server/codec/label_profile_json.h).
#include "server/codec/label_profile_json.h"

#include <gtest/gtest.h>

namespace hevcal::codec {
namespace {

using Json = nlohmann::json;

Json Doc(const std::string& patch) {
  Json j = Json::parse(patch);
  j["kind"] = "label_profile";
  return j;
}

std::string PointerOf(const std::string& patch) {
  auto p = LabelProfileFromJson(Doc(patch));
  return p.ok() ? "ok" : p.status().Pointer();
}

TEST(LabelProfileJson, KindAloneIsTheDefaultProfile) {
  auto p = LabelProfileFromJson(Doc("{}"));
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(LabelProfileToJson(*p).dump(), [] {
    LabelProfile d = DefaultLabelProfile();
    d.description.clear();
    return LabelProfileToJson(d).dump();
  }());
  EXPECT_EQ(p->upshift.label, "ShftUp_{from}_{to}{layer}");
  EXPECT_EQ(p->gear_map.encoding.type, EcuType::kUbyte);
  EXPECT_EQ(p->never_shift_kph, 999);
  EXPECT_TRUE(ValidateLabelProfile(DefaultLabelProfile()).ok());
}

TEST(LabelProfileJson, ReadsEveryFieldAndRoundTripsCanonically) {
  const Json j = Doc(R"({"name": "tcu-a", "description": "d", "shift_line_layout": "map_per_line",
    "never_shift_kph": 300, "precision": "full", "functions": {"shift": "S", "params": "P"},
    "memory": {"base_address": "0x8004A000", "byte_order": "big_endian"}, "c_prefix": "tcu",
    "axes": {"app": {"shared": true, "label": "AppAx", "type": "UBYTE", "conversion": {"factor": 0.5, "unit": "pct"}},
             "speed": {"shared": true, "label": "SpdAx", "type": "UWORD", "conversion": {"factor": 0.01}, "address": 4096},
             "soc": {"shared": true, "label": "SocAx"}},
    "tables": {"upshift": {"label": "Up{from}{to}", "type": "SWORD", "conversion": {"factor": 0.1, "offset": -5}},
               "downshift": {"label": "Dn{from}{to}"}, "gear_map": {"label": "G{soc}", "long_name": "gears at {soc}"}},
    "parameters": {"ts_x": {"label": "TsX", "type": "FLOAT32_IEEE", "conversion": "identity"}},
    "default_parameter": {"type": "FLOAT32_IEEE"}, "other_parameters": "omit"})");
  auto p = LabelProfileFromJson(j);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(p->shift_line_layout, ShiftLineLayout::kMapPerLine);
  EXPECT_EQ(p->precision, Precision::kFull);
  EXPECT_EQ(*p->base_address, 0x8004A000u);
  EXPECT_EQ(p->byte_order, ByteOrder::kBigEndian);
  EXPECT_EQ(p->app.encoding.unit, "pct");
  EXPECT_EQ(p->speed.encoding.unit, "km/h");  // kept from the default
  EXPECT_EQ(*p->speed.address, 4096u);
  EXPECT_EQ(p->upshift.encoding.type, EcuType::kSword);
  EXPECT_EQ(p->upshift.encoding.conversion.offset, -5);
  EXPECT_EQ(p->parameters.at("ts_x").encoding.type, EcuType::kFloat32);
  EXPECT_TRUE(p->omit_other_parameters);
  auto again = LabelProfileFromJson(LabelProfileToJson(*p));
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(LabelProfileToJson(*again), LabelProfileToJson(*p));
}

TEST(LabelProfileJson, ErrorsNameTheField) {
  EXPECT_EQ(LabelProfileFromJson(Json::object()).status().Pointer(), "/kind");
  EXPECT_EQ(PointerOf(R"({"shift_line_layout": "cube"})"), "/shift_line_layout");
  EXPECT_EQ(PointerOf(R"({"tables": {"upshift": {"type": "UINT16"}}})"), "/tables/upshift/type");
  EXPECT_EQ(PointerOf(R"({"tables": {"upshift": {"labl": "x"}}})"), "/tables/upshift/labl");
  EXPECT_EQ(PointerOf(R"({"axes": {"app": {"conversion": {"factor": 0}}}})"), "/axes/app/conversion/factor");
  EXPECT_EQ(PointerOf(R"({"memory": {"base_address": "0xZZ"}})"), "/memory/base_address");
  EXPECT_EQ(PointerOf(R"({"memory": {"base_address": "0x1FFFFFFFF"}})"), "/memory/base_address");
  EXPECT_EQ(PointerOf(R"({"never_shift_kph": -1})"), "/never_shift_kph");
  EXPECT_EQ(PointerOf(R"({"other_parameters": "some"})"), "/other_parameters");
  EXPECT_EQ(PointerOf(R"({"c_prefix": "hev__cal"})"), "/c_prefix");
}

TEST(LabelProfileJson, LabelsMustBeLegalIdentifiers) {
  EXPECT_EQ(PointerOf(R"({"parameters": {"ts_x": {"label": "3x"}}})"), "/parameters/ts_x/label");
  EXPECT_EQ(PointerOf(R"({"parameters": {"ts_x": {"label": "a__b"}}})"), "/parameters/ts_x/label");
  EXPECT_EQ(PointerOf(R"({"parameters": {"ts_x": {"label": "a-b"}}})"), "/parameters/ts_x/label");
  EXPECT_EQ(PointerOf(R"({"parameters": {"ts_x": {"label": "double"}}})"), "/parameters/ts_x/label");
  EXPECT_EQ(PointerOf(R"({"parameters": {"ts_x": {"label": "CURVE"}}})"), "/parameters/ts_x/label");
  EXPECT_EQ(PointerOf(R"({"parameters": {"ts_x": {"label": "_x"}}})"), "/parameters/ts_x/label");
  EXPECT_EQ(PointerOf("{\"parameters\": {\"ts_x\": {\"label\": \"" + std::string(129, 'a') + "\"}}}"),
            "/parameters/ts_x/label");
  EXPECT_EQ(PointerOf(R"({"axes": {"app": {"shared": true}}})"), "/axes/app/label");
  EXPECT_EQ(PointerOf(R"({"axes": {"app": {"label": "A"}}})"), "/axes/app/label");  // not shared
  EXPECT_EQ(PointerOf(R"({"tables": {"upshift": {"label": "Up{pair}"}}})"), "/tables/upshift/label");
  auto p = LabelProfileFromJson(Doc(R"({"parameters": {"ts_x": {"label": "a__b"}}})"));
  EXPECT_NE(p.status().Reason().find("\"__\""), std::string::npos) << p.status().ToString();
}

TEST(LabelProfileJson, LabelsThatWouldCollideAreRefused) {
  // Two parameters, a parameter and an axis, a template without its pair or layer.
  EXPECT_EQ(PointerOf(R"({"parameters": {"a": {"label": "X"}, "b": {"label": "X"}}})"), "/parameters/b/label");
  EXPECT_EQ(PointerOf(R"({"axes": {"app": {"shared": true, "label": "X"}, "speed": {"shared": true, "label": "S"}},
                          "parameters": {"a": {"label": "X"}}})"),
            "/parameters/a/label");
  EXPECT_EQ(PointerOf(R"({"tables": {"upshift": {"label": "Up{layer}"}}})"), "/tables/upshift/label");
  EXPECT_EQ(PointerOf(R"({"tables": {"upshift": {"label": "Up{from}{to}"}}})"), "/tables/upshift/label");
  EXPECT_EQ(PointerOf(R"({"tables": {"gear_map": {"label": "Gears"}}})"), "/tables/gear_map/label");
  EXPECT_EQ(PointerOf(R"({"tables": {"upshift": {"label": "L_{to}{layer}"}, "downshift": {"label": "L_{from}{layer}"}}})"),
            "/tables/downshift/label");
  EXPECT_EQ(PointerOf(R"({"shift_line_layout": "map_per_line", "tables": {"upshift": {"label": "Up{from}{to}{soc}"}}})"),
            "/tables/upshift/label");
  EXPECT_EQ(PointerOf(R"({"shift_line_layout": "map_per_line", "tables": {"upshift": {"label": "Up{from}{to}"},
                          "downshift": {"label": "Dn{from}{to}"}}})"),
            "ok");
  // A map's axes are both shared or both inline.
  EXPECT_EQ(PointerOf(R"({"axes": {"app": {"shared": true, "label": "A"}}})"), "/axes/speed/shared");
}

}  // namespace
}  // namespace hevcal::codec
