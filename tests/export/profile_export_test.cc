// Exports through a non-default label profile (issue 15): the A2L read back by the suite's
// own ASAP2 reader (tests/export/a2l_reader.h), the DCM by the strict DCM reader, the CDFX
// through pugixml, and the three consistent label by label (same labels, kinds, axes,
// dimensions, units, values; every value a raw value of its data type); the values against
// the schedule within the quantization; the typed C pair compiled as C99 and C++17; the tidy
// csv read by a plain CSV reader; the errors of a profile that cannot hold a calibration.
#include <cmath>
#include <map>
#include <pugixml.hpp>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "server/codec/label_profile_json.h"
#include "server/export/calibration_export.h"
#include "tests/export/a2l_reader.h"
#include "tests/export/export_checks.h"
#include "tests/export/export_fixtures.h"
#include "tests/testing/require.h"

namespace hevcal::exports {
namespace {

using testing::A2lFile;
using testing::DcmBlock;
using testing::DcmFile;
using testing::HandSchedule;
using testing::MakeExport;

// Shared axes, integer types with linear conversions, map_per_line, big-endian addresses.
const char* const kTcuProfile = R"json({
  "kind": "label_profile", "name": "tcu-a", "description": "TCU A (UBYTE/UWORD, shared axes)",
  "shift_line_layout": "map_per_line", "never_shift_kph": 250,
  "functions": {"shift": "TcuShift", "params": "TcuPar"},
  "memory": {"base_address": "0x80040000", "byte_order": "big_endian"},
  "c_prefix": "tcu",
  "axes": {
    "app": {"shared": true, "label": "TCU_AppAx", "type": "UBYTE", "conversion": {"factor": 0.5, "unit": "%"}},
    "speed": {"shared": true, "label": "TCU_SpdAx", "type": "UWORD", "conversion": {"factor": 0.01, "unit": "km/h"}},
    "soc": {"shared": true, "label": "TCU_SocAx", "type": "UBYTE", "conversion": {"factor": 0.5}}},
  "tables": {
    "gear_map": {"label": "TCU_GearMap{layer}", "type": "UBYTE"},
    "upshift": {"label": "TCU_Up_{from}{to}", "type": "UWORD", "conversion": {"factor": 0.01, "unit": "km/h"}},
    "downshift": {"label": "TCU_Dn_{from}{to}", "type": "SWORD", "conversion": {"factor": 0.02, "offset": -100}}},
  "parameters": {
    "weight_efficiency": {"label": "TCU_WEta", "type": "UWORD", "conversion": {"factor": 0.001}},
    "hysteresis_kph": {"label": "TCU_Hyst", "type": "FLOAT32_IEEE"}}
})json";

// Inline axes, curves per layer, FLOAT32 shift lines, addresses pinned per family.
const char* const kCurveProfile = R"json({
  "kind": "label_profile", "name": "tcu-b", "shift_line_layout": "curve_per_layer",
  "axes": {"app": {"type": "UWORD", "conversion": {"factor": 0.1}}, "speed": {"type": "FLOAT32_IEEE"}},
  "tables": {"upshift": {"label": "Up{from}{to}{layer}", "type": "FLOAT32_IEEE", "address": "0x1000"},
             "downshift": {"label": "Dn{from}{to}{layer}", "type": "UWORD", "conversion": {"factor": 0.05}},
             "gear_map": {"label": "Gears{layer}"}},
  "other_parameters": "omit",
  "parameters": {"weight_efficiency": {"label": "WEta"}}
})json";

codec::LabelProfile Profile(const char* json) {
  auto p = codec::LabelProfileFromJson(nlohmann::json::parse(json));
  if (!p.ok()) throw std::runtime_error(p.status().ToString());
  return std::move(p).value();
}

struct CdfxInstance {
  std::string category, unit;
  std::vector<size_t> size;
  std::vector<double> values;  // [y][x], x fastest
  struct Axis {
    std::string category, ref, unit;
    std::vector<double> values;
  };
  std::vector<Axis> axes;
};

