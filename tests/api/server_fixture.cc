#include "tests/api/server_fixture.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

namespace hevcal::testing {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
namespace fs = std::filesystem;

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// fork + exec of the hevcal binary with stdout/stderr sent to the given descriptors.
// The child dies with the test: PR_SET_PDEATHSIG has the kernel SIGKILL it when the
// thread that forked it ends — a test binary killed by ctest's timeout or crashing
// leaves no `hevcal serve` holding a port and a database (the destructor's SIGTERM never
// runs then). Servers and CLI runs are started, waited for and stopped by the same thread.
pid_t Spawn(const std::vector<std::string>& args, int out_fd, int err_fd) {
  std::vector<char*> argv;
  const std::string binary = TestServer::BinaryPath();
  argv.push_back(const_cast<char*>(binary.c_str()));
  for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // The parent may have died between fork and prctl: then there is no one to wait.
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(127);
    dup2(out_fd, STDOUT_FILENO);
    dup2(err_fd, STDERR_FILENO);
    const int null_fd = open("/dev/null", O_RDONLY);
    dup2(null_fd, STDIN_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace

std::string HttpResult::Header(std::string_view name) const {
  const auto it = headers.find(Lower(std::string(name)));
  return it == headers.end() ? std::string() : it->second;
}

nlohmann::json HttpResult::Json() const { return nlohmann::json::parse(body, nullptr, false); }

bool HttpResult::IsProblem() const {
  if (Header("content-type").rfind("application/problem+json", 0) != 0) return false;
  const nlohmann::json j = Json();
  return j.is_object() && j.contains("type") && j.contains("title") && j.contains("status") &&
         j.contains("detail") && j["status"] == status;
}

HttpResult SendHttp(std::uint16_t port, const HttpRequestSpec& spec) {
  HttpResult result;
  try {
    asio::io_context io;
    beast::tcp_stream stream(io);
    stream.expires_after(std::chrono::seconds(60));
    stream.connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    bhttp::request<bhttp::string_body> request(bhttp::string_to_verb(spec.method), spec.target, 11);
    if (request.method() == bhttp::verb::unknown) request.method_string(spec.method);  // any token
    request.set(bhttp::field::host, "127.0.0.1:" + std::to_string(port));
    request.set(bhttp::field::connection, "close");
    for (const auto& [name, value] : spec.headers) request.set(name, value);
    beast::error_code write_error;
    if (spec.header_only_content_length >= 0) {
      request.content_length(spec.header_only_content_length);
      bhttp::request_serializer<bhttp::string_body> serializer(request);
      bhttp::write_header(stream, serializer, write_error);
    } else {
      request.body() = spec.body;
      request.prepare_payload();
      bhttp::write(stream, request, write_error);
    }
    // Read the answer even when writing failed: the server may answer early and close.
    beast::flat_buffer buffer;
    bhttp::response_parser<bhttp::string_body> parser;
    parser.body_limit(std::numeric_limits<std::uint64_t>::max());
    if (spec.method == "HEAD") parser.skip(true);
    beast::error_code read_error;
    bhttp::read(stream, buffer, parser, read_error);
    if (read_error) {
      result.error = "read: " + read_error.message() + (write_error ? "; write: " + write_error.message() : "");
      return result;
    }
    const auto& response = parser.get();
    result.status = response.result_int();
    result.body = response.body();
    for (const auto& field : response) {
      result.headers[Lower(std::string(field.name_string()))] = std::string(field.value());
    }
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  return result;
}

std::string TestServer::BinaryPath() { return std::string(HEVCAL_BINARY_DIR) + "/hevcal"; }

TestServer::TestServer(Options options) : options_(std::move(options)) {
  std::string pattern = (fs::temp_directory_path() / "hevcal-api-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  dir_ = pattern;
  fs::create_directories(dir_ + "/web");
  std::ofstream(dir_ + "/web/index.html") << "<!doctype html><title>hevcal test</title><p>test page</p>\n";
  for (const char* role : kRoles) {
    const CliResult created = RunCli({"token", "create", "--db", db_path(), "--role", role, "--name", role});
    if (created.exit_code != 0) throw std::runtime_error("token create failed: " + created.err);
    std::string token = created.out;
    while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back()))) token.pop_back();
    tokens_[role] = token;
  }
}

TestServer::~TestServer() {
  if (running()) Stop();
  ExpectNoSanitizerReport();
  if (std::getenv("HEVCAL_KEEP_TEST_DIRS") == nullptr) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
}

std::string TestServer::web_dir() const { return options_.web_dir.empty() ? dir_ + "/web" : options_.web_dir; }

std::string TestServer::Log() const { return ReadWholeFile(dir_ + "/server.log"); }

void TestServer::ExpectNoSanitizerReport() const {
  const std::string log = Log();
  for (const char* marker : {"ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:",
                             "WARNING: ThreadSanitizer"}) {
    const std::size_t at = log.find(marker);
    if (at != std::string::npos) ADD_FAILURE() << "the server's log holds a sanitizer report:\n" << log.substr(at, 4000);
  }
}

const std::string& TestServer::Token(std::string_view role) const {
  const auto it = tokens_.find(role);
  if (it == tokens_.end()) throw std::invalid_argument("no token for role " + std::string(role));
  return it->second;
}

void TestServer::Start() {
  if (running()) return;
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw std::runtime_error("pipe failed");
  const int log_fd = open((dir_ + "/server.log").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  std::vector<std::string> args = {"serve", "--listen", "127.0.0.1:" + std::to_string(port_), "--db", db_path(),
                                   "--web", web_dir()};
  args.insert(args.end(), options_.extra_args.begin(), options_.extra_args.end());
  pid_ = Spawn(args, pipe_fds[1], log_fd);
  close(pipe_fds[1]);
  close(log_fd);
  // The server prints "hevcal listening on http://127.0.0.1:PORT" once it is bound (other
  // stdout lines before it are skipped).
  std::string line;
  char c = 0;
  while (read(pipe_fds[0], &c, 1) == 1) {
    if (c != '\n') {
      line.push_back(c);
      continue;
    }
    if (line.rfind("hevcal listening on", 0) == 0) break;
    line.clear();
  }
  close(pipe_fds[0]);
  const std::size_t colon = line.rfind(':');
  if (line.rfind("hevcal listening on", 0) != 0 || colon == std::string::npos) {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    throw std::runtime_error("hevcal serve did not start; log:\n" + Log());
  }
  port_ = static_cast<std::uint16_t>(std::stoi(line.substr(colon + 1)));
  WaitHealthy();
}

void TestServer::WaitHealthy() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    HttpRequestSpec spec;
    spec.target = "/healthz";
    if (SendHttp(port_, spec).status == 200) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  throw std::runtime_error("hevcal serve never became healthy; log:\n" + Log());
}

int TestServer::Stop() {
  if (!running()) return -1;
  kill(pid_, SIGTERM);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void TestServer::Kill9() {
  if (!running()) return;
  kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

HttpResult TestServer::WithToken(std::string method, const std::string& target, const std::string& body,
                                 const std::string& content_type, std::string_view role) const {
  HttpRequestSpec spec;
  spec.method = std::move(method);
  spec.target = target;
  spec.body = body;
  spec.headers.emplace_back("Authorization", "Bearer " + Token(role));
  if (!content_type.empty()) spec.headers.emplace_back("Content-Type", content_type);
  return SendHttp(port_, spec);
}

HttpResult TestServer::Get(const std::string& target, std::string_view role) const {
  return WithToken("GET", target, "", "", role);
}

HttpResult TestServer::Post(const std::string& target, const std::string& body, const std::string& content_type,
                            std::string_view role) const {
  return WithToken("POST", target, body, content_type, role);
}

HttpResult TestServer::Put(const std::string& target, const std::string& body, const std::string& content_type,
                           std::string_view role) const {
  return WithToken("PUT", target, body, content_type, role);
}

HttpResult TestServer::Delete(const std::string& target, std::string_view role) const {
  return WithToken("DELETE", target, "", "", role);
}

CliResult TestServer::RunCli(const std::vector<std::string>& args, std::chrono::milliseconds timeout) const {
  static int counter = 0;
  const std::string stem = dir_ + "/cli-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
  const int out_fd = open((stem + ".out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err_fd = open((stem + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const pid_t pid = Spawn(args, out_fd, err_fd);
  close(out_fd);
  close(err_fd);
  int status = 0;
  if (timeout.count() > 0) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  } else {
    waitpid(pid, &status, 0);
  }
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadWholeFile(stem + ".out");
  result.err = ReadWholeFile(stem + ".err");
  return result;
}

MultipartBody BuildMultipart(const std::vector<MultipartField>& fields) {
  const std::string boundary = "hevcal-test-boundary-7d1f";
  MultipartBody out;
  out.content_type = "multipart/form-data; boundary=" + boundary;
  for (const MultipartField& field : fields) {
    out.body += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"" + field.name + "\"";
    if (!field.filename.empty()) out.body += "; filename=\"" + field.filename + "\"\r\nContent-Type: text/csv";
    out.body += "\r\n\r\n" + field.value + "\r\n";
  }
  out.body += "--" + boundary + "--\r\n";
  return out;
}

}  // namespace hevcal::testing
