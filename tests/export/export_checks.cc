// The export checkers shared by the export tests and the API tests (tests/api): a strict
// DCM reader, the CDFX element checks, the .h compiled by the C compiler and the .m
// evaluated by GNU Octave, each compared with the schedule JSON of the calibration.
#include "tests/export/export_checks.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <pugixml.hpp>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "server/codec/schedule_json.h"
#include "tests/export/export_fixtures.h"

namespace hevcal::exports::testing {

namespace {

// Splits a line into words; a "quoted string" is one word (without the quotes).
std::vector<std::string> Words(const std::string& line) {
  std::vector<std::string> words;
  size_t i = 0;
  while (i < line.size()) {
    if (line[i] == ' ' || line[i] == '\t') {
      ++i;
    } else if (line[i] == '"') {
      const size_t end = line.find('"', i + 1);
      if (end == std::string::npos) throw std::runtime_error("unterminated string: " + line);
      words.push_back(line.substr(i + 1, end - i - 1));
      i = end + 1;
    } else {
      size_t end = line.find_first_of(" \t", i);
      if (end == std::string::npos) end = line.size();
      words.push_back(line.substr(i, end - i));
      i = end;
    }
  }
  return words;
}

double Number(const std::string& w) {
  size_t used = 0;
  const double v = std::stod(w, &used);
  if (used != w.size() || w.find(',') != std::string::npos) throw std::runtime_error("not a number: " + w);
  return v;
}

}  // namespace

DcmFile ParseDcm(const std::string& text) {
  DcmFile file;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool format_seen = false;
  DcmBlock* block = nullptr;
  bool in_functions = false;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error("line " + std::to_string(line_no) + ": " + why + ": " + line);
  };
  while (std::getline(in, line)) {
    ++line_no;
    // "*SSTX <axis>" / "*SSTY <axis>" inside a group block name its shared axes (DCM 2.0);
    // other '*' lines are comments.
    if (block != nullptr && (line.rfind("*SSTX", 0) == 0 || line.rfind("*SSTY", 0) == 0)) {
      const std::vector<std::string> w = Words(line.substr(1));
      if (w.size() != 2) fail("expected *SSTX <axis name>");
      if (block->kind.rfind("GRUPPEN", 0) != 0) fail("*SSTX/*SSTY outside a group curve or map");
      block->strings[w[0]] = w[1];
      continue;
    }
    if (line.empty() || line[0] == '*' || line[0] == '!' || line[0] == '.') continue;
    for (char c : line) {
      if (static_cast<unsigned char>(c) >= 0x80) fail("not ASCII");
    }
    const std::vector<std::string> w = Words(line);
    if (w.empty()) continue;
    if (!format_seen) {
      if (w.size() != 2 || w[0] != "KONSERVIERUNG_FORMAT" || w[1] != "2.0") fail("expected KONSERVIERUNG_FORMAT 2.0");
      format_seen = true;
      continue;
    }
    if (in_functions) {
      if (w[0] == "END") {
        in_functions = false;
      } else if (w[0] == "FKT" && w.size() == 4) {
        file.functions.push_back(w[1]);
      } else {
        fail("bad FUNKTIONEN line");
      }
      continue;
    }
    if (block == nullptr) {
      if (w[0] == "FUNKTIONEN") {
        in_functions = true;
        continue;
      }
      DcmBlock b;
      b.kind = w[0];
      if (b.kind == "FESTWERT" && w.size() == 2) {
        b.nx = 1;
      } else if ((b.kind == "KENNLINIE" || b.kind == "GRUPPENKENNLINIE" || b.kind == "STUETZSTELLENVERTEILUNG") &&
                 w.size() == 3) {
        b.nx = static_cast<size_t>(std::stoul(w[2]));
      } else if ((b.kind == "KENNFELD" || b.kind == "GRUPPENKENNFELD") && w.size() == 4) {
        b.nx = static_cast<size_t>(std::stoul(w[2]));
        b.ny = static_cast<size_t>(std::stoul(w[3]));
      } else {
        fail("unknown block header");
      }
      b.name = w[1];
      if (file.blocks.count(b.name)) fail("duplicate name");
      block = &file.blocks[b.name];
      *block = b;
      continue;
    }
    const std::string& key = w[0];
    if (key == "END") {
      DcmBlock& b = *block;
      if (b.kind == "FESTWERT") {
        if (b.wert.size() != 1 || b.wert[0].size() != 1) fail("FESTWERT needs one WERT");
      } else if (b.kind == "STUETZSTELLENVERTEILUNG") {
        if (b.st_x.size() != b.nx) fail("ST/X count differs from the declared size");
        if (!b.wert.empty()) fail("an axis distribution has no WERT");
      } else if (b.kind == "KENNLINIE" || b.kind == "GRUPPENKENNLINIE") {
        if (b.st_x.size() != b.nx) fail("ST/X count differs from the declared size");
        if (b.wert.size() != 1 || b.wert[0].size() != b.nx) fail("WERT count differs from ST/X count");
        if ((b.kind == "GRUPPENKENNLINIE") != (b.strings.count("SSTX") == 1)) fail("a group curve names its *SSTX");
      } else {
        if (b.kind == "GRUPPENKENNFELD" && (!b.strings.count("SSTX") || !b.strings.count("SSTY"))) {
          fail("a group map names its *SSTX and *SSTY");
        }
        if (b.st_x.size() != b.nx) fail("ST/X count differs from the declared size");
        if (b.st_y.size() != b.ny || b.wert.size() != b.ny) fail("ST/Y count differs from the declared size");
        for (const auto& row : b.wert) {
          if (row.size() != b.nx) fail("a WERT row differs from the ST/X count");
        }
      }
      block = nullptr;
    } else if (key == "LANGNAME" || key == "FUNKTION" || key == "EINHEIT_X" || key == "EINHEIT_Y" ||
               key == "EINHEIT_W") {
      if (w.size() != 2) fail("expected one value");
      block->strings[key] = w[1];
    } else if (key == "ST/X") {
      for (size_t i = 1; i < w.size(); ++i) block->st_x.push_back(Number(w[i]));
    } else if (key == "ST/Y") {
      if ((block->kind != "KENNFELD" && block->kind != "GRUPPENKENNFELD") || w.size() != 2) fail("ST/Y outside a map");
      block->st_y.push_back(Number(w[1]));
      block->wert.emplace_back();
    } else if (key == "WERT") {
      if ((block->kind == "KENNFELD" || block->kind == "GRUPPENKENNFELD") && block->st_y.empty()) fail("WERT before ST/Y");
      if (block->kind == "STUETZSTELLENVERTEILUNG") fail("WERT in an axis distribution");
      if (block->wert.empty()) block->wert.emplace_back();
      for (size_t i = 1; i < w.size(); ++i) block->wert.back().push_back(Number(w[i]));
      if (w.size() > 7) fail("more than six numbers on a line");
    } else {
      fail("unknown keyword");
    }
  }
  if (!format_seen) throw std::runtime_error("no KONSERVIERUNG_FORMAT");
  if (block != nullptr || in_functions) throw std::runtime_error("block not closed at end of file");
  return file;
}

