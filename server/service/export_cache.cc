#include "server/service/export_cache.h"

#include "server/util/etag.h"
#include "server/util/gzip.h"
#include "server/util/log.h"
#include "server/util/sha256.h"

namespace hevcal::service {

std::string ExportCache::Key(std::string_view name, std::int64_t version, std::string_view what) {
  std::string key(name);
  key.push_back('\n');
  key += std::to_string(version);
  key.push_back('\n');
  key += what;
  return key;
}

std::shared_ptr<const CachedBytes> ExportCache::Find(std::string_view name, std::int64_t version,
                                                     std::string_view what) const {
  const std::string key = Key(name, version, what);
  ReaderLock lock(&mutex_);
  const auto it = entries_.find(key);
  return it == entries_.end() ? nullptr : it->second;
}

void ExportCache::Insert(std::string_view name, std::int64_t version, std::string_view what,
                         std::shared_ptr<const CachedBytes> entry) {
  std::string key = Key(name, version, what);
  WriterLock lock(&mutex_);
  if (entries_.size() >= max_entries_ && entries_.find(key) == entries_.end()) entries_.clear();
  entries_[std::move(key)] = std::move(entry);
}

std::optional<std::int64_t> ExportCache::Released(std::string_view name) const {
  const std::string key(name);
  ReaderLock lock(&mutex_);
  const auto it = released_.find(key);
  if (it == released_.end() || it->second.expires < clock_->SteadyNow()) return std::nullopt;
  return it->second.version;
}

void ExportCache::SetReleased(std::string_view name, std::int64_t version) {
  WriterLock lock(&mutex_);
  if (released_.size() >= max_entries_) released_.clear();
  released_[std::string(name)] = ReleasedEntry{version, clock_->SteadyNow() + released_ttl_};
}

CachedBytes MakeCachedBytes(std::string bytes, std::string content_type, std::string file_name) {
  CachedBytes entry;
  entry.etag = QuotedSha256(bytes);
  Result<std::string> gzip = util::GzipCompress(bytes);
  if (!gzip.ok()) {
    util::LogWarning("serving " + entry.etag + " without gzip: " + gzip.status().ToString());
  } else if (gzip->size() < bytes.size()) {
    entry.gzip_bytes = std::make_shared<const std::string>(std::move(gzip).value());
    entry.gzip_etag = GzipEtag(entry.etag);
  }
  entry.bytes = std::make_shared<const std::string>(std::move(bytes));
  entry.content_type = std::move(content_type);
  entry.file_name = std::move(file_name);
  return entry;
}

std::string GzipEtag(std::string_view identity_etag) {
  std::string etag(identity_etag.substr(0, identity_etag.size() - (identity_etag.ends_with('"') ? 1 : 0)));
  etag += "-gzip\"";
  return etag;
}

std::string QuotedSha256(std::string_view bytes) {
  std::string etag = "\"";
  etag += util::Sha256Hex(bytes);
  etag.push_back('"');
  return etag;
}

bool IfNoneMatchMatches(std::string_view header, std::string_view etag) {
  return util::EtagListMatches(header, etag, util::EtagComparison::kWeak);
}

}  // namespace hevcal::service
