#include "server/config.h"

#include <charconv>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include "server/codec/json_parse.h"
#include "server/codec/validation_json.h"
#include "server/util/log.h"

namespace hevcal {
namespace {

using Json = nlohmann::json;

template <typename T>
Status ReadInteger(const Json& value, const std::string& key, T* out) {
  if (!value.is_number_integer()) return Status::FieldError("/" + key, "expected an integer");
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) {
      return Status::FieldError("/" + key, "too large");
    }
    *out = static_cast<T>(v);
    return Status::Ok();
  }
  const auto v = value.get<std::int64_t>();
  if (v < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
      (v > 0 && static_cast<std::uint64_t>(v) > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))) {
    return Status::FieldError("/" + key, "out of range");
  }
  *out = static_cast<T>(v);
  return Status::Ok();
}

Status ReadString(const Json& value, const std::string& key, std::string* out) {
  if (!value.is_string()) return Status::FieldError("/" + key, "expected a string");
  *out = value.get<std::string>();
  return Status::Ok();
}

// The "validation" object; its errors point into it ("/validation/checklist/2/cycle").
Status ReadValidation(const Json& value, ValidationParams* out) {
  auto params = codec::ValidationParamsFromJson(value);
  if (!params.ok()) return params.status().Prefixed("/validation");
  *out = std::move(params).value();
  return Status::Ok();
}

}  // namespace

Result<std::pair<std::string, std::uint16_t>> Config::ListenEndpoint() const {
  const std::size_t colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0) {
    return Status::FieldError("/listen", "expected HOST:PORT, got '" + listen + "'");
  }
  std::string host = listen.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  unsigned port = 0;
  const std::string_view port_text(listen.data() + colon + 1, listen.size() - colon - 1);
  const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (ec != std::errc() || end != port_text.data() + port_text.size() || port > 65535) {
    return Status::FieldError("/listen", "bad port in '" + listen + "'");
  }
  return std::make_pair(host, static_cast<std::uint16_t>(port));
}

int Config::EffectiveWorkers() const {
  if (workers > 0) return workers;
  return std::max(1u, std::thread::hardware_concurrency());
}

int Config::EffectiveJobWorkers() const {
  if (job_workers > 0) return job_workers;
  return std::max(1u, std::thread::hardware_concurrency());
}

Status ApplyConfigJson(const Json& file, Config* c) {
  if (!file.is_object()) return Status::InvalidArgument("expected a JSON object");
  for (const auto& [key, value] : file.items()) {
    if (key.starts_with('_')) continue;
    Status s;
    if (key == "listen") s = ReadString(value, key, &c->listen);
    else if (key == "db_path") s = ReadString(value, key, &c->db_path);
    else if (key == "web_dir") s = ReadString(value, key, &c->web_dir);
    else if (key == "log_level") s = ReadString(value, key, &c->log_level);
    else if (key == "workers") s = ReadInteger(value, key, &c->workers);
    else if (key == "io_threads") s = ReadInteger(value, key, &c->io_threads);
    else if (key == "large_body_bytes") s = ReadInteger(value, key, &c->large_body_bytes);
    else if (key == "large_body_workers") s = ReadInteger(value, key, &c->large_body_workers);
    else if (key == "max_connections") s = ReadInteger(value, key, &c->max_connections);
    else if (key == "max_connections_per_client") s = ReadInteger(value, key, &c->max_connections_per_client);
    else if (key == "header_timeout_ms") s = ReadInteger(value, key, &c->header_timeout_ms);
    else if (key == "limits") s = ApplyLimitsJson(value, &c->limits);
    else if (key == "header_limit_bytes") s = ReadInteger(value, key, &c->header_limit_bytes);
    else if (key == "body_limit_bytes") s = ReadInteger(value, key, &c->body_limit_bytes);
    else if (key == "read_timeout_ms") s = ReadInteger(value, key, &c->read_timeout_ms);
    else if (key == "write_timeout_ms") s = ReadInteger(value, key, &c->write_timeout_ms);
    else if (key == "idle_timeout_ms") s = ReadInteger(value, key, &c->idle_timeout_ms);
    else if (key == "drain_timeout_ms") s = ReadInteger(value, key, &c->drain_timeout_ms);
    else if (key == "pipeline_limit") s = ReadInteger(value, key, &c->pipeline_limit);
    else if (key == "busy_timeout_ms") s = ReadInteger(value, key, &c->busy_timeout_ms);
    else if (key == "token_cache_ms") s = ReadInteger(value, key, &c->token_cache_ms);
    else if (key == "job_workers") s = ReadInteger(value, key, &c->job_workers);
    else if (key == "job_queue_limit") s = ReadInteger(value, key, &c->job_queue_limit);
    else if (key == "validation") s = ReadValidation(value, &c->validation);
    else s = Status::FieldError("/" + key, "unknown field");
    HEVCAL_RETURN_IF_ERROR(s);
  }
  return Status::Ok();
}

