#include "server/http/server.h"

#include <array>
#include <csignal>
#include <deque>
#include <optional>
#include <thread>
#include <vector>

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "server/http/problem.h"
#include "server/util/log.h"

namespace hevcal::http {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;

// One connection. All members are used on the session's strand only.
class HttpServer::Session : public std::enable_shared_from_this<Session> {
 public:
  Session(HttpServer* server, tcp::socket socket) : server_(server), stream_(std::move(socket)) {
    server_->open_connections_.fetch_add(1);
  }
  ~Session() {
    server_->Unregister(this);
    server_->open_connections_.fetch_sub(1);
  }

  void Start() {
    server_->Register(this, weak_from_this());
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->ReadHeader(); });
  }

  // Finish what was read, then close.
  void Drain() {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] {
      self->draining_ = true;
      if (self->reading_) {
        beast::error_code ec;
        self->stream_.socket().cancel(ec);
      }
      self->MaybeFinish();
    });
  }

  void ForceClose() {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->Close(); });
  }

 private:
  // A read request, or an error answer produced here (over a limit) that ends the
  // connection once written.
  struct Pending {
    std::optional<Request> request;
    std::optional<Response> error;
  };

  bool CanReadMore() const {
    return !closing_ && !draining_ && !stop_reading_ && !reading_ &&
           static_cast<int>(queue_.size()) + (busy_ ? 1 : 0) < server_->options_.pipeline_limit;
  }

  void ReadHeader() {
    if (!CanReadMore()) return;
    reading_ = true;
    parser_.emplace();
    parser_->header_limit(server_->options_.header_limit_bytes);
    parser_->body_limit(server_->options_.body_limit_bytes);
    // While a request is handled, its response's write sets the deadline.
    if (busy_) {
      stream_.expires_never();
    } else {
      stream_.expires_after(server_->options_.idle_timeout);
    }
    beast_http::async_read_header(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->OnHeader(ec); });
  }

  void OnHeader(beast::error_code ec) {
    if (closing_) return;
    if (ec == beast_http::error::header_limit) {
      return Fail(ProblemResponse(
          Status::ResourceExhausted("request header larger than " +
                                    std::to_string(server_->options_.header_limit_bytes) +
                                    " bytes"),
          HttpStatus::request_header_fields_too_large));
    }
    // Beast checks Content-Length against the body limit as soon as the header is read.
    if (ec == beast_http::error::body_limit) return Fail(BodyTooLarge());
    if (ec) return EndOfInput(ec);
    const auto length = parser_->content_length();
    if (length && *length > server_->options_.body_limit_bytes) {
      return Fail(BodyTooLarge());
    }
    const auto& header = parser_->get();
    const auto expect = header.find(beast_http::field::expect);
    if (expect != header.end() && beast::iequals(expect->value(), "100-continue") && !writing_) {
      auto interim = std::make_shared<beast_http::response<beast_http::empty_body>>(
          HttpStatus::continue_, header.version());
      writing_ = true;
      beast_http::async_write(stream_, *interim,
                              [self = shared_from_this(), interim](beast::error_code write_ec,
                                                                   std::size_t) {
                                self->writing_ = false;
                                if (write_ec) return self->Close();
                                self->ReadBody();
                              });
      return;
    }
    ReadBody();
  }

  void ReadBody() {
    if (closing_) return;
    stream_.expires_after(server_->options_.read_timeout);
    beast_http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->OnBody(ec); });
  }

  void OnBody(beast::error_code ec) {
    if (closing_) return;
    if (ec == beast_http::error::body_limit) return Fail(BodyTooLarge());
    if (ec) return EndOfInput(ec);
    reading_ = false;
    Request request = parser_->release();
    if (!request.keep_alive()) stop_reading_ = true;
    queue_.push_back(Pending{std::move(request), std::nullopt});
    HandleNext();
    ReadHeader();
  }

  Response BodyTooLarge() const {
    return ProblemResponse(Status::ResourceExhausted(
        "request body larger than the limit of " +
        std::to_string(server_->options_.body_limit_bytes) + " bytes"));
  }

  // The peer closed, a timeout fired or a read was cancelled: stop reading and close once
  // the responses already owed are written.
  void EndOfInput(beast::error_code ec) {
    reading_ = false;
    stop_reading_ = true;
    if (ec != beast_http::error::end_of_stream && ec != asio::error::operation_aborted &&
        ec != beast::error::timeout && ec != asio::error::connection_reset) {
      util::LogDebug("connection read error: " + ec.message());
    }
    if (ec == beast::error::timeout) return Close();
    MaybeFinish();
  }

  // Answers `response` after the responses already owed, then closes.
  void Fail(Response response) {
    reading_ = false;
    stop_reading_ = true;
    linger_ = true;
    response.keep_alive(false);
    queue_.push_back(Pending{std::nullopt, std::move(response)});
    HandleNext();
  }

  void HandleNext() {
    if (busy_ || queue_.empty() || closing_) return;
    busy_ = true;
    Pending next = std::move(queue_.front());
    queue_.pop_front();
    if (next.error) return Write(std::move(*next.error));
    auto request = std::make_shared<Request>(std::move(*next.request));
    asio::post(server_->handler_pool_, [self = shared_from_this(), request] {
      auto response = std::make_shared<Response>(self->server_->handler_(*request));
      response->keep_alive(request->keep_alive());
      asio::post(self->stream_.get_executor(), [self, response] { self->Write(std::move(*response)); });
    });
  }

  void Write(Response response) {
    if (closing_) return;
    if (draining_ && queue_.empty()) response.keep_alive(false);
    if (!response.keep_alive()) stop_reading_ = true;
    auto owned = std::make_shared<Response>(std::move(response));
    writing_ = true;
    stream_.expires_after(server_->options_.write_timeout);
    beast_http::async_write(stream_, *owned,
                            [self = shared_from_this(), owned](beast::error_code ec, std::size_t) {
                              self->OnWrite(ec, owned->need_eof());
                            });
  }

  void OnWrite(beast::error_code ec, bool need_eof) {
    writing_ = false;
    busy_ = false;
    if (closing_) return;
    if (ec) return Close();
    if (need_eof) {
      beast::error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      if (linger_) return Discard(0);
      return Close();
    }
    HandleNext();
    if (reading_ && !busy_) stream_.expires_after(server_->options_.idle_timeout);
    ReadHeader();
    MaybeFinish();
  }

  // After an error answer to a request whose body was not read: read and drop what the
  // client still sends for a while, so that closing does not reset the connection before
  // the client has read the answer.
  void Discard(std::size_t discarded_bytes) {
    static constexpr std::size_t kMaxDiscardBytes = 64u << 20;
    if (closing_ || discarded_bytes > kMaxDiscardBytes) return Close();
    stream_.expires_after(std::chrono::seconds(2));
    auto scratch = std::make_shared<std::array<char, 16384>>();
    stream_.async_read_some(asio::buffer(*scratch), [self = shared_from_this(), scratch, discarded_bytes](
                                                        beast::error_code ec, std::size_t n) {
      if (ec) return self->Close();
      self->Discard(discarded_bytes + n);
    });
  }

  void MaybeFinish() {
    if ((draining_ || stop_reading_) && !reading_ && !busy_ && queue_.empty()) Close();
  }

  void Close() {
    if (closing_) return;
    closing_ = true;
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.close();
  }

  HttpServer* server_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<beast_http::request_parser<beast_http::string_body>> parser_;
  std::deque<Pending> queue_;
  bool reading_ = false;       // a read is outstanding
  bool busy_ = false;          // a request is being handled or its response written
  bool writing_ = false;       // a write is outstanding
  bool stop_reading_ = false;  // no more requests on this connection
  bool draining_ = false;
  bool closing_ = false;
  bool linger_ = false;  // an error answer ends the connection: drain the input first
};

