// The static files of the web UI, served from an allow-list built once at start-up.
//
// Load() walks the web directory recursively and keeps every regular file (hidden files
// and directories, those starting with '.', are skipped) in memory under its exact
// relative URL path ("/index.html", "/vendor/uplot/uPlot.min.js"); "/" serves
// "/index.html". A request path is looked up in that table and nothing else: no part of
// the URL ever reaches the filesystem. Adding files under web/ (including a vendored
// web/vendor/ tree) needs no code change, only a restart. Content types come from the
// file extension; every file carries an ETag (its SHA-256) and answers If-None-Match
// with 304.
//
// Immutable after Load(); safe to share across threads.
#ifndef HEVCAL_SERVER_HTTP_STATIC_FILES_H_
#define HEVCAL_SERVER_HTTP_STATIC_FILES_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "core/status.h"
#include "server/http/message.h"

namespace hevcal::http {

// The Content-Type for a file name's extension (application/octet-stream when unknown).
std::string_view ContentTypeFor(std::string_view file_name);

class StaticFiles {
 public:
  struct File {
    std::shared_ptr<const std::string> content;  // shared with the responses, never copied
    std::string content_type;
    std::string etag;  // "\"<sha256>\""
  };

  // A missing directory gives an empty set (and a warning); a directory holding more than
  // `max_total_bytes` is refused.
  static Result<std::unique_ptr<StaticFiles>> Load(const std::string& dir,
                                                   std::uint64_t max_total_bytes = 256ull << 20);

  // nullptr when `url_path` is not on the allow-list.
  const File* Find(std::string_view url_path) const;
  // The file as a 200 (or 304) response, or a 404 problem.
  Response Serve(const Request& request, std::string_view url_path) const;

  std::size_t size() const { return files_.size(); }

 private:
  std::map<std::string, File, std::less<>> files_;
};

}  // namespace hevcal::http

#endif  // HEVCAL_SERVER_HTTP_STATIC_FILES_H_
