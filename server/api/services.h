// What the API handlers share: the database pool, the authenticator, metrics, the static
// files, the configuration, the job queue and the service layer's document catalog. Built once by `hevcal serve` (server/cli/serve.cc) and
// passed to every Register...Routes function; later capabilities (the job queue, ...) add
// a member here and set it in serve.cc.
//
// The pointed-to objects are thread-safe; the struct itself is immutable after start-up.
#ifndef HEVCAL_SERVER_API_SERVICES_H_
#define HEVCAL_SERVER_API_SERVICES_H_

#include "server/auth/authenticator.h"
#include "server/config.h"
#include "server/http/metrics.h"
#include "server/http/static_files.h"
#include "server/jobs/job_queue.h"
#include "server/service/catalog.h"
#include "server/service/releases.h"
#include "server/storage/database.h"

namespace hevcal::api {

struct ApiServices {
  storage::DatabasePool* db = nullptr;
  auth::Authenticator* authenticator = nullptr;
  http::Metrics* metrics = nullptr;
  const http::StaticFiles* static_files = nullptr;
  const Config* config = nullptr;
  jobs::JobQueue* jobs = nullptr;  // null when the server runs no queue (tests of other routes)
  service::Catalog* catalog = nullptr;  // the documents (required)
  // Signed releases with the server's signing key (null: releases are refused, 503).
  const service::Releases* releases = nullptr;
};

}  // namespace hevcal::api

#endif  // HEVCAL_SERVER_API_SERVICES_H_