HttpServer::HttpServer(const ServerOptions& options, RequestHandler handler)
    : options_(options),
      handler_(std::move(handler)),
      io_context_(std::max(options.io_threads, 1)),
      work_(asio::make_work_guard(io_context_)),
      acceptor_(io_context_),
      signals_(io_context_),
      drain_timer_(io_context_),
      handler_pool_(static_cast<std::size_t>(std::max(options.handler_threads, 1))) {}

HttpServer::~HttpServer() {
  handler_pool_.join();
}

Result<std::unique_ptr<HttpServer>> HttpServer::Create(const ServerOptions& options,
                                                       RequestHandler handler) {
  std::unique_ptr<HttpServer> server(new HttpServer(options, std::move(handler)));
  beast::error_code ec;
  const auto address = asio::ip::make_address(options.host, ec);
  if (ec) return Status::InvalidArgument("listen address '" + options.host + "': " + ec.message());
  const tcp::endpoint endpoint(address, options.port);
  const std::string where = options.host + ":" + std::to_string(options.port);
  server->acceptor_.open(endpoint.protocol(), ec);
  if (!ec) server->acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) server->acceptor_.bind(endpoint, ec);
  if (!ec) server->acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) return Status::Unavailable("cannot listen on " + where + ": " + ec.message());
  server->port_ = server->acceptor_.local_endpoint().port();
  return server;
}