Status LoadConfigFile(const std::string& path, Config* config) {
  std::ifstream in(path);
  if (!in) return Status::InvalidArgument("cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  HEVCAL_ASSIGN_OR_RETURN(const Json file, codec::ParseJson(text.str()));
  return ApplyConfigJson(file, config);
}

Status ValidateConfig(const Config& c) {
  HEVCAL_RETURN_IF_ERROR(c.ListenEndpoint().status());
  util::LogLevel level;
  if (!util::ParseLogLevel(c.log_level, &level)) {
    return Status::FieldError("/log_level", "must be debug, info, warning, error or off");
  }
  if (c.db_path.empty()) return Status::FieldError("/db_path", "must not be empty");
  const std::pair<const char*, long long> positive[] = {
      {"/io_threads", c.io_threads},
      {"/large_body_bytes", static_cast<long long>(c.large_body_bytes)},
      {"/large_body_workers", c.large_body_workers},
      {"/max_connections", c.max_connections},
      {"/max_connections_per_client", c.max_connections_per_client},
      {"/header_timeout_ms", c.header_timeout_ms},
      {"/header_limit_bytes", c.header_limit_bytes},
      {"/body_limit_bytes", static_cast<long long>(c.body_limit_bytes)},
      {"/read_timeout_ms", c.read_timeout_ms},
      {"/write_timeout_ms", c.write_timeout_ms},
      {"/idle_timeout_ms", c.idle_timeout_ms},
      {"/drain_timeout_ms", c.drain_timeout_ms},
      {"/pipeline_limit", c.pipeline_limit},
      {"/busy_timeout_ms", c.busy_timeout_ms},
      {"/job_queue_limit", c.job_queue_limit}};
  for (const auto& [pointer, value] : positive) {
    if (value <= 0) return Status::FieldError(pointer, "must be > 0");
  }
  if (c.workers < 0) return Status::FieldError("/workers", "must be >= 0 (0 = number of cores)");
  if (c.job_workers < 0) return Status::FieldError("/job_workers", "must be >= 0 (0 = number of cores)");
  if (c.token_cache_ms < 0) return Status::FieldError("/token_cache_ms", "must be >= 0");
  return ValidateLimits(c.limits);
}

Json ConfigToJson(const Config& c) {
  return Json{{"listen", c.listen},
              {"db_path", c.db_path},
              {"web_dir", c.web_dir},
              {"workers", c.workers},
              {"io_threads", c.io_threads},
              {"large_body_bytes", c.large_body_bytes},
              {"large_body_workers", c.large_body_workers},
              {"max_connections", c.max_connections},
              {"max_connections_per_client", c.max_connections_per_client},
              {"header_timeout_ms", c.header_timeout_ms},
              {"header_limit_bytes", c.header_limit_bytes},
              {"body_limit_bytes", c.body_limit_bytes},
              {"read_timeout_ms", c.read_timeout_ms},
              {"write_timeout_ms", c.write_timeout_ms},
              {"idle_timeout_ms", c.idle_timeout_ms},
              {"drain_timeout_ms", c.drain_timeout_ms},
              {"pipeline_limit", c.pipeline_limit},
              {"busy_timeout_ms", c.busy_timeout_ms},
              {"token_cache_ms", c.token_cache_ms},
              {"job_workers", c.job_workers},
              {"job_queue_limit", c.job_queue_limit},
              {"log_level", c.log_level},
              {"limits", LimitsToJson(c.limits)},
              {"validation", codec::ValidationParamsToJson(c.validation)}};
}

Status ApplyLimitsJson(const Json& object, Limits* limits) {
  if (!object.is_object()) return Status::FieldError("/limits", "expected an object {name: value}");
  for (const auto& [key, value] : object.items()) {
    if (key.starts_with('_')) continue;
    const LimitInfo* info = FindLimit(key);
    if (info == nullptr) return Status::FieldError("/limits/" + key, "unknown limit");
    HEVCAL_RETURN_IF_ERROR(ReadInteger(value, "limits/" + key, &(limits->*(info->field))));
  }
  return Status::Ok();
}

Json LimitsToJson(const Limits& limits) {
  Json j = Json::object();
  for (const LimitInfo& info : LimitTable()) j[std::string(info.name)] = limits.*(info.field);
  return j;
}

}  // namespace hevcal
