// The real-time daemon's mocap receive thread (mocap_thread.hpp), over a real UDP socket on
// 127.0.0.1: what the receiver accepts reaches the loop's LatestValue, newest first; what it
// refuses (garbage, a replayed sequence) never does. No assertion depends on timing: each step
// waits for the frame it sent to come through.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>

#include <array>
#include <cstddef>
#include <thread>

#include "mimetic/firmware/daemon/mocap_thread.hpp"
#include "mimetic/hal/mocap_receiver.hpp"
#include "mimetic/hal/mocap_stream.hpp"
#include "mimetic/hal/udp_socket.hpp"

namespace mimetic::firmware::daemon {
namespace {

class Sender {
 public:
  explicit Sender(std::uint16_t port) : socket_("127.0.0.1", 0) {
    to_.sin_family = AF_INET;
    to_.sin_port = htons(port);
    to_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  void frame(std::uint32_t sequence) {
    hal::MocapFrame f;
    f.sequence = sequence;
    f.captureTimeNs = 1'000'000ULL * sequence;
    f.count = 1;
    f.markers[0] = hal::StreamMarker{0, true, 0.1F * static_cast<float>(sequence), 0.2F, 1.0F};
    std::array<std::byte, hal::kMaxMocapDatagram> bytes{};
    const std::size_t n = hal::encodeMocapFrame(f, bytes);
    ASSERT_GT(n, 0U);
    send(std::span<const std::byte>(bytes.data(), n));
  }
  void send(std::span<const std::byte> bytes) {
    std::error_code ec;
    socket_.sendTo(bytes, to_, ec);
    ASSERT_FALSE(ec) << ec.message();
  }

 private:
  hal::UdpSocket socket_;
  sockaddr_in to_{};
};

// Waits until the newest frame handed over has `sequence`; returns it.
hal::MocapFrame waitFor(rt::LatestValue<hal::MocapFrame>& frames, std::uint32_t sequence) {
  hal::MocapFrame f;
  std::uint64_t seq = 0;
  while (!frames.readLatest(f, seq) || f.sequence != sequence) std::this_thread::yield();
  return f;
}

// A receiver on 127.0.0.1 (any free port) and its thread, started, handing frames to `frames`.
struct Rig {
  Rig() : receiver(config()), thread(receiver, frames) { thread.start(); }
  static hal::MocapReceiverConfig config() {
    hal::MocapReceiverConfig mc;
    mc.bindAddress = "127.0.0.1";
    mc.port = 0;
    return mc;
  }
  hal::MocapReceiver receiver;
  rt::LatestValue<hal::MocapFrame> frames;
  MocapThread thread;
};

TEST(MocapThread, HandsTheAcceptedFramesToTheLoopAndNothingElse) {
  Rig rig;
  hal::MocapReceiver& receiver = rig.receiver;
  rt::LatestValue<hal::MocapFrame>& frames = rig.frames;
  MocapThread& thread = rig.thread;
  Sender sender(receiver.port());

  sender.frame(1);
  const hal::MocapFrame first = waitFor(frames, 1);
  EXPECT_EQ(first.count, 1);
  EXPECT_FLOAT_EQ(first.markers[0].x, 0.1F);
  EXPECT_EQ(thread.framesPublished(), 1U);

  const std::array<std::byte, 5> garbage{std::byte{1}, std::byte{2}, std::byte{3}, std::byte{4},
                                         std::byte{5}};
  sender.send(garbage);
  sender.frame(1);  // replayed: not newer than the last accepted
  sender.frame(2);
  const hal::MocapFrame second = waitFor(frames, 2);
  EXPECT_FLOAT_EQ(second.markers[0].x, 0.2F);
  thread.stop();

  // Only the two good frames came through; the receiver counted the others.
  EXPECT_LE(thread.framesPublished(), 2U);
  EXPECT_EQ(receiver.stats().accepted, 2U);
  EXPECT_EQ(receiver.stats().malformedTotal(), 1U);
  EXPECT_EQ(receiver.stats().stale, 1U);
}

TEST(MocapThread, StopsWithoutAnyTraffic) {
  Rig rig;
  rt::LatestValue<hal::MocapFrame>& frames = rig.frames;
  MocapThread& thread = rig.thread;
  thread.stop();  // within one 50 ms wait
  EXPECT_EQ(thread.framesPublished(), 0U);
  hal::MocapFrame f;
  std::uint64_t seq = 0;
  EXPECT_FALSE(frames.readLatest(f, seq));
}

}  // namespace
}  // namespace mimetic::firmware::daemon
