#include "server/http/static_files.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "server/http/problem.h"
#include "server/util/log.h"
#include "server/util/sha256.h"

namespace hevcal::http {

std::string_view ContentTypeFor(std::string_view file_name) {
  static constexpr std::pair<std::string_view, std::string_view> kTypes[] = {
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".webp", "image/webp"},
      {".ico", "image/x-icon"},
      {".woff", "font/woff"},
      {".woff2", "font/woff2"},
      {".ttf", "font/ttf"},
      {".txt", "text/plain; charset=utf-8"},
      {".md", "text/plain; charset=utf-8"},
      {".csv", "text/csv; charset=utf-8"},
      {".wasm", "application/wasm"},
  };
  const std::size_t dot = file_name.rfind('.');
  if (dot != std::string_view::npos) {
    std::string extension(file_name.substr(dot));
    for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const auto& [ext, type] : kTypes) {
      if (ext == extension) return type;
    }
  }
  return "application/octet-stream";
}

Result<std::unique_ptr<StaticFiles>> StaticFiles::Load(const std::string& dir,
                                                       std::uint64_t max_total_bytes) {
  namespace fs = std::filesystem;
  auto files = std::unique_ptr<StaticFiles>(new StaticFiles());
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    util::LogWarning("web directory " + dir + " does not exist; serving no static files");
    return files;
  }
  std::uint64_t total_bytes = 0;
  fs::recursive_directory_iterator it(dir, fs::directory_options::none, ec);
  if (ec) return Status::Unavailable("cannot read web directory " + dir + ": " + ec.message());
  for (; it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) return Status::Unavailable("cannot read web directory " + dir + ": " + ec.message());
    const fs::path& path = it->path();
    if (path.filename().string().starts_with('.')) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file()) continue;
    std::ifstream in(path, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    if (!in.good() && !in.eof()) return Status::Unavailable("cannot read " + path.string());
    File file;
    file.content = std::make_shared<const std::string>(std::move(content).str());
    total_bytes += file.content->size();
    if (total_bytes > max_total_bytes) {
      return Status::ResourceExhausted("web directory " + dir + " holds more than " +
                                       std::to_string(max_total_bytes) + " bytes");
    }
    file.content_type = std::string(ContentTypeFor(path.filename().string()));
    file.etag.push_back('"');
    file.etag += util::Sha256Hex(*file.content);
    file.etag.push_back('"');
    std::string url(1, '/');
    url += fs::relative(path, dir).generic_string();
    files->files_.emplace(url, std::move(file));
  }
  return files;
}

const StaticFiles::File* StaticFiles::Find(std::string_view url_path) const {
  if (url_path == "/") url_path = "/index.html";
  const auto it = files_.find(url_path);
  return it == files_.end() ? nullptr : &it->second;
}

Response StaticFiles::Serve(const Request& request, std::string_view url_path) const {
  const File* file = Find(url_path);
  if (file == nullptr) {
    return ProblemResponse(Status::NotFound("no resource at " + std::string(url_path)));
  }
  if (HeaderValue(request, beast_http::field::if_none_match) == file->etag) {
    Response response(HttpStatus::not_modified, request.version());
    response.set(beast_http::field::etag, file->etag);
    return response;
  }
  Response response = MakeSharedResponse(HttpStatus::ok, file->content, file->content_type);
  response.set(beast_http::field::etag, file->etag);
  response.set(beast_http::field::cache_control, "no-cache");
  return response;
}

}  // namespace hevcal::http
