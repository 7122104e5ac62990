#include "scheduler/dir_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <system_error>
#include <utility>

#include "engine/diagnostics.h"

namespace openkrash {
namespace {

int OpenLockFile(const std::string& path) {
  int fd;
  do {
    fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "open lock file '" + path + "'");
  return fd;
}

// flock without blocking; false if another process holds a conflicting lock.
bool TryLock(int fd, int op) {
  int rc;
  do {
    rc = ::flock(fd, op | LOCK_NB);
  } while (rc != 0 && errno == EINTR);
  if (rc == 0) return true;
  if (errno == EWOULDBLOCK) return false;
  throw std::system_error(errno, std::generic_category(), "flock");
}

std::string ReadHolder(int fd) {
  char buf[512];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return "";
  std::string s(buf, static_cast<size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
  return s;
}

void WriteHolder(int fd, const std::string& who) {
  const std::string text = who + "\n";
  if (::ftruncate(fd, 0) != 0) return;  // best effort: the text is for messages only
  const ssize_t n = ::pwrite(fd, text.data(), text.size(), 0);
  (void)n;
}

[[noreturn]] void Busy(const std::string& dir, const std::string& what, const std::string& holder) {
  Diagnostics d;
  d.Error("", what + (holder.empty() ? "" : " (" + holder + ")") +
                  ": wait for it to finish, or give another output directory");
  throw InputError(dir, d);
}

}  // namespace

std::string LockHolderText(const std::string& command) {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&now, &tm);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", &tm);
  return "pid " + std::to_string(::getpid()) + " on " + host + " since " + when + ": " + command;
}

DirLock DirLock::Acquire(const std::string& dir, Mode mode, const std::string& shard, const std::string& who) {
  DirLock lock;
  lock.dir_ = dir;
  lock.shard_ = mode == Mode::kShard;
  lock.fd_ = OpenLockFile(dir + "/.lock");
  if (TryLock(lock.fd_, LOCK_EX)) {
    lock.alone_ = true;
    WriteHolder(lock.fd_, who);
  } else if (mode == Mode::kExclusive || !TryLock(lock.fd_, LOCK_SH)) {
    // A whole sweep wants the directory to itself; a shard can share it with
    // other shards, but not with a whole sweep.
    const std::string holder = ReadHolder(lock.fd_);
    const bool shards_running = mode == Mode::kExclusive && holder.find("--shard") != std::string::npos;
    Busy(dir, shards_running ? "shards of a sweep are running in this directory"
                             : "another openkrash sweep is running in this directory",
         holder);
  }
  if (lock.shard_) {
    lock.shard_fd_ = OpenLockFile(dir + "/.lock-shard-" + shard);
    if (!TryLock(lock.shard_fd_, LOCK_EX)) {
      Busy(dir, "shard " + shard + " of this sweep is already running in this directory",
           ReadHolder(lock.shard_fd_));
    }
    WriteHolder(lock.shard_fd_, who);
  }
  return lock;
}

DirLock::DirLock(DirLock&& other) noexcept
    : dir_(std::move(other.dir_)),
      fd_(std::exchange(other.fd_, -1)),
      shard_fd_(std::exchange(other.shard_fd_, -1)),
      alone_(other.alone_),
      shard_(other.shard_) {}

DirLock::~DirLock() {
  // Closing the descriptors releases the locks.
  if (shard_fd_ >= 0) ::close(shard_fd_);
  if (fd_ >= 0) ::close(fd_);
}

void DirLock::Share() {
  if (!shard_ || !alone_) return;
  // Not atomic (flock drops the old lock first), so a whole sweep starting
  // at this instant could take the directory; then this shard stops here.
  if (!TryLock(fd_, LOCK_SH)) Busy(dir_, "another openkrash sweep took this directory", ReadHolder(fd_));
  alone_ = false;
}

}  // namespace openkrash
