#include "mimetic/learning/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <string>
#include <system_error>

namespace mimetic {

namespace {

constexpr std::string_view kMarker = ".mimetic-tmp.";
constexpr std::size_t kChunkBytes = 64 * 1024;  // bounded write() calls, and hook points

std::atomic<testing::AtomicWriteHook> gHook{nullptr};
std::atomic<unsigned> gCounter{0};

[[noreturn]] void fail(int error, const std::filesystem::path& path, const std::string& step) {
  throw std::system_error(error, std::generic_category(),
                          "writeFileAtomically " + path.string() + ": " + step);
}

// Closes the descriptor on every path out; release() hands it back for a checked close.
class Fd {
 public:
  explicit Fd(int fd) noexcept : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const noexcept { return fd_; }
  int release() noexcept {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_;
};

// Deletes the temporary unless the rename consumed it.
class TemporaryGuard {
 public:
  explicit TemporaryGuard(const std::filesystem::path& path) : path_(path) {}
  ~TemporaryGuard() {
    if (armed_) ::unlink(path_.c_str());
  }
  TemporaryGuard(const TemporaryGuard&) = delete;
  TemporaryGuard& operator=(const TemporaryGuard&) = delete;
  void disarm() noexcept { armed_ = false; }

 private:
  const std::filesystem::path& path_;
  bool armed_ = true;
};

void writeAll(int fd, std::string_view bytes, const std::filesystem::path& path,
              const std::filesystem::path& temporary) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const std::size_t chunk = std::min(kChunkBytes, bytes.size() - written);
    const ssize_t n = ::write(fd, bytes.data() + written, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno, path, "write " + temporary.string());
    }
    written += static_cast<std::size_t>(n);
    if (const auto hook = gHook.load(std::memory_order_relaxed)) hook(written, bytes.size());
  }
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path directory =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const std::filesystem::path temporary =
      directory / ("." + path.filename().string() + std::string(kMarker) +
                   std::to_string(::getpid()) + "." + std::to_string(gCounter++));

  Fd file(::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
  if (file.get() < 0) fail(errno, path, "create " + temporary.string());
  TemporaryGuard guard(temporary);
  writeAll(file.get(), bytes, path, temporary);
  if (::fsync(file.get()) != 0) fail(errno, path, "fsync " + temporary.string());
  if (::close(file.release()) != 0) fail(errno, path, "close " + temporary.string());
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    fail(errno, path, "rename " + temporary.string());
  }
  guard.disarm();

  Fd dir(::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.get() < 0) fail(errno, path, "open directory " + directory.string() + " (replaced)");
  if (::fsync(dir.get()) != 0) {
    fail(errno, path, "fsync directory " + directory.string() + " (replaced, maybe not durable)");
  }
}

bool isAtomicWriteTemporary(const std::filesystem::path& fileName) {
  const std::string name = fileName.filename().string();
  return name.size() > 1 && name.front() == '.' && name.find(kMarker) != std::string::npos;
}

std::size_t removeStaleTemporaries(const std::filesystem::path& directory) {
  std::size_t removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    if (!isAtomicWriteTemporary(name) || !entry.is_regular_file()) continue;
    // ".<file>.mimetic-tmp.<pid>.<n>": the pid follows the last marker.
    const std::size_t at = name.rfind(kMarker) + kMarker.size();
    pid_t pid = 0;
    const auto [end, ec] = std::from_chars(name.data() + at, name.data() + name.size(), pid);
    if (ec != std::errc() || pid <= 0) continue;          // not a name we made: leave it
    if (pid == ::getpid()) continue;                      // ours: possibly being written right now
    if (::kill(pid, 0) == 0 || errno == EPERM) continue;  // that writer is still alive
    std::error_code ignored;
    if (std::filesystem::remove(entry.path(), ignored)) ++removed;
  }
  return removed;
}

namespace testing {
void setAtomicWriteHook(AtomicWriteHook hook) noexcept {
  gHook.store(hook, std::memory_order_relaxed);
}
}  // namespace testing

}  // namespace mimetic
