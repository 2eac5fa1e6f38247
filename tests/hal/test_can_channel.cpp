// The CAN channel without a kernel CAN stack: the in-process bus (delivery, filters, overflow,
// FD, error frames, threads, no allocation), frame validation, error-frame decoding, and what
// the SocketCAN backend reports when it cannot open (tests/hil/ runs it on a real vcan).
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <string>
#include <thread>
#include <vector>

#include "alloc_guard.hpp"
#include "can_frames.hpp"
#include "mimetic/hal/can/inprocess_bus.hpp"
#include "mimetic/hal/can/socketcan_channel.hpp"

namespace mimetic::hal::can {
namespace {

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes = {}) {
  return test::canFrame(id, bytes);
}

InProcessEndpointConfig endpoint(const std::string& name, std::size_t capacity = 64) {
  InProcessEndpointConfig c;
  c.name = name;
  c.queueCapacity = capacity;
  return c;
}

bool receiveOne(CanChannel& ch, CanFrame& out) {
  std::error_code ec;
  const bool got = ch.receive(out, ec);
  if (!got) {
    EXPECT_EQ(ec, std::errc::operation_would_block) << ec.message();
  }
  return got;
}

// ---------------------------------------------------------------- in-process bus

TEST(InProcessBus, SendReachesEveryOtherEndpointButNotTheSender) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  InProcessChannel b(bus, endpoint("b"));
  InProcessChannel c(bus, endpoint("c"));
  EXPECT_EQ(bus.endpointCount(), 3U);
  std::error_code ec;
  ASSERT_TRUE(a.send(frame(0x181, {1, 2, 3}), ec)) << ec.message();
  for (InProcessChannel* ch : {&b, &c}) {
    CanFrame got;
    ASSERT_TRUE(receiveOne(*ch, got)) << ch->name();
    EXPECT_EQ(got.id, 0x181U);
    EXPECT_EQ(got.length, 3);
    EXPECT_EQ(got.data[2], 3);
    EXPECT_GT(got.timestampNs, 0U);
  }
  CanFrame none;
  EXPECT_FALSE(receiveOne(a, none));
  EXPECT_EQ(a.name(), "a");
}

TEST(InProcessBus, EmptyQueueIsWouldBlockNotAnError) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  CanFrame f;
  std::error_code ec;
  EXPECT_FALSE(a.receive(f, ec));
  EXPECT_EQ(ec, std::errc::operation_would_block);
  EXPECT_FALSE(a.receive(f));  // the throwing form returns false, does not throw
}

TEST(InProcessBus, OwnMessagesOnlyWhenAsked) {
  InProcessBus bus;
  auto cfg = endpoint("echo");
  cfg.receiveOwnMessages = true;
  InProcessChannel echo(bus, cfg);
  InProcessChannel quiet(bus, endpoint("quiet"));
  echo.send(frame(0x10));
  quiet.send(frame(0x20));
  CanFrame f;
  ASSERT_TRUE(receiveOne(echo, f));
  EXPECT_EQ(f.id, 0x10U);
  ASSERT_TRUE(receiveOne(echo, f));
  EXPECT_EQ(f.id, 0x20U);
  ASSERT_TRUE(receiveOne(quiet, f));
  EXPECT_EQ(f.id, 0x10U);
  EXPECT_FALSE(receiveOne(quiet, f));
}

TEST(InProcessBus, KeepsOrderAndDataOfManyFrames) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  InProcessChannel b(bus, endpoint("b", 200));
  for (std::uint32_t i = 0; i < 200; ++i) {
    a.send(frame(i & 0x7FF, {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8)}));
  }
  std::uint64_t lastStamp = 0;
  for (std::uint32_t i = 0; i < 200; ++i) {
    CanFrame f;
    ASSERT_TRUE(receiveOne(b, f)) << i;
    EXPECT_EQ(f.id, i & 0x7FF);
    EXPECT_EQ(f.data[0], static_cast<std::uint8_t>(i));
    EXPECT_GE(f.timestampNs, lastStamp);
    lastStamp = f.timestampNs;
  }
  EXPECT_EQ(b.overflowCount(), 0U);
}

