#pragma once
// A full disk as the process sees it, for the tests of atomic saves: while a FileSizeLimit lives
// no file may grow beyond `bytes` (root included, unlike a read-only folder), and SIGXFSZ is
// ignored, so a write fails with EFBIG instead of killing the test.
#include <sys/resource.h>

#include <csignal>
#include <stdexcept>

namespace mimetic::test {

class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    if (::getrlimit(RLIMIT_FSIZE, &original_) != 0) throw std::runtime_error("getrlimit failed");
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = original_;
    limit.rlim_cur = bytes;
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) throw std::runtime_error("setrlimit failed");
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &original_);
    std::signal(SIGXFSZ, previous_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit original_{};
  void (*previous_)(int) = nullptr;
};

}  // namespace mimetic::test
