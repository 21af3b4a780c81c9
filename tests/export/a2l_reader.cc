#include "tests/export/a2l_reader.h"

#include <cctype>
#include <cfloat>
#include <functional>
#include <set>
#include <stdexcept>

namespace hevcal::exports::testing {
namespace {

enum class TokenKind { kBegin, kEnd, kIdent, kString, kNumber, kEof };

struct Token {
  TokenKind kind;
  std::string text;
  int line;
};

std::vector<Token> Tokenize(const std::string& s) {
  std::vector<Token> out;
  int line = 1;
  size_t i = 0;
  auto fail = [&](const std::string& why) { throw std::runtime_error("line " + std::to_string(line) + ": " + why); };
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (s.compare(i, 2, "/*") == 0) {
      const size_t end = s.find("*/", i + 2);
      if (end == std::string::npos) fail("unterminated comment");
      for (size_t k = i; k < end; ++k) line += s[k] == '\n';
      i = end + 2;
    } else if (s.compare(i, 2, "//") == 0) {
      i = s.find('\n', i);
      if (i == std::string::npos) i = s.size();
    } else if (c == '"') {
      std::string text;
      ++i;
      while (true) {
        if (i >= s.size() || s[i] == '\n') fail("unterminated string");
        if (s[i] == '\\' && i + 1 < s.size()) {
          text.push_back(s[i + 1]);
          i += 2;
        } else if (s[i] == '"' && i + 1 < s.size() && s[i + 1] == '"') {
          text.push_back('"');
          i += 2;
        } else if (s[i] == '"') {
          ++i;
          break;
        } else {
          text.push_back(s[i++]);
        }
      }
      out.push_back({TokenKind::kString, text, line});
    } else if (c == '/') {
      size_t end = i + 1;
      while (end < s.size() && std::isalpha(static_cast<unsigned char>(s[end]))) ++end;
      const std::string word = s.substr(i, end - i);
      if (word == "/begin") {
        out.push_back({TokenKind::kBegin, word, line});
      } else if (word == "/end") {
        out.push_back({TokenKind::kEnd, word, line});
      } else {
        fail("unexpected '" + word + "'");
      }
      i = end;
    } else {
      size_t end = i;
      while (end < s.size() && !std::isspace(static_cast<unsigned char>(s[end])) && s[end] != '"') ++end;
      const std::string word = s.substr(i, end - i);
      const bool number = std::isdigit(static_cast<unsigned char>(word[0])) ||
                          ((word[0] == '-' || word[0] == '+' || word[0] == '.') && word.size() > 1);
      out.push_back({number ? TokenKind::kNumber : TokenKind::kIdent, word, line});
      i = end;
    }
  }
  out.push_back({TokenKind::kEof, "", line});
  return out;
}

// Parameter types of the grammar.
enum class P { kIdent, kString, kInt, kLong, kFloat, kEnum };

struct Param {
  P type;
  std::set<std::string> values;  // for kEnum
};

const std::set<std::string> kDataTypes = {"UBYTE",  "SBYTE",  "UWORD",        "SWORD",        "ULONG",       "SLONG",
                                          "A_UINT64", "A_INT64", "FLOAT16_IEEE", "FLOAT32_IEEE", "FLOAT64_IEEE"};
const std::set<std::string> kAddrTypes = {"PBYTE", "PWORD", "PLONG", "PLONGLONG", "DIRECT"};
const std::set<std::string> kIndexModes = {"ALTERNATE_CURVES", "ALTERNATE_WITH_X", "ALTERNATE_WITH_Y", "COLUMN_DIR",
                                           "ROW_DIR"};
const std::set<std::string> kByteOrders = {"MSB_FIRST", "MSB_LAST", "MSB_FIRST_MSW_LAST", "MSB_LAST_MSW_FIRST"};

Param Id() { return {P::kIdent, {}}; }
Param Str() { return {P::kString, {}}; }
Param Int() { return {P::kInt, {}}; }
Param Long() { return {P::kLong, {}}; }
Param Flt() { return {P::kFloat, {}}; }
Param En(std::set<std::string> v) { return {P::kEnum, std::move(v)}; }

struct Block {
  std::vector<Param> params;
  bool repeat_last = false;                         // DEF_CHARACTERISTIC: ident*
  std::map<std::string, std::vector<Param>> options;  // optional keywords and their parameters
  std::set<std::string> multi_options;              // may occur more than once
  std::set<std::string> blocks;                     // allowed sub-blocks
};

const std::map<std::string, Block>& Grammar() {
  static const std::map<std::string, Block> g = {
      {"PROJECT", {{Id(), Str()}, false, {}, {}, {"HEADER", "MODULE"}}},
      {"HEADER", {{Str()}, false, {{"VERSION", {Str()}}, {"PROJECT_NO", {Id()}}}, {}, {}}},
      {"MODULE",
       {{Id(), Str()},
        false,
        {},
        {},
        {"MOD_COMMON", "MOD_PAR", "COMPU_METHOD", "COMPU_VTAB", "RECORD_LAYOUT", "AXIS_PTS", "CHARACTERISTIC",
         "MEASUREMENT", "FUNCTION", "GROUP", "UNIT"}}},
      {"MOD_COMMON",
       {{Str()},
        false,
        {{"DEPOSIT", {En({"ABSOLUTE", "DIFFERENCE"})}},
         {"BYTE_ORDER", {En(kByteOrders)}},
         {"DATA_SIZE", {Int()}},
         {"ALIGNMENT_BYTE", {Int()}},
         {"ALIGNMENT_WORD", {Int()}},
         {"ALIGNMENT_LONG", {Int()}},
         {"ALIGNMENT_INT64", {Int()}},
         {"ALIGNMENT_FLOAT16_IEEE", {Int()}},
         {"ALIGNMENT_FLOAT32_IEEE", {Int()}},
         {"ALIGNMENT_FLOAT64_IEEE", {Int()}}},
        {},
        {}}},
      {"MOD_PAR",
       {{Str()},
        false,
        {{"VERSION", {Str()}},
         {"ADDR_EPK", {Long()}},
         {"EPK", {Str()}},
         {"SUPPLIER", {Str()}},
         {"CUSTOMER", {Str()}},
         {"CUSTOMER_NO", {Str()}},
         {"USER", {Str()}},
         {"PHONE_NO", {Str()}},
         {"ECU", {Str()}},
         {"CPU_TYPE", {Str()}},
         {"NO_OF_INTERFACES", {Int()}},
         {"SYSTEM_CONSTANT", {Str(), Str()}}},
        {"SYSTEM_CONSTANT", "ADDR_EPK"},
        {}}},
      {"COMPU_METHOD",
       {{Id(), Str(), En({"IDENTICAL", "FORM", "LINEAR", "RAT_FUNC", "TAB_INTP", "TAB_NOINTP", "TAB_VERB"}), Str(), Str()},
        false,
        {{"COEFFS", {Flt(), Flt(), Flt(), Flt(), Flt(), Flt()}},
         {"COEFFS_LINEAR", {Flt(), Flt()}},
         {"COMPU_TAB_REF", {Id()}},
         {"REF_UNIT", {Id()}}},
        {},
        {}}},
      {"RECORD_LAYOUT",
       {{Id()},
        false,
        {{"FNC_VALUES", {Int(), En(kDataTypes), En(kIndexModes), En(kAddrTypes)}},
         {"AXIS_PTS_X", {Int(), En(kDataTypes), En({"INDEX_INCR", "INDEX_DECR"}), En(kAddrTypes)}},
         {"AXIS_PTS_Y", {Int(), En(kDataTypes), En({"INDEX_INCR", "INDEX_DECR"}), En(kAddrTypes)}},
         {"NO_AXIS_PTS_X", {Int(), En(kDataTypes)}},
         {"NO_AXIS_PTS_Y", {Int(), En(kDataTypes)}},
         {"ALIGNMENT_BYTE", {Int()}},
         {"ALIGNMENT_WORD", {Int()}},
         {"ALIGNMENT_LONG", {Int()}},
         {"ALIGNMENT_FLOAT32_IEEE", {Int()}},
         {"ALIGNMENT_FLOAT64_IEEE", {Int()}}},
        {},
        {}}},
      {"AXIS_PTS",
       {{Id(), Str(), Long(), Id(), Id(), Flt(), Id(), Int(), Flt(), Flt()},
        false,
        {{"FORMAT", {Str()}},
         {"DEPOSIT", {En({"ABSOLUTE", "DIFFERENCE"})}},
         {"PHYS_UNIT", {Str()}},
         {"BYTE_ORDER", {En(kByteOrders)}},
         {"EXTENDED_LIMITS", {Flt(), Flt()}},
         {"MONOTONY", {En({"MON_DECREASE", "MON_INCREASE", "STRICT_DECREASE", "STRICT_INCREASE", "MONOTONOUS",
                           "STRICT_MON", "NOT_MON"})}},
         {"READ_ONLY", {}},
         {"GUARD_RAILS", {}}},
        {},
        {}}},
      {"CHARACTERISTIC",
       {{Id(), Str(), En({"ASCII", "CURVE", "MAP", "CUBOID", "CUBE_4", "CUBE_5", "VAL_BLK", "VALUE"}), Long(), Id(), Flt(),
         Id(), Flt(), Flt()},
        false,
        {{"FORMAT", {Str()}},
         {"NUMBER", {Int()}},
         {"PHYS_UNIT", {Str()}},
         {"BYTE_ORDER", {En(kByteOrders)}},
         {"EXTENDED_LIMITS", {Flt(), Flt()}},
         {"READ_ONLY", {}},
         {"GUARD_RAILS", {}}},
        {},
        {"AXIS_DESCR"}}},
      {"AXIS_DESCR",
       {{En({"CURVE_AXIS", "COM_AXIS", "FIX_AXIS", "RES_AXIS", "STD_AXIS"}), Id(), Id(), Int(), Flt(), Flt()},
        false,
        {{"AXIS_PTS_REF", {Id()}},
         {"FORMAT", {Str()}},
         {"PHYS_UNIT", {Str()}},
         {"DEPOSIT", {En({"ABSOLUTE", "DIFFERENCE"})}},
         {"BYTE_ORDER", {En(kByteOrders)}},
         {"MONOTONY", {En({"MON_DECREASE", "MON_INCREASE", "STRICT_DECREASE", "STRICT_INCREASE", "MONOTONOUS",
                           "STRICT_MON", "NOT_MON"})}},
         {"EXTENDED_LIMITS", {Flt(), Flt()}},
         {"READ_ONLY", {}}},
        {},
        {}}},
      {"FUNCTION", {{Id(), Str()}, false, {{"FUNCTION_VERSION", {Str()}}}, {}, {"DEF_CHARACTERISTIC", "REF_CHARACTERISTIC"}}},
      {"DEF_CHARACTERISTIC", {{Id()}, true, {}, {}, {}}},
      {"REF_CHARACTERISTIC", {{Id()}, true, {}, {}, {}}},
  };
  return g;
}

bool IsIdent(const std::string& s) {
  if (s.empty() || s.size() > 1024) return false;
  if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' || c == ']')) return false;
  }
  return true;
}

