// Hardware-in-loop tests of the SocketCAN channel on real kernel vcan interfaces (label `hil`).
// They need vcan0 (classic), vcan1 (CAN FD, MTU 72), vcan2 and vcan3, which
// tests/hil/run-in-uml.sh creates inside user-mode Linux; elsewhere they skip, saying so (inside
// the guest, MIMETIC_HIL_REQUIRED=1 turns a missing interface into a failure). Timing in UML is
// coarse: these tests check behaviour, never jitter; the throughput is printed, not asserted.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hil_support.hpp"
#include "mimetic/hal/can/socketcan_channel.hpp"

namespace mimetic::hal::can {
namespace {

using test::hil::monotonicNs;
using test::hil::Process;
using test::hil::readFile;
using test::hil::runTool;
using test::hil::tempPath;

SocketCanConfig config(const std::string& interface) {
  SocketCanConfig c;
  c.interface = interface;
  return c;
}

/// Waits up to timeoutMs for one frame (poll on the socket). False on timeout.
bool receiveWithin(SocketCanChannel& ch, CanFrame& out, int timeoutMs = 2000) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
  for (;;) {
    std::error_code ec;
    if (ch.receive(out, ec)) return true;
    EXPECT_EQ(ec, std::errc::operation_would_block) << ec.message();
    if (ec != std::errc::operation_would_block) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{ch.nativeHandle(), POLLIN, 0};
    ::poll(&p, 1, static_cast<int>(left.count()));
  }
}

/// No frame arrives within a short wait (a sentinel sent after the frames under test is the
/// primary check; this only confirms nothing trails it).
bool quiet(SocketCanChannel& ch, int waitMs = 100) {
  CanFrame f;
  return !receiveWithin(ch, f, waitMs);
}

CanFrame frame(std::uint32_t id, std::vector<std::uint8_t> bytes = {}, bool extended = false) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.length = static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}

/// A child process (can-utils), stdout and stderr to `logPath` when given.
// ---------------------------------------------------------------- tests

TEST(HilSocketCan, SendAndReceiveBetweenTwoChannels) {
  REQUIRE_VCAN("vcan0");
  SocketCanChannel a(config("vcan0"));
  SocketCanChannel b(config("vcan0"));
  EXPECT_TRUE(a.isOpen());
  EXPECT_EQ(a.name(), "vcan0");
  EXPECT_GT(a.interfaceIndex(), 0);
  std::vector<CanFrame> sent;
  for (std::uint32_t i = 0; i < 100; ++i) {
    std::vector<std::uint8_t> data(i % 9);
    for (std::size_t k = 0; k < data.size(); ++k) data[k] = static_cast<std::uint8_t>(i + k);
    CanFrame f = i % 3 == 1 ? frame(0x1000000 + i, data, true) : frame(0x100 + i, data);
    if (i % 10 == 9) {
      f.remote = true;
      f.data.fill(0);
    }
    sent.push_back(f);
    std::error_code ec;
    ASSERT_TRUE(a.send(f, ec)) << i << ": " << ec.message();
  }
  for (std::size_t i = 0; i < sent.size(); ++i) {
    CanFrame r;
    ASSERT_TRUE(receiveWithin(b, r)) << "frame " << i << " did not arrive";
    EXPECT_EQ(r.id, sent[i].id) << i;
    EXPECT_EQ(r.extended, sent[i].extended) << i;
    EXPECT_EQ(r.remote, sent[i].remote) << i;
    EXPECT_EQ(r.length, sent[i].length) << i;
    EXPECT_FALSE(r.fd);
    EXPECT_FALSE(r.error);
    EXPECT_EQ(r.data, sent[i].data) << i;
  }
  EXPECT_TRUE(quiet(b));
  EXPECT_TRUE(quiet(a, 20)) << "the sender received its own frames (receiveOwnMessages is off)";
}

TEST(HilSocketCan, OwnMessagesOnlyWhenConfigured) {
  REQUIRE_VCAN("vcan0");
  auto cfg = config("vcan0");
  cfg.receiveOwnMessages = true;
  SocketCanChannel echo(cfg);
  echo.send(frame(0x321, {9}));
  CanFrame r;
  ASSERT_TRUE(receiveWithin(echo, r));
  EXPECT_EQ(r.id, 0x321U);
}