void CheckDcmSchedule(const DcmFile& f, const ShiftSchedule& s, const std::string& suffix_of_layer0,
                      size_t param_count) {
  const ExpectedTables e = Expected(s);
  for (size_t l = 0; l < s.soc.size(); ++l) {
    std::string suffix;
    if (s.soc_dependent) {
      std::ostringstream os;
      os << "_Soc" << e.soc_pct[l];
      suffix = os.str();
      for (char& c : suffix) {
        if (c == '.') c = 'p';
      }
    }
    if (l == 0) {
      EXPECT_EQ(suffix, suffix_of_layer0);
    }
    const DcmBlock& gm = f.blocks.at("GearMap" + suffix);
    EXPECT_EQ(gm.kind, "KENNFELD");
    EXPECT_EQ(gm.strings.at("EINHEIT_X"), "km/h");
    EXPECT_EQ(gm.strings.at("EINHEIT_Y"), "%");
    EXPECT_EQ(gm.strings.at("FUNKTION"), "HevcalShift");
    ExpectNear(gm.st_x, e.speed_kph, gm.name + " ST/X");
    ExpectNear(gm.st_y, e.app_pct, gm.name + " ST/Y");
    for (size_t j = 0; j < s.app.size(); ++j) {
      for (size_t i = 0; i < s.speed_mps.size(); ++i) {
        EXPECT_EQ(gm.wert[j][i], s.gear_map[l][j][i]) << gm.name << " app " << j << " speed " << i;
      }
    }
    for (int k = 1; k < s.gears; ++k) {
      const std::string up = "ShftUp_" + std::to_string(k) + "_" + std::to_string(k + 1) + suffix;
      const std::string dn = "ShftDn_" + std::to_string(k + 1) + "_" + std::to_string(k) + suffix;
      for (const auto& [name, values] :
           {std::pair{up, e.up_kph[l][static_cast<size_t>(k - 1)]}, std::pair{dn, e.dn_kph[l][static_cast<size_t>(k - 1)]}}) {
        const DcmBlock& b = f.blocks.at(name);
        EXPECT_EQ(b.kind, "KENNLINIE") << name;
        EXPECT_EQ(b.strings.at("EINHEIT_X"), "%") << name;
        EXPECT_EQ(b.strings.at("EINHEIT_W"), "km/h") << name;
        EXPECT_FALSE(b.strings.at("LANGNAME").empty()) << name;
        ExpectNear(b.st_x, e.app_pct, name + " ST/X");
        ExpectNear(b.wert[0], values, name + " WERT");
      }
    }
  }
  const size_t expected_blocks = param_count + s.soc.size() * (1 + 2 * static_cast<size_t>(s.gears - 1));
  EXPECT_EQ(f.blocks.size(), expected_blocks);
}

