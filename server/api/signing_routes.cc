// /api/v1/signing-keys: the public keys that verify release manifests, as a JWKS (RFC 7517,
// RFC 8037: OKP / Ed25519, kid = RFC 7638 thumbprint), the active key first. Keys retired by
// `hevcal signing-key rotate` stay listed, so manifests signed before a rotation verify.
#include "server/api/route_util.h"
#include "server/api/routes.h"

namespace hevcal::api {

void RegisterSigningKeyRoutes(http::Router& router, const ApiServices& services) {
  const service::Releases* releases = services.releases;
  router.Add({http::Verb::get, "/api/v1/signing-keys", auth::Access::kReleasedRead,
              [releases](const http::RequestContext&) -> Result<http::Response> {
                if (releases == nullptr) return Status::Unavailable("this server has no signing key");
                return http::JsonResponse(http::HttpStatus::ok, releases->keys().Jwks());
              },
              openapi::Operation("listSigningKeys", "The release signing keys (JWKS)",
                                 "Every Ed25519 public key of this server as a JWK Set, the active one first: "
                                 "the key whose kid is a manifest's key_id verifies its manifest.sig.",
                                 {{"200", openapi::JsonResponse("The JWK Set", openapi::Ref("Jwks"))},
                                  {"503", openapi::ProblemResponse("The server runs without a signing key")}})});
}

}  // namespace hevcal::api
