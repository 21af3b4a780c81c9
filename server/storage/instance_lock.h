// One `hevcal serve` per database: an exclusive advisory lock (flock) on a lock file
// beside the database ("<db>.lock", mode 0600), taken before anything touches the job
// state (the migration, the recovery of interrupted jobs) and held for the life of the
// process. The OS releases it when the process ends, however it ends, so a crashed
// server never blocks its restart. The lock file holds the holder's pid, for the message
// a second server prints. Other commands (token, import, seed, export) do not take it:
// they may run beside a server, as SQLite's own locking allows.
//
// Thread-compatible.
#ifndef HEVCAL_SERVER_STORAGE_INSTANCE_LOCK_H_
#define HEVCAL_SERVER_STORAGE_INSTANCE_LOCK_H_

#include <string>

#include "core/status.h"

namespace hevcal::storage {

class InstanceLock {
 public:
  // kFailedPrecondition when another process holds it ("... is in use by hevcal serve
  // (pid 1234) ..."); kUnavailable when the lock file cannot be opened.
  static Result<InstanceLock> Acquire(const std::string& db_path);

  InstanceLock(InstanceLock&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) { other.fd_ = -1; }
  InstanceLock& operator=(InstanceLock&&) = delete;
  InstanceLock(const InstanceLock&) = delete;
  ~InstanceLock();

  const std::string& path() const { return path_; }

 private:
  InstanceLock(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::string path_;
};

}  // namespace hevcal::storage

#endif  // HEVCAL_SERVER_STORAGE_INSTANCE_LOCK_H_
