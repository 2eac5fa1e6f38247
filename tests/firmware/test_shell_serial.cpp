// The shell through real terminals: device open errors, a real pty (the shell's own, and one the
// test makes and opens as a "serial device"), the published symlink, a real client (socat) as a
// child process, and a client that never reads (output dropped and counted, never blocking).
// Waits are bounded loops of poll(); nothing asserts on time.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "mimetic/firmware/shell/serial_port.hpp"
#include "mimetic/firmware/shell/shell_server.hpp"

extern char** environ;

namespace mimetic::firmware::shell {
namespace {

namespace fs = std::filesystem;

class TinyBackend : public ShellBackend {
 public:
  void describe(Topic topic, std::string& out) override {
    out = topic == Topic::Status ? "supervisor: READY, loop 2.00 ms" : "fake";
  }
  void gains(std::vector<GainInfo>& out) override { out.clear(); }
  ActionResult setGain(std::string_view, double) override { return ActionResult::success(); }
  ActionResult setMode(Mode) override { return ActionResult::success(); }
  ActionResult estop() override { return ActionResult::success(); }
  ActionResult reset() override { return ActionResult::success(); }
  ActionResult recordStart() override { return ActionResult::success(); }
  ActionResult recordStop() override { return ActionResult::success(); }
};

/// A file descriptor closed on scope exit.
struct Fd {
  int fd = -1;
  explicit Fd(int f) : fd(f) {}
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
};

/// A fresh directory under the temp dir, removed on scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "mimetic-shell-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

/// Appends what `fd` has now (after waiting up to 10 ms) to `out`.
void drain(int fd, std::string& out) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, 10) <= 0 || (p.revents & POLLIN) == 0) return;
  char buf[1024];
  const ssize_t n = ::read(fd, buf, sizeof buf);
  if (n > 0) out.append(buf, static_cast<std::size_t>(n));
}

/// Services the shell and reads the client until `out` contains `needle` (bounded: ~1000 polls).
bool serviceUntil(ShellServer& server, int clientFd, std::string& out, const std::string& needle) {
  for (int i = 0; i < 1000 && out.find(needle) == std::string::npos; ++i) {
    const ServiceResult r = server.serviceOnce(5);
    EXPECT_FALSE(r.error) << r.error.message();
    drain(clientFd, out);
  }
  return out.find(needle) != std::string::npos;
}

void writeAll(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    ASSERT_GT(n, 0) << std::strerror(errno);
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

int openClient(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  EXPECT_GE(fd, 0) << path << ": " << std::strerror(errno);
  return fd;
}

template <typename Fn>
std::string errorOf(Fn&& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

ShellConfig quietConfig() {
  ShellConfig c;
  c.echo = false;
  return c;
}

TEST(SerialPortOpen, MissingDeviceNamesPathAndReason) {
  const std::string what =
      errorOf([] { SerialPort::openDevice("/dev/mimetic-no-such-tty", 115200); });
  EXPECT_NE(what.find("cannot open serial device '/dev/mimetic-no-such-tty'"), std::string::npos)
      << what;
  EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  EXPECT_THROW(SerialPort::openDevice("/dev/mimetic-no-such-tty", 115200), std::system_error);
}

TEST(SerialPortOpen, NonTerminalIsNotASerialDevice) {
  const std::string what = errorOf([] { SerialPort::openDevice("/dev/null", 115200); });
  EXPECT_NE(what.find("'/dev/null' is not a serial device"), std::string::npos) << what;
  EXPECT_NE(what.find("Inappropriate ioctl"), std::string::npos) << what;
}

TEST(SerialPortOpen, UnsupportedBaudRate) {
  const std::string what = errorOf([] { SerialPort::openDevice("/dev/ttyS0", 12345); });
  EXPECT_NE(what.find("unsupported baud rate 12345"), std::string::npos) << what;
  EXPECT_NE(what.find("'/dev/ttyS0'"), std::string::npos) << what;
  EXPECT_THROW(SerialPort::openDevice("/dev/ttyS0", 12345), std::invalid_argument);
}

TEST(SerialPortOpen, DeviceIsSetRawAtTheConfiguredBaud) {
  int master = -1;
  int slave = -1;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  Fd m(master);
  Fd s(slave);
  std::array<char, 128> name{};
  ASSERT_EQ(::ptsname_r(master, name.data(), name.size()), 0);

  SerialConfig config;
  config.device = name.data();
  config.baud = 9600;
  SerialPort port = SerialPort::open(config);
  EXPECT_FALSE(port.isPty());
  EXPECT_EQ(port.path(), name.data());
  termios t{};
  ASSERT_EQ(::tcgetattr(slave, &t), 0);
  EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B9600));
  EXPECT_EQ(t.c_lflag & (ECHO | ICANON), 0U);
  EXPECT_EQ(t.c_oflag & OPOST, 0U);

  // The test's master side plays the operator's terminal.
  TinyBackend backend;
  Shell shell(backend, quietConfig());
  ShellServer server(shell, std::move(port));
  std::string out;
  ASSERT_TRUE(serviceUntil(server, master, out, "mimetic> ")) << out;
  writeAll(master, "status\r");
  ASSERT_TRUE(serviceUntil(server, master, out, "READY, loop 2.00 ms\r\nmimetic> ")) << out;
}