struct Node {
  std::string keyword;
  std::vector<std::string> params;
  std::vector<std::pair<std::string, std::vector<std::string>>> options;
  std::vector<Node> children;
  int line = 0;
};

class Parser {
 public:
  explicit Parser(std::vector<Token> tokens) : t_(std::move(tokens)) {}

  const Token& Peek() const { return t_[i_]; }
  Token Next() { return t_[i_++]; }
  [[noreturn]] void Fail(const std::string& why) const {
    throw std::runtime_error("line " + std::to_string(Peek().line) + ": " + why);
  }

  std::string Value(const Param& p) {
    const Token tok = Next();
    auto fail = [&](const std::string& what) {
      throw std::runtime_error("line " + std::to_string(tok.line) + ": expected " + what + ", got '" + tok.text + "'");
    };
    switch (p.type) {
      case P::kIdent:
        if (tok.kind != TokenKind::kIdent || !IsIdent(tok.text)) fail("an identifier");
        return tok.text;
      case P::kString:
        if (tok.kind != TokenKind::kString) fail("a \"string\"");
        return tok.text;
      case P::kEnum:
        if (tok.kind != TokenKind::kIdent || !p.values.count(tok.text)) fail("one of the keyword's enumerators");
        return tok.text;
      case P::kInt:
      case P::kLong: {
        if (tok.kind != TokenKind::kNumber) fail("an integer");
        size_t used = 0;
        try {
          const bool hex = tok.text.rfind("0x", 0) == 0 || tok.text.rfind("0X", 0) == 0;
          (void)std::stoull(hex ? tok.text.substr(2) : tok.text, &used, hex ? 16 : 10);
          if (used != (hex ? tok.text.size() - 2 : tok.text.size())) fail("an integer");
        } catch (const std::logic_error&) {
          fail("an integer");
        }
        return tok.text;
      }
      case P::kFloat: {
        if (tok.kind != TokenKind::kNumber) fail("a number");
        size_t used = 0;
        try {
          (void)std::stod(tok.text, &used);
        } catch (const std::logic_error&) {
          fail("a number");
        }
        if (used != tok.text.size()) fail("a number");
        return tok.text;
      }
    }
    return tok.text;
  }

