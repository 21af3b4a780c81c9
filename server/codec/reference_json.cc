#include "server/codec/reference_json.h"

#include "server/codec/json_reader.h"

namespace hevcal::codec {

using Json = nlohmann::json;

Result<VersionReference> VersionReferenceFromJson(const Json& j, const std::string& pointer, bool allow_released) {
  VersionReference ref;
  if (j.is_string()) {
    ref.name = j.get<std::string>();
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      if (key != "name" && key != "version") return Status::FieldError(pointer + "/" + PointerEscape(key), "unknown field");
    }
    const auto name = j.find("name");
    if (name == j.end() || !name->is_string()) return Status::FieldError(pointer + "/name", "expected a string");
    ref.name = name->get<std::string>();
    const auto version = j.find("version");
    if (version != j.end() && !version->is_null()) {
      if (version->is_number_integer() && version->get<std::int64_t>() >= 1) {
        ref.version = version->get<std::int64_t>();
      } else if (version->is_string() && *version == "latest") {
        ref.keyword = VersionReference::Keyword::kLatest;
      } else if (version->is_string() && allow_released && *version == "released") {
        ref.keyword = VersionReference::Keyword::kReleased;
      } else {
        return Status::FieldError(pointer + "/version", allow_released
                                                            ? "expected a version >= 1, \"latest\" or \"released\""
                                                            : "expected a version >= 1 or \"latest\"");
      }
    }
  } else {
    return Status::FieldError(pointer, "expected a name or {\"name\", \"version\"}");
  }
  if (ref.name.empty()) return Status::FieldError(pointer, "the name is empty");
  return ref;
}

Json VersionReferenceToJson(const VersionReference& r) {
  if (r.version > 0) return Json{{"name", r.name}, {"version", r.version}};
  switch (r.keyword) {
    case VersionReference::Keyword::kLatest: return Json{{"name", r.name}, {"version", "latest"}};
    case VersionReference::Keyword::kReleased: return Json{{"name", r.name}, {"version", "released"}};
    case VersionReference::Keyword::kNone: break;
  }
  return r.name;
}

Json VersionReferenceSchema(bool allow_released) {
  Json words = allow_released ? Json{"latest", "released"} : Json{"latest"};
  return Json{{"oneOf",
               {Json{{"type", "string"}, {"minLength", 1}, {"description", "a name: its latest version"}},
                Json{{"type", "object"},
                     {"required", {"name"}},
                     {"additionalProperties", false},
                     {"properties",
                      {{"name", {{"type", "string"}, {"minLength", 1}}},
                       {"version", {{"oneOf", {Json{{"type", "integer"}, {"minimum", 1}}, Json{{"enum", words}},
                                               Json{{"type", "null"}}}}}}}}}}}};
}

Json ResolvedVersionToJson(const ResolvedVersion& r) {
  return Json{{"name", r.name}, {"version", r.version}, {"sha256", r.sha256}};
}

Result<ResolvedVersion> ResolvedVersionFromJson(const Json& j, const std::string& pointer) {
  ObjectReader r(j, pointer);
  ResolvedVersion out;
  out.name = r.String("name");
  out.version = r.Integer("version");
  out.sha256 = r.String("sha256");
  HEVCAL_RETURN_IF_ERROR(r.Finish());
  return out;
}

Json ResolvedVersionSchema() {
  return Json{{"type", "object"},
              {"required", {"name", "version", "sha256"}},
              {"properties",
               {{"name", {{"type", "string"}}},
                {"version", {{"type", "integer"}, {"minimum", 1}}},
                {"sha256", {{"type", "string"}}}}}};
}

std::string VersionLabel(const ResolvedVersion& r) { return r.name + " v" + std::to_string(r.version); }

Json ResolvedCycleToJson(const ResolvedCycle& c) {
  if (!c.composite) return ResolvedVersionToJson(c.stored);
  Json cycles = Json::array();
  for (const ResolvedVersion& v : c.cycles) cycles.push_back(ResolvedVersionToJson(v));
  return Json{{"name", c.name}, {"composite", true}, {"cycles", std::move(cycles)}};
}

Result<ResolvedCycle> ResolvedCycleFromJson(const Json& j, const std::string& pointer) {
  ResolvedCycle out;
  if (!j.is_object() || !j.value("composite", false)) {
    HEVCAL_ASSIGN_OR_RETURN(out.stored, ResolvedVersionFromJson(j, pointer));
    out.name = out.stored.name;
    return out;
  }
  ObjectReader r(j, pointer);
  out.name = r.String("name");
  out.composite = r.BoolOr("composite", true);
  const Json* cycles = r.Raw("cycles");
  if (cycles == nullptr || !cycles->is_array()) r.Fail("cycles", "expected an array");
  HEVCAL_RETURN_IF_ERROR(r.Finish());
  for (std::size_t i = 0; i < cycles->size(); ++i) {
    HEVCAL_ASSIGN_OR_RETURN(ResolvedVersion v,
                            ResolvedVersionFromJson((*cycles)[i], r.PointerTo("cycles") + "/" + std::to_string(i)));
    out.cycles.push_back(std::move(v));
  }
  return out;
}

Json ResolvedCycleSchema() {
  return Json{{"oneOf",
               {ResolvedVersionSchema(),
                Json{{"type", "object"},
                     {"required", {"name", "composite", "cycles"}},
                     {"properties",
                      {{"name", {{"type", "string"}}},
                       {"composite", {{"const", true}}},
                       {"cycles", {{"type", "array"}, {"items", ResolvedVersionSchema()}}}}}}}}};
}

}  // namespace hevcal::codec
