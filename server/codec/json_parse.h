// Parsing JSON text, strictly, with a location in every error: where nlohmann reports a
// byte offset, ParseJson names the JSON pointer of the value being read when the text
// broke off ("/engine/fuel_gps/3/7: invalid JSON: ... NaN is not a JSON number"), so that
// a hand-edited file's error names its field like every other input error.
//
// Stricter than nlohmann::json::parse: a key that appears twice in one object is an error
// naming it ("/engine/name: duplicate key \"name\" ..."; nlohmann keeps the last one), a
// number too large for a double (1e309, a 400-digit integer) is an error ("not finite: a
// number too large for a double"), and nesting deeper than kMaxJsonDepth is refused (every later recursive walk of
// the document stays bounded). Every body and file the service reads goes through here.
//
// Stateless functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_JSON_PARSE_H_
#define HEVCAL_SERVER_CODEC_JSON_PARSE_H_

#include <cstddef>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/status.h"

namespace hevcal::codec {

inline constexpr std::size_t kMaxJsonDepth = 100;

// The parsed document, or kInvalidArgument with a field-error message ("/a/1: invalid
// JSON ..."; "/: ..." when the error is at the top level).
Result<nlohmann::json> ParseJson(std::string_view text);

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_JSON_PARSE_H_