namespace {

std::vector<double> Values(const pugi::xml_node& phys) {
  std::vector<double> out;
  for (const pugi::xml_node& v : phys.children("V")) out.push_back(std::stod(v.child_value()));
  return out;
}

std::vector<size_t> ArraySize(const pugi::xml_node& cont) {
  std::vector<size_t> out;
  for (const pugi::xml_node& v : cont.child("SW-ARRAYSIZE").children("V")) out.push_back(std::stoul(v.child_value()));
  return out;
}

}  // namespace

void CheckCdfx(const std::string& xml, const CalibrationExport& c) {
  const ShiftSchedule& s = c.schedule;
  const ExpectedTables e = Expected(s);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size());
  ASSERT_TRUE(parsed) << parsed.description() << " at " << parsed.offset;
  const pugi::xml_node msrsw = doc.child("MSRSW");
  ASSERT_TRUE(msrsw);
  EXPECT_STREQ(msrsw.child_value("CATEGORY"), "CDF20");
  const pugi::xml_node tree =
      msrsw.child("SW-SYSTEMS").child("SW-SYSTEM").child("SW-INSTANCE-SPEC").child("SW-INSTANCE-TREE");
  ASSERT_TRUE(tree);
  // A legal SHORT-NAME (a letter first, then letters, digits, '_'); the name itself in LONG-NAME.
  const std::string tree_name = tree.child_value("SHORT-NAME");
  ASSERT_FALSE(tree_name.empty());
  EXPECT_TRUE(std::isalpha(static_cast<unsigned char>(tree_name[0]))) << tree_name;
  EXPECT_EQ(tree_name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_"),
            std::string::npos)
      << tree_name;
  EXPECT_EQ(std::string(tree.child_value("LONG-NAME")), c.name + " v" + std::to_string(c.version));

  std::map<std::string, pugi::xml_node> instances;
  for (const pugi::xml_node& inst : tree.children("SW-INSTANCE")) {
    const std::string name = inst.child_value("SHORT-NAME");
    EXPECT_TRUE(instances.emplace(name, inst).second) << "duplicate " << name;
    EXPECT_TRUE(inst.child("LONG-NAME")) << name;
    EXPECT_TRUE(inst.child("SW-VALUE-CONT").child("UNIT-DISPLAY-NAME")) << name;
  }
  EXPECT_EQ(instances.size(), c.params.size() + s.soc.size() * (1 + 2 * static_cast<size_t>(s.gears - 1)));

  for (const ExportScalar& p : c.params) {
    const pugi::xml_node inst = instances.at(p.name);
    EXPECT_STREQ(inst.child_value("CATEGORY"), "VALUE");
    EXPECT_EQ(std::string(inst.child("SW-VALUE-CONT").child_value("UNIT-DISPLAY-NAME")), p.unit);
    EXPECT_EQ(Values(inst.child("SW-VALUE-CONT").child("SW-VALUES-PHYS")), std::vector<double>{p.value});
    EXPECT_EQ(std::string(inst.child_value("LONG-NAME")), p.description);  // escaped and read back
  }

  for (size_t l = 0; l < s.soc.size(); ++l) {
    std::string suffix;
    if (s.soc_dependent) suffix = "_Soc" + std::to_string(static_cast<int>(std::lround(e.soc_pct[l])));
    const pugi::xml_node map = instances.at("GearMap" + suffix);
    EXPECT_STREQ(map.child_value("CATEGORY"), "MAP");
    EXPECT_EQ(ArraySize(map.child("SW-VALUE-CONT")), (std::vector<size_t>{s.speed_mps.size(), s.app.size()}));
    std::vector<pugi::xml_node> axes;
    for (const pugi::xml_node& a : map.child("SW-AXIS-CONTS").children("SW-AXIS-CONT")) axes.push_back(a);
    ASSERT_EQ(axes.size(), 2u);
    EXPECT_STREQ(axes[0].child_value("CATEGORY"), "STD_AXIS");
    EXPECT_STREQ(axes[0].child_value("UNIT-DISPLAY-NAME"), "km/h");
    EXPECT_STREQ(axes[1].child_value("UNIT-DISPLAY-NAME"), "%");
    ExpectNear(Values(axes[0].child("SW-VALUES-PHYS")), e.speed_kph, "speed axis");
    ExpectNear(Values(axes[1].child("SW-VALUES-PHYS")), e.app_pct, "app axis");
    size_t i = 0;
    for (const pugi::xml_node& vg : map.child("SW-VALUE-CONT").child("SW-VALUES-PHYS").children("VG")) {
      ASSERT_LT(i, s.speed_mps.size());
      EXPECT_NEAR(std::stod(vg.child_value("LABEL")), e.speed_kph[i], 1e-6);
      const std::vector<double> column = Values(vg);
      ASSERT_EQ(column.size(), s.app.size());
      for (size_t j = 0; j < s.app.size(); ++j) EXPECT_EQ(column[j], s.gear_map[l][j][i]) << "speed " << i << " app " << j;
      ++i;
    }
    EXPECT_EQ(i, s.speed_mps.size());

    for (int k = 1; k < s.gears; ++k) {
      const auto pair = static_cast<size_t>(k - 1);
      const std::string up = "ShftUp_" + std::to_string(k) + "_" + std::to_string(k + 1) + suffix;
      const std::string dn = "ShftDn_" + std::to_string(k + 1) + "_" + std::to_string(k) + suffix;
      for (const auto& [name, values] : {std::pair{up, e.up_kph[l][pair]}, std::pair{dn, e.dn_kph[l][pair]}}) {
        const pugi::xml_node curve = instances.at(name);
        EXPECT_STREQ(curve.child_value("CATEGORY"), "CURVE") << name;
        EXPECT_STREQ(curve.child("SW-VALUE-CONT").child_value("UNIT-DISPLAY-NAME"), "km/h") << name;
        ExpectNear(Values(curve.child("SW-VALUE-CONT").child("SW-VALUES-PHYS")), values, name);
        const pugi::xml_node axis = curve.child("SW-AXIS-CONTS").child("SW-AXIS-CONT");
        EXPECT_STREQ(axis.child_value("UNIT-DISPLAY-NAME"), "%") << name;
        EXPECT_EQ(ArraySize(axis), std::vector<size_t>{s.app.size()}) << name;
        ExpectNear(Values(axis.child("SW-VALUES-PHYS")), e.app_pct, name + " axis");
      }
    }
  }
}

