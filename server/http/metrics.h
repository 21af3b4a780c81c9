// Request metrics in the Prometheus text format: a counter of requests by method, route
// template and status, and a latency histogram by route template. Other components add
// their own lines through AddCollector() (e.g. the job queue's depth).
//
// Thread-safe.
#ifndef HEVCAL_SERVER_HTTP_METRICS_H_
#define HEVCAL_SERVER_HTTP_METRICS_H_

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/mutex.h"

namespace hevcal::http {

class Metrics {
 public:
  // Upper bounds of the latency buckets, in seconds.
  static constexpr std::array<double, 14> kBucketsS = {0.0005, 0.001, 0.0025, 0.005, 0.01,
                                                       0.025,  0.05,  0.1,    0.25,  0.5,
                                                       1.0,    2.5,   5.0,    10.0};

  void Record(std::string_view method, std::string_view route, int status, double duration_s);

  // A collector appends complete exposition lines (with # HELP / # TYPE) to its argument.
  // Register before serving; collectors run on every scrape.
  void AddCollector(std::function<void(std::string&)> collector);

  std::string PrometheusText() const;

 private:
  struct Counter {
    std::string method;
    int status;
    std::uint64_t count;
  };
  // Everything recorded for one route template (a handful of method/status pairs).
  struct RouteStats {
    std::vector<Counter> requests;
    std::array<std::uint64_t, kBucketsS.size()> buckets{};
    std::uint64_t count = 0;
    double sum_s = 0;
  };
  mutable Mutex mutex_;
  std::map<std::string, RouteStats, std::less<>> routes_ GUARDED_BY(mutex_);
  std::vector<std::function<void(std::string&)>> collectors_ GUARDED_BY(mutex_);
};

}  // namespace hevcal::http

#endif  // HEVCAL_SERVER_HTTP_METRICS_H_