std::vector<double> Vs(const pugi::xml_node& phys) {
  std::vector<double> out;
  for (const pugi::xml_node& v : phys.children("V")) out.push_back(std::stod(v.child_value()));
  return out;
}

std::map<std::string, CdfxInstance> ReadCdfx(const std::string& xml) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size());
  if (!parsed) throw std::runtime_error(std::string("CDFX: ") + parsed.description());
  std::map<std::string, CdfxInstance> out;
  const pugi::xml_node tree =
      doc.child("MSRSW").child("SW-SYSTEMS").child("SW-SYSTEM").child("SW-INSTANCE-SPEC").child("SW-INSTANCE-TREE");
  for (const pugi::xml_node& inst : tree.children("SW-INSTANCE")) {
    CdfxInstance c;
    c.category = inst.child_value("CATEGORY");
    const pugi::xml_node cont = inst.child("SW-VALUE-CONT");
    c.unit = cont.child_value("UNIT-DISPLAY-NAME");
    for (const pugi::xml_node& v : cont.child("SW-ARRAYSIZE").children("V")) c.size.push_back(std::stoul(v.child_value()));
    const pugi::xml_node phys = cont.child("SW-VALUES-PHYS");
    if (phys.child("VG")) {
      std::vector<std::vector<double>> columns;  // one VG per x, a V per y
      for (const pugi::xml_node& vg : phys.children("VG")) columns.push_back(Vs(vg));
      for (size_t y = 0; !columns.empty() && y < columns[0].size(); ++y) {
        for (const auto& column : columns) c.values.push_back(column.at(y));
      }
    } else {
      c.values = Vs(phys);
    }
    for (const pugi::xml_node& a : inst.child("SW-AXIS-CONTS").children("SW-AXIS-CONT")) {
      c.axes.push_back({a.child_value("CATEGORY"), a.child_value("SW-INSTANCE-REF"), a.child_value("UNIT-DISPLAY-NAME"),
                        Vs(a.child("SW-VALUES-PHYS"))});
    }
    const std::string name = inst.child_value("SHORT-NAME");
    EXPECT_TRUE(out.emplace(name, c).second) << "duplicate CDFX instance " << name;
  }
  return out;
}

// Every value must be a raw value of `type` under the compu method.
void ExpectRepresentable(const std::vector<double>& values, const testing::A2lCompuMethod& cm, const std::string& type,
                         const std::string& what) {
  const auto [lo, hi] = testing::A2lTypeRange(type);
  for (size_t i = 0; i < values.size(); ++i) {
    const double raw = (values[i] - cm.b) / cm.a;
    EXPECT_GE(raw, lo - 1e-9) << what << "[" << i << "]";
    EXPECT_LE(raw, hi + 1e-9) << what << "[" << i << "]";
    if (type != "FLOAT32_IEEE" && type != "FLOAT64_IEEE") {
      EXPECT_NEAR(raw, std::round(raw), 1e-6 * std::max(1.0, std::fabs(raw))) << what << "[" << i << "] raw " << raw;
    }
  }
}

void ExpectSame(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-6 * std::max(1.0, std::fabs(a[i]))) << what << i;
}

