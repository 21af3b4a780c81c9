// The JSON codec of label profiles (server/codec/label_profile.h).
//
//   {"kind": "label_profile",                       required
//    "name": "tcu-a", "description": "...",
//    "shift_line_layout": "curve_per_layer" | "map_per_line",
//    "never_shift_kph": 999, "precision": "default" | "full",
//    "functions": {"shift": "HevcalShift", "params": "HevcalParams"},
//    "memory": {"base_address": "0x80040000", "byte_order": "little_endian" | "big_endian"},
//    "c_prefix": "hevcal",
//    "axes": {"app" | "speed" | "soc": {"shared": false, "label": "...", "long_name": "...",
//             ENCODING, "address": ADDRESS}},
//    "tables": {"gear_map" | "upshift" | "downshift": {"label": TEMPLATE, "long_name": TEMPLATE,
//               ENCODING, "address": ADDRESS}},
//    "parameters": {"<hevcal name>": {"label": "...", "long_name": "...", ENCODING, "address": ADDRESS}},
//    "default_parameter": {ENCODING},
//    "other_parameters": "include" | "omit"}
// ENCODING is "type": "UBYTE" | ... | "FLOAT64_IEEE" and "conversion": "identity" or
// {"factor": 0.01, "offset": 0, "unit": "km/h"} (physical = raw * factor + offset; a missing
// factor is 1, offset 0, unit hevcal's). ADDRESS is "0x..." (hex) or an integer.
// Every field but "kind" is optional and defaults to the default profile's value, so
// {"kind": "label_profile"} is the default profile. Unknown fields are errors; every error
// is a JSON pointer and a reason, and the decoded profile has passed ValidateLabelProfile.
// LabelProfileToJson writes every field (canonical: decoding it gives the same profile).
//
// Stateless functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_LABEL_PROFILE_JSON_H_
#define HEVCAL_SERVER_CODEC_LABEL_PROFILE_JSON_H_

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "server/codec/label_profile.h"

namespace hevcal::codec {

Result<LabelProfile> LabelProfileFromJson(const nlohmann::json& j);
nlohmann::json LabelProfileToJson(const LabelProfile& p);
// The JSON Schema of a profile document (the OpenAPI component LabelProfile).
nlohmann::json LabelProfileSchema();

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_LABEL_PROFILE_JSON_H_
