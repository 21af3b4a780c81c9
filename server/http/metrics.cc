#include "server/http/metrics.h"

#include <cstdio>

namespace hevcal::http {

void Metrics::Record(std::string_view method, std::string_view route, int status,
                     double duration_s) {
  MutexLock lock(&mutex_);
  auto it = routes_.find(route);
  if (it == routes_.end()) it = routes_.emplace(std::string(route), RouteStats{}).first;
  RouteStats& stats = it->second;
  bool counted = false;
  for (Counter& counter : stats.requests) {
    if (counter.status == status && counter.method == method) {
      ++counter.count;
      counted = true;
      break;
    }
  }
  if (!counted) stats.requests.push_back({std::string(method), status, 1});
  for (std::size_t i = 0; i < kBucketsS.size(); ++i) {
    if (duration_s <= kBucketsS[i]) ++stats.buckets[i];
  }
  ++stats.count;
  stats.sum_s += duration_s;
}

void Metrics::AddCollector(std::function<void(std::string&)> collector) {
  MutexLock lock(&mutex_);
  collectors_.push_back(std::move(collector));
}

namespace {

std::string FormatDouble(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", value);
  return buffer;
}

}  // namespace

std::string Metrics::PrometheusText() const {
  std::string out;
  std::vector<std::function<void(std::string&)>> collectors;
  {
    MutexLock lock(&mutex_);
    out += "# HELP hevcal_http_requests_total HTTP requests by method, route template and status.\n";
    out += "# TYPE hevcal_http_requests_total counter\n";
    for (const auto& [route, stats] : routes_) {
      for (const Counter& counter : stats.requests) {
        out += "hevcal_http_requests_total{method=\"" + counter.method + "\",route=\"" + route +
               "\",status=\"" + std::to_string(counter.status) + "\"} " + std::to_string(counter.count) + "\n";
      }
    }
    out += "# HELP hevcal_http_request_duration_seconds Handler latency by route template.\n";
    out += "# TYPE hevcal_http_request_duration_seconds histogram\n";
    for (const auto& [route, histogram] : routes_) {
      const std::string label = "route=\"" + route + "\"";
      for (std::size_t i = 0; i < kBucketsS.size(); ++i) {
        out += "hevcal_http_request_duration_seconds_bucket{" + label + ",le=\"" +
               FormatDouble(kBucketsS[i]) + "\"} " + std::to_string(histogram.buckets[i]) + "\n";
      }
      out += "hevcal_http_request_duration_seconds_bucket{" + label + ",le=\"+Inf\"} " +
             std::to_string(histogram.count) + "\n";
      out += "hevcal_http_request_duration_seconds_sum{" + label + "} " +
             FormatDouble(histogram.sum_s) + "\n";
      out += "hevcal_http_request_duration_seconds_count{" + label + "} " +
             std::to_string(histogram.count) + "\n";
    }
    collectors = collectors_;
  }
  for (const auto& collector : collectors) collector(out);
  return out;
}

}  // namespace hevcal::http