TEST(InProcessBus, FullQueueDropsNewFramesAndCountsThem) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  InProcessChannel small(bus, endpoint("small", 4));
  for (std::uint32_t i = 1; i <= 10; ++i) a.send(frame(i));
  EXPECT_EQ(small.pending(), 4U);
  EXPECT_EQ(small.overflowCount(), 6U);
  CanFrame f;
  for (std::uint32_t i = 1; i <= 4; ++i) {
    ASSERT_TRUE(receiveOne(small, f));
    EXPECT_EQ(f.id, i);  // the oldest kept, as a full socket buffer keeps what it has
  }
  EXPECT_FALSE(receiveOne(small, f));
  a.send(frame(99));  // room again
  ASSERT_TRUE(receiveOne(small, f));
  EXPECT_EQ(f.id, 99U);
  EXPECT_EQ(small.overflowCount(), 6U);
}

TEST(InProcessBus, ZeroCapacityIsRefused) {
  InProcessBus bus;
  EXPECT_THROW(InProcessChannel(bus, endpoint("zero", 0)), std::invalid_argument);
  EXPECT_EQ(bus.endpointCount(), 0U);
}

TEST(InProcessBus, DestroyedEndpointLeavesTheBus) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  {
    InProcessChannel b(bus, endpoint("b"));
    EXPECT_EQ(bus.endpointCount(), 2U);
  }
  EXPECT_EQ(bus.endpointCount(), 1U);
  std::error_code ec;
  EXPECT_TRUE(a.send(frame(1), ec));  // nobody listening is not an error on CAN (no ACK aside)
}

TEST(InProcessBus, FiltersPassOnlyMatchingIds) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  auto cfg = endpoint("filtered");
  cfg.filters = {{0x181, 0x7FF, false, false},   // exactly 0x181
                 {0x700, 0x780, false, false}};  // 0x700..0x77F (heartbeats)
  InProcessChannel f(bus, cfg);
  for (std::uint32_t id : {0x180U, 0x181U, 0x182U, 0x6FFU, 0x700U, 0x77FU, 0x780U}) {
    a.send(frame(id));
  }
  std::vector<std::uint32_t> got;
  CanFrame r;
  while (receiveOne(f, r)) got.push_back(r.id);
  EXPECT_EQ(got, (std::vector<std::uint32_t>{0x181, 0x700, 0x77F}));
}

TEST(InProcessBus, StandardFilterDoesNotPassExtendedFramesOfTheSameId) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  auto cfg = endpoint("std");
  cfg.filters = {{0x181, 0x7FF, false, false}};
  InProcessChannel s(bus, cfg);
  auto ext = frame(0x181);
  ext.extended = true;
  a.send(ext);
  a.send(frame(0x181));
  CanFrame r;
  ASSERT_TRUE(receiveOne(s, r));
  EXPECT_FALSE(r.extended);
  EXPECT_FALSE(receiveOne(s, r));
}

TEST(InProcessBus, InvertedFilterPassesEverythingElse) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  auto cfg = endpoint("inv");
  cfg.filters = {{0x080, 0x7FF, false, true}};  // all but SYNC
  InProcessChannel s(bus, cfg);
  a.send(frame(0x080));
  a.send(frame(0x201));
  CanFrame r;
  ASSERT_TRUE(receiveOne(s, r));
  EXPECT_EQ(r.id, 0x201U);
  EXPECT_FALSE(receiveOne(s, r));
}

TEST(CanFilter, ExtendedMaskedMatch) {
  CanFrame f = frame(0x18FF1234);
  f.extended = true;
  EXPECT_TRUE(passes({0x18FF0000, 0x1FFF0000, true, false}, f));
  EXPECT_FALSE(passes({0x18FE0000, 0x1FFF0000, true, false}, f));
  EXPECT_FALSE(passes({0x18FF0000, 0x1FFF0000, false, false}, f));
  EXPECT_TRUE(passesAny({}, f));
}