// The A2L, DCM and CDFX agree label by label.
void CheckLabelByLabel(const A2lFile& a2l, const DcmFile& dcm, const std::map<std::string, CdfxInstance>& cdfx) {
  EXPECT_EQ(dcm.blocks.size(), a2l.characteristics.size() + a2l.axis_pts.size());
  EXPECT_EQ(cdfx.size(), a2l.characteristics.size() + a2l.axis_pts.size());
  std::map<std::string, std::string> function_of;
  for (const auto& [function, labels] : a2l.functions) {
    for (const std::string& label : labels) function_of[label] = function;
  }
  for (const auto& [name, axis] : a2l.axis_pts) {
    SCOPED_TRACE(name);
    const DcmBlock& b = dcm.blocks.at(name);
    EXPECT_EQ(b.kind, "STUETZSTELLENVERTEILUNG");
    EXPECT_EQ(b.nx, static_cast<size_t>(axis.max_axis_points));
    EXPECT_EQ(b.strings.at("FUNKTION"), function_of.at(name));
    const auto& cm = a2l.compu_methods.at(axis.conversion);
    EXPECT_EQ(b.strings.at("EINHEIT_X"), cm.unit);
    const CdfxInstance& c = cdfx.at(name);
    EXPECT_EQ(c.category, "COM_AXIS");
    EXPECT_EQ(c.size, std::vector<size_t>{b.nx});
    ExpectSame(c.values, b.st_x, name + " CDFX vs DCM");
    ExpectRepresentable(b.st_x, cm, a2l.record_layouts.at(axis.deposit).axis_types.at(0), name);
  }
  for (const auto& [name, ch] : a2l.characteristics) {
    SCOPED_TRACE(name);
    const DcmBlock& b = dcm.blocks.at(name);
    const CdfxInstance& c = cdfx.at(name);
    const auto& cm = a2l.compu_methods.at(ch.conversion);
    const auto& rl = a2l.record_layouts.at(ch.deposit);
    EXPECT_EQ(b.strings.at("FUNKTION"), function_of.at(name));
    EXPECT_EQ(b.strings.at("EINHEIT_W"), cm.unit);
    EXPECT_EQ(c.unit, cm.unit);
    EXPECT_EQ(c.category, ch.type);
    std::vector<double> dcm_values;
    for (const auto& row : b.wert) dcm_values.insert(dcm_values.end(), row.begin(), row.end());
    ExpectSame(c.values, dcm_values, name + " CDFX vs DCM");
    ExpectRepresentable(dcm_values, cm, rl.fnc_type, name);
    if (ch.type == "VALUE") {
      EXPECT_EQ(b.kind, "FESTWERT");
      continue;
    }
    const bool grouped = ch.axes[0].attribute == "COM_AXIS";
    const std::string prefix = grouped ? "GRUPPEN" : "";
    EXPECT_EQ(b.kind, prefix + (ch.type == "CURVE" ? "KENNLINIE" : "KENNFELD"));
    ASSERT_EQ(c.axes.size(), ch.axes.size());
    size_t std_axis = 0;
    for (size_t k = 0; k < ch.axes.size(); ++k) {
      const auto& d = ch.axes[k];
      const std::vector<double>& points = k == 0 ? b.st_x : b.st_y;
      EXPECT_EQ(points.size(), static_cast<size_t>(d.max_axis_points));
      EXPECT_EQ(c.axes[k].category, d.attribute);
      EXPECT_EQ(c.axes[k].unit, a2l.compu_methods.at(d.conversion).unit);
      EXPECT_EQ(b.strings.at(k == 0 ? "EINHEIT_X" : "EINHEIT_Y"), a2l.compu_methods.at(d.conversion).unit);
      ExpectSame(c.axes[k].values, points, name + " axis CDFX vs DCM");
      if (d.attribute == "COM_AXIS") {
        EXPECT_EQ(c.axes[k].ref, d.axis_pts_ref);
        EXPECT_EQ(b.strings.at(k == 0 ? "SSTX" : "SSTY"), d.axis_pts_ref);
        ExpectSame(points, dcm.blocks.at(d.axis_pts_ref).st_x, name + " points vs the shared axis");
      } else {
        ExpectRepresentable(points, a2l.compu_methods.at(d.conversion), rl.axis_types.at(std_axis++), name + " axis");
      }
    }
    const size_t nx = static_cast<size_t>(ch.axes[0].max_axis_points);
    const size_t ny = ch.type == "MAP" ? static_cast<size_t>(ch.axes[1].max_axis_points) : 1;
    EXPECT_EQ(dcm_values.size(), nx * ny);
    EXPECT_EQ(c.size, ch.type == "MAP" ? (std::vector<size_t>{nx, ny}) : std::vector<size_t>{nx});
  }
}

struct Exported {
  std::string dcm, cdfx, a2l, csv, h, c;
};

