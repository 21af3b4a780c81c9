// The HTTP/1.1 server: a listener and one session per connection on Asio I/O threads,
// which only move bytes, and a separate handler thread pool that runs the RequestHandler
// (the Router); requests with a large body run on a pool of their own, so that uploads
// that take long to parse never hold up small requests. Per connection it enforces a header limit, a body limit (413 when over),
// timeouts, and a bound on pipelined requests (at most `pipeline_limit` read ahead of the
// response being written). Timeouts: a new connection must deliver its first request head
// within `header_timeout`; between requests a keep-alive connection may stay silent for
// `idle_timeout`, and once the next request's first byte arrives its head must be complete
// within `header_timeout` (a client trickling bytes cannot hold a slot for longer); a body
// has `read_timeout`, a response `write_timeout`. Connections beyond `max_connections`, or
// beyond `max_connections_per_client` from one client address, are answered 503 and
// closed, so that one address cannot take every slot. Shutdown() (or SIGINT/SIGTERM when
// `handle_signals`) stops accepting, lets in-flight and already-read requests finish,
// closes idle connections and returns from Run() once all are done or `drain_timeout` has
// passed.
//
// Thread-safe: Run() blocks the calling thread; Shutdown() may be called from any thread.
#ifndef HEVCAL_SERVER_HTTP_SERVER_H_
#define HEVCAL_SERVER_HTTP_SERVER_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <map>
#include <string>
#include <string_view>
#include <unordered_map>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/thread_pool.hpp>

#include "core/mutex.h"
#include "core/status.h"
#include "server/http/message.h"

namespace hevcal::http {

struct ServerOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;  // 0: any free port (see HttpServer::port())
  int io_threads = 1;
  int handler_threads = 2;
  // Requests with at least large_body_bytes of body run on large_body_threads threads of
  // their own (a 16 MiB JSON body takes a handler about half a second to parse).
  std::uint64_t large_body_bytes = 1u << 20;
  int large_body_threads = 1;
  int max_connections = 1024;
  int max_connections_per_client = 128;  // open connections from one client IP address
  std::uint32_t header_limit_bytes = 16 * 1024;
  std::uint64_t body_limit_bytes = 16ull << 20;
  std::chrono::milliseconds header_timeout{10'000};  // a new connection's first request head; any head once begun
  std::chrono::milliseconds read_timeout{30'000};    // reading one request's body
  std::chrono::milliseconds write_timeout{30'000};   // writing one response
  std::chrono::milliseconds idle_timeout{60'000};    // keep-alive: waiting for the next request's first byte
  int pipeline_limit = 8;
  std::chrono::milliseconds drain_timeout{10'000};
  bool handle_signals = true;  // SIGINT and SIGTERM call Shutdown()
};

class HttpServer {
 public:
  // Runs on a handler-pool thread; must not throw (the Router catches).
  using RequestHandler = std::function<Response(const Request&)>;

  // Binds and listens (so port() is known); serving starts in Run().
  static Result<std::unique_ptr<HttpServer>> Create(const ServerOptions& options,
                                                    RequestHandler handler);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  std::uint16_t port() const { return port_; }
  int open_connections() const { return open_connections_.load(); }

  void Run();
  void Shutdown();

 private:
  class Session;
  HttpServer(const ServerOptions& options, RequestHandler handler);
  void Accept();
  void BeginShutdown();  // on the I/O context
  void ReleaseWork();    // lets Run() return once the I/O context has no more work
  void Register(Session* session, std::weak_ptr<Session> weak);
  void Unregister(Session* session);
  // Counts a connection from `client` unless that address has max_connections_per_client.
  bool AddClient(const boost::asio::ip::address& client);
  void RemoveClient(const boost::asio::ip::address& client);
  // Writes a 503 problem to a connection that is not taken, then closes it.
  static void RefuseConnection(boost::asio::ip::tcp::socket& socket, std::string_view detail);

  ServerOptions options_;
  RequestHandler handler_;
  boost::asio::io_context io_context_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::signal_set signals_;
  boost::asio::steady_timer drain_timer_;
  boost::asio::steady_timer accept_retry_timer_;  // used by the accept chain only
  bool accept_paused_ = false;                    // used by the accept chain only
  boost::asio::thread_pool handler_pool_;
  boost::asio::thread_pool large_body_pool_;  // requests with large_body_bytes or more of body
  std::uint16_t port_ = 0;
  std::atomic<int> open_connections_{0};
  std::atomic<bool> shutting_down_{false};
  std::atomic<bool> work_released_{false};

  Mutex sessions_mutex_;
  std::unordered_map<Session*, std::weak_ptr<Session>> sessions_ GUARDED_BY(sessions_mutex_);
  Mutex clients_mutex_;
  std::map<boost::asio::ip::address, int> clients_ GUARDED_BY(clients_mutex_);  // open connections per address
};

}  // namespace hevcal::http

#endif  // HEVCAL_SERVER_HTTP_SERVER_H_