TEST(InProcessBus, FdFramesKeepTheirPayloadAndSkipClassicEndpoints) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  InProcessChannel fd(bus, endpoint("fd"));
  auto classicCfg = endpoint("classic");
  classicCfg.fd = false;
  InProcessChannel classic(bus, classicCfg);
  EXPECT_TRUE(fd.fdEnabled());
  EXPECT_FALSE(classic.fdEnabled());
  CanFrame f = frame(0x123);
  f.fd = true;
  f.bitrateSwitch = true;
  f.length = 64;
  for (std::size_t i = 0; i < 64; ++i) f.data[i] = static_cast<std::uint8_t>(i * 3);
  a.send(f);
  CanFrame r;
  ASSERT_TRUE(receiveOne(fd, r));
  EXPECT_TRUE(r.fd);
  EXPECT_TRUE(r.bitrateSwitch);
  EXPECT_EQ(r.length, 64);
  EXPECT_EQ(r.data[63], static_cast<std::uint8_t>(63 * 3));
  EXPECT_FALSE(receiveOne(classic, r));
  std::error_code ec;
  EXPECT_FALSE(classic.send(f, ec));
  EXPECT_EQ(ec, CanErrc::fd_not_enabled);
}

TEST(InProcessBus, InjectedErrorFramesBypassFiltersUnlessDisabled) {
  InProcessBus bus;
  auto cfg = endpoint("filtered");
  cfg.filters = {{0x181, 0x7FF, false, false}};
  InProcessChannel listener(bus, cfg);
  auto deafCfg = endpoint("deaf");
  deafCfg.errorFrames = false;
  InProcessChannel deaf(bus, deafCfg);
  CanFrame err = frame(0x040 /* CAN_ERR_BUSOFF */, {0, 0, 0, 0, 0, 0, 0, 0});
  err.error = true;
  EXPECT_EQ(bus.inject(err), 1U);
  CanFrame r;
  ASSERT_TRUE(receiveOne(listener, r));
  EXPECT_TRUE(r.error);
  CanBusError e;
  ASSERT_TRUE(decodeErrorFrame(r, e));
  EXPECT_TRUE(e.busOff);
  EXPECT_FALSE(receiveOne(deaf, r));
}

TEST(InProcessBus, ReceiveBatchDrainsAndClearsWouldBlock) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  InProcessChannel b(bus, endpoint("b"));
  for (std::uint32_t i = 0; i < 5; ++i) a.send(frame(i));
  std::array<CanFrame, 3> batch{};
  std::error_code ec;
  EXPECT_EQ(b.receiveBatch(batch, ec), 3U);
  EXPECT_FALSE(ec);
  EXPECT_EQ(batch[2].id, 2U);
  EXPECT_EQ(b.receiveBatch(batch, ec), 2U);
  EXPECT_FALSE(ec) << ec.message();
  EXPECT_EQ(batch[1].id, 4U);
  EXPECT_EQ(b.receiveBatch(batch, ec), 0U);
  EXPECT_FALSE(ec);
}