namespace {

// A program that prints every array of the pair in physical units (raw * FACTOR + OFFSET).
// "hevcal"/"HEVCAL" stand for the profile's C prefix.
constexpr const char* kMain = R"(#include <stdio.h>
#include "HEADER"
#include "HEADER" /* the include guard makes a second inclusion harmless */

#define PHYS(array, x) ((double)(x) * array##_FACTOR + array##_OFFSET)

int main(void) {
  int l, j, i;
  printf("name %s %d %s\n", HEVCAL_CALIBRATION_NAME, HEVCAL_CALIBRATION_VERSION, HEVCAL_CONTENT_SHA256);
  printf("sizes %d %d %d %d %d %d\n", HEVCAL_NUM_GEARS, HEVCAL_NUM_PAIRS, HEVCAL_NUM_APP, HEVCAL_NUM_SPEED,
         HEVCAL_NUM_SOC, HEVCAL_SOC_DEPENDENT);
  printf("never %.17g\n", HEVCAL_NEVER_SHIFT_KPH);
  for (j = 0; j < HEVCAL_NUM_APP; ++j) printf("app %d %.17g\n", j, PHYS(HEVCAL_APP_PCT, hevcal_app_pct[j]));
  for (i = 0; i < HEVCAL_NUM_SPEED; ++i) printf("speed %d %.17g\n", i, PHYS(HEVCAL_SPEED_KPH, hevcal_speed_kph[i]));
  for (l = 0; l < HEVCAL_NUM_SOC; ++l) printf("soc %d %.17g\n", l, PHYS(HEVCAL_SOC_PCT, hevcal_soc_pct[l]));
  for (l = 0; l < HEVCAL_NUM_SOC; ++l)
    for (j = 0; j < HEVCAL_NUM_APP; ++j)
      for (i = 0; i < HEVCAL_NUM_SPEED; ++i)
        printf("gear %d %d %d %d\n", l, j, i, (int)PHYS(HEVCAL_GEAR_MAP, hevcal_gear_map[l][j][i]));
  for (l = 0; l < HEVCAL_NUM_SOC; ++l)
    for (i = 0; i < HEVCAL_NUM_PAIRS; ++i)
      for (j = 0; j < HEVCAL_NUM_APP; ++j) {
        printf("up %d %d %d %.17g\n", l, i, j, PHYS(HEVCAL_UPSHIFT_KPH, hevcal_upshift_kph[l][i][j]));
        printf("dn %d %d %d %.17g\n", l, i, j, PHYS(HEVCAL_DOWNSHIFT_KPH, hevcal_downshift_kph[l][i][j]));
      }
)";

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

std::string UpperCase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string ParamLabel(const codec::LabelProfile& profile, const std::string& name) {
  const auto it = profile.parameters.find(name);
  return it != profile.parameters.end() && !it->second.label.empty() ? it->second.label : name;
}

}  // namespace

