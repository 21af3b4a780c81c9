#include "server/codec/unit_text.h"

#include "core/units.h"

namespace hevcal::codec {
namespace {

struct UnitName {
  std::string_view text;  // normalized: lower case, no spaces
  Quantity quantity;
  double to_si;
};

constexpr double kRpm = units::kPi / 30.0;
constexpr double kGal = units::kLitersPerUsGallon;

constexpr UnitName kUnits[] = {
    {"s", Quantity::kTime, 1.0},
    {"sec", Quantity::kTime, 1.0},
    {"secs", Quantity::kTime, 1.0},
    {"seconds", Quantity::kTime, 1.0},
    {"ms", Quantity::kTime, 1e-3},
    {"us", Quantity::kTime, 1e-6},
    {"µs", Quantity::kTime, 1e-6},
    {"ns", Quantity::kTime, 1e-9},
    {"min", Quantity::kTime, 60.0},
    {"h", Quantity::kTime, 3600.0},
    {"m/s", Quantity::kSpeed, 1.0},
    {"mps", Quantity::kSpeed, 1.0},
    {"km/h", Quantity::kSpeed, 1.0 / 3.6},
    {"kph", Quantity::kSpeed, 1.0 / 3.6},
    {"kmh", Quantity::kSpeed, 1.0 / 3.6},
    {"km/hr", Quantity::kSpeed, 1.0 / 3.6},
    {"kmph", Quantity::kSpeed, 1.0 / 3.6},
    {"mph", Quantity::kSpeed, units::kMpsPerMph},
    {"mi/h", Quantity::kSpeed, units::kMpsPerMph},
    {"rpm", Quantity::kAngularSpeed, kRpm},
    {"1/min", Quantity::kAngularSpeed, kRpm},
    {"min-1", Quantity::kAngularSpeed, kRpm},
    {"min^-1", Quantity::kAngularSpeed, kRpm},
    {"u/min", Quantity::kAngularSpeed, kRpm},
    {"rev/min", Quantity::kAngularSpeed, kRpm},
    {"r/min", Quantity::kAngularSpeed, kRpm},
    {"rad/s", Quantity::kAngularSpeed, 1.0},
    {"radps", Quantity::kAngularSpeed, 1.0},
    {"rad/sec", Quantity::kAngularSpeed, 1.0},
    {"nm", Quantity::kTorque, 1.0},
    {"n·m", Quantity::kTorque, 1.0},
    {"n⋅m", Quantity::kTorque, 1.0},
    {"n*m", Quantity::kTorque, 1.0},
    {"n.m", Quantity::kTorque, 1.0},
    {"n-m", Quantity::kTorque, 1.0},
    {"knm", Quantity::kTorque, 1000.0},
    {"g/s", Quantity::kMassFlow, 1.0},
    {"gps", Quantity::kMassFlow, 1.0},
    {"mg/s", Quantity::kMassFlow, 1e-3},
    {"g/min", Quantity::kMassFlow, 1.0 / 60.0},
    {"g/h", Quantity::kMassFlow, 1.0 / 3600.0},
    {"kg/h", Quantity::kMassFlow, 1000.0 / 3600.0},
    {"kg/hr", Quantity::kMassFlow, 1000.0 / 3600.0},
    {"kg/s", Quantity::kMassFlow, 1000.0},
    {"l/s", Quantity::kVolumeFlow, 1.0},
    {"l/min", Quantity::kVolumeFlow, 1.0 / 60.0},
    {"l/h", Quantity::kVolumeFlow, 1.0 / 3600.0},
    {"l/hr", Quantity::kVolumeFlow, 1.0 / 3600.0},
    {"lph", Quantity::kVolumeFlow, 1.0 / 3600.0},
    {"ml/s", Quantity::kVolumeFlow, 1e-3},
    {"ml/min", Quantity::kVolumeFlow, 1e-3 / 60.0},
    {"ml/h", Quantity::kVolumeFlow, 1e-3 / 3600.0},
    {"gal/h", Quantity::kVolumeFlow, kGal / 3600.0},
    {"gph", Quantity::kVolumeFlow, kGal / 3600.0},
    {"a", Quantity::kCurrent, 1.0},
    {"amp", Quantity::kCurrent, 1.0},
    {"ma", Quantity::kCurrent, 1e-3},
    {"ka", Quantity::kCurrent, 1000.0},
    {"v", Quantity::kVoltage, 1.0},
    {"volt", Quantity::kVoltage, 1.0},
    {"mv", Quantity::kVoltage, 1e-3},
    {"kv", Quantity::kVoltage, 1000.0},
    {"%", Quantity::kFraction, 0.01},
    {"pct", Quantity::kFraction, 0.01},
    {"percent", Quantity::kFraction, 0.01},
    {"-", Quantity::kFraction, 1.0},
    {"1", Quantity::kFraction, 1.0},
    {"frac", Quantity::kFraction, 1.0},
    {"fraction", Quantity::kFraction, 1.0},
    {"ratio", Quantity::kFraction, 1.0},
    {"m/m", Quantity::kFraction, 1.0},
};

std::string Normalize(std::string_view unit) {
  std::string out;
  for (char c : unit) {
    if (c == ' ' || c == '\t') continue;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() > suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

std::string_view SiUnit(Quantity q) {
  switch (q) {
    case Quantity::kTime: return "s";
    case Quantity::kSpeed: return "m/s";
    case Quantity::kAngularSpeed: return "rad/s";
    case Quantity::kTorque: return "N·m";
    case Quantity::kMassFlow: return "g/s";
    case Quantity::kVolumeFlow: return "L/s";
    case Quantity::kCurrent: return "A";
    case Quantity::kVoltage: return "V";
    case Quantity::kFraction: return "1";
  }
  return "";
}

std::string_view QuantityName(Quantity q) {
  switch (q) {
    case Quantity::kTime: return "time";
    case Quantity::kSpeed: return "speed";
    case Quantity::kAngularSpeed: return "angular speed";
    case Quantity::kTorque: return "torque";
    case Quantity::kMassFlow: return "mass flow";
    case Quantity::kVolumeFlow: return "volume flow";
    case Quantity::kCurrent: return "current";
    case Quantity::kVoltage: return "voltage";
    case Quantity::kFraction: return "fraction";
  }
  return "";
}

std::optional<UnitScale> ParseUnit(std::string_view unit) {
  const std::string u = Normalize(unit);
  if (u.empty()) return std::nullopt;
  for (const UnitName& k : kUnits) {
    if (k.text == u) return UnitScale{k.quantity, k.to_si};
  }
  return std::nullopt;
}

std::string UnitFromName(std::string_view name) { return SplitUnitSuffix(name).unit; }

NameWithoutUnit SplitUnitSuffix(std::string_view name) {
  const std::string n = Normalize(name);
  if (n == "cycsecs" || n == "secs") return {std::string(name), "s"};
  if (n == "cycmps") return {std::string(name), "m/s"};
  struct Suffix {
    std::string_view suffix;
    std::string_view unit;
  };
  static constexpr Suffix kSuffixes[] = {
      {"_mps", "m/s"},  {"_m_s", "m/s"},   {"_kph", "km/h"}, {"_kmh", "km/h"}, {"_km_h", "km/h"},
      {"_mph", "mph"},  {"_rpm", "rpm"},   {"_radps", "rad/s"}, {"_rad_s", "rad/s"}, {"_nm", "N·m"},
      {"_gps", "g/s"},  {"_g_s", "g/s"},   {"_kgph", "kg/h"}, {"_kg_h", "kg/h"}, {"_lph", "L/h"},
      {"_l_h", "L/h"},  {"_pct", "%"},     {"_ms", "ms"},    {"_s", "s"},      {"_a", "A"},
      {"_v", "V"},      {"_frac", "1"},
  };
  for (const Suffix& s : kSuffixes) {
    if (EndsWith(n, s.suffix)) return {std::string(name.substr(0, name.size() - s.suffix.size())), std::string(s.unit)};
  }
  return {std::string(name), ""};
}

}  // namespace hevcal::codec