// A master sends its cycle as one batch: delivered in order with one time stamp, and the
// batch stops at the first frame the channel refuses (the frames before it are on the bus).
TEST(InProcessBus, SendBatchDeliversInOrderAndStopsAtTheFirstBadFrame) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  InProcessChannel b(bus, endpoint("b"));
  std::array<CanFrame, 4> cycle{frame(0x201, {1}), frame(0x202, {2}), frame(0x80), frame(0x203)};
  cycle[2].id = 0x800;  // above the 11-bit range: refused
  std::error_code ec;
  EXPECT_EQ(a.sendBatch(cycle, ec), 2U);
  EXPECT_EQ(ec, CanErrc::invalid_id) << ec.message();
  std::array<CanFrame, 8> got{};
  EXPECT_EQ(b.receiveBatch(got, ec), 2U);
  EXPECT_EQ(got[0].id, 0x201U);
  EXPECT_EQ(got[1].id, 0x202U);
  EXPECT_EQ(got[1].data[0], 2);
  EXPECT_EQ(got[0].timestampNs, got[1].timestampNs);
  EXPECT_GT(got[0].timestampNs, 0U);
  const std::array<CanFrame, 2> good{frame(0x204), frame(0x205)};
  EXPECT_EQ(a.sendBatch(good, ec), 2U);
  EXPECT_FALSE(ec) << ec.message();
  EXPECT_EQ(b.receiveBatch(got, ec), 2U);
  EXPECT_EQ(got[1].id, 0x205U);
}

TEST(InProcessBus, SendAndReceiveDoNotAllocate) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("a"));
  InProcessChannel b(bus, endpoint("b", 8));
  CanFrame f = frame(0x201, {1, 2, 3, 4, 5, 6, 7, 8});
  CanFrame r;
  std::error_code ec;
  test::AllocGuard guard;
  for (int i = 0; i < 100; ++i) {  // includes overflow and empty-queue paths
    a.send(f, ec);
    if (i % 3 == 0) b.receive(r, ec);
  }
  while (b.receive(r, ec)) {
  }
  EXPECT_EQ(guard.allocations(), 0U);
}

TEST(InProcessBus, ConcurrentSenderAndReceiverLoseNothing) {
  InProcessBus bus;
  InProcessChannel producer(bus, endpoint("producer"));
  InProcessChannel consumer(bus, endpoint("consumer", 64));
  constexpr std::uint32_t kFrames = 20000;
  std::atomic<bool> done{false};
  std::thread t([&] {
    for (std::uint32_t i = 0; i < kFrames; ++i) {
      while (consumer.pending() >= 60) std::this_thread::yield();  // flow control, no drops
      CanFrame f = frame(i & 0x7FF, {static_cast<std::uint8_t>(i >> 11)});
      producer.send(f);
    }
    done = true;
  });
  std::uint32_t expected = 0;
  CanFrame r;
  std::error_code ec;
  while (expected < kFrames) {
    if (consumer.receive(r, ec)) {
      ASSERT_EQ(r.id, expected & 0x7FF);
      ASSERT_EQ(r.data[0], static_cast<std::uint8_t>(expected >> 11));
      ++expected;
    } else if (done && consumer.pending() == 0) {
      break;
    }
  }
  t.join();
  EXPECT_EQ(expected, kFrames);
  EXPECT_EQ(consumer.overflowCount(), 0U);
}

TEST(CanChannel, ThrowingSendNamesTheChannelAndTheProblem) {
  InProcessBus bus;
  InProcessChannel a(bus, endpoint("joint-bus-2"));
  try {
    a.send(frame(0x800));
    FAIL() << "expected std::system_error";
  } catch (const std::system_error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.code(), CanErrc::invalid_id);
    EXPECT_NE(msg.find("'joint-bus-2'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0x800"), std::string::npos) << msg;
    EXPECT_NE(msg.find("identifier out of range"), std::string::npos) << msg;
  }
}

// ---------------------------------------------------------------- frame validation

TEST(ValidateForSend, AcceptsWellFormedFrames) {
  EXPECT_FALSE(validateForSend(frame(0x7FF, {1, 2, 3, 4, 5, 6, 7, 8}), false));
  CanFrame ext = frame(0x1FFFFFFF);
  ext.extended = true;
  EXPECT_FALSE(validateForSend(ext, false));
  CanFrame rtr = frame(0x701);
  rtr.remote = true;
  rtr.length = 1;
  EXPECT_FALSE(validateForSend(rtr, false));
  CanFrame fd = frame(0x100);
  fd.fd = true;
  for (int n : {0, 8, 12, 16, 20, 24, 32, 48, 64}) {
    fd.length = static_cast<std::uint8_t>(n);
    EXPECT_FALSE(validateForSend(fd, true)) << n;
  }
}

