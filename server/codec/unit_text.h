// Units as files write them ("km/h", "1/min", "N·m", "kg/h", "%"), mapped to the SI-style
// units of core/ (s, m/s, rad/s, N·m, g/s, A, V, fraction). One table, read by the cycle
// importer (cycle_text.h) and the measured-run decoder (server/testcell/).
//
// ParseUnit is case-insensitive and ignores spaces; "" is no unit (nullopt). Volume flows
// (L/h, mL/s, gal/h) are their own quantity: they become g/s only with a fuel density.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_UNIT_TEXT_H_
#define HEVCAL_SERVER_CODEC_UNIT_TEXT_H_

#include <optional>
#include <string>
#include <string_view>

namespace hevcal::codec {

enum class Quantity {
  kTime,          // s
  kSpeed,         // m/s
  kAngularSpeed,  // rad/s
  kTorque,        // N·m
  kMassFlow,      // g/s
  kVolumeFlow,    // L/s
  kCurrent,       // A
  kVoltage,       // V
  kFraction,      // 1 (% → 0.01)
};

// The SI-style unit core/ uses for a quantity ("m/s").
std::string_view SiUnit(Quantity q);
// A quantity's name for messages ("speed", "angular speed").
std::string_view QuantityName(Quantity q);

struct UnitScale {
  Quantity quantity;
  double to_si = 1.0;  // value_si = value · to_si
};
std::optional<UnitScale> ParseUnit(std::string_view unit);

// The unit a name's suffix carries in hevcal's and FASTSim's naming: "speed_kph" → "km/h",
// "engine_speed_rpm" → "rpm", "fuel_gps" → "g/s", "soc_pct" → "%", "time_s" → "s",
// "cycMps" → "m/s", "cycSecs" → "s". Empty when the name carries none.
std::string UnitFromName(std::string_view name);
// The name without that suffix and the unit it carried: "engine_speed_rpm" → {"engine_speed",
// "rpm"}; {name, ""} when it carries none.
struct NameWithoutUnit {
  std::string base;
  std::string unit;
};
NameWithoutUnit SplitUnitSuffix(std::string_view name);

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_UNIT_TEXT_H_
