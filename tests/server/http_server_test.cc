// The HTTP server in-process with a trivial handler: pipelining, limits, connection cap,
// graceful shutdown.
#include "server/http/server.h"

#include <atomic>
#include <chrono>
#include <thread>

#include <boost/asio/connect.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <gtest/gtest.h>

namespace hevcal::http {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

// A running server whose handler echoes the target (after `delay`).
class ServerHarness {
 public:
  explicit ServerHarness(ServerOptions options, std::chrono::milliseconds delay = {}) {
    options.host = "127.0.0.1";
    options.port = 0;
    options.handle_signals = false;
    auto server = HttpServer::Create(options, [this, delay](const Request& request) {
      handled_.fetch_add(1);
      if (delay.count() > 0) std::this_thread::sleep_for(delay);
      return MakeResponse(HttpStatus::ok, std::string(request.target()), "text/plain");
    });
    EXPECT_TRUE(server.ok()) << server.status().ToString();
    server_ = std::move(server).value();
    thread_ = std::thread([this] { server_->Run(); });
  }
  ~ServerHarness() {
    server_->Shutdown();
    thread_.join();
  }
  std::uint16_t port() const { return server_->port(); }
  HttpServer& server() { return *server_; }
  int handled() const { return handled_.load(); }

 private:
  std::unique_ptr<HttpServer> server_;
  std::thread thread_;
  std::atomic<int> handled_{0};
};

// Writes `bytes` on a fresh connection and reads until the peer closes or `timeout`.
std::string Exchange(std::uint16_t port, const std::string& bytes, std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  asio::io_context io;
  tcp::socket socket(io);
  socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  boost::system::error_code ec;
  asio::write(socket, asio::buffer(bytes), ec);
  std::string received;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  socket.non_blocking(true);
  char buffer[4096];
  while (std::chrono::steady_clock::now() < deadline) {
    const std::size_t n = socket.read_some(asio::buffer(buffer), ec);
    if (ec == asio::error::would_block) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    if (ec) break;
    received.append(buffer, n);
  }
  return received;
}

int Count(const std::string& text, const std::string& needle) {
  int count = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1)) ++count;
  return count;
}

TEST(HttpServer, AnswersPipelinedRequestsInOrder) {
  ServerHarness harness(ServerOptions{}, std::chrono::milliseconds(2));
  std::string requests;
  for (int i = 0; i < 20; ++i) requests += "GET /r" + std::to_string(i) + " HTTP/1.1\r\nHost: x\r\n\r\n";
  requests += "GET /last HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
  const std::string answer = Exchange(harness.port(), requests);
  EXPECT_EQ(Count(answer, "HTTP/1.1 200 OK"), 21);
  std::size_t previous = 0;
  for (int i = 0; i < 20; ++i) {
    const std::size_t at = answer.find("\r\n\r\n/r" + std::to_string(i));
    ASSERT_NE(at, std::string::npos) << i;
    EXPECT_GE(at, previous);
    previous = at;
  }
  EXPECT_NE(answer.find("/last"), std::string::npos);
}

TEST(HttpServer, HeaderAndBodyLimits) {
  ServerOptions options;
  options.header_limit_bytes = 1024;
  options.body_limit_bytes = 100;
  ServerHarness harness(options);
  const std::string big_header = "GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(2000, 'a') + "\r\n\r\n";
  EXPECT_NE(Exchange(harness.port(), big_header).find("HTTP/1.1 431"), std::string::npos);
  const std::string big_body = "POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 101\r\n\r\n" + std::string(101, 'b');
  const std::string answer = Exchange(harness.port(), big_body);
  EXPECT_NE(answer.find("HTTP/1.1 413"), std::string::npos) << answer;
  EXPECT_NE(answer.find("application/problem+json"), std::string::npos);
  const std::string chunked = "POST / HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n"
                              "40\r\n" + std::string(64, 'c') + "\r\n40\r\n" + std::string(64, 'c') + "\r\n0\r\n\r\n";
  EXPECT_NE(Exchange(harness.port(), chunked).find("HTTP/1.1 413"), std::string::npos);
  const std::string fits = "POST /ok HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Length: 100\r\n\r\n" + std::string(100, 'd');
  EXPECT_NE(Exchange(harness.port(), fits).find("HTTP/1.1 200"), std::string::npos);
  EXPECT_EQ(harness.handled(), 1);
}