TEST(ValidateForSend, StandardIdAbove0x7FF) {
  EXPECT_EQ(validateForSend(frame(0x800), false), CanErrc::invalid_id);
}

TEST(ValidateForSend, ExtendedIdAbove29Bits) {
  CanFrame f = frame(0x20000000);
  f.extended = true;
  EXPECT_EQ(validateForSend(f, false), CanErrc::invalid_id);
}

TEST(ValidateForSend, ClassicLongerThan8) {
  CanFrame f = frame(0x100);
  f.length = 9;
  EXPECT_EQ(validateForSend(f, true), CanErrc::invalid_length);
}

TEST(ValidateForSend, FdLengthNotAnFdSize) {
  CanFrame f = frame(0x100);
  f.fd = true;
  for (int n : {9, 13, 33, 63, 65}) {
    f.length = static_cast<std::uint8_t>(n);
    EXPECT_EQ(validateForSend(f, true), CanErrc::invalid_length) << n;
  }
}

TEST(ValidateForSend, FdOnClassicChannel) {
  CanFrame f = frame(0x100);
  f.fd = true;
  EXPECT_EQ(validateForSend(f, false), CanErrc::fd_not_enabled);
}

TEST(ValidateForSend, RemoteFdFrame) {
  CanFrame f = frame(0x100);
  f.fd = true;
  f.remote = true;
  EXPECT_EQ(validateForSend(f, true), CanErrc::invalid_flags);
}

TEST(ValidateForSend, BitrateSwitchWithoutFd) {
  CanFrame f = frame(0x100);
  f.bitrateSwitch = true;
  EXPECT_EQ(validateForSend(f, true), CanErrc::invalid_flags);
}

TEST(ValidateForSend, ErrorFramesAreNotSent) {
  CanFrame f = frame(0x040);
  f.error = true;
  EXPECT_EQ(validateForSend(f, true), CanErrc::invalid_flags);
}

TEST(CanErrc, CategoryAndMessages) {
  const std::error_code ec = CanErrc::interface_not_fd_capable;
  EXPECT_STREQ(ec.category().name(), "mimetic.can");
  EXPECT_NE(ec.message().find("mtu 72"), std::string::npos) << ec.message();
  for (int i = 1; i <= static_cast<int>(CanErrc::not_open); ++i) {
    EXPECT_EQ(std::error_code(static_cast<CanErrc>(i)).message().find("unknown"), std::string::npos)
        << i;
  }
  EXPECT_NE(canCategory().message(999).find("unknown"), std::string::npos);
}

// ---------------------------------------------------------------- error frames

CanFrame errorFrame(std::uint32_t cls, std::array<std::uint8_t, 8> d) {
  CanFrame f;
  f.error = true;
  f.id = cls;
  f.length = 8;
  std::copy(d.begin(), d.end(), f.data.begin());
  return f;
}

TEST(ErrorFrame, OrdinaryFrameIsNotDecoded) {
  CanBusError e;
  e.busOff = true;
  EXPECT_FALSE(decodeErrorFrame(frame(0x040), e));
  EXPECT_TRUE(e.busOff);  // untouched
}

TEST(ErrorFrame, BusOff) {
  CanBusError e;
  ASSERT_TRUE(decodeErrorFrame(errorFrame(0x040, {}), e));
  EXPECT_TRUE(e.busOff);
  EXPECT_EQ(e.state(), CanBusState::busOff);
  EXPECT_EQ(describe(e), "bus-off");
  EXPECT_STREQ(toString(e.state()), "bus-off");
}