Exported ExportAll(const CalibrationExport& c, const codec::LabelProfile& p) {
  ExportOptions options;
  options.profile = &p;
  Exported e;
  const std::pair<ExportFormat, std::string*> formats[] = {{ExportFormat::kDcm, &e.dcm}, {ExportFormat::kCdfx, &e.cdfx},
                                                            {ExportFormat::kA2l, &e.a2l}, {ExportFormat::kCsv, &e.csv},
                                                            {ExportFormat::kCHeader, &e.h},
                                                            {ExportFormat::kCSource, &e.c}};
  for (const auto& [format, out] : formats) {
    auto bytes = Export(c, format, options);
    if (!bytes.ok()) throw std::runtime_error(bytes.status().ToString());
    *out = *bytes;
  }
  return e;
}

double Kph(double mps) { return codec::RoundSignificant(units::MpsToKph(mps), 12); }

TEST(ProfileExport, TcuProfileIsConsistentLabelByLabelAcrossA2lDcmAndCdfx) {
  const codec::LabelProfile p = Profile(kTcuProfile);
  const CalibrationExport c = MakeExport(HandSchedule(true));
  const Exported e = ExportAll(c, p);
  const A2lFile a2l = testing::ParseA2l(e.a2l);
  const DcmFile dcm = testing::ParseDcm(e.dcm);
  CheckLabelByLabel(a2l, dcm, ReadCdfx(e.cdfx));

  // What the profile asked for.
  EXPECT_EQ(a2l.version_no, 1);
  EXPECT_EQ(a2l.upgrade_no, 71);
  EXPECT_EQ(a2l.byte_order, "MSB_FIRST");
  EXPECT_EQ(a2l.system_constants.at("hevcal_content_sha256"), c.content_sha256);
  EXPECT_EQ((std::set<std::string>{"TCU_AppAx", "TCU_SpdAx", "TCU_SocAx"}),
            (std::set<std::string>{a2l.axis_pts.begin()->first, std::next(a2l.axis_pts.begin())->first,
                                   std::next(a2l.axis_pts.begin(), 2)->first}));
  const std::set<std::string> expected = {"TCU_WEta", "TCU_Hyst", "current_saturation_a", "TCU_GearMap_Soc30",
                                          "TCU_GearMap_Soc40", "TCU_Up_12", "TCU_Up_23", "TCU_Dn_21", "TCU_Dn_32"};
  std::set<std::string> names;
  for (const auto& [name, ch] : a2l.characteristics) names.insert(name);
  EXPECT_EQ(names, expected);
  const auto& up = a2l.characteristics.at("TCU_Up_12");
  EXPECT_EQ(up.type, "MAP");  // one APP x SOC map per shift line
  EXPECT_EQ(up.axes[0].axis_pts_ref, "TCU_AppAx");
  EXPECT_EQ(up.axes[1].axis_pts_ref, "TCU_SocAx");
  EXPECT_EQ(a2l.record_layouts.at(up.deposit).fnc_type, "UWORD");
  EXPECT_EQ(a2l.compu_methods.at(up.conversion).type, "LINEAR");
  EXPECT_DOUBLE_EQ(a2l.compu_methods.at(up.conversion).a, 0.01);
  const auto& dn = a2l.characteristics.at("TCU_Dn_21");
  EXPECT_DOUBLE_EQ(a2l.compu_methods.at(dn.conversion).b, -100);
  EXPECT_EQ(a2l.record_layouts.at(a2l.characteristics.at("TCU_Hyst").deposit).fnc_type, "FLOAT32_IEEE");
  EXPECT_EQ(a2l.functions.at("TcuShift").size(), 3u + 6u);
  // Addresses from the base, one after another, none overlapping.
  std::map<std::uint64_t, std::string> by_address;
  for (const auto& [name, a] : a2l.axis_pts) by_address[a.address] = name;
  for (const auto& [name, ch] : a2l.characteristics) by_address[ch.address] = name;
  EXPECT_EQ(by_address.size(), a2l.axis_pts.size() + a2l.characteristics.size());
  EXPECT_EQ(by_address.begin()->first, 0x80040000u);

  // Values against the schedule, within the quantization (half a raw step).
  const ShiftSchedule s = HandSchedule(true);
  const DcmBlock& up12 = dcm.blocks.at("TCU_Up_12");
  for (size_t l = 0; l < 2; ++l) {
    EXPECT_NEAR(up12.st_y[l], s.soc[l] * 100, 0.25);
    for (size_t a = 0; a < 3; ++a) EXPECT_NEAR(up12.wert[l][a], Kph(s.upshift_mps[l][0][a]), 0.005 + 1e-9);
  }
  EXPECT_EQ(dcm.blocks.at("TCU_Up_23").wert[1][2], 250);  // never shifts: the profile's speed
  EXPECT_EQ(dcm.blocks.at("TCU_Dn_32").wert[0][2], 250);
  EXPECT_NEAR(dcm.blocks.at("TCU_WEta").wert[0][0], 0.5, 0.0005);
  EXPECT_EQ(dcm.blocks.at("TCU_GearMap_Soc40").wert[2][0], 1);
  // The header says how values were rounded and the largest quantization error.
  EXPECT_NE(e.dcm.find("* quantization: none: every value is held exactly"), std::string::npos);
  EXPECT_NE(e.a2l.find("label profile: tcu-a"), std::string::npos);
  EXPECT_NE(e.cdfx.find("rounding: table values and axes fixed-point"), std::string::npos);
}

