// /healthz, /metrics, the OpenAPI document, static files, HEAD, graceful shutdown.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "tests/api/server_fixture.h"
#include "tests/testing/shared_data.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;

HttpResult Public(const TestServer& server, const std::string& target, const std::string& method = "GET") {
  HttpRequestSpec spec;
  spec.method = method;
  spec.target = target;
  return server.Request(spec);
}

TEST_F(ApiTest, HealthzAnswersWithoutAToken) {
  const HttpResult health = Public(server(), "/healthz");
  ASSERT_EQ(health.status, 200);
  EXPECT_EQ(health.Json()["status"], "ok");
  EXPECT_GE(health.Json()["schema_version"], 1);
}

TEST_F(ApiTest, MetricsCountRequestsByRouteTemplateAndStatus) {
  ASSERT_EQ(server().Post("/api/v1/maps/engine/saturn-1p9l", ReadShared("data/json/maps/engine-saturn-1p9l.json"),
                          "application/json").status, 201);
  ASSERT_EQ(server().Get("/api/v1/maps/engine/saturn-1p9l/versions/1").status, 200);
  ASSERT_EQ(server().Get("/api/v1/maps/engine/saturn-1p9l/versions/9").status, 404);
  const HttpResult metrics = Public(server(), "/metrics");
  ASSERT_EQ(metrics.status, 200);
  EXPECT_EQ(metrics.Header("content-type").rfind("text/plain", 0), 0u);
  const std::string& text = metrics.body;
  EXPECT_NE(text.find("# TYPE hevcal_http_requests_total counter"), std::string::npos);
  EXPECT_NE(text.find("hevcal_http_requests_total{method=\"GET\",route=\"/api/v1/maps/{kind}/{name}/versions/{version}\","
                      "status=\"200\"} 1"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("route=\"/api/v1/maps/{kind}/{name}/versions/{version}\",status=\"404\"} 1"), std::string::npos);
  EXPECT_NE(text.find("method=\"POST\",route=\"/api/v1/maps/{kind}/{name}\",status=\"201\"} 1"), std::string::npos);
  EXPECT_NE(text.find("# TYPE hevcal_http_request_duration_seconds histogram"), std::string::npos);
  EXPECT_NE(text.find("hevcal_http_request_duration_seconds_bucket{route=\"/api/v1/maps/{kind}/{name}/versions/{version}\","
                      "le=\"+Inf\"} 2"),
            std::string::npos);
  EXPECT_NE(text.find("hevcal_http_request_duration_seconds_count{route=\"/healthz\"}"), std::string::npos);
}

// The document names the server by the request's Host header when that is a host[:port];
// any other Host (invalid UTF-8 was a 500: the http_request fuzz target) leaves only the
// relative server.
TEST_F(ApiTest, OpenApiServersTakeOnlyAValidHostHeader) {
  const HttpResult normal = Public(server(), "/api/v1/openapi.json");
  ASSERT_EQ(normal.status, 200);
  EXPECT_EQ(normal.Json()["servers"][0]["url"], "http://127.0.0.1:" + std::to_string(server().port()));
  for (const std::string& host : {std::string("\xe1\x87"), std::string("a b"), std::string("x\"y"), std::string(300, 'h')}) {
    for (const char* method : {"GET", "HEAD"}) {
      HttpRequestSpec spec;
      spec.method = method;
      spec.target = "/api/v1/openapi.json";
      spec.headers.emplace_back("Host", host);
      const HttpResult r = server().Request(spec);
      ASSERT_EQ(r.status, 200) << method << " with Host " << host << ": " << r.body;
      if (std::string(method) == "HEAD") continue;
      const Json servers = r.Json()["servers"];
      ASSERT_EQ(servers.size(), 1u) << host;
      EXPECT_EQ(servers[0]["url"], "/");
    }
  }
  EXPECT_EQ(server().Log().find("handler threw"), std::string::npos) << server().Log();
}

TEST_F(ApiTest, OpenApiDocumentsEveryRoute) {
  const HttpResult document = Public(server(), "/api/v1/openapi.json");
  ASSERT_EQ(document.status, 200);
  const Json doc = document.Json();
  EXPECT_EQ(doc["openapi"], "3.1.0");
  const Json& paths = doc["paths"];
  for (const char* path : {"/healthz", "/metrics", "/api/v1/openapi.json", "/api/v1/maps/{kind}",
                           "/api/v1/maps/{kind}/{name}", "/api/v1/maps/{kind}/{name}/versions/{version}",
                           "/api/v1/vehicles/{name}/versions/{version}", "/api/v1/cycles/{name}", "/api/v1/tokens"}) {
    EXPECT_TRUE(paths.contains(path)) << path;
  }
  const Json& post_map = paths["/api/v1/maps/{kind}/{name}"]["post"];
  EXPECT_TRUE(post_map["responses"].contains("201"));
  EXPECT_TRUE(post_map["responses"].contains("401"));
  EXPECT_TRUE(post_map["responses"].contains("403"));
  EXPECT_TRUE(post_map.contains("requestBody"));
  EXPECT_EQ(post_map["parameters"].size(), 2u);
  EXPECT_EQ(post_map["x-hevcal-roles"], "engineer, releaser, admin");
}

// Whether `pid` is a live process (a zombie, dead but not yet reaped, is not).
bool Alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const size_t paren = line.rfind(')');
  return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] != 'Z';
}

