// Connection slots cannot be held without a token: a per-client-address cap, a deadline for
// a request head separate from the keep-alive idle timeout, and the 503 that refuses a
// connection (issue 16, items 4 and 7). The attacker connects from 127.0.0.2, the
// well-behaved client from 127.0.0.1 (both loopback).
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/api/server_fixture.h"
#include "tests/server/temp_dir.h"

namespace hevcal::testing {
namespace {

using Clock = std::chrono::steady_clock;

// Soft RLIMIT_NOFILE up to the hard limit; the servers the tests start inherit it.
rlim_t RaiseOpenFileLimit() {
  rlimit limit{};
  getrlimit(RLIMIT_NOFILE, &limit);
  limit.rlim_cur = limit.rlim_max;
  setrlimit(RLIMIT_NOFILE, &limit);
  getrlimit(RLIMIT_NOFILE, &limit);
  return limit.rlim_cur;
}

// A non-blocking TCP connection from `source` to 127.0.0.1:port; -1 when it fails.
int ConnectFrom(const char* source, std::uint16_t port) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return -1;
  sockaddr_in local{};
  local.sin_family = AF_INET;
  inet_pton(AF_INET, source, &local.sin_addr);
  sockaddr_in remote{};
  remote.sin_family = AF_INET;
  remote.sin_port = htons(port);
  inet_pton(AF_INET, "127.0.0.1", &remote.sin_addr);
  if (bind(fd, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0 ||
      (connect(fd, reinterpret_cast<sockaddr*>(&remote), sizeof remote) != 0 && errno != EINPROGRESS)) {
    close(fd);
    return -1;
  }
  pollfd p{fd, POLLOUT, 0};
  if (poll(&p, 1, 3000) != 1) {
    close(fd);
    return -1;
  }
  int error = 0;
  socklen_t length = sizeof error;
  getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length);
  if (error != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

void Send(int fd, const std::string& text) { (void)!send(fd, text.data(), text.size(), MSG_NOSIGNAL); }

// What the peer sent so far, and whether it closed (reads without blocking).
struct Received {
  std::string bytes;
  bool closed = false;
};
void Drain(int fd, Received* r) {
  char buffer[4096];
  while (true) {
    const ssize_t n = recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
    if (n > 0) {
      r->bytes.append(buffer, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK)) r->closed = true;
    return;
  }
}

// Waits up to `timeout` for `fd` to be closed by the peer; the time it took, or -1 s.
std::chrono::milliseconds WaitClosed(int fd, std::chrono::milliseconds timeout, Received* r,
                                     const std::function<void()>& each_tick = {}) {
  const auto start = Clock::now();
  while (Clock::now() - start < timeout) {
    Drain(fd, r);
    if (r->closed) return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
    if (each_tick) each_tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return std::chrono::milliseconds(-1);
}

// A config file in its own folder.
class ConfigFile {
 public:
  explicit ConfigFile(const std::string& json) {
    std::ofstream(dir_.File("config.json")) << json;
  }
  std::string path() const { return dir_.File("config.json"); }

 private:
  TempDir dir_;
};

// The declared Content-Length of a raw response and the length of what follows the head.
void ExpectConsistentLength(const std::string& response) {
  const std::size_t end = response.find("\r\n\r\n");
  ASSERT_NE(end, std::string::npos) << response;
  const std::string head = response.substr(0, end);
  const std::size_t at = head.find("Content-Length: ");
  ASSERT_NE(at, std::string::npos) << head;
  const std::size_t declared = std::stoul(head.substr(at + 16));
  EXPECT_EQ(declared, response.size() - end - 4) << response;
  const auto body = nlohmann::json::parse(response.substr(end + 4), nullptr, false);
  EXPECT_EQ(body["status"], 503) << response;
  EXPECT_EQ(body["type"], "urn:hevcal:problem:unavailable");
}

TEST(Connections, TheTooManyConnectionsAnswerDeclaresItsLength) {
  ConfigFile config(R"({"max_connections": 2})");
  TestServer server(TestServer::Options{{"--config", config.path()}, ""});
  server.Start();
  const int a = ConnectFrom("127.0.0.1", server.port());
  const int b = ConnectFrom("127.0.0.1", server.port());
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // both accepted
  const int c = ConnectFrom("127.0.0.1", server.port());
  ASSERT_GE(c, 0);
  Received refused;
  EXPECT_GE(WaitClosed(c, std::chrono::seconds(5), &refused).count(), 0);
  EXPECT_EQ(refused.bytes.rfind("HTTP/1.1 503", 0), 0u) << refused.bytes;
  ExpectConsistentLength(refused.bytes);
  EXPECT_NE(refused.bytes.find("too many connections"), std::string::npos);
  for (const int fd : {a, b, c}) close(fd);
}

// 1 100 connections from 127.0.0.2 — half silent, half trickling a request head a line a
// second — kept up for longer than the head deadline: /healthz from 127.0.0.1 answers
// throughout, the address gets max_connections_per_client slots, and those are closed at
// the head deadline.
TEST(Connections, SlowClientsOfOneAddressCannotStarveTheOthers) {
  constexpr int kAttackers = 1100;
  ASSERT_GE(RaiseOpenFileLimit(), static_cast<rlim_t>(2 * kAttackers + 200)) << "ulimit -n is too low for this test";
  ConfigFile config(R"({"header_timeout_ms": 3000, "max_connections_per_client": 128})");
  TestServer server(TestServer::Options{{"--config", config.path()}, ""});
  server.Start();

  struct Attacker {
    int fd = -1;
    bool trickle = false;
    Clock::time_point opened;
    Received received;
  };
  std::vector<Attacker> attackers(kAttackers);
  int refused_503 = 0;
  int closed_by_server = 0;
  std::vector<double> closed_after_s;  // accepted connections the server closed, seconds after opening
  auto open = [&](Attacker& a, int i) {
    a.fd = ConnectFrom("127.0.0.2", server.port());
    a.trickle = i % 2 == 1;
    a.opened = Clock::now();
    a.received = {};
    if (a.fd >= 0 && a.trickle) Send(a.fd, "GET /healthz HTTP/1.1\r\nHost: x\r\n");
  };
  for (int i = 0; i < kAttackers; ++i) open(attackers[static_cast<std::size_t>(i)], i);

  const auto start = Clock::now();
  auto last_trickle = start;
  int healthy = 0;
  int checks = 0;
  double slowest_s = 0;
  while (Clock::now() - start < std::chrono::seconds(8)) {
    // The well-behaved client.
    const auto before = Clock::now();
    HttpRequestSpec spec;
    spec.target = "/healthz";
    const HttpResult health = server.Request(spec);
    const double took = std::chrono::duration<double>(Clock::now() - before).count();
    slowest_s = std::max(slowest_s, took);
    ++checks;
    if (health.status == 200 && took < 2.0) ++healthy;
    // The attackers: trickle, notice closes, reconnect.
    const bool tick = Clock::now() - last_trickle > std::chrono::seconds(1);
    if (tick) last_trickle = Clock::now();
    for (int i = 0; i < kAttackers; ++i) {
      Attacker& a = attackers[static_cast<std::size_t>(i)];
      if (a.fd < 0) {
        if (tick) open(a, i);  // reconnect once a second: a steady 1 100 without running out of ports
        continue;
      }
      Drain(a.fd, &a.received);
      if (a.received.closed) {
        if (a.received.bytes.rfind("HTTP/1.1 503", 0) == 0) {
          ++refused_503;
        } else {
          ++closed_by_server;
          closed_after_s.push_back(std::chrono::duration<double>(Clock::now() - a.opened).count());
        }
        close(a.fd);
        a.fd = -1;
        continue;
      }
      if (tick && a.trickle) Send(a.fd, "X-Slow: 1\r\n");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (Attacker& a : attackers) {
    if (a.fd >= 0) close(a.fd);
  }
  EXPECT_EQ(healthy, checks) << "slowest /healthz " << slowest_s << " s";
  EXPECT_GE(checks, 20);
  // At most 128 slots for 127.0.0.2; the rest were refused at once.
  EXPECT_GE(refused_503, kAttackers - 128);
  // The admitted ones (silent or trickling) were closed at the 3 s head deadline, not the
  // 60 s idle timeout.
  EXPECT_GE(closed_by_server, 100);
  for (const double s : closed_after_s) {
    EXPECT_GT(s, 2.5);
    EXPECT_LT(s, 6.0);
  }
  EXPECT_EQ(server.Get("/healthz").status, 200);
}

TEST(Connections, TheHeadDeadlineIsSeparateFromTheIdleTimeout) {
  ConfigFile config(R"({"header_timeout_ms": 1500, "idle_timeout_ms": 8000})");
  TestServer server(TestServer::Options{{"--config", config.path()}, ""});
  server.Start();
  // Trickling a head: closed at ~1.5 s although a byte arrives every 200 ms.
  const int slow = ConnectFrom("127.0.0.1", server.port());
  ASSERT_GE(slow, 0);
  Send(slow, "GET /healthz HTTP/1.1\r\n");
  Received slow_received;
  const auto slow_closed = WaitClosed(slow, std::chrono::seconds(6), &slow_received, [&, last = Clock::now()]() mutable {
    if (Clock::now() - last > std::chrono::milliseconds(200)) {
      Send(slow, "X");
      last = Clock::now();
    }
  });
  EXPECT_GE(slow_closed.count(), 1200);
  EXPECT_LE(slow_closed.count(), 4000);
  close(slow);
  // Silent after connecting: closed at the head deadline too.
  const int silent = ConnectFrom("127.0.0.1", server.port());
  Received silent_received;
  const auto silent_closed = WaitClosed(silent, std::chrono::seconds(6), &silent_received);
  EXPECT_GE(silent_closed.count(), 1200);
  EXPECT_LE(silent_closed.count(), 4000);
  close(silent);
  // A keep-alive connection that completed a request may stay silent for the idle timeout.
  const int keep = ConnectFrom("127.0.0.1", server.port());
  Send(keep, "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n");
  Received keep_received;
  EXPECT_EQ(WaitClosed(keep, std::chrono::seconds(4), &keep_received).count(), -1);  // open after 4 s
  EXPECT_EQ(keep_received.bytes.rfind("HTTP/1.1 200", 0), 0u) << keep_received.bytes;
  keep_received.bytes.clear();
  Send(keep, "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(WaitClosed(keep, std::chrono::milliseconds(500), &keep_received).count(), -1);
  EXPECT_EQ(keep_received.bytes.rfind("HTTP/1.1 200", 0), 0u) << keep_received.bytes;
  close(keep);
}

}  // namespace
}  // namespace hevcal::testing