TEST(HilSocketCan, LocalLoopbackOffHidesFramesFromOtherSockets) {
  REQUIRE_VCAN("vcan0");
  auto cfg = config("vcan0");
  cfg.localLoopback = false;
  SocketCanChannel silent(cfg);
  SocketCanChannel listener(config("vcan0"));
  silent.send(frame(0x322));
  listener.send(frame(0x323));  // reaches `silent`: it still receives
  CanFrame r;
  ASSERT_TRUE(receiveWithin(silent, r));
  EXPECT_EQ(r.id, 0x323U);
  EXPECT_TRUE(quiet(listener));
}

TEST(HilSocketCan, KernelFiltersDropNonMatchingIds) {
  REQUIRE_VCAN("vcan0");
  auto cfg = config("vcan0");
  cfg.filters = {{0x181, 0x7FF, false, false},            // one TPDO
                 {0x700, 0x780, false, false},            // heartbeats 0x700..0x77F
                 {0x18FF0000, 0x1FFF0000, true, false}};  // a 29-bit range
  SocketCanChannel filtered(cfg);
  SocketCanChannel sender(config("vcan0"));
  const std::vector<CanFrame> traffic = {
      frame(0x180),
      frame(0x181, {1}),
      frame(0x182),
      frame(0x6FF),
      frame(0x701, {5}),
      frame(0x780),
      frame(0x181, {2}, true) /* 29-bit 0x181: not the 11-bit filter */,
      frame(0x18FF1234, {3}, true),
      frame(0x18FE1234, {}, true),
      frame(0x77F, {0x7F})};
  for (const auto& f : traffic) sender.send(f);
  std::vector<std::pair<std::uint32_t, bool>> got;
  CanFrame r;
  while (got.size() < 4 && receiveWithin(filtered, r)) got.emplace_back(r.id, r.extended);
  const std::vector<std::pair<std::uint32_t, bool>> expected = {
      {0x181, false}, {0x701, false}, {0x18FF1234, true}, {0x77F, false}};
  EXPECT_EQ(got, expected);
  EXPECT_TRUE(quiet(filtered));
}

TEST(HilSocketCan, CandumpRecordsOurTrafficInOrder) {
  REQUIRE_VCAN("vcan2");
  const std::string log = tempPath("candump");
  SocketCanChannel ch(config("vcan2"));
  Process candump({"candump", "-L", "vcan2"}, log);
  // candump gives no ready signal: send a probe until it shows up in its log.
  bool ready = false;
  for (int i = 0; i < 100 && !ready; ++i) {
    ch.send(frame(0x7FE, {0xAA}));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ready = readFile(log).find("7FE#AA") != std::string::npos;
  }
  ASSERT_TRUE(ready) << "candump did not start recording vcan2: " << readFile(log);
  ch.send(frame(0x080));                            // SYNC, no data
  ch.send(frame(0x201, {0x0F, 0x00, 0x10, 0x27}));  // an RPDO
  ch.send(frame(0x1ABCDEF0, {0x01, 0x02}, true));   // 29-bit
  CanFrame rtr = frame(0x701);
  rtr.remote = true;
  ch.send(rtr);
  ch.send(frame(0x7FD, {0xEE}));  // end marker
  bool done = false;
  for (int i = 0; i < 100 && !done; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    done = readFile(log).find("7FD#EE") != std::string::npos;
  }
  candump.stop();
  const std::string text = readFile(log);
  std::remove(log.c_str());
  ASSERT_TRUE(done) << text;
  // After the last probe: exactly our frames, in order, in candump's log format.
  std::vector<std::string> lines;
  const std::regex line(R"(^\(\d+\.\d+\) vcan2 (\S+)$)");
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(l, m, line)) << "unexpected candump line: " << l;
    if (m[1] == "7FE#AA") {
      lines.clear();
    } else {
      lines.push_back(m[1]);
    }
  }
  EXPECT_EQ(lines,
            (std::vector<std::string>{"080#", "201#0F001027", "1ABCDEF0#0102", "701#R", "7FD#EE"}));
}