std::vector<std::string> CompileAndRunC(const std::string& header, const std::string& source, const CalibrationExport& c,
                                        const std::string& scratch, bool cplusplus, const codec::LabelProfile& profile) {
  const auto dir = ScratchDir(scratch);
  const std::string header_name = FileName(c.name, c.version, ExportFormat::kCHeader);
  WriteText(dir / header_name, header);
  WriteText(dir / "calibration.c", source);
  std::string main = ReplaceAll(kMain, "HEADER", header_name);
  for (const ExportScalar& p : c.params) {
    const std::string label = ParamLabel(profile, p.name);
    main += "  printf(\"param " + p.name + " %.17g\\n\", PHYS(HEVCAL_PARAM_" + UpperCase(label) + ", hevcal_param_" +
            label + "));\n";
  }
  main += "  return 0;\n}\n";
  main = ReplaceAll(ReplaceAll(main, "HEVCAL_", UpperCase(profile.c_prefix) + "_"), "hevcal_", profile.c_prefix + "_");
  WriteText(dir / "main.c", main);
  const std::string compiler = cplusplus ? "c++ -std=c++17 -x c++" : "cc -std=c99";
  const auto compile = RunCommand(compiler + " -pedantic -Wall -Wextra -Werror -o " + (dir / "main").string() + " " +
                                  (dir / "main.c").string() + " " + (dir / "calibration.c").string());
  EXPECT_EQ(compile.status, 0) << compile.output;
  const auto run = RunCommand((dir / "main").string());
  EXPECT_EQ(run.status, 0) << run.output;
  std::vector<std::string> lines;
  std::istringstream in(run.output);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

namespace {

double KphOrSentinel(const nlohmann::json& v) { return v.is_null() ? kNeverShiftKph : v.get<double>(); }

}  // namespace

void CheckCHeaderOutput(const std::vector<std::string>& lines, const CalibrationExport& c, double tolerance) {
  const nlohmann::json j = codec::ScheduleToJson(c.schedule);
  size_t gears = 0, ups = 0, params = 0;
  double never_kph = -1;  // the "never" line comes first
  for (const std::string& line : lines) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "name") {
      std::string name, sha;
      int version = -1;
      in >> name >> version >> sha;
      EXPECT_EQ(name, c.name);
      EXPECT_EQ(version, c.version);
      EXPECT_EQ(sha, c.content_sha256);
    } else if (tag == "sizes") {
      int k, pairs, n_app, n_speed, n_soc, dependent;
      in >> k >> pairs >> n_app >> n_speed >> n_soc >> dependent;
      EXPECT_EQ(k, j["gears"].get<int>());
      EXPECT_EQ(pairs, k - 1);
      EXPECT_EQ(n_app, static_cast<int>(j["app_pct"].size()));
      EXPECT_EQ(n_speed, static_cast<int>(j["speed_kph"].size()));
      EXPECT_EQ(n_soc, static_cast<int>(j["soc_pct"].size()));
      EXPECT_EQ(dependent != 0, j["soc_dependent"].get<bool>());
    } else if (tag == "never") {
      in >> never_kph;
    } else if (tag == "app" || tag == "speed" || tag == "soc") {
      size_t i;
      double v;
      in >> i >> v;
      const char* key = tag == "app" ? "app_pct" : tag == "speed" ? "speed_kph" : "soc_pct";
      EXPECT_NEAR(v, j[key][i].get<double>(), tolerance) << line;
    } else if (tag == "gear") {
      size_t l, a, s;
      int g;
      in >> l >> a >> s >> g;
      EXPECT_EQ(g, j["gear_map"][l][a][s].get<int>()) << line;
      ++gears;
    } else if (tag == "up" || tag == "dn") {
      size_t l, k, a;
      double v;
      in >> l >> k >> a >> v;
      const nlohmann::json& cell = j[tag == "up" ? "upshift_kph" : "downshift_kph"][l][k][a];
      EXPECT_NEAR(v, cell.is_null() ? never_kph : cell.get<double>(), tolerance) << line;
      ups += tag == "up";
    } else if (tag == "param") {
      std::string name;
      double v;
      in >> name >> v;
      const auto it = std::find_if(c.params.begin(), c.params.end(), [&](const ExportScalar& p) { return p.name == name; });
      ASSERT_NE(it, c.params.end()) << line;
      EXPECT_NEAR(v, it->value, tolerance == 1e-6 ? 0 : tolerance) << line;
      ++params;
    } else {
      ADD_FAILURE() << "unexpected line " << line;
    }
  }
  const size_t layers = c.schedule.soc.size();
  EXPECT_EQ(gears, layers * c.schedule.app.size() * c.schedule.speed_mps.size());
  EXPECT_EQ(ups, layers * c.schedule.app.size() * static_cast<size_t>(c.schedule.gears - 1));
  EXPECT_EQ(params, c.params.size());
}

