// hevcal serve: config (defaults < --config FILE < flags), the instance lock (one server per
// database), migrate, build the router, serve.
#include <sys/resource.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "server/api/routes.h"
#include "server/api/services.h"
#include "server/auth/authenticator.h"
#include "server/cli/args.h"
#include "server/cli/command.h"
#include "server/config.h"
#include "server/http/metrics.h"
#include "server/http/router.h"
#include "server/http/server.h"
#include "server/http/static_files.h"
#include "server/jobs/job_queue.h"
#include "server/service/catalog.h"
#include "server/service/releases.h"
#include "server/signing/key_store.h"
#include "server/storage/instance_lock.h"
#include "server/util/log.h"

namespace hevcal::cli {

namespace {

// Every connection takes a descriptor: raise the soft RLIMIT_NOFILE to the hard limit (a
// soft 1024 is common), and say so when max_connections cannot fit.
void RaiseOpenFileLimit(int max_connections) {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0) return;
  if (limit.rlim_cur < limit.rlim_max) {
    rlimit raised = limit;
    raised.rlim_cur = limit.rlim_max;
    if (setrlimit(RLIMIT_NOFILE, &raised) == 0) limit = raised;
  }
  // Connections, database files, the web files read at start, some slack.
  const rlim_t needed = static_cast<rlim_t>(max_connections) + 256;
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur < needed) {
    util::LogWarning("open-file limit " + std::to_string(limit.rlim_cur) + " is below max_connections + 256 (" +
                     std::to_string(needed) + "); accepts pause when descriptors run out");
  }
}

Status ApplyFlags(const Args& args, Config* config) {
  if (auto v = args.Get("listen")) config->listen = *v;
  if (auto v = args.Get("db")) config->db_path = *v;
  if (auto v = args.Get("web")) config->web_dir = *v;
  if (auto v = args.Get("log-level")) config->log_level = *v;
  HEVCAL_ASSIGN_OR_RETURN(const auto workers, args.GetInt("workers"));
  if (workers) config->workers = static_cast<int>(*workers);
  HEVCAL_ASSIGN_OR_RETURN(const auto io_threads, args.GetInt("io-threads"));
  if (io_threads) config->io_threads = static_cast<int>(*io_threads);
  HEVCAL_ASSIGN_OR_RETURN(const auto body_limit, args.GetInt("body-limit-bytes"));
  if (body_limit) config->body_limit_bytes = static_cast<std::uint64_t>(std::max(0LL, *body_limit));
  HEVCAL_ASSIGN_OR_RETURN(const auto job_workers, args.GetInt("job-workers"));
  if (job_workers) config->job_workers = static_cast<int>(*job_workers);
  HEVCAL_ASSIGN_OR_RETURN(const auto job_queue_limit, args.GetInt("job-queue-limit"));
  if (job_queue_limit) config->job_queue_limit = static_cast<int>(*job_queue_limit);
  return Status::Ok();
}

}  // namespace