TEST(HilSocketCan, CansendFramesReachOurChannel) {
  REQUIRE_VCAN("vcan0");
  SocketCanChannel ch(config("vcan0"));
  ASSERT_EQ(runTool({"cansend", "vcan0", "123#DEADBEEF"}), 0);
  ASSERT_EQ(runTool({"cansend", "vcan0", "12345678#11"}), 0);
  ASSERT_EQ(runTool({"cansend", "vcan0", "7FF#R"}), 0);
  CanFrame r;
  ASSERT_TRUE(receiveWithin(ch, r));
  EXPECT_EQ(r.id, 0x123U);
  EXPECT_FALSE(r.extended);
  ASSERT_EQ(r.length, 4);
  EXPECT_EQ(r.data[0], 0xDE);
  EXPECT_EQ(r.data[3], 0xEF);
  ASSERT_TRUE(receiveWithin(ch, r));
  EXPECT_EQ(r.id, 0x12345678U);
  EXPECT_TRUE(r.extended);
  EXPECT_EQ(r.length, 1);
  EXPECT_EQ(r.data[0], 0x11);
  ASSERT_TRUE(receiveWithin(ch, r));
  EXPECT_EQ(r.id, 0x7FFU);
  EXPECT_TRUE(r.remote);
}

TEST(HilSocketCan, ErrorFramesAreReceivedAndDecoded) {
  REQUIRE_VCAN("vcan0");
  SocketCanChannel ch(config("vcan0"));
  auto deafCfg = config("vcan0");
  deafCfg.errorFrames = false;
  SocketCanChannel deaf(deafCfg);
  // A vcan has no controller: inject what one reports. cansend sends an 8-digit id with bit 29
  // (CAN_ERR_FLAG) as an error frame: bus-off + controller TX passive + counters 200/12.
  ASSERT_EQ(runTool({"cansend", "vcan0", "20000244#002000000000C80C"}), 0);
  CanFrame r;
  ASSERT_TRUE(receiveWithin(ch, r));
  ASSERT_TRUE(r.error);
  CanBusError e;
  ASSERT_TRUE(decodeErrorFrame(r, e));
  EXPECT_TRUE(e.busOff);
  EXPECT_TRUE(e.errorPassive());
  EXPECT_EQ(e.txErrorCounter, 200);
  EXPECT_EQ(e.rxErrorCounter, 12);
  EXPECT_EQ(e.state(), CanBusState::busOff);
  EXPECT_EQ(describe(e), "bus-off; controller: TX error passive; TEC 200 REC 12");
  EXPECT_TRUE(quiet(deaf)) << "error frames reached a channel that disabled them";
}

TEST(HilSocketCan, RandomAndOddFramesDoNotDisturbTheReader) {
  REQUIRE_VCAN("vcan0");
  auto cfg = config("vcan0");
  cfg.receiveBufferBytes = 1 << 20;
  SocketCanChannel ch(cfg);
  // cangen: random ids, lengths and payloads; 11-bit data, 29-bit data, then remote frames.
  for (const char* mode : {"", "-e", "-R"}) {
    std::vector<std::string> argv = {"cangen", "vcan0", "-n", "100", "-g", "0",
                                     "-I",     "r",     "-L", "r",   "-D", "r"};
    if (*mode != '\0') argv.emplace_back(mode);
    ASSERT_EQ(runTool(argv), 0) << mode;
  }
  ASSERT_EQ(runTool({"cansend", "vcan0", "000#"}), 0);
  ASSERT_EQ(runTool({"cansend", "vcan0", "1FFFFFFF#FFFFFFFFFFFFFFFF"}), 0);
  ASSERT_EQ(runTool({"cansend", "vcan0", "7FF#R8"}), 0);
  int n = 0;
  CanFrame r;
  bool sawMaxExtended = false;
  while (receiveWithin(ch, r, 500)) {
    ++n;
    EXPECT_LE(r.length, 8);
    EXPECT_FALSE(r.fd);
    EXPECT_LE(r.id, r.extended ? 0x1FFFFFFFU : 0x7FFU);
    if (r.extended && r.id == 0x1FFFFFFF) sawMaxExtended = true;
  }
  EXPECT_EQ(n + static_cast<int>(ch.kernelDrops()), 303);
  EXPECT_TRUE(sawMaxExtended);
  // Still healthy afterwards.
  SocketCanChannel sender(config("vcan0"));
  sender.send(frame(0x42, {4, 2}));
  ASSERT_TRUE(receiveWithin(ch, r));
  EXPECT_EQ(r.id, 0x42U);
}