TEST(ProfileExport, CurvePerLayerProfileWithInlineAxesIsConsistentToo) {
  const codec::LabelProfile p = Profile(kCurveProfile);
  for (bool soc_dependent : {false, true}) {
    const CalibrationExport c = MakeExport(HandSchedule(soc_dependent));
    const Exported e = ExportAll(c, p);
    const A2lFile a2l = testing::ParseA2l(e.a2l);
    const DcmFile dcm = testing::ParseDcm(e.dcm);
    CheckLabelByLabel(a2l, dcm, ReadCdfx(e.cdfx));
    EXPECT_TRUE(a2l.axis_pts.empty());
    const std::string up = soc_dependent ? "Up12_Soc40" : "Up12";
    ASSERT_TRUE(a2l.characteristics.count(up)) << e.a2l.substr(0, 3000);
    EXPECT_EQ(a2l.characteristics.at(up).type, "CURVE");
    EXPECT_EQ(a2l.characteristics.at(up).axes[0].attribute, "STD_AXIS");
    EXPECT_EQ(a2l.record_layouts.at(a2l.characteristics.at(up).deposit).axis_types,
              std::vector<std::string>{"UWORD"});
    // Only the listed parameter (other_parameters: omit); the upshift family from 0x1000.
    EXPECT_TRUE(a2l.characteristics.count("WEta"));
    EXPECT_FALSE(a2l.characteristics.count("hysteresis_kph"));
    EXPECT_EQ(a2l.characteristics.at(soc_dependent ? "Up12_Soc30" : "Up12").address, 0x1000u);
    EXPECT_EQ(dcm.blocks.at(soc_dependent ? "Dn21_Soc30" : "Dn21").kind, "KENNLINIE");
  }
}

TEST(ProfileExport, DefaultProfileA2lDescribesTheDefaultDcmAndCdfx) {
  for (bool soc_dependent : {false, true}) {
    const CalibrationExport c = MakeExport(testing::DemoSchedule(soc_dependent));
    const Exported e = ExportAll(c, codec::DefaultLabelProfile());
    const A2lFile a2l = testing::ParseA2l(e.a2l);
    CheckLabelByLabel(a2l, testing::ParseDcm(e.dcm), ReadCdfx(e.cdfx));
    EXPECT_EQ(a2l.compu_methods.at(a2l.characteristics.at("GearMap" + std::string(soc_dependent ? "_Soc35" : "")).conversion)
                  .type,
              "IDENTICAL");
  }
}