TEST(ErrorFrame, ControllerTxPassiveAndRxWarning) {
  CanBusError e;
  ASSERT_TRUE(decodeErrorFrame(
      errorFrame(0x004, {0, 0x24 /* TX passive | RX warning */, 0, 0, 0, 0, 0, 0}), e));
  EXPECT_TRUE(e.controllerProblem);
  EXPECT_TRUE(e.errorPassive());
  EXPECT_TRUE(e.errorWarning());
  EXPECT_EQ(e.state(), CanBusState::passive);
  EXPECT_EQ(describe(e), "controller: RX error warning, TX error passive");
}

TEST(ErrorFrame, WarningOnly) {
  CanBusError e;
  ASSERT_TRUE(decodeErrorFrame(errorFrame(0x004, {0, 0x08, 0, 0, 0, 0, 0, 0}), e));
  EXPECT_EQ(e.state(), CanBusState::warning);
  EXPECT_FALSE(e.errorPassive());
}

TEST(ErrorFrame, ControllerOverflowsAndRecovery) {
  CanBusError e;
  ASSERT_TRUE(
      decodeErrorFrame(errorFrame(0x004, {0, 0x43 /* overflows | active */, 0, 0, 0, 0, 0, 0}), e));
  EXPECT_TRUE(e.rxOverflow());
  EXPECT_TRUE(e.txOverflow());
  EXPECT_TRUE(e.backToActive());
  EXPECT_EQ(e.state(), CanBusState::active);
  EXPECT_EQ(describe(e),
            "controller: RX buffer overflow, TX buffer overflow, back to error active");
}

TEST(ErrorFrame, AckMissing) {
  CanBusError e;
  ASSERT_TRUE(decodeErrorFrame(errorFrame(0x020, {}), e));
  EXPECT_TRUE(e.ackMissing);
  EXPECT_NE(describe(e).find("no ACK"), std::string::npos);
}

TEST(ErrorFrame, ProtocolViolationWithLocation) {
  CanBusError e;
  ASSERT_TRUE(
      decodeErrorFrame(errorFrame(0x008, {0, 0, 0x84 /* stuff | tx */, 0x19, 0, 0, 0, 0}), e));
  EXPECT_TRUE(e.protocolViolation);
  EXPECT_EQ(describe(e), "protocol violation: bit stuffing error, on transmission at ACK slot");
}

TEST(ErrorFrame, TransceiverLostArbitrationTimeoutRestart) {
  CanBusError e;
  ASSERT_TRUE(decodeErrorFrame(
      errorFrame(0x010 | 0x002 | 0x001 | 0x100 | 0x080, {7, 0, 0, 0, 0x70, 0, 0, 0}), e));
  const std::string d = describe(e);
  EXPECT_NE(d.find("transceiver: CANL short to ground"), std::string::npos) << d;
  EXPECT_NE(d.find("lost arbitration at bit 7"), std::string::npos) << d;
  EXPECT_NE(d.find("TX timeout"), std::string::npos) << d;
  EXPECT_NE(d.find("controller restarted"), std::string::npos) << d;
  EXPECT_NE(d.find("bus error"), std::string::npos) << d;
}

TEST(ErrorFrame, CountersDecideTheState) {
  CanBusError e;
  ASSERT_TRUE(decodeErrorFrame(errorFrame(0x200, {0, 0, 0, 0, 0, 0, 130, 5}), e));
  EXPECT_EQ(e.txErrorCounter, 130);
  EXPECT_EQ(e.rxErrorCounter, 5);
  EXPECT_EQ(e.state(), CanBusState::passive);
  EXPECT_EQ(describe(e), "TEC 130 REC 5");
  ASSERT_TRUE(decodeErrorFrame(errorFrame(0x200, {0, 0, 0, 0, 0, 0, 0, 100}), e));
  EXPECT_EQ(e.state(), CanBusState::warning);
}

TEST(ErrorFrame, NoClassBits) {
  CanBusError e;
  ASSERT_TRUE(decodeErrorFrame(errorFrame(0, {}), e));
  EXPECT_EQ(describe(e), "error frame without error class");
}

