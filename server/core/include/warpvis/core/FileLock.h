#pragma once
// An exclusive lock between processes on a path, for "one build per key" in a folder several
// daemons share (the warp cache). It is an flock(2) on a lock file: the kernel releases it when
// its holder dies, however it dies (kill -9 included), so a killed builder's lock never blocks
// the next one and there is no stale lock to detect or time out. On Linux, flock on NFS is
// carried as an fcntl byte-range lock, which NFSv4 servers honour across clients.
//
// The holder removes the lock file while it still holds it, so a finished build leaves no file
// behind. A waiter that then gets the lock holds it on a file no longer at the path; it sees that
// (the path's inode differs from its descriptor's, or the path is gone) and takes the lock anew,
// so two processes never both believe they hold the path.

#include <warpvis/core/Result.h>

#include <filesystem>
#include <functional>
#include <utility>

namespace warpvis {

class FileLock {
 public:
  // Takes the lock on `path` (created when absent; its folder must exist), waiting as long as
  // another process (or another FileLock in this one) holds it. `onWait` is called once, before
  // the first wait, so a caller can say whom it waits for. Errors name the path and the reason.
  static Result<FileLock> acquire(const std::filesystem::path& path, const std::function<void()>& onWait = {});
  // The lock without waiting: when another holder has it, an error with ErrorCode::Unavailable;
  // other failures as for acquire.
  static Result<FileLock> tryAcquire(const std::filesystem::path& path);

  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();  // removes the lock file, then releases the lock

  const std::filesystem::path& path() const { return mPath; }
  bool waited() const { return mWaited; }  // another holder had it first

 private:
  FileLock(std::filesystem::path path, int fd, bool waited) : mPath(std::move(path)), mFd(fd), mWaited(waited) {}
  static Result<FileLock> take(const std::filesystem::path& path, bool wait, const std::function<void()>& onWait);
  void release() noexcept;

  std::filesystem::path mPath;
  int mFd = -1;
  bool mWaited = false;
};

}  // namespace warpvis
