#include "server/signing/release_manifest.h"

#include "server/signing/ed25519.h"
#include "server/util/sha256.h"

namespace hevcal::signing {
namespace {

constexpr std::string_view kKind = "hevcal_release_manifest";

Status Field(const std::string& pointer, const std::string& reason) { return Status::FieldError(pointer, reason); }

}  // namespace

ManifestFile FileEntry(std::string file_name, std::string_view bytes) {
  return {std::move(file_name), util::Sha256Hex(bytes), bytes.size()};
}

nlohmann::json ManifestToJson(const ReleaseManifest& m) {
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [format, f] : m.files) {
    files[format] = {{"file_name", f.file_name}, {"sha256", f.sha256}, {"size", f.size}};
  }
  nlohmann::json profile = nullptr;
  if (m.profile) profile = {{"name", m.profile->first}, {"version", m.profile->second}};
  const nlohmann::json gate = {
      {"validation_job_id", m.validation_job_id > 0 ? nlohmann::json(m.validation_job_id) : nlohmann::json(nullptr)},
      {"override_reason", m.override_reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(m.override_reason)}};
  return {{"kind", kKind},       {"manifest_version", 1},       {"calibration", m.calibration},
          {"version", m.version}, {"state", m.state},           {"released_by", m.released_by},
          {"released_at", m.released_at}, {"note", m.note},     {"profile", profile},
          {"key_id", m.key_id},  {"release_gate", gate},        {"files", files}};
}

std::string CanonicalManifestBytes(const ReleaseManifest& m) { return ManifestToJson(m).dump(); }

Result<ReleaseManifest> ParseManifest(std::string_view bytes) {
  const nlohmann::json j = nlohmann::json::parse(bytes, nullptr, false);
  if (!j.is_object()) return Status::InvalidArgument("the manifest is not a JSON object");
  // Every member's type is checked before it is read: json::value() throws on a member of
  // another type ({"kind": 5}), and a manifest is a file from outside.
  if (const auto kind = j.find("kind"); kind == j.end() || !kind->is_string() || *kind != kKind) {
    return Field("/kind", "expected \"hevcal_release_manifest\"");
  }
  ReleaseManifest m;
  auto text = [&](const char* key, std::string& out) -> Status {
    if (!j.contains(key) || !j[key].is_string()) return Field(std::string("/") + key, "expected a string");
    out = j[key].get<std::string>();
    return Status::Ok();
  };
  HEVCAL_RETURN_IF_ERROR(text("calibration", m.calibration));
  HEVCAL_RETURN_IF_ERROR(text("state", m.state));
  HEVCAL_RETURN_IF_ERROR(text("released_by", m.released_by));
  HEVCAL_RETURN_IF_ERROR(text("released_at", m.released_at));
  HEVCAL_RETURN_IF_ERROR(text("note", m.note));
  HEVCAL_RETURN_IF_ERROR(text("key_id", m.key_id));
  if (!j.contains("version") || !j["version"].is_number_integer()) return Field("/version", "expected an integer");
  m.version = j["version"].get<std::int64_t>();
  if (j.contains("profile") && j["profile"].is_object()) {
    const nlohmann::json& p = j["profile"];
    if (!p.contains("name") || !p["name"].is_string()) return Field("/profile/name", "expected a string");
    if (!p.contains("version") || !p["version"].is_number_integer()) {
      return Field("/profile/version", "expected an integer");
    }
    m.profile = {p["name"].get<std::string>(), p["version"].get<std::int64_t>()};
  }
  // Manifests signed before the release gate have no release_gate.
  if (const auto gate = j.find("release_gate"); gate != j.end() && gate->is_object()) {
    if (const auto id = gate->find("validation_job_id"); id != gate->end() && id->is_number_integer()) {
      m.validation_job_id = id->get<std::int64_t>();
    }
    if (const auto why = gate->find("override_reason"); why != gate->end() && why->is_string()) {
      m.override_reason = why->get<std::string>();
    }
  }
  if (!j.contains("files") || !j["files"].is_object()) return Field("/files", "expected an object");
  for (const auto& [format, f] : j["files"].items()) {
    const std::string where = "/files/" + format;
    if (!f.is_object() || !f.contains("file_name") || !f["file_name"].is_string() || !f.contains("sha256") ||
        !f["sha256"].is_string() || !f.contains("size") || !f["size"].is_number_unsigned()) {
      return Field(where, "expected {\"file_name\", \"sha256\", \"size\"}");
    }
    m.files[format] = {f["file_name"].get<std::string>(), f["sha256"].get<std::string>(),
                       f["size"].get<std::uint64_t>()};
  }
  return m;
}

Result<std::string> PublicKeyFor(const nlohmann::json& keys, const std::string& key_id) {
  std::vector<nlohmann::json> candidates;
  if (keys.is_object() && keys.contains("keys") && keys["keys"].is_array()) {
    for (const nlohmann::json& k : keys["keys"]) candidates.push_back(k);
  } else {
    candidates.push_back(keys);
  }
  std::string problem = "no key has kid " + key_id;
  for (const nlohmann::json& jwk : candidates) {
    std::string kid;
    auto raw = PublicKeyFromJwk(jwk, &kid);
    if (!raw.ok()) {
      problem = raw.status().message();
      continue;
    }
    if (kid != key_id) continue;
    if (KeyId(*raw) != key_id) return Status::InvalidArgument("the key listed as " + key_id + " has another thumbprint");
    return raw;
  }
  return Status::InvalidArgument(problem);
}

Result<ReleaseManifest> VerifyRelease(std::string_view manifest_bytes, std::string_view signature_base64,
                                      const nlohmann::json& keys, const std::vector<DownloadedFile>& files) {
  auto parsed = ParseManifest(manifest_bytes);
  if (!parsed.ok()) return Status::InvalidArgument("manifest: " + parsed.status().message());
  const ReleaseManifest& m = *parsed;
  auto signature = Base64Decode(signature_base64);
  if (!signature.ok()) return Status::InvalidArgument("signature: " + signature.status().message());
  auto key = PublicKeyFor(keys, m.key_id);
  if (!key.ok()) return Status::InvalidArgument("key: " + key.status().message());
  HEVCAL_RETURN_IF_ERROR(VerifyEd25519(*key, manifest_bytes, *signature));
  if (m.state != "released") return Status::InvalidArgument("manifest: state is '" + m.state + "', not released");
  for (const DownloadedFile& file : files) {
    const std::string sha = util::Sha256Hex(file.bytes);
    const ManifestFile* entry = nullptr;
    for (const auto& [format, f] : m.files) {
      if (f.file_name == file.name) entry = &f;
    }
    for (const auto& [format, f] : m.files) {
      if (entry == nullptr && f.sha256 == sha) entry = &f;
    }
    if (entry == nullptr) return Status::InvalidArgument(file.name + ": not in the manifest (no entry has its name or SHA-256)");
    if (entry->size != file.bytes.size()) {
      return Status::InvalidArgument(file.name + ": " + std::to_string(file.bytes.size()) + " bytes, the manifest says " +
                                     std::to_string(entry->size) + " (" + entry->file_name + ")");
    }
    if (entry->sha256 != sha) {
      return Status::InvalidArgument(file.name + ": SHA-256 " + sha + " differs from the manifest's " + entry->sha256 +
                                     " (" + entry->file_name + ")");
    }
  }
  return parsed;
}

}  // namespace hevcal::signing
