// The signing keys of a hevcal installation, kept beside its database: the folder
// "<db>.signing-keys/" (mode 0700) holds one "<kid>.pem" per key (PKCS#8, mode 0600) and
// "keys.json" (mode 0600): {"active": kid, "keys": [{"kid", "created_at"}, ...]}, oldest
// first. Open(create) makes the first key when there is none; Rotate() makes a new key the
// active one while every older key stays listed (and in Jwks()), so signatures made before
// a rotation still verify. Files are written to a temporary name and renamed, so a crash
// leaves the old set or the new one.
//
// Thread-compatible: one process opens a store; Rotate() is for the CLI (the server takes
// the store as it was at start).
#ifndef HEVCAL_SERVER_SIGNING_KEY_STORE_H_
#define HEVCAL_SERVER_SIGNING_KEY_STORE_H_

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "server/signing/ed25519.h"

namespace hevcal::signing {

struct SigningKey {
  std::string kid;
  std::string created_at;  // ISO 8601 UTC
  Ed25519Key key;
};

class KeyStore {
 public:
  // "<db_path>.signing-keys".
  static std::string DirFor(std::string_view db_path);
  // Opens the folder; with `create`, makes it and a first key when missing. kNotFound when
  // there is no store and !create; kDataLoss when a file is unreadable or not a key.
  static Result<KeyStore> Open(const std::string& dir, bool create);

  const SigningKey& active() const { return keys_[active_]; }
  const std::vector<SigningKey>& keys() const { return keys_; }
  const std::string& dir() const { return dir_; }

  // A new key becomes the active one; the old ones stay for verification.
  Result<SigningKey> Rotate();

  // {"keys": [public JWK of every key, the active one first]} (RFC 7517 / RFC 8037).
  nlohmann::json Jwks() const;
  // The 64-byte signature of `message` by the active key.
  Result<std::string> Sign(std::string_view message) const;

 private:
  KeyStore() = default;
  Status Save() const;
  Result<SigningKey> AddKey();

  std::string dir_;
  std::vector<SigningKey> keys_;
  size_t active_ = 0;
};

}  // namespace hevcal::signing

#endif  // HEVCAL_SERVER_SIGNING_KEY_STORE_H_