TEST(ProfileExport, QuantizedDemoScheduleReportsItsLargestErrorAndStaysWithinIt) {
  codec::LabelProfile p = Profile(kTcuProfile);
  const CalibrationExport c = MakeExport(testing::DemoSchedule(true));
  const Exported e = ExportAll(c, p);
  const DcmFile dcm = testing::ParseDcm(e.dcm);
  CheckLabelByLabel(testing::ParseA2l(e.a2l), dcm, ReadCdfx(e.cdfx));
  const size_t at = e.dcm.find("largest error ");
  ASSERT_NE(at, std::string::npos);
  const double reported = std::stod(e.dcm.substr(at + 14));
  EXPECT_GT(reported, 0);
  EXPECT_LE(reported, 0.25 + 1e-12);  // half the coarsest step (APP 0.5 %)
  const ShiftSchedule& s = testing::DemoSchedule(true);
  double largest_up = 0;
  const DcmBlock& up = dcm.blocks.at("TCU_Up_12");
  for (size_t l = 0; l < s.soc.size(); ++l) {
    for (size_t a = 0; a < s.app.size(); ++a) {
      const double exact = std::isnan(s.upshift_mps[l][0][a]) ? 250 : Kph(s.upshift_mps[l][0][a]);
      largest_up = std::max(largest_up, std::fabs(up.wert[l][a] - exact));
    }
  }
  EXPECT_LE(largest_up, 0.005 + 1e-9);
  EXPECT_LE(largest_up, reported + 1e-12);
}

TEST(ProfileExport, TypedCPairCompilesAsC99AndCxx17WithTheProfilesTypes) {
  HEVCAL_SKIP_OR_FAIL_UNLESS(testing::HaveTool("cc") && testing::HaveTool("c++"), "no C or C++ compiler");
  const codec::LabelProfile p = Profile(kTcuProfile);
  const CalibrationExport c = MakeExport(HandSchedule(true));
  const Exported e = ExportAll(c, p);
  EXPECT_NE(e.h.find("extern const uint16_t tcu_upshift_kph[TCU_NUM_SOC][TCU_NUM_PAIRS][TCU_NUM_APP];"),
            std::string::npos);
  EXPECT_NE(e.h.find("extern const int16_t tcu_downshift_kph["), std::string::npos);
  EXPECT_NE(e.h.find("#define TCU_DOWNSHIFT_KPH_OFFSET -100.0"), std::string::npos);
  EXPECT_NE(e.h.find("#ifndef TCU_CALIBRATION_P3_DEMO_H_"), std::string::npos);
  for (bool cplusplus : {false, true}) {
    const auto lines = testing::CompileAndRunC(e.h, e.c, c, cplusplus ? "tcu_cxx" : "tcu_c99", cplusplus, p);
    // The never-shift speed is the profile's; the checker reads it from the header.
    testing::CheckCHeaderOutput(lines, c, 0.25 + 1e-9);
  }
}

