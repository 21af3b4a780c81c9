#include "server/signing/ed25519.h"

#include <openssl/evp.h>
#include <openssl/pem.h>

#include <memory>

#include "server/util/sha256.h"

namespace hevcal::signing {
namespace {

using PKey = std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)>;
using Bio = std::unique_ptr<BIO, decltype(&BIO_free)>;
using MdCtx = std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)>;

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

Result<PKey> ReadPrivate(std::string_view pem) {
  Bio bio(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())), &BIO_free);
  if (!bio) return Status::Internal("OpenSSL: no memory for a BIO");
  PKey key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr), &EVP_PKEY_free);
  if (!key || EVP_PKEY_get_base_id(key.get()) != EVP_PKEY_ED25519) {
    return Status::InvalidArgument("not an Ed25519 private key in PKCS#8 PEM");
  }
  return key;
}

Result<std::string> PublicOf(EVP_PKEY* key) {
  std::string raw(kPublicKeyBytes, '\0');
  size_t length = raw.size();
  if (EVP_PKEY_get_raw_public_key(key, reinterpret_cast<unsigned char*>(raw.data()), &length) != 1 ||
      length != kPublicKeyBytes) {
    return Status::Internal("OpenSSL: cannot read the Ed25519 public key");
  }
  return raw;
}

int Sextet(char c) {
  for (int i = 0; i < 64; ++i) {
    if (kAlphabet[i] == c) return i;
  }
  return -1;
}

}  // namespace

Result<Ed25519Key> GenerateEd25519Key() {
  EVP_PKEY* raw_key = EVP_PKEY_Q_keygen(nullptr, nullptr, "ED25519");
  if (raw_key == nullptr) return Status::Internal("OpenSSL: Ed25519 key generation failed");
  PKey key(raw_key, &EVP_PKEY_free);
  Bio bio(BIO_new(BIO_s_mem()), &BIO_free);
  if (!bio || PEM_write_bio_PrivateKey(bio.get(), key.get(), nullptr, nullptr, 0, nullptr, nullptr) != 1) {
    return Status::Internal("OpenSSL: cannot write the private key");
  }
  char* data = nullptr;
  const long length = BIO_get_mem_data(bio.get(), &data);
  Ed25519Key out;
  out.private_pem.assign(data, static_cast<size_t>(length));
  HEVCAL_ASSIGN_OR_RETURN(out.public_raw, PublicOf(key.get()));
  return out;
}

Result<Ed25519Key> Ed25519KeyFromPem(std::string_view private_pem) {
  HEVCAL_ASSIGN_OR_RETURN(PKey key, ReadPrivate(private_pem));
  Ed25519Key out;
  out.private_pem = std::string(private_pem);
  HEVCAL_ASSIGN_OR_RETURN(out.public_raw, PublicOf(key.get()));
  return out;
}

Result<std::string> SignEd25519(std::string_view private_pem, std::string_view message) {
  HEVCAL_ASSIGN_OR_RETURN(PKey key, ReadPrivate(private_pem));
  MdCtx ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  std::string signature(kSignatureBytes, '\0');
  size_t length = signature.size();
  if (!ctx || EVP_DigestSignInit(ctx.get(), nullptr, nullptr, nullptr, key.get()) != 1 ||
      EVP_DigestSign(ctx.get(), reinterpret_cast<unsigned char*>(signature.data()), &length,
                     reinterpret_cast<const unsigned char*>(message.data()), message.size()) != 1 ||
      length != kSignatureBytes) {
    return Status::Internal("OpenSSL: Ed25519 signing failed");
  }
  return signature;
}

Status VerifyEd25519(std::string_view public_raw, std::string_view message, std::string_view signature) {
  if (public_raw.size() != kPublicKeyBytes) return Status::InvalidArgument("the public key is not 32 bytes");
  if (signature.size() != kSignatureBytes) {
    return Status::InvalidArgument("the signature is " + std::to_string(signature.size()) + " bytes, not 64");
  }
  PKey key(EVP_PKEY_new_raw_public_key(EVP_PKEY_ED25519, nullptr,
                                       reinterpret_cast<const unsigned char*>(public_raw.data()), public_raw.size()),
           &EVP_PKEY_free);
  MdCtx ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  if (!key || !ctx || EVP_DigestVerifyInit(ctx.get(), nullptr, nullptr, nullptr, key.get()) != 1) {
    return Status::Internal("OpenSSL: cannot set up Ed25519 verification");
  }
  if (EVP_DigestVerify(ctx.get(), reinterpret_cast<const unsigned char*>(signature.data()), signature.size(),
                       reinterpret_cast<const unsigned char*>(message.data()), message.size()) != 1) {
    return Status::InvalidArgument("the signature does not match the manifest bytes and key");
  }
  return Status::Ok();
}