int RunServe(const std::vector<std::string>& argv) {
  // A closed stdout or a peer gone mid-write must not kill the server.
  std::signal(SIGPIPE, SIG_IGN);
  auto args = Args::Parse(argv, {"config", "listen", "db", "web", "workers", "io-threads", "log-level",
                                 "body-limit-bytes", "job-workers", "job-queue-limit"});
  if (!args.ok()) return ReportError(args.status(), "hevcal serve");
  Config config;
  if (auto file = args->Get("config")) {
    Status loaded = LoadConfigFile(*file, &config);
    if (!loaded.ok()) return ReportError(loaded, *file);
  }
  Status status = ApplyFlags(*args, &config);
  if (status.ok()) status = ValidateConfig(config);
  if (!status.ok()) return ReportError(status, args->Get("config").value_or("hevcal serve"));
  util::LogLevel level = util::LogLevel::kInfo;
  util::ParseLogLevel(config.log_level, &level);
  util::SetLogLevel(level);
  SetActiveLimits(config.limits);  // before any thread starts (core/limits.h)
  RaiseOpenFileLimit(config.max_connections);

  // One server per database, decided before anything touches the job state (a second one
  // would take over the first one's running jobs); the OS releases the lock on any exit.
  const std::filesystem::path db_parent = std::filesystem::path(config.db_path).parent_path();
  if (!db_parent.empty()) {
    std::error_code ignored;
    std::filesystem::create_directories(db_parent, ignored);
  }
  auto instance_lock = storage::InstanceLock::Acquire(config.db_path);
  if (!instance_lock.ok()) return ReportError(instance_lock.status(), config.db_path);

  auto migrated = OpenMigratedDatabase(config.db_path);
  if (!migrated.ok()) return ReportError(migrated.status(), config.db_path);
  migrated->reset();  // the pool opens its own connections

  const int workers = config.EffectiveWorkers();
  storage::DatabaseOptions db_options;
  db_options.busy_timeout_ms = config.busy_timeout_ms;
  auto pool = storage::DatabasePool::Open(config.db_path, workers + 1, db_options);
  if (!pool.ok()) return ReportError(pool.status(), config.db_path);
  auto static_files = http::StaticFiles::Load(config.web_dir);
  if (!static_files.ok()) return ReportError(static_files.status(), config.web_dir);

  // The job workers have connections of their own; running jobs a crash left behind are
  // marked interrupted and queued again before anything else runs.
  // The documents, decoded once per process, shared by the handlers and the job workers.
  service::Catalog catalog;
  jobs::JobQueueOptions job_options;
  job_options.db_path = config.db_path;
  job_options.catalog = &catalog;
  job_options.db_options = db_options;
  job_options.workers = config.EffectiveJobWorkers();
  job_options.max_queued = config.job_queue_limit;
  jobs::RunnerOptions runner_options;
  runner_options.validation = config.validation;
  auto job_queue = jobs::JobQueue::Start(job_options, jobs::DefaultRunners(runner_options));
  if (!job_queue.ok()) return ReportError(job_queue.status(), config.db_path);

  // The release signing key, beside the database (<db>.signing-keys/, 0700/0600): made at
  // the first start, loaded after; `hevcal signing-key rotate` adds keys (read at start).
  auto signing_keys = signing::KeyStore::Open(signing::KeyStore::DirFor(config.db_path), /*create=*/true);
  if (!signing_keys.ok()) return ReportError(signing_keys.status(), signing::KeyStore::DirFor(config.db_path));
  util::LogInfo("release signing key " + signing_keys->active().kid + " (" + std::to_string(signing_keys->keys().size()) +
                " key(s) in " + signing_keys->dir() + ")");
  const service::Releases releases(&catalog, &*signing_keys);

  http::Metrics metrics;
  auth::Authenticator authenticator(pool->get(), std::chrono::milliseconds(config.token_cache_ms));
  api::ApiServices services;
  services.db = pool->get();
  services.authenticator = &authenticator;
  services.metrics = &metrics;
  services.static_files = static_files->get();
  services.config = &config;
  services.jobs = job_queue->get();
  services.catalog = &catalog;
  services.releases = &releases;

  http::Router router(
      [&authenticator](std::string_view header) { return authenticator.Authenticate(header); }, &metrics);
  api::RegisterAllRoutes(router, services);

  const auto endpoint = config.ListenEndpoint();
  http::ServerOptions options;
  options.host = endpoint->first;
  options.port = endpoint->second;
  options.io_threads = config.io_threads;
  options.handler_threads = workers;
  options.large_body_bytes = config.large_body_bytes;
  options.large_body_threads = config.large_body_workers;
  options.max_connections = config.max_connections;
  options.max_connections_per_client = config.max_connections_per_client;
  options.header_timeout = std::chrono::milliseconds(config.header_timeout_ms);
  options.header_limit_bytes = config.header_limit_bytes;
  options.body_limit_bytes = config.body_limit_bytes;
  options.read_timeout = std::chrono::milliseconds(config.read_timeout_ms);
  options.write_timeout = std::chrono::milliseconds(config.write_timeout_ms);
  options.idle_timeout = std::chrono::milliseconds(config.idle_timeout_ms);
  options.drain_timeout = std::chrono::milliseconds(config.drain_timeout_ms);
  options.pipeline_limit = config.pipeline_limit;
  metrics.AddCollector([](std::string& out) {
    out += "# HELP hevcal_up 1 while the server runs.\n# TYPE hevcal_up gauge\nhevcal_up 1\n";
  });
  metrics.AddCollector([queue = job_queue->get()](std::string& out) { queue->AppendMetrics(out); });
  metrics.AddCollector([&catalog](std::string& out) { catalog.AppendMetrics(out); });
  auto server = http::HttpServer::Create(
      options, [&router](const http::Request& request) { return router.Handle(request); });
  if (!server.ok()) return ReportError(server.status(), "hevcal serve");
  http::HttpServer* raw_server = server->get();
  metrics.AddCollector([raw_server](std::string& out) {
    out += "# HELP hevcal_http_open_connections Open client connections.\n"
           "# TYPE hevcal_http_open_connections gauge\nhevcal_http_open_connections " +
           std::to_string(raw_server->open_connections()) + "\n";
  });

  // Scripts and the API-test fixture read this line to learn the port (--listen HOST:0).
  std::cout << "hevcal listening on http://" << options.host << ":" << raw_server->port() << std::endl;
  util::LogInfo("serving " + config.db_path + " on " + options.host + ":" +
                std::to_string(raw_server->port()) + " with " + std::to_string(workers) +
                " handler threads, " + std::to_string(job_options.workers) + " job workers, " +
                std::to_string((*static_files)->size()) + " static files");
  raw_server->Run();
  // Running jobs are stopped and put back in the queue; they run after the next start.
  (*job_queue)->Shutdown();
  util::LogInfo("stopped");
  return kExitOk;
}

}  // namespace hevcal::cli