// ---------------------------------------------------------------- SocketCAN without CAN

bool kernelHasCan() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (fd >= 0) ::close(fd);
  return fd >= 0;
}

std::string openError(const SocketCanConfig& config, std::error_code* code = nullptr) {
  SocketCanChannel ch;
  try {
    ch.open(config);
  } catch (const std::system_error& e) {
    EXPECT_FALSE(ch.isOpen());
    if (code != nullptr) *code = e.code();
    return e.what();
  }
  ADD_FAILURE() << "opening '" << config.interface << "' did not fail";
  return {};
}

TEST(SocketCan, MissingInterfaceIsNamed) {
  SocketCanConfig cfg;
  cfg.interface = "mimetic_nx0";
  std::error_code code;
  const std::string msg = openError(cfg, &code);
  EXPECT_NE(msg.find("CAN interface 'mimetic_nx0'"), std::string::npos) << msg;
  if (kernelHasCan()) {
    EXPECT_EQ(code, CanErrc::interface_not_found);
    EXPECT_NE(msg.find("no such network interface"), std::string::npos) << msg;
  } else {
    EXPECT_EQ(code, CanErrc::no_kernel_can_support);
    EXPECT_NE(msg.find("the kernel lacks CAN support"), std::string::npos) << msg;
  }
}

TEST(SocketCan, KernelWithoutCanSaysSo) {
  if (kernelHasCan()) GTEST_SKIP() << "this kernel has PF_CAN; tests/hil covers opening";
  EXPECT_EQ(errno, EAFNOSUPPORT);
  SocketCanConfig cfg;
  cfg.interface = "vcan0";
  std::error_code code;
  const std::string msg = openError(cfg, &code);
  EXPECT_EQ(code, CanErrc::no_kernel_can_support);
  EXPECT_EQ(msg,
            "CAN interface 'vcan0': socket(PF_CAN, SOCK_RAW, CAN_RAW): the kernel lacks CAN "
            "support (socket(PF_CAN) failed with EAFNOSUPPORT: address family not supported); "
            "load the can and can-raw modules");
}

TEST(SocketCan, EmptyOrLongNameIsRefused) {
  for (const char* name : {"", "a_name_of_16_chr"}) {
    SocketCanConfig cfg;
    cfg.interface = name;
    std::error_code code;
    const std::string msg = openError(cfg, &code);
    EXPECT_EQ(code, CanErrc::invalid_interface_name) << name;
    EXPECT_NE(msg.find("invalid interface name"), std::string::npos) << msg;
  }
}

TEST(SocketCan, TooManyFiltersIsRefused) {
  SocketCanConfig cfg;
  cfg.interface = "vcan0";
  cfg.filters.resize(513);
  std::error_code code;
  openError(cfg, &code);
  EXPECT_EQ(code, CanErrc::too_many_filters);
}

TEST(SocketCan, NoexceptOpenReportsInTheErrorCode) {
  SocketCanChannel ch;
  SocketCanConfig cfg;
  cfg.interface = "mimetic_nx0";
  std::error_code ec;
  ch.open(cfg, ec);
  EXPECT_TRUE(ec);
  EXPECT_FALSE(ch.isOpen());
  EXPECT_EQ(ch.name(), "mimetic_nx0");
}

TEST(SocketCan, ClosedChannelReportsNotOpen) {
  SocketCanChannel ch;
  std::error_code ec;
  CanFrame f = frame(0x100);
  EXPECT_FALSE(ch.send(f, ec));
  EXPECT_EQ(ec, CanErrc::not_open);
  EXPECT_FALSE(ch.receive(f, ec));
  EXPECT_EQ(ec, CanErrc::not_open);
  EXPECT_THROW(ch.receive(f), std::system_error);
  EXPECT_EQ(ch.nativeHandle(), -1);
}

}  // namespace
}  // namespace mimetic::hal::can
