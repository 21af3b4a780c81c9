#include "server/signing/key_store.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "server/util/time.h"

namespace hevcal::signing {
namespace fs = std::filesystem;
namespace {

// Writes `bytes` to `path` with mode 0600 through a temporary file and a rename.
Status WritePrivateFile(const fs::path& path, std::string_view bytes) {
  const fs::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) return Status::Unavailable(tmp.string() + ": cannot be written: " + std::strerror(errno));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) {
      ::close(fd);
      return Status::Unavailable(tmp.string() + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
  // The mode is 0600 whatever the umask made of it.
  if (::fchmod(fd, 0600) != 0 || ::fsync(fd) != 0 || ::close(fd) != 0) {
    return Status::Unavailable(tmp.string() + ": cannot be finished: " + std::strerror(errno));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return Status::Unavailable(path.string() + ": cannot be renamed into place: " + ec.message());
  return Status::Ok();
}

Result<std::string> ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::DataLoss(path.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string KeyStore::DirFor(std::string_view db_path) { return std::string(db_path) + ".signing-keys"; }

Result<KeyStore> KeyStore::Open(const std::string& dir, bool create) {
  KeyStore store;
  store.dir_ = dir;
  const fs::path index = fs::path(dir) / "keys.json";
  std::error_code ec;
  if (!fs::exists(index, ec)) {
    if (!create) return Status::NotFound(dir + ": no signing keys (keys.json is missing)");
    fs::create_directories(dir, ec);
    if (ec) return Status::Unavailable(dir + ": cannot be created: " + ec.message());
    if (::chmod(dir.c_str(), 0700) != 0) return Status::Unavailable(dir + ": cannot be made private");
    HEVCAL_RETURN_IF_ERROR(store.AddKey().status());
    HEVCAL_RETURN_IF_ERROR(store.Save());
    return store;
  }
  HEVCAL_ASSIGN_OR_RETURN(const std::string text, ReadFile(index));
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("keys") || !j["keys"].is_array() || !j.contains("active") ||
      !j["active"].is_string()) {
    return Status::DataLoss(index.string() + ": not a key index");
  }
  for (const nlohmann::json& entry : j["keys"]) {
    if (!entry.is_object() || !entry.contains("kid") || !entry["kid"].is_string()) {
      return Status::DataLoss(index.string() + ": a key entry has no kid");
    }
    SigningKey key;
    key.kid = entry["kid"].get<std::string>();
    key.created_at = entry.value("created_at", "");
    HEVCAL_ASSIGN_OR_RETURN(const std::string pem, ReadFile(fs::path(dir) / (key.kid + ".pem")));
    auto parsed = Ed25519KeyFromPem(pem);
    if (!parsed.ok()) return Status::DataLoss(key.kid + ".pem: " + parsed.status().message());
    key.key = std::move(parsed).value();
    if (KeyId(key.key.public_raw) != key.kid) return Status::DataLoss(key.kid + ".pem: holds a different key");
    if (key.kid == j["active"].get<std::string>()) store.active_ = store.keys_.size();
    store.keys_.push_back(std::move(key));
  }
  if (store.keys_.empty() || store.keys_[store.active_].kid != j["active"].get<std::string>()) {
    return Status::DataLoss(index.string() + ": the active key is not listed");
  }
  return store;
}

Result<SigningKey> KeyStore::AddKey() {
  SigningKey key;
  HEVCAL_ASSIGN_OR_RETURN(key.key, GenerateEd25519Key());
  key.kid = KeyId(key.key.public_raw);
  key.created_at = util::NowRfc3339();
  HEVCAL_RETURN_IF_ERROR(WritePrivateFile(fs::path(dir_) / (key.kid + ".pem"), key.key.private_pem));
  keys_.push_back(key);
  active_ = keys_.size() - 1;
  return key;
}

Result<SigningKey> KeyStore::Rotate() {
  HEVCAL_ASSIGN_OR_RETURN(SigningKey key, AddKey());
  HEVCAL_RETURN_IF_ERROR(Save());
  return key;
}

Status KeyStore::Save() const {
  nlohmann::json keys = nlohmann::json::array();
  for (const SigningKey& k : keys_) keys.push_back({{"kid", k.kid}, {"created_at", k.created_at}});
  const nlohmann::json index = {{"active", keys_[active_].kid}, {"keys", keys}};
  return WritePrivateFile(fs::path(dir_) / "keys.json", index.dump(2) + "\n");
}

nlohmann::json KeyStore::Jwks() const {
  nlohmann::json keys = nlohmann::json::array();
  keys.push_back(PublicJwk(active().key.public_raw));
  for (size_t i = keys_.size(); i-- > 0;) {
    if (i != active_) keys.push_back(PublicJwk(keys_[i].key.public_raw));
  }
  return {{"keys", keys}};
}

Result<std::string> KeyStore::Sign(std::string_view message) const {
  return SignEd25519(active().key.private_pem, message);
}

}  // namespace hevcal::signing