// The fixture's own guarantee: a test process that dies without stopping its server (ctest's
// timeout, a crash) takes the server with it, so no orphaned `hevcal serve` keeps a port,
// a database and a core after the test run.
TEST(TestServerFixture, AServerDiesWithTheTestProcessThatStartedIt) {
  int fds[2];
  ASSERT_EQ(pipe2(fds, O_CLOEXEC), 0);  // the server the child execs must not hold the write end
  const pid_t test_process = fork();
  ASSERT_GE(test_process, 0);
  if (test_process == 0) {
    close(fds[0]);
    try {
      auto* server = new TestServer();  // never destroyed: the process is killed
      server->Start();
      const pid_t pid = server->pid();
      const std::string dir = server->dir();
      if (write(fds[1], &pid, sizeof pid) != sizeof pid) _exit(1);
      if (write(fds[1], dir.data(), dir.size()) != static_cast<ssize_t>(dir.size())) _exit(1);
      close(fds[1]);
      pause();
    } catch (...) {
    }
    _exit(1);
  }
  close(fds[1]);
  pid_t server_pid = 0;
  const bool got_pid = read(fds[0], &server_pid, sizeof server_pid) == sizeof server_pid;
  std::string dir;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) dir.append(buf, static_cast<size_t>(n));
  close(fds[0]);
  kill(test_process, SIGKILL);
  waitpid(test_process, nullptr, 0);
  ASSERT_TRUE(got_pid && server_pid > 0) << "the forked test process did not start its server";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (Alive(server_pid) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const bool orphan = Alive(server_pid);
  if (orphan) kill(server_pid, SIGKILL);
  if (!dir.empty()) std::filesystem::remove_all(dir);
  EXPECT_FALSE(orphan) << "hevcal serve (pid " << server_pid << ") outlived the test process that started it";
}

TEST(StaticFilesApi, ServesTheWebFolderByExactPathOnly) {
  TestServer server;
  std::filesystem::create_directories(server.web_dir() + "/vendor/plot");
  std::ofstream(server.web_dir() + "/app.js") << "export const x = 1;\n";
  std::ofstream(server.web_dir() + "/style.css") << "body { margin: 0 }\n";
  std::ofstream(server.web_dir() + "/vendor/plot/plot.min.js") << "/* vendored */\n";
  std::ofstream(server.web_dir() + "/.secret") << "no\n";
  server.Start();
  const HttpResult index = Public(server, "/");
  ASSERT_EQ(index.status, 200);
  EXPECT_EQ(index.Header("content-type"), "text/html; charset=utf-8");
  EXPECT_NE(index.body.find("test page"), std::string::npos);
  EXPECT_EQ(Public(server, "/index.html").body, index.body);
  EXPECT_EQ(Public(server, "/app.js").Header("content-type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(Public(server, "/style.css").Header("content-type"), "text/css; charset=utf-8");
  EXPECT_EQ(Public(server, "/vendor/plot/plot.min.js").status, 200);
  for (const char* target : {"/.secret", "/vendor", "/vendor/", "/../hevcal.db", "/hevcal.db", "//etc/passwd",
                             "/vendor/plot/../../app.js", "/APP.JS"}) {
    const HttpResult result = Public(server, target);
    EXPECT_EQ(result.status, 404) << target;
  }
  HttpRequestSpec conditional;
  conditional.target = "/app.js";
  conditional.headers = {{"If-None-Match", Public(server, "/app.js").Header("etag")}};
  EXPECT_EQ(server.Request(conditional).status, 304);
  const HttpResult head = Public(server, "/app.js", "HEAD");
  EXPECT_EQ(head.status, 200);
  EXPECT_EQ(head.Header("content-length"), "20");
}

TEST_F(ApiTest, SigtermExitsCleanly) {
  ASSERT_EQ(Public(server(), "/healthz").status, 200);
  EXPECT_EQ(server().Stop(), 0);
  EXPECT_NE(server().Log().find("draining"), std::string::npos) << server().Log();
}

}  // namespace
}  // namespace hevcal::testing
