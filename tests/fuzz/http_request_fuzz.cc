// Whole HTTP requests through what the server runs on them: Beast's parser with the
// server's header and body limits, then the real router with every route (request target,
// path parameters and query strings, percent-decoding, headers such as Authorization,
// If-Match, If-None-Match, Accept-Encoding, the bodies) against the fuzz database. The
// first byte picks the caller's token (none, viewer, engineer, releaser, admin, vehicle).
// Invariants: no 500 (a handler error the router had to catch), a problem body is JSON.
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <fstream>
#include <memory>

#include "server/api/routes.h"
#include "server/api/services.h"
#include "server/auth/authenticator.h"
#include "server/config.h"
#include "server/http/metrics.h"
#include "server/http/router.h"
#include "server/http/static_files.h"
#include "server/storage/token_repository.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_database.h"

namespace {

namespace beast = boost::beast;
using hevcal::Status;

void Require(const Status& status) {
  if (!status.ok()) throw std::runtime_error(status.ToString());
}

struct Server {
  std::unique_ptr<hevcal::storage::DatabasePool> pool;
  std::unique_ptr<hevcal::auth::Authenticator> authenticator;
  hevcal::http::Metrics metrics;
  std::unique_ptr<hevcal::http::StaticFiles> static_files;
  hevcal::Config config;
  std::unique_ptr<hevcal::http::Router> router;
  std::vector<std::string> tokens;  // "" then one per role
};

Server& Get() {
  static Server* server = [] {
    auto* s = new Server;
    hevcal::storage::Database& db = hevcal::fuzz::FuzzDatabase();
    s->tokens.emplace_back();
    for (const char* role : {"viewer", "engineer", "releaser", "admin", "vehicle"}) {
      auto created = hevcal::storage::CreateToken(db, role, role, "fuzz");
      Require(created.status());
      s->tokens.push_back(created->token);
    }
    auto pool = hevcal::storage::DatabasePool::Open(hevcal::fuzz::FuzzDatabasePath(), 2, {});
    Require(pool.status());
    s->pool = std::move(pool).value();
    s->authenticator = std::make_unique<hevcal::auth::Authenticator>(s->pool.get(), std::chrono::milliseconds(60000));
    const std::string web = hevcal::fuzz::FuzzDir() + "/web";
    std::filesystem::create_directories(web);
    std::ofstream(web + "/index.html") << "<!doctype html><p>fuzz</p>\n";
    auto files = hevcal::http::StaticFiles::Load(web);
    Require(files.status());
    s->static_files = std::move(files).value();
    hevcal::api::ApiServices services;
    services.db = s->pool.get();
    services.authenticator = s->authenticator.get();
    services.metrics = &s->metrics;
    services.static_files = s->static_files.get();
    services.config = &s->config;
    services.jobs = nullptr;  // job submits answer 503; their readers have their own target
    services.catalog = &hevcal::fuzz::FuzzCatalog();
    s->router = std::make_unique<hevcal::http::Router>(
        [a = s->authenticator.get()](std::string_view header) { return a->Authenticate(header); }, &s->metrics);
    hevcal::api::RegisterAllRoutes(*s->router, services);
    return s;
  }();
  return *server;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Server& server = Get();
  const std::string& token = server.tokens[data[0] % server.tokens.size()];
  beast::http::request_parser<beast::http::string_body> parser;
  parser.header_limit(16 * 1024);
  parser.body_limit(1 << 20);
  parser.eager(true);
  beast::error_code ec;
  parser.put(boost::asio::buffer(data + 1, size - 1), ec);
  if (!ec && !parser.is_done()) parser.put_eof(ec);
  if (ec || !parser.is_done()) return 0;
  hevcal::http::Request request = parser.release();
  if (!token.empty()) request.set(beast::http::field::authorization, "Bearer " + token);
  const hevcal::http::Response response = server.router->Handle(request);
  FUZZ_CHECK(response.result_int() != 500);
  const std::string content_type(response[beast::http::field::content_type]);
  if (content_type == "application/problem+json" && request.method() != beast::http::verb::head) {
    const auto problem = nlohmann::json::parse(response.body().view(), nullptr, false);
    FUZZ_CHECK(problem.is_object() && problem["status"] == response.result_int());
  }
  return 0;
}
