#include <warpvis/core/FileLock.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace warpvis {

namespace {

std::string failure(const std::filesystem::path& path, const char* what) {
  return path.string() + ": " + what + " failed (" + std::strerror(errno) + ")";
}

}  // namespace

Result<FileLock> FileLock::acquire(const std::filesystem::path& path, const std::function<void()>& onWait) {
  return take(path, true, onWait);
}

Result<FileLock> FileLock::tryAcquire(const std::filesystem::path& path) {
  return take(path, false, {});
}

Result<FileLock> FileLock::take(const std::filesystem::path& path, bool wait, const std::function<void()>& onWait) {
  bool waited = false;
  for (;;) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return makeError(ErrorCode::Internal, failure(path, "opening the lock file"));
    int locked = ::flock(fd, LOCK_EX | LOCK_NB);
    if (locked != 0 && errno == EWOULDBLOCK) {
      if (!wait) {
        ::close(fd);
        return makeError(ErrorCode::Unavailable, path.string() + ": held by another process");
      }
      if (!waited && onWait) onWait();
      waited = true;
      do {
        locked = ::flock(fd, LOCK_EX);
      } while (locked != 0 && errno == EINTR);
    }
    if (locked != 0) {
      const std::string message = failure(path, "flock");
      ::close(fd);
      return makeError(ErrorCode::Internal, message);
    }
    // The holder before us may have removed the file it locked (see the header): then ours is
    // a lock on nothing, and the path (if any) is somebody else's to lock.
    struct stat held {
    }, named{};
    if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino) {
      return FileLock(path, fd, waited);
    }
    ::close(fd);
  }
}

FileLock::FileLock(FileLock&& other) noexcept
    : mPath(std::move(other.mPath)), mFd(std::exchange(other.mFd, -1)), mWaited(other.mWaited) {}

FileLock& FileLock::operator=(FileLock&& other) noexcept {
  if (this != &other) {
    release();
    mPath = std::move(other.mPath);
    mFd = std::exchange(other.mFd, -1);
    mWaited = other.mWaited;
  }
  return *this;
}

FileLock::~FileLock() {
  release();
}

void FileLock::release() noexcept {
  if (mFd < 0) return;
  // Removed while held, so nobody can lock this file after we let go (see the header).
  ::unlink(mPath.c_str());
  ::close(mFd);
  mFd = -1;
}

}  // namespace warpvis
