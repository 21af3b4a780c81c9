// References to stored versions as a request writes them, and the resolved forms a job
// records (its `inputs`):
//   reference  "p3-demo" | {"name": "p3-demo", "version": 2 | "latest" | "released"}
//              (version absent or null = the latest; "released" only where allowed:
//              calibrations)
//   resolved   {"name", "version", "sha256"}; a built-in composite cycle resolves to
//              {"name": "eec", "composite": true, "cycles": [{"name","version","sha256"}, ...]}
// The service layer (server/service/references.h) turns a Reference into a resolved one.
//
// Value types and free functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_REFERENCE_JSON_H_
#define HEVCAL_SERVER_CODEC_REFERENCE_JSON_H_

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/status.h"

namespace hevcal::codec {

struct VersionReference {
  enum class Keyword { kNone, kLatest, kReleased };
  std::string name;
  std::int64_t version = 0;  // 0: by keyword (absent = the latest)
  Keyword keyword = Keyword::kNone;
};

// Errors at `pointer` ("/vehicle/version: expected a version >= 1 or \"latest\"").
Result<VersionReference> VersionReferenceFromJson(const nlohmann::json& j, const std::string& pointer,
                                                  bool allow_released);
// "name" when only the name is given, else {"name", "version"}.
nlohmann::json VersionReferenceToJson(const VersionReference& r);
// The JSON Schema of a reference.
nlohmann::json VersionReferenceSchema(bool allow_released);

struct ResolvedVersion {
  std::string name;
  std::int64_t version = 0;
  std::string sha256;
};
nlohmann::json ResolvedVersionToJson(const ResolvedVersion& r);
Result<ResolvedVersion> ResolvedVersionFromJson(const nlohmann::json& j, const std::string& pointer);
nlohmann::json ResolvedVersionSchema();
// "name v3" for labels and summaries.
std::string VersionLabel(const ResolvedVersion& r);

// A stored cycle, or a built-in composite with the stored cycles it is made of.
struct ResolvedCycle {
  std::string name;
  bool composite = false;
  ResolvedVersion stored;                // plain cycles
  std::vector<ResolvedVersion> cycles;   // composites
};
nlohmann::json ResolvedCycleToJson(const ResolvedCycle& c);
Result<ResolvedCycle> ResolvedCycleFromJson(const nlohmann::json& j, const std::string& pointer);
nlohmann::json ResolvedCycleSchema();

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_REFERENCE_JSON_H_