TEST(SerialPortPty, CreatesARawPtyAndPublishesTheSymlink) {
  TempDir dir;
  const fs::path link = dir.path / "run" / "mimetic" / "shell";  // parents do not exist yet
  {
    SerialPort port = SerialPort::createPty(link.string());
    EXPECT_TRUE(port.isPty());
    EXPECT_EQ(port.path().rfind("/dev/pts/", 0), 0U) << port.path();
    EXPECT_EQ(port.symlinkPath(), link.string());
    ASSERT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(fs::read_symlink(link).string(), port.path());
    EXPECT_EQ(std::distance(fs::directory_iterator(link.parent_path()), fs::directory_iterator()),
              1)
        << "the temporary link was left behind";

    Fd client(openClient(link.string()));
    termios t{};
    ASSERT_EQ(::tcgetattr(client.fd, &t), 0);
    EXPECT_EQ(t.c_lflag & (ECHO | ICANON), 0U);

    SerialPort moved = std::move(port);  // the link follows the owner
    EXPECT_EQ(moved.symlinkPath(), link.string());
    // The moved-from port gives the link up (its destructor must not remove it).
    // NOLINTNEXTLINE(bugprone-use-after-move,clang-analyzer-cplusplus.Move)
    EXPECT_TRUE(port.symlinkPath().empty());
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(link))) << "the symlink outlived its pty";
}

TEST(SerialPortPty, ReplacesAStaleSymlink) {
  TempDir dir;
  const fs::path link = dir.path / "shell";
  fs::create_symlink("/dev/pts/does-not-exist", link);
  SerialPort port = SerialPort::createPty(link.string());
  EXPECT_EQ(fs::read_symlink(link).string(), port.path());
}

TEST(SerialPortPty, LeavesASymlinkSomeoneElseReplaced) {
  TempDir dir;
  const fs::path link = dir.path / "shell";
  {
    SerialPort port = SerialPort::createPty(link.string());
    fs::remove(link);
    fs::create_symlink("/dev/pts/newer-daemon", link);
  }
  ASSERT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(fs::read_symlink(link).string(), "/dev/pts/newer-daemon");
}

TEST(SerialPortPty, SymlinkErrorNamesThePath) {
  TempDir dir;
  const fs::path file = dir.path / "plain-file";
  std::ofstream(file) << "x";
  const std::string link = (file / "shell").string();  // parent is a regular file
  const std::string what = errorOf([&] { SerialPort::createPty(link); });
  EXPECT_NE(what.find("'" + link + "'"), std::string::npos) << what;
  EXPECT_NE(what.find("ot a directory"), std::string::npos) << what;
}

TEST(SerialPortPty, SymlinkOntoADirectoryFails) {
  TempDir dir;
  const fs::path link = dir.path / "occupied";
  fs::create_directory(link);
  fs::create_directory(link / "inside");  // a non-empty directory cannot be renamed over
  const std::string what = errorOf([&] { SerialPort::createPty(link.string()); });
  EXPECT_NE(what.find("cannot publish pty symlink '" + link.string() + "'"), std::string::npos)
      << what;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 1)
      << "the temporary link was left behind";
}

class ShellOverPty : public ::testing::Test {
 protected:
  TinyBackend backend;
  Shell shell{backend, quietConfig()};
  ShellServer server{shell, SerialPort::createPty()};
};

TEST_F(ShellOverPty, BannerPromptRepliesAndErrors) {
  Fd client(openClient(server.port().path()));
  std::string out;
  ASSERT_TRUE(serviceUntil(server, client.fd, out, "type 'help'\r\nmimetic> ")) << out;
  out.clear();
  writeAll(client.fd, "status\r");
  ASSERT_TRUE(serviceUntil(server, client.fd, out, "READY, loop 2.00 ms\r\nmimetic> ")) << out;
  EXPECT_NE(out.find("mimeticd "), std::string::npos) << out;
  EXPECT_NE(out.find("armed: no\r\n"), std::string::npos) << out;
  out.clear();
  writeAll(client.fd, "jonts\n");
  ASSERT_TRUE(serviceUntil(server, client.fd, out, "mimetic> ")) << out;
  EXPECT_EQ(out, "error: unknown command 'jonts' (try 'help')\r\nmimetic> ");
}

TEST_F(ShellOverPty, ReportsLinesHandled) {
  Fd client(openClient(server.port().path()));
  writeAll(client.fd, "ft\nbus\n\n");
  std::size_t lines = 0;
  for (int i = 0; i < 1000 && lines < 3; ++i) lines += server.serviceOnce(5).linesHandled;
  EXPECT_EQ(lines, 3U);
}

