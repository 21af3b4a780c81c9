// The configuration of `hevcal serve`: defaults, overridden by a JSON config file
// (--config FILE; every field optional, unknown fields rejected, keys starting with '_'
// ignored so the file can carry "_doc" notes), overridden by command-line flags.
// deploy/config.example.json lists every field with its default and meaning.
//
// Value type; thread-compatible.
#ifndef HEVCAL_SERVER_CONFIG_H_
#define HEVCAL_SERVER_CONFIG_H_

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/limits.h"
#include "core/status.h"
#include "core/validation.h"

namespace hevcal {

struct Config {
  std::string listen = "127.0.0.1:8080";  // HOST:PORT; port 0 picks a free one
  std::string db_path = "var/hevcal.db";  // SQLite database file
  std::string web_dir = "web";            // static files of the web UI
  int workers = 0;                        // handler threads; 0 = number of cores
  std::uint64_t large_body_bytes = 1u << 20;  // requests with this much body or more run on
  int large_body_workers = 1;                 // ... this many threads of their own
  int io_threads = 1;                     // Asio I/O threads
  int max_connections = 1024;             // further connections get 503
  int max_connections_per_client = 128;   // from one client address; further ones get 503
  std::uint32_t header_limit_bytes = 16 * 1024;
  std::uint64_t body_limit_bytes = 16ull << 20;  // 16 MiB
  int header_timeout_ms = 10'000;  // a request head: a new connection's first, any once begun
  int read_timeout_ms = 30'000;   // reading one request body
  int write_timeout_ms = 30'000;  // writing one response
  int idle_timeout_ms = 60'000;   // keep-alive wait for the next request
  int drain_timeout_ms = 10'000;  // on SIGINT/SIGTERM, wait this long for in-flight requests
  int pipeline_limit = 8;         // requests read ahead per connection
  int busy_timeout_ms = 5'000;    // SQLite busy timeout
  int token_cache_ms = 5'000;     // how long a token lookup is cached
  int job_workers = 0;            // job worker threads (separate from handlers); 0 = number of cores
  int job_queue_limit = 1000;     // jobs waiting at most; a submit beyond answers 429
  std::string log_level = "info";  // debug | info | warning | error | off
  Limits limits;                   // "limits": {name: value} overrides core/limits.h's defaults
  // "validation": the release gate's checklist and limits, what every validate job of this
  // deployment runs (codec/validation_json.h; default: eec2 from 30, 35 and 40 %, udds,
  // hwfet and us06, the limits of core/validation.h).
  ValidationParams validation;

  // The host and port parts of `listen`.
  Result<std::pair<std::string, std::uint16_t>> ListenEndpoint() const;
  // Handler threads after resolving workers = 0.
  int EffectiveWorkers() const;
  // Job worker threads after resolving job_workers = 0.
  int EffectiveJobWorkers() const;
};

// Applies the fields of `file` (a JSON object) on top of `config`.
Status ApplyConfigJson(const nlohmann::json& file, Config* config);
// Reads and applies a config file. Errors name the field ("/workers: expected an integer");
// the caller puts the file name in front.
Status LoadConfigFile(const std::string& path, Config* config);
// Checks ranges (positive limits, a known log level, a valid listen address).
Status ValidateConfig(const Config& config);
// The configuration as JSON (the format of the config file).
nlohmann::json ConfigToJson(const Config& config);

// The config file's "limits" object ({"cycle_points": 50000, ...}: names of core/limits.h,
// integers) on top of `limits`; an unknown name is an error ("/limits/foo: unknown limit").
Status ApplyLimitsJson(const nlohmann::json& object, Limits* limits);
nlohmann::json LimitsToJson(const Limits& limits);

}  // namespace hevcal

#endif  // HEVCAL_SERVER_CONFIG_H_