  Node ParseBlock() {
    if (Next().kind != TokenKind::kBegin) Fail("expected /begin");
    const Token name = Next();
    const auto& grammar = Grammar();
    const auto it = grammar.find(name.text);
    if (name.kind != TokenKind::kIdent || it == grammar.end()) {
      throw std::runtime_error("line " + std::to_string(name.line) + ": unknown block /begin " + name.text);
    }
    const Block& b = it->second;
    Node node;
    node.keyword = name.text;
    node.line = name.line;
    for (const Param& p : b.params) node.params.push_back(Value(p));
    if (b.repeat_last) {
      while (Peek().kind == TokenKind::kIdent) node.params.push_back(Value(b.params.back()));
    }
    std::set<std::string> seen;
    while (true) {
      const Token& tok = Peek();
      if (tok.kind == TokenKind::kEnd) {
        Next();
        const Token end_name = Next();
        if (end_name.text != node.keyword) {
          throw std::runtime_error("line " + std::to_string(end_name.line) + ": /end " + end_name.text +
                                   " closes /begin " + node.keyword + " of line " + std::to_string(node.line));
        }
        return node;
      }
      if (tok.kind == TokenKind::kBegin) {
        const std::string sub = t_[i_ + 1].text;
        if (!b.blocks.count(sub)) Fail("/begin " + sub + " is not allowed in " + node.keyword);
        node.children.push_back(ParseBlock());
        continue;
      }
      if (tok.kind != TokenKind::kIdent) Fail("unexpected '" + tok.text + "' in " + node.keyword);
      const auto option = b.options.find(tok.text);
      if (option == b.options.end()) Fail("unknown keyword " + tok.text + " in " + node.keyword);
      if (!seen.insert(tok.text).second && !b.multi_options.count(tok.text) && node.keyword != "RECORD_LAYOUT") {
        Fail(tok.text + " twice in " + node.keyword);
      }
      Next();
      std::vector<std::string> values;
      for (const Param& p : option->second) values.push_back(Value(p));
      node.options.emplace_back(option->first, std::move(values));
    }
  }