void HttpServer::Register(Session* session, std::weak_ptr<Session> weak) {
  MutexLock lock(&sessions_mutex_);
  sessions_.emplace(session, std::move(weak));
}

void HttpServer::Unregister(Session* session) {
  bool last = false;
  {
    MutexLock lock(&sessions_mutex_);
    sessions_.erase(session);
    last = sessions_.empty();
  }
  if (last && shutting_down_.load()) {
    asio::post(io_context_, [this] {
      drain_timer_.cancel();
      ReleaseWork();
    });
  }
}

void HttpServer::Accept() {
  acceptor_.async_accept(asio::make_strand(io_context_), [this](beast::error_code ec,
                                                                tcp::socket socket) {
    if (ec) {
      if (ec != asio::error::operation_aborted) util::LogWarning("accept: " + ec.message());
      if (!shutting_down_.load() && acceptor_.is_open()) Accept();
      return;
    }
    if (open_connections_.load() >= options_.max_connections) {
      static constexpr std::string_view kBusy =
          "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/problem+json\r\n"
          "Connection: close\r\nContent-Length: 115\r\n\r\n"
          "{\"type\":\"urn:hevcal:problem:unavailable\",\"title\":\"Unavailable\",\"status\":503,"
          "\"detail\":\"too many connections\"}";
      beast::error_code ignored;
      socket.non_blocking(true, ignored);
      socket.write_some(asio::buffer(kBusy), ignored);
      socket.close(ignored);
    } else {
      std::make_shared<Session>(this, std::move(socket))->Start();
    }
    Accept();
  });
}

void HttpServer::Run() {
  if (options_.handle_signals) {
    signals_.add(SIGINT);
    signals_.add(SIGTERM);
    signals_.async_wait([this](beast::error_code ec, int signal_number) {
      if (ec) return;
      util::LogInfo("signal " + std::to_string(signal_number) + ": draining connections");
      BeginShutdown();
    });
  }
  Accept();
  std::vector<std::thread> threads;
  for (int i = 1; i < options_.io_threads; ++i) threads.emplace_back([this] { io_context_.run(); });
  io_context_.run();
  for (auto& thread : threads) thread.join();
  handler_pool_.join();
}

void HttpServer::ReleaseWork() {
  if (!work_released_.exchange(true)) work_.reset();
}

void HttpServer::Shutdown() {
  asio::post(io_context_, [this] { BeginShutdown(); });
}

void HttpServer::BeginShutdown() {
  if (shutting_down_.exchange(true)) return;
  beast::error_code ignored;
  acceptor_.close(ignored);
  signals_.cancel(ignored);
  std::vector<std::shared_ptr<Session>> sessions;
  {
    MutexLock lock(&sessions_mutex_);
    for (auto& [raw, weak] : sessions_) {
      if (auto session = weak.lock()) sessions.push_back(std::move(session));
    }
  }
  if (sessions.empty()) {
    ReleaseWork();
    return;
  }
  for (auto& session : sessions) session->Drain();
  drain_timer_.expires_after(options_.drain_timeout);
  drain_timer_.async_wait([this](beast::error_code ec) {
    if (ec) return;
    util::LogWarning("drain timeout: closing the remaining connections");
    std::vector<std::shared_ptr<Session>> sessions;
    {
      MutexLock lock(&sessions_mutex_);
      for (auto& [raw, weak] : sessions_) {
        if (auto session = weak.lock()) sessions.push_back(std::move(session));
      }
    }
    for (auto& session : sessions) session->ForceClose();
    ReleaseWork();
  });
}

}  // namespace hevcal::http