TEST_F(ShellOverPty, ClientThatTurnsOnEchoIsSwitchedBack) {
  Fd client(openClient(server.port().path()));
  termios t{};
  ASSERT_EQ(::tcgetattr(client.fd, &t), 0);
  t.c_lflag |= ECHO;
  ASSERT_EQ(::tcsetattr(client.fd, TCSANOW, &t), 0);
  server.serviceOnce(0);
  ASSERT_EQ(::tcgetattr(client.fd, &t), 0);
  EXPECT_EQ(t.c_lflag & ECHO, 0U);
}

TEST_F(ShellOverPty, ClientThatNeverReadsDoesNotBlockTheShell) {
  // If a write ever blocked, SIGALRM's default action would end the test as a failure.
  ::alarm(120);
  Fd client(openClient(server.port().path()));
  bool dropped = false;
  for (int i = 0; i < 5000 && !dropped; ++i) {
    (void)!::write(client.fd, "help\n", 5);  // the client types but never reads
    const ServiceResult r = server.serviceOnce(0);
    EXPECT_FALSE(r.error) << r.error.message();
    EXPECT_LE(server.pendingOutput(), server.outputCapacity());
    dropped = server.droppedBytes() > 0;
  }
  EXPECT_TRUE(dropped) << "the output never filled up";
  EXPECT_EQ(server.pendingOutput(), server.outputCapacity());

  // Once the client reads again, the shell answers as before.
  std::string out;
  for (int i = 0; i < 1000; ++i) {
    server.serviceOnce(0);
    const std::size_t before = out.size();
    drain(client.fd, out);
    if (out.size() == before && server.pendingOutput() == 0) break;
  }
  ::tcflush(client.fd, TCIFLUSH);
  out.clear();
  writeAll(client.fd, "status\n");
  EXPECT_TRUE(serviceUntil(server, client.fd, out, "READY, loop 2.00 ms\r\nmimetic> ")) << out;
  ::alarm(0);
}

TEST(ShellServerConfig, RejectsZeroCapacity) {
  TinyBackend b;
  Shell shell(b, ShellConfig{});
  EXPECT_THROW(ShellServer(shell, SerialPort::createPty(), 0), std::invalid_argument);
}

/// A child process with its stdin and stdout on pipes.
struct Child {
  pid_t pid = -1;
  int in = -1;   // we write the child's stdin here
  int out = -1;  // we read the child's stdout here
};

Child spawn(const std::vector<std::string>& argv) {
  int toChild[2];
  int fromChild[2];
  if (::pipe2(toChild, O_CLOEXEC) != 0 || ::pipe2(fromChild, O_CLOEXEC) != 0) {
    throw std::system_error(errno, std::generic_category(), "pipe2");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, toChild[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fromChild[1], STDOUT_FILENO);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  Child c;
  const int rc = ::posix_spawnp(&c.pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(toChild[0]);
  ::close(fromChild[1]);
  if (rc != 0) throw std::system_error(rc, std::generic_category(), "posix_spawnp " + argv[0]);
  c.in = toChild[1];
  c.out = fromChild[0];
  ::fcntl(c.out, F_SETFL, ::fcntl(c.out, F_GETFL) | O_NONBLOCK);
  return c;
}

bool onPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    if (::access((dirs.substr(start, end - start) + "/" + program).c_str(), X_OK) == 0) {
      return true;
    }
    start = end + 1;
  }
  return false;
}

TEST_F(ShellOverPty, SocatClientGetsTheStatusReplyAndOneErrorLine) {
  if (!onPath("socat")) GTEST_SKIP() << "socat is not installed (Debian package socat)";
  Child socat = spawn({"socat", "STDIO", "FILE:" + server.port().path() + ",raw,echo=0"});
  writeAll(socat.in, "status\nfoo\n");  // stdin stays open so socat keeps the terminal

  std::string out;
  const bool got = serviceUntil(server, socat.out, out, "unknown command 'foo'");
  for (int i = 0; i < 20; ++i) {  // let the prompt after the error arrive too
    server.serviceOnce(5);
    drain(socat.out, out);
  }
  ::close(socat.in);
  ::kill(socat.pid, SIGTERM);
  int status = 0;
  ::waitpid(socat.pid, &status, 0);
  ::close(socat.out);

  ASSERT_TRUE(got) << out;
  EXPECT_NE(out.find("armed: no\r\nsupervisor: READY, loop 2.00 ms\r\nmimetic> "),
            std::string::npos)
      << out;
  const std::string error = "error: unknown command 'foo' (try 'help')\r\n";
  EXPECT_NE(out.find(error), std::string::npos) << out;
  EXPECT_EQ(out.find("error:"), out.rfind("error:")) << "more than one error line:\n" << out;
}

}  // namespace
}  // namespace mimetic::firmware::shell