 private:
  std::vector<Token> t_;
  size_t i_ = 0;
};

const std::vector<std::string>* Option(const Node& n, const std::string& keyword) {
  for (const auto& [k, v] : n.options) {
    if (k == keyword) return &v;
  }
  return nullptr;
}

std::uint64_t Address(const std::string& text) {
  const bool hex = text.rfind("0x", 0) == 0 || text.rfind("0X", 0) == 0;
  return std::stoull(hex ? text.substr(2) : text, nullptr, hex ? 16 : 10);
}

}  // namespace

int A2lTypeSize(const std::string& type) {
  if (type == "UBYTE" || type == "SBYTE") return 1;
  if (type == "UWORD" || type == "SWORD" || type == "FLOAT16_IEEE") return 2;
  if (type == "ULONG" || type == "SLONG" || type == "FLOAT32_IEEE") return 4;
  if (type == "A_UINT64" || type == "A_INT64" || type == "FLOAT64_IEEE") return 8;
  throw std::runtime_error("not a data type: " + type);
}

std::pair<double, double> A2lTypeRange(const std::string& type) {
  if (type == "UBYTE") return {0, 255};
  if (type == "SBYTE") return {-128, 127};
  if (type == "UWORD") return {0, 65535};
  if (type == "SWORD") return {-32768, 32767};
  if (type == "ULONG") return {0, 4294967295.0};
  if (type == "SLONG") return {-2147483648.0, 2147483647.0};
  if (type == "FLOAT32_IEEE") return {-FLT_MAX, FLT_MAX};
  if (type == "FLOAT64_IEEE") return {-DBL_MAX, DBL_MAX};
  throw std::runtime_error("no range for " + type);
}

