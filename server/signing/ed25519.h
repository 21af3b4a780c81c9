// Ed25519 signatures (RFC 8032) through OpenSSL 3's EVP interface, and the encodings around
// them: base64 (RFC 4648 section 4, the signature files), base64url without padding (section
// 5, JWK "x") and JWKs of public keys (RFC 8037: {"kty":"OKP","crv":"Ed25519","x","kid"}).
//
// Keys: the private key as PKCS#8 PEM text, the public key as its 32 raw bytes; a key's id
// (kid) is its RFC 7638 JWK thumbprint (base64url of the SHA-256 of the canonical
// {"crv","kty","x"}), so anyone holding the public key can recompute it.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_SIGNING_ED25519_H_
#define HEVCAL_SERVER_SIGNING_ED25519_H_

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/status.h"

namespace hevcal::signing {

inline constexpr size_t kPublicKeyBytes = 32;
inline constexpr size_t kSignatureBytes = 64;

struct Ed25519Key {
  std::string private_pem;  // PKCS#8 PEM ("-----BEGIN PRIVATE KEY-----")
  std::string public_raw;   // 32 bytes
};

// A fresh key from OpenSSL's random generator.
Result<Ed25519Key> GenerateEd25519Key();
// The key of a PKCS#8 PEM text (its public half derived).
Result<Ed25519Key> Ed25519KeyFromPem(std::string_view private_pem);

// The 64-byte signature of `message`.
Result<std::string> SignEd25519(std::string_view private_pem, std::string_view message);
// Ok when `signature` (64 bytes) signs `message` under `public_raw` (32 bytes); else
// kInvalidArgument saying why ("signature does not match").
Status VerifyEd25519(std::string_view public_raw, std::string_view message, std::string_view signature);

std::string Base64(std::string_view bytes);
// Strict: the RFC 4648 alphabet, '=' padding; surrounding whitespace (a trailing newline) is
// ignored.
Result<std::string> Base64Decode(std::string_view text);
std::string Base64Url(std::string_view bytes);  // no padding
Result<std::string> Base64UrlDecode(std::string_view text);

// RFC 7638 thumbprint of the Ed25519 public key.
std::string KeyId(std::string_view public_raw);
// {"kty":"OKP","crv":"Ed25519","x":<base64url>,"kid":<KeyId>,"use":"sig","alg":"EdDSA"}.
nlohmann::json PublicJwk(std::string_view public_raw);
// The 32-byte public key of a JWK (kty OKP, crv Ed25519); its "kid" is returned in `kid`
// (the thumbprint when it has none).
Result<std::string> PublicKeyFromJwk(const nlohmann::json& jwk, std::string* kid);

}  // namespace hevcal::signing

#endif  // HEVCAL_SERVER_SIGNING_ED25519_H_