TEST(HilSocketCan, FdFramesOnTheFdInterface) {
  REQUIRE_VCAN("vcan1");
  auto cfg = config("vcan1");
  cfg.fd = true;
  SocketCanChannel a(cfg);
  SocketCanChannel b(cfg);
  SocketCanChannel classic(config("vcan1"));
  EXPECT_TRUE(a.fdEnabled());
  CanFrame big = frame(0x123);
  big.fd = true;
  big.bitrateSwitch = true;
  big.length = 64;
  for (std::size_t i = 0; i < 64; ++i) big.data[i] = static_cast<std::uint8_t>(255 - i);
  CanFrame mid = frame(0x1F000001, {}, true);
  mid.fd = true;
  mid.length = 12;
  mid.data[11] = 0x5A;
  std::error_code ec;
  ASSERT_TRUE(a.send(big, ec)) << ec.message();
  ASSERT_TRUE(a.send(mid, ec)) << ec.message();
  ASSERT_TRUE(a.send(frame(0x124, {1, 2}), ec)) << ec.message();  // classic on an FD channel
  CanFrame r;
  ASSERT_TRUE(receiveWithin(b, r));
  EXPECT_TRUE(r.fd);
  EXPECT_TRUE(r.bitrateSwitch);
  EXPECT_EQ(r.length, 64);
  EXPECT_EQ(r.data, big.data);
  ASSERT_TRUE(receiveWithin(b, r));
  EXPECT_TRUE(r.fd);
  EXPECT_FALSE(r.bitrateSwitch);
  EXPECT_TRUE(r.extended);
  EXPECT_EQ(r.length, 12);
  EXPECT_EQ(r.data[11], 0x5A);
  ASSERT_TRUE(receiveWithin(b, r));
  EXPECT_FALSE(r.fd);
  EXPECT_EQ(r.id, 0x124U);
  // A classic socket never sees FD frames (the kernel drops them), only the classic one.
  ASSERT_TRUE(receiveWithin(classic, r));
  EXPECT_EQ(r.id, 0x124U);
  EXPECT_FALSE(r.fd);
  EXPECT_TRUE(quiet(classic));
  // cansend's FD frames arrive too.
  ASSERT_EQ(runTool({"cansend", "vcan1", "456##1112233445566778899AABBCC"}), 0);
  ASSERT_TRUE(receiveWithin(b, r));
  EXPECT_TRUE(r.fd);
  EXPECT_TRUE(r.bitrateSwitch);
  EXPECT_EQ(r.length, 12);
  EXPECT_EQ(r.data[0], 0x11);
  EXPECT_EQ(r.data[11], 0xCC);
  // The classic channel refuses to send FD.
  EXPECT_FALSE(classic.send(big, ec));
  EXPECT_EQ(ec, CanErrc::fd_not_enabled);
}

TEST(HilSocketCan, FdOnAClassicInterfaceIsAClearError) {
  REQUIRE_VCAN("vcan0");
  auto cfg = config("vcan0");
  cfg.fd = true;
  try {
    SocketCanChannel ch(cfg);
    FAIL() << "opened vcan0 (MTU 16) with CAN FD";
  } catch (const std::system_error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.code(), CanErrc::interface_not_fd_capable);
    EXPECT_NE(msg.find("'vcan0'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not CAN FD capable"), std::string::npos) << msg;
  }
}

TEST(HilSocketCan, OpenErrorsNameTheInterface) {
  REQUIRE_VCAN("vcan0");
  std::error_code ec;
  SocketCanChannel ch;
  ch.open(config("can42"), ec);
  EXPECT_EQ(ec, CanErrc::interface_not_found);
  try {
    SocketCanChannel missing(config("can42"));
    FAIL() << "opened a missing interface";
  } catch (const std::system_error& e) {
    EXPECT_STREQ(e.what(), "CAN interface 'can42': no such network interface");
  }
  try {
    SocketCanChannel lo(config("lo"));
    FAIL() << "opened lo as CAN";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code(), CanErrc::not_a_can_interface);
    EXPECT_STREQ(e.what(), "CAN interface 'lo': not a CAN interface");
  }
}