const char* const kOctaveDriverFunctions = R"(1;
function dump_cal(tag, h)
  printf('%s name %s %d %s\n', tag, h.name, h.version, h.content_sha256);
  printf('%s gears %d %d\n', tag, h.gears, h.soc_dependent);
  printf('%s app %s\n', tag, sprintf('%.17g ', h.app_pct));
  printf('%s speed %s\n', tag, sprintf('%.17g ', h.speed_kph));
  printf('%s soc %s\n', tag, sprintf('%.17g ', h.soc_pct));
  printf('%s gear_map_size %d %d %d\n', tag, size(h.gear_map, 1), size(h.gear_map, 2), size(h.gear_map, 3));
  printf('%s gear_map %s\n', tag, sprintf('%d ', h.gear_map(:)));
  for k = 1:h.gears - 1
    up = h.(sprintf('ShftUp_%d_%d', k, k + 1));
    dn = h.(sprintf('ShftDn_%d_%d', k + 1, k));
    printf('%s up %d %d %d %s\n', tag, k, rows(up), columns(up), sprintf('%.17g ', up(:)));
    printf('%s dn %d %d %d %s\n', tag, k, rows(dn), columns(dn), sprintf('%.17g ', dn(:)));
  end
  f = fieldnames(h.params);
  for i = 1:numel(f)
    printf('%s param %s %.17g\n', tag, f{i}, h.params.(f{i}));
  end
  up = h.ShftUp_1_2;
  printf('%s interp1 %.17g\n', tag, interp1(h.app_pct, up(:, 1), 25));
  if numel(h.soc_pct) > 1
    printf('%s interp2 %.17g\n', tag, interp2(h.soc_pct, h.app_pct, up, 35, 25));
  end
