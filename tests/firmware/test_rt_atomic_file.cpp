// writeFileAtomically: replaces whole files, names the path on failure, and a process killed
// mid-write leaves the earlier file intact (plus a recognisable temporary that is cleaned up).
#include <gtest/gtest.h>

#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

#include "mimetic/firmware/rt/atomic_file.hpp"

namespace fs = std::filesystem;
namespace rt = mimetic::firmware::rt;

namespace {

class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "mimetic-rt-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::system_error(errno, std::generic_category());
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t countTemporaries(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    n += rt::isAtomicWriteTemporary(e.path()) ? 1 : 0;
  return n;
}

void killAtHalf(std::size_t written, std::size_t total) noexcept {
  if (written >= total / 2) raise(SIGKILL);
}

}  // namespace

TEST(AtomicFile, WritesAndReplacesWholeContent) {
  ScratchDir dir;
  const fs::path target = dir.path() / "state.csv";
  rt::writeFileAtomically(target, "first\n");
  EXPECT_EQ(readAll(target), "first\n");
  rt::writeFileAtomically(target, "second, longer\n");
  EXPECT_EQ(readAll(target), "second, longer\n");
  rt::writeFileAtomically(target, "");
  EXPECT_EQ(readAll(target), "");
  EXPECT_EQ(countTemporaries(dir.path()), 0U);
}

TEST(AtomicFile, FailureNamesThePath) {
  ScratchDir dir;
  const fs::path target = dir.path() / "missing-dir" / "out.csv";
  try {
    rt::writeFileAtomically(target, "x");
    ADD_FAILURE() << "expected std::system_error";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    EXPECT_EQ(e.code().value(), ENOENT);
  }
}

TEST(AtomicFile, TemporaryNamesAreRecognisable) {
  EXPECT_TRUE(rt::isAtomicWriteTemporary(".dump.csv.mimetic-tmp.123.0"));
  EXPECT_FALSE(rt::isAtomicWriteTemporary("dump.csv"));
  EXPECT_FALSE(rt::isAtomicWriteTemporary("dump.csv.mimetic-tmp.123.0"));  // no leading dot
}

TEST(AtomicFile, CrashMidWriteKeepsEarlierFileAndLeavesOnlyACleanableTemporary) {
  ScratchDir dir;
  const fs::path target = dir.path() / "blackbox.csv";
  const std::string earlier = "# earlier dump\n1,2,3\n";
  rt::writeFileAtomically(target, earlier);

  const std::string large(8 * 1024 * 1024, 'x');
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    rt::testing::setAtomicWriteHook(&killAtHalf);
    try {
      rt::writeFileAtomically(target, large);
    } catch (...) {
      _exit(2);
    }
    _exit(3);  // the hook should have killed us first
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exit status " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGKILL);

  EXPECT_EQ(readAll(target), earlier);  // byte-identical: the partial file replaced nothing
  ASSERT_EQ(countTemporaries(dir.path()), 1U);
  for (const auto& e : fs::directory_iterator(dir.path())) {
    if (!rt::isAtomicWriteTemporary(e.path())) continue;
    EXPECT_GT(fs::file_size(e.path()), 0U);
    EXPECT_LT(fs::file_size(e.path()), large.size());  // it really stopped half-way
  }
  fs::path other = dir.path() / "notes.txt";
  std::ofstream(other) << "keep me";

  EXPECT_EQ(rt::removeStaleTemporaries(dir.path()), 1U);
  EXPECT_EQ(countTemporaries(dir.path()), 0U);
  EXPECT_TRUE(fs::exists(other));
  EXPECT_EQ(readAll(target), earlier);
}

TEST(AtomicFile, TemporariesOfLiveProcessesAreKept) {
  ScratchDir dir;
  const fs::path mine = dir.path() / (".x.csv.mimetic-tmp." + std::to_string(getpid()) + ".0");
  std::ofstream(mine) << "in progress";
  const fs::path parent = dir.path() / (".y.csv.mimetic-tmp." + std::to_string(getppid()) + ".0");
  std::ofstream(parent) << "in progress";
  EXPECT_EQ(rt::removeStaleTemporaries(dir.path()), 0U);
  EXPECT_TRUE(fs::exists(mine));
  EXPECT_TRUE(fs::exists(parent));
}