// A plain RFC 4180 reader: quoted fields, doubled quotes.
std::vector<std::vector<std::string>> ReadCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field.push_back('"');
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        field.push_back(ch);
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      rows.back().push_back(field);
      field.clear();
    } else if (ch == '\n') {
      rows.back().push_back(field);
      field.clear();
      rows.emplace_back();
    } else {
      field.push_back(ch);
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

TEST(TidyCsv, EveryRowHasTheSameColumnsAndOneValueWithTheDcmLabels) {
  const codec::LabelProfile p = Profile(kTcuProfile);
  const CalibrationExport c = MakeExport(HandSchedule(true));
  const Exported e = ExportAll(c, p);
  EXPECT_EQ(e.csv.find('#'), std::string::npos);  // no comment lines
  const auto rows = ReadCsv(e.csv);
  ASSERT_GT(rows.size(), 1u);
  const std::vector<std::string> header = {"table", "label", "soc_pct", "app_pct", "speed_kph", "from_gear",
                                           "to_gear", "value", "unit", "text"};
  EXPECT_EQ(rows[0], header);
  std::map<std::string, size_t> per_table;
  const DcmFile dcm = testing::ParseDcm(e.dcm);
  for (size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), header.size()) << "row " << r;
    const auto& row = rows[r];
    ++per_table[row[0]];
    if (row[0] == "meta") continue;
    ASSERT_TRUE(dcm.blocks.count(row[1])) << row[1];
    const double value = std::stod(row[7]);
    const DcmBlock& b = dcm.blocks.at(row[1]);
    if (row[0] == "upshift" || row[0] == "downshift") {
      // Map over APP (x) and SOC (y): find the cell by its coordinates.
      const double app = std::stod(row[3]), soc = std::stod(row[2]);
      size_t x = 0, y = 0;
      while (x < b.st_x.size() && std::fabs(b.st_x[x] - app) > 1e-9) ++x;
      while (y < b.st_y.size() && std::fabs(b.st_y[y] - soc) > 1e-9) ++y;
      ASSERT_LT(x, b.st_x.size());
      ASSERT_LT(y, b.st_y.size());
      EXPECT_NEAR(value, b.wert[y][x], 1e-9) << row[1];
      EXPECT_EQ(row[8], "km/h");
      EXPECT_EQ(row[9].empty(), value != 250) << "never shifts is marked";
    }
  }
  // 2 layers x 3 APP x 5 speeds gears, 2 pairs x 2 directions x 3 APP x 2 layers shift speeds.
  EXPECT_EQ(per_table["gear_map"], 30u);
  EXPECT_EQ(per_table["upshift"], 12u);
  EXPECT_EQ(per_table["downshift"], 12u);
  EXPECT_EQ(per_table["parameter"], 3u);
  EXPECT_EQ(per_table["axis"], 3u + 5u + 2u);
  EXPECT_NE(e.csv.find("meta,never_shift_kph,,,,,,250,km/h,"), std::string::npos);
  EXPECT_NE(e.csv.find("meta,calibration,,,,,,,,p3-demo\n"), std::string::npos);
}

TEST(TidyCsv, FullPrecisionWritesTheShortestRoundTrip) {
  CalibrationExport c = MakeExport(HandSchedule(false));
  c.schedule.upshift_mps[0][0][0] = units::KphToMps(10.123456789);
  ExportOptions options;
  options.precision = codec::Precision::kFull;
  const auto full = Export(c, ExportFormat::kCsv, options);
  const auto rounded = Export(c, ExportFormat::kCsv);
  ASSERT_TRUE(full.ok() && rounded.ok());
  EXPECT_NE(full->find(",10.123456789,km/h"), std::string::npos);
  EXPECT_NE(rounded->find(",10.123457,km/h"), std::string::npos);
  EXPECT_NE(full->find("rounding: none (precision=full)"), std::string::npos);
  const auto dcm = Export(c, ExportFormat::kDcm, options);
  ASSERT_TRUE(dcm.ok());
  EXPECT_NE(dcm->find(" 10.123456789"), std::string::npos);
}

TEST(ProfileExport, AProfileThatCannotHoldTheCalibrationNamesTheFieldAndTheLabel) {
  codec::LabelProfile p = Profile(kTcuProfile);
  const CalibrationExport c = MakeExport(HandSchedule(true));
  ExportOptions options;
  options.profile = &p;
  p.never_shift_kph = 999;  // 99900 raw: more than UWORD holds
  auto r = Export(c, ExportFormat::kDcm, options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().Pointer(), "/tables/upshift");
  EXPECT_NE(r.status().Reason().find("TCU_Up_23"), std::string::npos) << r.status().ToString();
  EXPECT_NE(r.status().Reason().find("UWORD"), std::string::npos);

  p = Profile(kTcuProfile);
  p.never_shift_kph = 40;  // not above the grid's 50 km/h
  EXPECT_EQ(Export(c, ExportFormat::kA2l, options).status().Pointer(), "/never_shift_kph");

  p = Profile(kTcuProfile);
  p.app.encoding.conversion.factor = 120;  // APP 0 and 50 % both become raw 0
  EXPECT_EQ(Export(c, ExportFormat::kCdfx, options).status().Pointer(), "/axes/app/conversion");

  p = Profile(kTcuProfile);
  p.parameters["hysteresis_kph"].label = "TCU_Up_12";  // collides with a table label
  r = Export(c, ExportFormat::kCsv, options);
  EXPECT_EQ(r.status().Pointer(), "/tables/upshift/label") << r.status().ToString();
}

}  // namespace
}  // namespace hevcal::exports
