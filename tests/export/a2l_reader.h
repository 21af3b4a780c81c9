// A small, strict ASAP2 1.7 (ASAM MCD-2 MC) reader for the tests, written from the
// standard's keyword grammar independently of the exporter: a tokenizer (/* */ and //
// comments, "strings" with \" and "" escapes, identifiers, integers including 0x hex,
// floats) and a table-driven parser that knows, for every keyword it accepts, the types of
// its positional parameters, its optional keywords and its sub-blocks. Anything else -
// an unknown keyword, a parameter of the wrong type, an unclosed or mismatched /begin,
// an identifier that is not an ASAP2 ident, a reference to an undefined COMPU_METHOD,
// RECORD_LAYOUT or AXIS_PTS, a duplicate name - throws std::runtime_error naming the line.
//
// Plain data and free functions; thread-compatible.
#ifndef HEVCAL_TESTS_EXPORT_A2L_READER_H_
#define HEVCAL_TESTS_EXPORT_A2L_READER_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace hevcal::exports::testing {

struct A2lCompuMethod {
  std::string type;  // IDENTICAL | LINEAR | ...
  std::string unit;
  double a = 1, b = 0;  // physical = a * raw + b (LINEAR's COEFFS_LINEAR)
};

struct A2lRecordLayout {
  std::string fnc_type;                 // FNC_VALUES data type; empty for an axis layout
  std::string fnc_index_mode;           // ROW_DIR ...
  std::vector<std::string> axis_types;  // AXIS_PTS_X, AXIS_PTS_Y data types in position order
};

struct A2lAxisDescr {
  std::string attribute;  // STD_AXIS | COM_AXIS | ...
  std::string conversion;
  int max_axis_points = 0;
  double lower = 0, upper = 0;
  std::string axis_pts_ref;
};

struct A2lAxisPts {
  std::string name, long_name, deposit, conversion;
  std::uint64_t address = 0;
  int max_axis_points = 0;
  double lower = 0, upper = 0;
};

struct A2lCharacteristic {
  std::string name, long_name, type, deposit, conversion;
  std::uint64_t address = 0;
  double lower = 0, upper = 0;
  std::vector<A2lAxisDescr> axes;
};

struct A2lFile {
  int version_no = 0, upgrade_no = 0;
  std::string project, module, byte_order;
  std::map<std::string, A2lCompuMethod> compu_methods;
  std::map<std::string, A2lRecordLayout> record_layouts;
  std::map<std::string, A2lAxisPts> axis_pts;
  std::map<std::string, A2lCharacteristic> characteristics;
  std::map<std::string, std::vector<std::string>> functions;  // DEF_CHARACTERISTIC
  std::map<std::string, std::string> system_constants;
};

// Throws std::runtime_error("line N: ...") on anything that is not ASAP2 1.7 as above.
A2lFile ParseA2l(const std::string& text);

// The size in bytes of an ASAP2 data type (UBYTE 1 ... FLOAT64_IEEE 8); throws for others.
int A2lTypeSize(const std::string& type);
// The raw range of a data type ([0, 255] for UBYTE; +-max for floats).
std::pair<double, double> A2lTypeRange(const std::string& type);

}  // namespace hevcal::exports::testing

#endif  // HEVCAL_TESTS_EXPORT_A2L_READER_H_