A2lFile ParseA2l(const std::string& text) {
  Parser parser(Tokenize(text));
  A2lFile file;
  if (parser.Peek().text != "ASAP2_VERSION") parser.Fail("expected ASAP2_VERSION first");
  parser.Next();
  file.version_no = std::stoi(parser.Value(Int()));
  file.upgrade_no = std::stoi(parser.Value(Int()));
  if (file.version_no != 1 || file.upgrade_no < 70) parser.Fail("expected ASAP2_VERSION 1 7x");
  const Node project = parser.ParseBlock();
  if (project.keyword != "PROJECT") throw std::runtime_error("the top block is not PROJECT");
  if (parser.Peek().kind != TokenKind::kEof) parser.Fail("text after /end PROJECT");
  file.project = project.params[0];
  std::set<std::string> objects;  // CHARACTERISTIC and AXIS_PTS share one name space
  auto claim = [&](const std::string& name, int line) {
    if (!objects.insert(name).second) throw std::runtime_error("line " + std::to_string(line) + ": duplicate " + name);
  };
  int modules = 0;
  for (const Node& module : project.children) {
    if (module.keyword != "MODULE") continue;
    ++modules;
    file.module = module.params[0];
    for (const Node& n : module.children) {
      if (n.keyword == "MOD_COMMON") {
        if (const auto* order = Option(n, "BYTE_ORDER")) file.byte_order = (*order)[0];
      } else if (n.keyword == "MOD_PAR") {
        for (const auto& [k, v] : n.options) {
          if (k == "SYSTEM_CONSTANT") file.system_constants[v[0]] = v[1];
        }
      } else if (n.keyword == "COMPU_METHOD") {
        A2lCompuMethod cm;
        cm.type = n.params[2];
        cm.unit = n.params[4];
        if (cm.type == "LINEAR") {
          const auto* coeffs = Option(n, "COEFFS_LINEAR");
          if (coeffs == nullptr) throw std::runtime_error("line " + std::to_string(n.line) + ": LINEAR without COEFFS_LINEAR");
          cm.a = std::stod((*coeffs)[0]);
          cm.b = std::stod((*coeffs)[1]);
        }
        if (!file.compu_methods.emplace(n.params[0], cm).second) throw std::runtime_error("duplicate " + n.params[0]);
      } else if (n.keyword == "RECORD_LAYOUT") {
        A2lRecordLayout rl;
        std::map<int, std::string> positions;
        for (const auto& [k, v] : n.options) {
          const int position = std::stoi(v[0]);
          if (k == "FNC_VALUES" || k == "AXIS_PTS_X" || k == "AXIS_PTS_Y") {
            if (!positions.emplace(position, k).second) {
              throw std::runtime_error("line " + std::to_string(n.line) + ": two parts at position " + v[0]);
            }
          }
          if (k == "FNC_VALUES") {
            rl.fnc_type = v[1];
            rl.fnc_index_mode = v[2];
          }
        }
        for (const auto& [position, k] : positions) {
          for (const auto& [k2, v] : n.options) {
            if (k2 == k && k != "FNC_VALUES") rl.axis_types.push_back(v[1]);
          }
        }
        if (!file.record_layouts.emplace(n.params[0], rl).second) throw std::runtime_error("duplicate " + n.params[0]);
      } else if (n.keyword == "AXIS_PTS") {
        claim(n.params[0], n.line);
        A2lAxisPts a;
        a.name = n.params[0];
        a.long_name = n.params[1];
        a.address = Address(n.params[2]);
        a.deposit = n.params[4];
        a.conversion = n.params[6];
        a.max_axis_points = std::stoi(n.params[7]);
        a.lower = std::stod(n.params[8]);
        a.upper = std::stod(n.params[9]);
        file.axis_pts[a.name] = a;
      } else if (n.keyword == "CHARACTERISTIC") {
        claim(n.params[0], n.line);
        A2lCharacteristic c;
        c.name = n.params[0];
        c.long_name = n.params[1];
        c.type = n.params[2];
        c.address = Address(n.params[3]);
        c.deposit = n.params[4];
        c.conversion = n.params[6];
        c.lower = std::stod(n.params[7]);
        c.upper = std::stod(n.params[8]);
        for (const Node& ad : n.children) {
          A2lAxisDescr d;
          d.attribute = ad.params[0];
          d.conversion = ad.params[2];
          d.max_axis_points = std::stoi(ad.params[3]);
          d.lower = std::stod(ad.params[4]);
          d.upper = std::stod(ad.params[5]);
          if (const auto* ref = Option(ad, "AXIS_PTS_REF")) d.axis_pts_ref = (*ref)[0];
          if ((d.attribute == "COM_AXIS") != !d.axis_pts_ref.empty()) {
            throw std::runtime_error("line " + std::to_string(ad.line) + ": COM_AXIS goes with AXIS_PTS_REF");
          }
          c.axes.push_back(d);
        }
        const size_t want = c.type == "VALUE" ? 0 : c.type == "CURVE" ? 1 : c.type == "MAP" ? 2 : 99;
        if (c.axes.size() != want) {
          throw std::runtime_error("line " + std::to_string(n.line) + ": " + c.type + " " + c.name + " has " +
                                   std::to_string(c.axes.size()) + " AXIS_DESCR");
        }
        file.characteristics[c.name] = c;
      } else if (n.keyword == "FUNCTION") {
        for (const Node& def : n.children) {
          if (def.keyword == "DEF_CHARACTERISTIC") file.functions[n.params[0]] = def.params;
        }
      }
    }
  }
  if (modules != 1) throw std::runtime_error("expected one MODULE");
  // References.
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) throw std::runtime_error("undefined " + what);
  };
  for (const auto& [name, a] : file.axis_pts) {
    need(file.record_layouts.count(a.deposit) == 1, "RECORD_LAYOUT " + a.deposit + " (of " + name + ")");
    need(file.compu_methods.count(a.conversion) == 1, "COMPU_METHOD " + a.conversion + " (of " + name + ")");
  }
  for (const auto& [name, c] : file.characteristics) {
    need(file.record_layouts.count(c.deposit) == 1, "RECORD_LAYOUT " + c.deposit + " (of " + name + ")");
    need(file.compu_methods.count(c.conversion) == 1, "COMPU_METHOD " + c.conversion + " (of " + name + ")");
    size_t std_axes = 0;
    for (const A2lAxisDescr& d : c.axes) {
      need(file.compu_methods.count(d.conversion) == 1, "COMPU_METHOD " + d.conversion + " (of an axis of " + name + ")");
      if (!d.axis_pts_ref.empty()) {
        need(file.axis_pts.count(d.axis_pts_ref) == 1, "AXIS_PTS " + d.axis_pts_ref + " (of " + name + ")");
        need(file.axis_pts.at(d.axis_pts_ref).max_axis_points == d.max_axis_points,
             "point count of " + d.axis_pts_ref + " as in " + name);
      }
      std_axes += d.attribute == "STD_AXIS";
    }
    need(file.record_layouts.at(c.deposit).axis_types.size() == std_axes,
         "axis points in RECORD_LAYOUT " + c.deposit + " for the STD_AXIS of " + name);
  }
  for (const auto& [function, labels] : file.functions) {
    for (const std::string& label : labels) need(objects.count(label) == 1, label + " (in FUNCTION " + function + ")");
  }
  return file;
}

}  // namespace hevcal::exports::testing
