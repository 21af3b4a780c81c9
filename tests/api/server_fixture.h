// The API-test fixture: the real `build/hevcal serve` binary on 127.0.0.1, a temporary
// database and web folder, a token per role, and a real HTTP/1.1 client.
//
// Use it from any test suite (tests/api, later tests/web and the jobs/calibrations tests):
//
//   #include "tests/api/server_fixture.h"
//   using hevcal::testing::ApiTest;            // a gtest fixture owning a TestServer
//   TEST_F(ApiTest, StoresAMap) {
//     auto r = server().Post("/api/v1/maps/engine/e1", body_json, "application/json");
//     EXPECT_EQ(r.status, 201);                // role "engineer" by default for writes
//     auto got = server().Get("/api/v1/maps/engine/e1/versions/1");   // role "viewer"
//     EXPECT_EQ(got.Json()["name"], "e1");
//     server().Kill9(); server().Start();      // crash and restart on the same port/db
//   }
//
// In CMake: link `hevcal_test_server` (defined in tests/api/CMakeLists.txt) and make the
// suite depend on the `hevcal` target so the binary is built first.
//
// TestServer:
//  - Start() launches HEVCAL_BINARY_DIR/hevcal serve --listen 127.0.0.1:0 (the first start
//    learns the port from the "hevcal listening on" line; later starts reuse it), with
//    --db dir()/hevcal.db and --web dir()/web (write files there before Start(), or use
//    Options::web_dir), waits until GET /healthz answers 200. Server stderr goes to
//    dir()/server.log (Log()).
//  - Tokens for viewer, engineer, releaser, admin and vehicle are created with
//    `hevcal token create` before the first start: Token("admin").
//  - Get/Post/Put/Delete send the role's bearer token; Request() sends exactly what it is
//    given (no token), for the 401 tests. Each call opens a new connection.
//  - Stop() sends SIGTERM and waits; Kill9() sends SIGKILL; the destructor stops the server
//    and deletes dir() (unless HEVCAL_KEEP_TEST_DIRS is set). A server (or CLI run) whose
//    test process dies without that (ctest's timeout, a crash) is killed by the kernel.
//  - RunCli({"import", dir, "--db", db_path()}) runs the binary and returns its exit code,
//    stdout and stderr (optionally killed after a timeout).
//
// Thread-compatible.
#ifndef HEVCAL_TESTS_API_SERVER_FIXTURE_H_
#define HEVCAL_TESTS_API_SERVER_FIXTURE_H_

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace hevcal::testing {

struct HttpResult {
  int status = 0;  // 0 when the request failed at the socket level (see error)
  std::string body;
  std::map<std::string, std::string> headers;  // lower-case names
  std::string error;

  std::string Header(std::string_view name) const;
  // The body parsed as JSON (a discarded value when it is not JSON).
  nlohmann::json Json() const;
  // Content-Type application/problem+json with type, title, status and detail.
  bool IsProblem() const;
};

// One request on a fresh connection to 127.0.0.1:port.
struct HttpRequestSpec {
  std::string method = "GET";
  std::string target = "/";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  // Send only the header (with this Content-Length) and then read the answer: for tests of
  // early rejections (413) without sending the body.
  std::int64_t header_only_content_length = -1;
};
HttpResult SendHttp(std::uint16_t port, const HttpRequestSpec& spec);

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

class TestServer {
 public:
  struct Options {
    std::vector<std::string> extra_args;  // more `hevcal serve` flags
    std::string web_dir;                  // serve this folder instead of dir()/web
  };
  static constexpr const char* kRoles[] = {"viewer", "engineer", "releaser", "admin", "vehicle"};

  TestServer() : TestServer(Options{}) {}
  explicit TestServer(Options options);
  ~TestServer();
  TestServer(const TestServer&) = delete;
  TestServer& operator=(const TestServer&) = delete;

  void Start();
  // SIGTERM; returns the exit code (0 after a clean drain), or -1 when killed or not running.
  int Stop();
  void Kill9();
  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }

  std::uint16_t port() const { return port_; }
  const std::string& dir() const { return dir_; }
  std::string db_path() const { return dir_ + "/hevcal.db"; }
  std::string web_dir() const;
  std::string Log() const;
  // A test failure when the server's log holds a sanitizer report (sanitizer builds; the
  // destructor checks too).
  void ExpectNoSanitizerReport() const;
  const std::string& Token(std::string_view role) const;

  HttpResult Get(const std::string& target, std::string_view role = "viewer") const;
  HttpResult Post(const std::string& target, const std::string& body, const std::string& content_type,
                  std::string_view role = "engineer") const;
  HttpResult Put(const std::string& target, const std::string& body, const std::string& content_type,
                 std::string_view role = "engineer") const;
  HttpResult Delete(const std::string& target, std::string_view role = "engineer") const;
  HttpResult Request(const HttpRequestSpec& spec) const { return SendHttp(port_, spec); }

  // `timeout` > 0: the command is killed (SIGKILL) after it and exit_code is -1.
  CliResult RunCli(const std::vector<std::string>& args,
                   std::chrono::milliseconds timeout = std::chrono::milliseconds(0)) const;
  static std::string BinaryPath();

 private:
  HttpResult WithToken(std::string method, const std::string& target, const std::string& body,
                       const std::string& content_type, std::string_view role) const;
  void WaitHealthy();

  Options options_;
  std::string dir_;
  std::uint16_t port_ = 0;
  pid_t pid_ = -1;
  std::map<std::string, std::string, std::less<>> tokens_;
};

// A gtest fixture with a started TestServer.
class ApiTest : public ::testing::Test {
 protected:
  void SetUp() override { server_.Start(); }
  TestServer& server() { return server_; }

 private:
  TestServer server_;
};

// A multipart/form-data body; returns the Content-Type to send with it.
struct MultipartBody {
  std::string content_type;
  std::string body;
};
struct MultipartField {
  std::string name;
  std::string value;
  std::string filename;  // non-empty: a file part
};
MultipartBody BuildMultipart(const std::vector<MultipartField>& fields);

}  // namespace hevcal::testing

#endif  // HEVCAL_TESTS_API_SERVER_FIXTURE_H_