TEST(HttpServer, AnswersExpectContinue) {
  ServerHarness harness(ServerOptions{});
  const std::string answer = Exchange(
      harness.port(), "POST /x HTTP/1.1\r\nHost: x\r\nExpect: 100-continue\r\nContent-Length: 2\r\nConnection: close\r\n\r\nhi");
  EXPECT_EQ(answer.rfind("HTTP/1.1 100 Continue", 0), 0u) << answer;
  EXPECT_NE(answer.find("HTTP/1.1 200 OK"), std::string::npos);
}

TEST(HttpServer, SilentConnectionsTimeOut) {
  // A new connection that sends nothing has the head deadline (the idle timeout is for
  // keep-alive connections between requests).
  ServerOptions options;
  options.header_timeout = std::chrono::milliseconds(200);
  options.idle_timeout = std::chrono::seconds(30);
  ServerHarness harness(options);
  const auto start = std::chrono::steady_clock::now();
  const std::string answer = Exchange(harness.port(), "", std::chrono::seconds(5));
  EXPECT_TRUE(answer.empty());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(3));
}

TEST(HttpServer, RefusesConnectionsBeyondTheCap) {
  ServerOptions options;
  options.max_connections = 2;
  ServerHarness harness(options);
  asio::io_context io;
  tcp::socket first(io);
  tcp::socket second(io);
  first.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), harness.port()));
  second.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), harness.port()));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (harness.server().open_connections() < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_NE(Exchange(harness.port(), "GET / HTTP/1.1\r\nHost: x\r\n\r\n").find("HTTP/1.1 503"), std::string::npos);
}

TEST(HttpServer, LargeBodiesRunOffTheHandlerPool) {
  ServerOptions options;
  options.host = "127.0.0.1";
  options.port = 0;
  options.handle_signals = false;
  options.handler_threads = 1;
  options.large_body_bytes = 1000;
  std::atomic<int> large_started{0};
  auto created = HttpServer::Create(options, [&](const Request& request) {
    if (request.body().size() >= 1000) {
      large_started.fetch_add(1);
      std::this_thread::sleep_for(std::chrono::seconds(2));  // a long parse
    }
    return MakeResponse(HttpStatus::ok, "done", "text/plain");
  });
  ASSERT_TRUE(created.ok());
  std::unique_ptr<HttpServer> server = std::move(created).value();
  std::thread run([&] { server->Run(); });
  const std::string upload = "POST /maps HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Length: 5000\r\n\r\n" +
                             std::string(5000, '1');
  std::thread uploader([&] { Exchange(server->port(), upload); });
  while (large_started.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // The one handler thread is free while the upload is handled.
  const auto start = std::chrono::steady_clock::now();
  const std::string small = Exchange(server->port(), "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_NE(small.find("HTTP/1.1 200"), std::string::npos) << small;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  uploader.join();
  server->Shutdown();
  run.join();
}

TEST(HttpServer, ShutdownFinishesTheRequestInFlight) {
  auto harness = std::make_unique<ServerHarness>(ServerOptions{}, std::chrono::milliseconds(300));
  std::string answer;
  std::thread client([&] {
    answer = Exchange(harness->port(), "GET /slow HTTP/1.1\r\nHost: x\r\n\r\n", std::chrono::seconds(5));
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (harness->handled() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  harness.reset();  // Shutdown() + join: returns once the slow request is answered
  client.join();
  EXPECT_NE(answer.find("HTTP/1.1 200 OK"), std::string::npos);
  EXPECT_NE(answer.find("Connection: close"), std::string::npos) << answer;
}

}  // namespace
}  // namespace hevcal::http