end
)";

namespace {

std::vector<double> Doubles(std::istringstream& in) {
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  return v;
}

}  // namespace

void CheckOctaveOutput(const std::vector<std::string>& lines, const std::string& tag, const CalibrationExport& c) {
  const nlohmann::json j = codec::ScheduleToJson(c.schedule);
  const size_t n_app = j["app_pct"].size(), n_speed = j["speed_kph"].size(), n_soc = j["soc_pct"].size();
  std::map<std::string, int> seen;
  for (const std::string& line : lines) {
    std::istringstream in(line);
    std::string t, what;
    in >> t >> what;
    if (t != tag) continue;
    ++seen[what];
    auto near_all = [&](const std::vector<double>& got, const nlohmann::json& want, const std::string& label) {
      ASSERT_EQ(got.size(), want.size()) << label;
      for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i].get<double>(), 1e-6) << label << i;
    };
    if (what == "name") {
      std::string name, sha;
      int version;
      in >> name >> version >> sha;
      EXPECT_EQ(name, c.name);
      EXPECT_EQ(version, c.version);
      EXPECT_EQ(sha, c.content_sha256);
    } else if (what == "gears") {
      int gears, dependent;
      in >> gears >> dependent;
      EXPECT_EQ(gears, c.schedule.gears);
      EXPECT_EQ(dependent != 0, c.schedule.soc_dependent);
    } else if (what == "app") {
      near_all(Doubles(in), j["app_pct"], "app");
    } else if (what == "speed") {
      near_all(Doubles(in), j["speed_kph"], "speed");
    } else if (what == "soc") {
      near_all(Doubles(in), j["soc_pct"], "soc");
    } else if (what == "gear_map_size") {
      size_t a, s, l;
      in >> a >> s >> l;
      EXPECT_EQ(a, n_app);
      EXPECT_EQ(s, n_speed);
      EXPECT_EQ(l, n_soc);
    } else if (what == "gear_map") {
      const std::vector<double> g = Doubles(in);  // column-major: APP fastest, then speed, then SOC
      ASSERT_EQ(g.size(), n_app * n_speed * n_soc);
      for (size_t l = 0; l < n_soc; ++l) {
        for (size_t s = 0; s < n_speed; ++s) {
          for (size_t a = 0; a < n_app; ++a) {
            EXPECT_EQ(g[a + n_app * (s + n_speed * l)], j["gear_map"][l][a][s].get<int>()) << l << " " << a << " " << s;
          }
        }
      }
    } else if (what == "up" || what == "dn") {
      size_t k, rows, cols;
      in >> k >> rows >> cols;
      EXPECT_EQ(rows, n_app);
      EXPECT_EQ(cols, n_soc);
      const std::vector<double> v = Doubles(in);  // column-major: APP fastest, then SOC
      ASSERT_EQ(v.size(), n_app * n_soc);
      const nlohmann::json& lines_json = j[what == "up" ? "upshift_kph" : "downshift_kph"];
      for (size_t l = 0; l < n_soc; ++l) {
        for (size_t a = 0; a < n_app; ++a) {
          EXPECT_NEAR(v[a + n_app * l], KphOrSentinel(lines_json[l][k - 1][a]), 1e-6) << what << k << " " << l << " " << a;
        }
      }
    } else if (what == "param") {
      std::string name;
      double v;
      in >> name >> v;
      bool found = false;
      for (const ExportScalar& p : c.params) {
        if (p.name == name) {
          EXPECT_EQ(v, p.value) << name;
          found = true;
        }
      }
      EXPECT_TRUE(found) << name;
    }
  }
  EXPECT_EQ(seen["name"], 1) << tag;
  EXPECT_EQ(seen["gear_map"], 1) << tag;
  EXPECT_EQ(seen["up"], c.schedule.gears - 1) << tag;
  EXPECT_EQ(seen["dn"], c.schedule.gears - 1) << tag;
  EXPECT_EQ(seen["param"], static_cast<int>(c.params.size())) << tag;
}

double OctaveTagged(const std::vector<std::string>& lines, const std::string& tag, const std::string& what) {
  for (const std::string& line : lines) {
    if (line.rfind(tag + " " + what + " ", 0) == 0) return std::stod(line.substr(tag.size() + what.size() + 2));
  }
  ADD_FAILURE() << "no line '" << tag << " " << what << "'";
  return 0;
}

std::vector<std::string> RunOctaveScripts(const std::map<std::string, std::string>& scripts, const std::string& scratch) {
  const auto dir = ScratchDir(scratch);
  std::string driver = kOctaveDriverFunctions;
  for (const auto& [tag, script] : scripts) {
    WriteText(dir / (tag + ".m"), script);
    driver += "clear hevcal; source('" + (dir / (tag + ".m")).string() + "'); dump_cal('" + tag + "', hevcal);\n";
  }
  WriteText(dir / "driver.m", driver);
  const auto run = RunCommand("(octave-cli --no-gui --quiet --no-init-file " + (dir / "driver.m").string() + " 2>" +
                              (dir / "stderr.txt").string() + ")");
  EXPECT_EQ(run.status, 0) << run.output;
  std::vector<std::string> lines;
  std::istringstream in(run.output);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace hevcal::exports::testing
