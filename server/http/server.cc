#include "server/http/server.h"

#include <array>
#include <cerrno>
#include <csignal>
#include <deque>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "server/http/problem.h"
#include "server/http/router.h"
#include "server/util/log.h"

namespace hevcal::http {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;

// One connection. All members are used on the session's strand only.
class HttpServer::Session : public std::enable_shared_from_this<Session> {
 public:
  // `client` was counted by AddClient().
  Session(HttpServer* server, tcp::socket socket, asio::ip::address client)
      : server_(server), stream_(std::move(socket)), client_(std::move(client)) {
    server_->open_connections_.fetch_add(1);
  }
  ~Session() {
    server_->Unregister(this);
    server_->RemoveClient(client_);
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
    if (busy_) {
      // Read ahead while a request is handled: its response's write sets the deadline
      // (OnWrite sets this read's afterwards).
      stream_.expires_never();
      return ReadHead();
    }
    if (buffer_.size() > 0) {
      // The head has begun (pipelined bytes): the rest within header_timeout.
      stream_.expires_after(server_->options_.header_timeout);
      return ReadHead();
    }
    // Wait for the first byte: a new connection has header_timeout for its whole first
    // head, a keep-alive one idle_timeout of silence, then header_timeout for the head.
    stream_.expires_after(first_request_ ? server_->options_.header_timeout : server_->options_.idle_timeout);
    stream_.async_read_some(buffer_.prepare(4096), [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      if (self->closing_) return;
      self->buffer_.commit(n);
      if (ec) return self->EndOfInput(ec);
      if (!self->first_request_) self->stream_.expires_after(self->server_->options_.header_timeout);
      self->ReadHead();
    });
  }

  void ReadHead() {
    beast_http::async_read_header(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->OnHeader(ec); });
  }

  void OnHeader(beast::error_code ec) {
    if (closing_) return;
    first_request_ = false;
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
    // A large body (an upload of thousands of table cells) takes a handler for a long
    // parse: it runs on its own pool, so that small requests never wait behind it.
    auto& pool = request->body().size() >= server_->options_.large_body_bytes ? server_->large_body_pool_
                                                                              : server_->handler_pool_;
    asio::post(pool, [self = shared_from_this(), request] {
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
    // A head read that began while busy: its deadline from now (begun: header_timeout).
    if (reading_ && !busy_) {
      stream_.expires_after(buffer_.size() > 0 ? server_->options_.header_timeout : server_->options_.idle_timeout);
    }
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
  const asio::ip::address client_;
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
  bool first_request_ = true;  // no request head has been read yet
};

HttpServer::HttpServer(const ServerOptions& options, RequestHandler handler)
    : options_(options),
      handler_(std::move(handler)),
      io_context_(std::max(options.io_threads, 1)),
      work_(asio::make_work_guard(io_context_)),
      acceptor_(io_context_),
      signals_(io_context_),
      drain_timer_(io_context_),
      accept_retry_timer_(io_context_),
      handler_pool_(static_cast<std::size_t>(std::max(options.handler_threads, 1))),
      large_body_pool_(static_cast<std::size_t>(std::max(options.large_body_threads, 1))) {}

HttpServer::~HttpServer() {
  handler_pool_.join();
  large_body_pool_.join();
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

bool HttpServer::AddClient(const asio::ip::address& client) {
  MutexLock lock(&clients_mutex_);
  int& open = clients_[client];
  if (open >= options_.max_connections_per_client) {
    if (open == 0) clients_.erase(client);
    return false;
  }
  ++open;
  return true;
}

void HttpServer::RemoveClient(const asio::ip::address& client) {
  MutexLock lock(&clients_mutex_);
  const auto it = clients_.find(client);
  if (it != clients_.end() && --it->second <= 0) clients_.erase(it);
}

void HttpServer::RefuseConnection(tcp::socket& socket, std::string_view detail) {
  Response response = ProblemResponse(Status::Unavailable(std::string(detail)));
  response.keep_alive(false);
  SetSecurityHeaders(response);
  response.prepare_payload();
  std::ostringstream text;
  text << response;
  const std::string bytes = text.str();
  // One non-blocking write: the answer fits a fresh socket's send buffer, and a client
  // that does not read it loses nothing but the explanation.
  beast::error_code ignored;
  socket.non_blocking(true, ignored);
  socket.write_some(asio::buffer(bytes), ignored);
  socket.shutdown(tcp::socket::shutdown_send, ignored);
  socket.close(ignored);
}

void HttpServer::Accept() {
  acceptor_.async_accept(asio::make_strand(io_context_), [this](beast::error_code ec,
                                                                tcp::socket socket) {
    if (ec) {
      if (ec == asio::error::operation_aborted || shutting_down_.load() || !acceptor_.is_open()) return;
      // Out of descriptors (or buffers): retrying at once would spin; try again shortly,
      // when connections have closed.
      const bool exhausted = ec == asio::error::no_descriptors || ec.value() == ENFILE ||
                             ec == asio::error::no_buffer_space || ec == asio::error::no_memory;
      if (!exhausted) {
        util::LogWarning("accept: " + ec.message());
        return Accept();
      }
      if (!accept_paused_) util::LogWarning("accept: " + ec.message() + "; pausing accepts for 50 ms at a time");
      accept_paused_ = true;
      accept_retry_timer_.expires_after(std::chrono::milliseconds(50));
      accept_retry_timer_.async_wait([this](beast::error_code timer_ec) {
        if (!timer_ec && !shutting_down_.load() && acceptor_.is_open()) Accept();
      });
      return;
    }
    accept_paused_ = false;
    beast::error_code peer_error;
    const tcp::endpoint peer = socket.remote_endpoint(peer_error);
    if (peer_error) {
      beast::error_code ignored;
      socket.close(ignored);  // gone already
    } else if (open_connections_.load() >= options_.max_connections) {
      RefuseConnection(socket, "too many connections");
    } else if (!AddClient(peer.address())) {
      RefuseConnection(socket, "too many connections from this address");
    } else {
      std::make_shared<Session>(this, std::move(socket), peer.address())->Start();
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
  large_body_pool_.join();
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
  accept_retry_timer_.cancel();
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
