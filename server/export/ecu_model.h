// The calibration in an ECU's terms: the objects a label profile makes of one calibration
// (server/codec/label_profile.h), with every value quantized as the ECU holds it. The DCM,
// CDFX, A2L, typed C and tidy CSV writers all read this one model, so that their labels,
// types, axes, dimensions and values agree object by object.
//
// Objects, in file order: the parameters (VALUE), then per SOC layer the gear map (MAP: x
// speed, y APP) and, with curve_per_layer, the upshift and downshift curve of every pair
// (CURVE: x APP); with map_per_line the shift lines follow the gear maps as one MAP per
// line (x APP, y SOC) - for a SOC-dependent schedule; a 2-D schedule has curves either way.
// The three axes are described once (app, speed, soc); a shared axis is also an object of
// its own (AXIS_PTS / COM_AXIS / STUETZSTELLENVERTEILUNG) written before the tables when a
// table uses it.
//
// Quantization: raw = (physical - offset) / factor, rounded to the nearest integer for
// integer types, to the nearest float for FLOAT32_IEEE; `written` = raw * factor + offset is
// what DCM and CDFX carry (a tool that loads them against the A2L gets `raw` back exactly).
// A value outside the type's range, axis points that collapse onto one raw value, or a
// never-shift value not above every grid speed is an error naming the profile field.
//
// Plain data; thread-compatible. BuildEcuModel is thread-safe.
#ifndef HEVCAL_SERVER_EXPORT_ECU_MODEL_H_
#define HEVCAL_SERVER_EXPORT_ECU_MODEL_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "server/codec/label_profile.h"
#include "server/export/export_tables.h"

namespace hevcal::exports::internal {

enum class AxisKey { kApp = 0, kSpeed = 1, kSoc = 2 };

struct EcuAxis {
  AxisKey key = AxisKey::kApp;
  std::string name;        // "app" | "speed" | "soc" (the profile's key)
  bool shared = false;
  std::string label;       // the shared axis object's label
  std::string long_name;
  codec::Encoding encoding;  // unit filled in
  std::vector<double> exact, raw, written;
  std::optional<std::uint64_t> address;
  bool used = false;       // a table references this shared axis
};

enum class ObjectKind { kValue, kCurve, kMap };
enum class TableKind { kParameter, kGearMap, kUpshift, kDownshift };

struct EcuObject {
  ObjectKind kind = ObjectKind::kValue;
  TableKind table = TableKind::kParameter;
  std::string label, long_name, function;
  std::string profile_pointer;  // the profile entry ("/tables/upshift", "/parameters/x")
  codec::Encoding encoding;     // unit filled in
  int x_axis = -1, y_axis = -1;  // index into EcuModel::axes; -1 = none
  size_t nx = 1, ny = 1;
  // Values [y][x] (x fastest); `exact` in export units (never = the sentinel).
  std::vector<double> exact, raw, written;
  std::vector<bool> never;  // cells where the shift never happens
  std::optional<std::uint64_t> address;
  // Where the values come from, for the tidy CSV and messages.
  std::string param_name;           // the hevcal name of a parameter
  int from_gear = 0, to_gear = 0;   // shift lines
  std::optional<size_t> layer;      // objects of one SOC layer
  size_t value(size_t x, size_t y) const { return y * nx + x; }
};

struct QuantizationError {
  std::string entry;  // "tables/upshift", "axes/app", "parameters"
  double max_error = 0;
  std::string label;  // where the largest error is
  std::string unit;
};

struct EcuModel {
  const codec::LabelProfile* profile = nullptr;
  bool soc_dependent = false;
  bool map_per_line = false;  // the shift lines are maps (only for a SOC-dependent schedule)
  double never_kph = 999;
  EcuAxis axes[3];
  std::vector<EcuObject> objects;
  std::vector<QuantizationError> errors;  // per profile entry, in profile order
  bool addressed = false;  // memory.base_address given: every object has an address

  const EcuAxis& axis(int index) const { return axes[index]; }
  // One line: "largest 0.005 km/h at ShftUp_1_2 (tables/upshift); ..." or "none ...".
  std::string QuantizationSummary() const;
};

Result<EcuModel> BuildEcuModel(const CalibrationExport& c, const ExportTables& t, const codec::LabelProfile& profile);

// Bytes of an object in ECU memory (its record: axis points of inline axes first, each part
// aligned to its element size) and of a shared axis.
std::uint64_t ObjectSize(const EcuModel& m, const EcuObject& o);
std::uint64_t AxisSize(const EcuAxis& a);

}  // namespace hevcal::exports::internal

#endif  // HEVCAL_SERVER_EXPORT_ECU_MODEL_H_
