#include <warpvis/core/FileLock.h>

#include "TempDir.h"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <fcntl.h>
#include <mutex>
#include <optional>
#include <sys/file.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace warpvis {
namespace {

namespace fs = std::filesystem;

TEST(FileLockTest, OneHolderAtATimeAndNoFileLeftBehind) {
  test::TempDir dir;
  const fs::path path = dir.path() / "key.lock";
  {
    auto held = FileLock::acquire(path);
    ASSERT_TRUE(held) << held.error().message;
    EXPECT_FALSE(held->waited());
    EXPECT_TRUE(fs::exists(path));
    auto second = FileLock::tryAcquire(path);
    ASSERT_FALSE(second);
    EXPECT_EQ(second.error().code, ErrorCode::Unavailable);
    EXPECT_NE(second.error().message.find("key.lock"), std::string::npos) << second.error().message;
    FileLock moved = std::move(*held);  // the lock moves with the object, not released by the move
    EXPECT_FALSE(FileLock::tryAcquire(path));
  }
  EXPECT_FALSE(fs::exists(path));  // the holder removed it
  EXPECT_TRUE(FileLock::tryAcquire(path));
}

TEST(FileLockTest, AFolderThatCannotHoldTheLockIsAnErrorNamingThePath) {
  test::TempDir dir;
  auto lock = FileLock::acquire(dir.path() / "absent" / "key.lock");
  ASSERT_FALSE(lock);
  EXPECT_NE(lock.error().message.find("absent/key.lock"), std::string::npos) << lock.error().message;
}

// A waiter that gets the lock after its holder removed the file holds a lock on nothing; it
// must take the lock on the file now at the path, so a third process cannot also get it.
TEST(FileLockTest, AWaiterTakesTheLockAnewAfterTheHolderRemovedTheFile) {
  test::TempDir dir;
  const fs::path path = dir.path() / "key.lock";
  auto taken = FileLock::acquire(path);
  ASSERT_TRUE(taken) << taken.error().message;
  std::optional<FileLock> first(std::move(*taken));
  std::mutex m;
  std::condition_variable cv;
  bool waiting = false, got = false;
  bool waited = false;
  std::thread waiter([&] {
    auto lock = FileLock::acquire(path, [&] {
      std::lock_guard g(m);
      waiting = true;
      cv.notify_all();
    });
    std::unique_lock g(m);
    got = true;
    waited = lock && lock->waited();
    cv.notify_all();
    cv.wait(g, [&] { return !got; });  // hold it until the main thread has checked
  });
  {
    std::unique_lock g(m);
    cv.wait(g, [&] { return waiting; });
  }
  first.reset();  // removes the file, then releases
  {
    std::unique_lock g(m);
    cv.wait(g, [&] { return got; });
    EXPECT_TRUE(waited);
    EXPECT_TRUE(fs::exists(path));  // the waiter's own file
    auto third = FileLock::tryAcquire(path);
    EXPECT_FALSE(third) << "two holders of one path";
    got = false;
    cv.notify_all();
  }
  waiter.join();
  EXPECT_TRUE(FileLock::tryAcquire(path));
}

// A builder killed while it holds the lock (kill -9: no destructor runs, the file stays) does
// not block the next one: the kernel released its lock.
TEST(FileLockTest, AKilledHoldersLockDoesNotBlockTheNext) {
  test::TempDir dir;
  const fs::path path = dir.path() / "key.lock";
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Only system calls in the forked child: it takes the lock as FileLock does and waits.
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT, 0644);
    if (fd < 0 || ::flock(fd, LOCK_EX) != 0) ::_exit(1);
    const char c = 'y';
    if (::write(ready[1], &c, 1) != 1) ::_exit(1);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::close(ready[0]);
  auto busy = FileLock::tryAcquire(path);
  EXPECT_FALSE(busy);
  ::kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(fs::exists(path));  // the killed holder's file is still there
  auto next = FileLock::tryAcquire(path);
  ASSERT_TRUE(next) << next.error().message;
}

}  // namespace
}  // namespace warpvis