TEST(HilSocketCan, ReceiveTimestampsIncreaseAndAreMonotonic) {
  REQUIRE_VCAN("vcan0");
  SocketCanChannel a(config("vcan0"));
  SocketCanChannel b(config("vcan0"));
  std::uint64_t last = 0;
  for (int i = 0; i < 20; ++i) {
    const std::uint64_t before = monotonicNs();
    a.send(frame(0x300, {static_cast<std::uint8_t>(i)}));
    CanFrame r;
    ASSERT_TRUE(receiveWithin(b, r));
    const std::uint64_t after = monotonicNs();
    EXPECT_GT(r.timestampNs, last) << i;
    // The kernel's stamp converted to CLOCK_MONOTONIC lies between send and read (a generous
    // margin for the realtime->monotonic conversion; this checks the clock, not timing).
    EXPECT_GT(r.timestampNs + 50'000'000ULL, before) << i;
    EXPECT_LT(r.timestampNs, after + 50'000'000ULL) << i;
    last = r.timestampNs;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

TEST(HilSocketCan, FullReceiveBufferDropsAreCounted) {
  REQUIRE_VCAN("vcan0");
  auto cfg = config("vcan0");
  cfg.receiveBufferBytes = 4096;  // the kernel doubles it and keeps a minimum: a few dozen frames
  SocketCanChannel slow(cfg);
  SocketCanChannel sender(config("vcan0"));
  constexpr int kSent = 2000;
  for (int i = 0; i < kSent; ++i) sender.send(frame(0x400, {static_cast<std::uint8_t>(i)}));
  int received = 0;
  CanFrame r;
  while (receiveWithin(slow, r, 200)) ++received;
  EXPECT_LT(received, kSent);
  // The kernel attaches its drop count to each frame as it queues it: the drops after the last
  // queued frame show with the next one.
  sender.send(frame(0x401));
  ASSERT_TRUE(receiveWithin(slow, r));
  EXPECT_EQ(r.id, 0x401U);
  EXPECT_GT(slow.kernelDrops(), 0U);
  EXPECT_EQ(received + static_cast<int>(slow.kernelDrops()), kSent);
}

TEST(HilSocketCan, SeveralBusesAreIsolated) {
  REQUIRE_VCAN("vcan0", "vcan2", "vcan3");
  SocketCanChannel bus0(config("vcan0"));
  SocketCanChannel bus2(config("vcan2"));
  SocketCanChannel bus3(config("vcan3"));
  SocketCanChannel send3(config("vcan3"));
  send3.send(frame(0x333, {3}));
  CanFrame r;
  ASSERT_TRUE(receiveWithin(bus3, r));
  EXPECT_EQ(r.id, 0x333U);
  EXPECT_TRUE(quiet(bus0));
  EXPECT_TRUE(quiet(bus2, 20));
}

/// Sends `frames` from a to b in bursts and receives them; returns frames/s (0 on failure).
double sendReceiveRate(SocketCanChannel& a, SocketCanChannel& b, std::uint32_t frames) {
  constexpr std::uint32_t kBurst = 16;
  std::array<CanFrame, kBurst> batch{};
  std::uint32_t received = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint32_t sent = 0; sent < frames; sent += kBurst) {
    for (std::uint32_t k = 0; k < kBurst; ++k) {
      const std::uint32_t i = sent + k;
      CanFrame f = frame(0x200 + (i % 32),
                         {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8)});
      std::error_code ec;
      EXPECT_TRUE(a.send(f, ec)) << ec.message();
      if (ec) return 0;
    }
    std::uint32_t got = 0;
    while (got < kBurst) {
      std::error_code ec;
      const std::size_t n = b.receiveBatch(std::span(batch.data() + got, kBurst - got), ec);
      EXPECT_FALSE(ec) << ec.message();
      for (std::size_t k = 0; k < n; ++k) {
        const std::uint32_t i = received + got + static_cast<std::uint32_t>(k);
        EXPECT_EQ(batch[got + k].data[0], static_cast<std::uint8_t>(i)) << "out of order";
      }
      got += static_cast<std::uint32_t>(n);
      if (n == 0) {
        pollfd p{b.nativeHandle(), POLLIN, 0};
        if (::poll(&p, 1, 2000) <= 0) {
          ADD_FAILURE() << "frames lost after " << received + got;
          return 0;
        }
      }
    }
    received += got;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(received, frames);
  EXPECT_EQ(b.kernelDrops(), 0U);
  return frames / s;
}

TEST(HilSocketCan, ThroughputSendPlusReceive) {
  REQUIRE_VCAN("vcan3");
  constexpr std::uint32_t kFrames = 10000;
  for (const bool kernelStamps : {true, false}) {
    auto cfg = config("vcan3");
    cfg.kernelTimestamps = kernelStamps;
    SocketCanChannel a(cfg);
    SocketCanChannel b(cfg);
    const double rate = sendReceiveRate(a, b, kFrames);
    std::printf("HIL measurement: %u classic frames sent + received on vcan3 (%s): %.0f frames/s\n",
                kFrames, kernelStamps ? "kernel timestamps" : "read-time timestamps", rate);
    RecordProperty(kernelStamps ? "frames_per_second" : "frames_per_second_no_kernel_stamps",
                   std::to_string(static_cast<long>(rate)));
  }
}

}  // namespace
}  // namespace mimetic::hal::can