std::string Base64(std::string_view bytes) {
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], kAlphabet[v & 63]};
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63]};
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

Result<std::string> Base64Decode(std::string_view text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.remove_suffix(1);
  while (!text.empty() && (text.front() == ' ' || text.front() == '\n')) text.remove_prefix(1);
  if (text.size() % 4 != 0) return Status::InvalidArgument("not base64: the length is not a multiple of 4");
  std::string out;
  for (size_t i = 0; i < text.size(); i += 4) {
    int s[4];
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + static_cast<size_t>(k)];
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        s[k] = 0;
        ++pad;
        continue;
      }
      if (pad > 0 || (s[k] = Sextet(c)) < 0) return Status::InvalidArgument("not base64: bad character");
    }
    const unsigned v = (static_cast<unsigned>(s[0]) << 18) | (static_cast<unsigned>(s[1]) << 12) |
                       (static_cast<unsigned>(s[2]) << 6) | static_cast<unsigned>(s[3]);
    out.push_back(static_cast<char>(v >> 16));
    if (pad < 2) out.push_back(static_cast<char>((v >> 8) & 0xff));
    if (pad < 1) out.push_back(static_cast<char>(v & 0xff));
  }
  return out;
}

std::string Base64Url(std::string_view bytes) {
  std::string s = Base64(bytes);
  while (!s.empty() && s.back() == '=') s.pop_back();
  for (char& c : s) c = c == '+' ? '-' : c == '/' ? '_' : c;
  return s;
}

Result<std::string> Base64UrlDecode(std::string_view text) {
  std::string s(text);
  for (char& c : s) {
    if (c == '+' || c == '/' || c == '=') return Status::InvalidArgument("not base64url: '+', '/' or '='");
    c = c == '-' ? '+' : c == '_' ? '/' : c;
  }
  while (s.size() % 4 != 0) s.push_back('=');
  return Base64Decode(s);
}

std::string KeyId(std::string_view public_raw) {
  // RFC 7638: the members crv, kty, x in lexicographic order, no whitespace.
  const std::string canonical = R"({"crv":"Ed25519","kty":"OKP","x":")" + Base64Url(public_raw) + "\"}";
  std::string digest;
  const std::string hex = util::Sha256Hex(canonical);
  for (size_t i = 0; i < hex.size(); i += 2) digest.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return Base64Url(digest);
}

nlohmann::json PublicJwk(std::string_view public_raw) {
  return {{"kty", "OKP"}, {"crv", "Ed25519"}, {"x", Base64Url(public_raw)}, {"kid", KeyId(public_raw)},
          {"use", "sig"}, {"alg", "EdDSA"}};
}

Result<std::string> PublicKeyFromJwk(const nlohmann::json& jwk, std::string* kid) {
  if (!jwk.is_object()) return Status::InvalidArgument("a JWK is a JSON object");
  // Types checked before reading: json::value() throws on a member of another type.
  const auto is = [&](const char* key, const char* text) {
    const auto it = jwk.find(key);
    return it != jwk.end() && it->is_string() && *it == text;
  };
  if (!is("kty", "OKP") || !is("crv", "Ed25519")) {
    return Status::InvalidArgument("the JWK is not kty OKP, crv Ed25519");
  }
  if (!jwk.contains("x") || !jwk["x"].is_string()) return Status::InvalidArgument("the JWK has no \"x\"");
  auto raw = Base64UrlDecode(jwk["x"].get<std::string>());
  if (!raw.ok() || raw->size() != kPublicKeyBytes) {
    return Status::InvalidArgument("the JWK's \"x\" is not 32 bytes of base64url");
  }
  if (kid != nullptr) *kid = jwk.contains("kid") && jwk["kid"].is_string() ? jwk["kid"].get<std::string>() : KeyId(*raw);
  return std::move(raw).value();
}

}  // namespace hevcal::signing
