// CiA 402: the statusword table, the controlword for every (state, target), and Cia402Drive
// against a small simulated drive (an independent model of the device-control transitions).
#include <gtest/gtest.h>

#include <vector>

#include "alloc_guard.hpp"
#include "mimetic/hal/canopen/cia402.hpp"

namespace mimetic::hal::canopen {
namespace {

using S = Cia402State;
using T = Cia402Target;

struct Row {
  std::uint16_t statusword;
  S state;
};
// Canonical statuswords (bit 4 voltage enabled and bit 5 quick stop set where the state has them).
constexpr Row kStates[] = {
    {0x0000, S::NotReadyToSwitchOn},  {0x0040, S::SwitchOnDisabled},
    {0x0021, S::ReadyToSwitchOn},     {0x0033, S::SwitchedOn},
    {0x0037, S::OperationEnabled},    {0x0017, S::QuickStopActive},
    {0x001F, S::FaultReactionActive}, {0x0018, S::Fault},
};

TEST(Cia402Statusword, EveryStateDecodes) {
  for (const Row& r : kStates) {
    EXPECT_EQ(decodeStatusword(r.statusword), r.state) << std::hex << r.statusword;
  }
}

TEST(Cia402Statusword, BitsOutsideTheMaskDoNotMatter) {
  // Bits 4 (voltage enabled), 7 (warning), 8-15 (manufacturer, target reached, ...) are not part
  // of the state; bit 5 (quick stop) only matters for the states whose mask is 0x6F.
  for (const Row& r : kStates) {
    const bool mask6F = r.state == S::ReadyToSwitchOn || r.state == S::SwitchedOn ||
                        r.state == S::OperationEnabled || r.state == S::QuickStopActive;
    const std::uint16_t free = mask6F ? 0xFF90 : 0xFFB0;
    for (std::uint32_t extra = 0; extra <= 0xFFFF; extra += 0x10) {
      const auto sw = static_cast<std::uint16_t>((r.statusword & ~free) | (extra & free));
      ASSERT_EQ(decodeStatusword(sw), r.state) << std::hex << sw;
    }
  }
}

TEST(Cia402Statusword, ImpossiblePatternsAreUnknown) {
  EXPECT_EQ(decodeStatusword(0x0001), S::Unknown);  // ready without quick stop / disabled
  EXPECT_EQ(decodeStatusword(0x0047), S::Unknown);  // switch on disabled + operation enabled
  EXPECT_EQ(decodeStatusword(0x0003), S::Unknown);
}

TEST(Cia402Controlword, TowardsOperationEnabled) {
  const std::pair<S, std::uint16_t> table[] = {
      {S::NotReadyToSwitchOn, 0x00},  {S::SwitchOnDisabled, 0x06}, {S::ReadyToSwitchOn, 0x07},
      {S::SwitchedOn, 0x0F},          {S::OperationEnabled, 0x0F}, {S::QuickStopActive, 0x00},
      {S::FaultReactionActive, 0x00}, {S::Unknown, 0x00},
  };
  for (const auto& [state, cw] : table) {
    EXPECT_EQ(nextControlword(state, T::OperationEnabled, 0x0F), cw) << toString(state);
  }
}

TEST(Cia402Controlword, TowardsSwitchOnDisabled) {
  const std::pair<S, std::uint16_t> table[] = {
      {S::NotReadyToSwitchOn, 0x00},
      {S::SwitchOnDisabled, 0x00},
      {S::ReadyToSwitchOn, 0x00},
      {S::SwitchedOn, 0x06},
      {S::OperationEnabled, 0x07},
      {S::QuickStopActive, 0x00},
      {S::FaultReactionActive, 0x00},
      {S::Fault, 0x00},
      {S::Unknown, 0x00},
  };
  for (const auto& [state, cw] : table) {
    EXPECT_EQ(nextControlword(state, T::SwitchOnDisabled, 0x0F), cw) << toString(state);
  }
}

TEST(Cia402Controlword, FaultResetIsARisingEdgeOfBit7) {
  EXPECT_EQ(nextControlword(S::Fault, T::OperationEnabled, 0x0F), 0x00);  // bit 7 low first
  EXPECT_EQ(nextControlword(S::Fault, T::OperationEnabled, 0x00), 0x80);  // then the edge
  EXPECT_EQ(nextControlword(S::Fault, T::OperationEnabled, 0x80), 0x80);  // held
}

// An independent model of a drive's device control (IEC 61800-7-201 transitions), with an
// integrator standing in for the position loop.
class SimDrive {
 public:
  S state = S::SwitchOnDisabled;
  std::int32_t position = 12345;
  std::int32_t target = 0;
  bool stuck = false;        // ignores every command
  bool faultSticks = false;  // a fault reset does not clear the fault
  std::uint16_t lastCw = 0;

  std::uint16_t statusword() const {
    switch (state) {
      case S::NotReadyToSwitchOn:
        return 0x0000;
      case S::SwitchOnDisabled:
        return 0x0250;
      case S::ReadyToSwitchOn:
        return 0x0231;
      case S::SwitchedOn:
        return 0x0233;
      case S::OperationEnabled:
        return 0x0237;
      case S::QuickStopActive:
        return 0x0217;
      case S::FaultReactionActive:
        return 0x021F;
      case S::Fault:
        return 0x0218;
      default:
        return 0xFFFF;
    }
  }
  void apply(std::uint16_t cw, std::int32_t targetPosition) {
    const bool edge = (cw & 0x80) != 0 && (lastCw & 0x80) == 0;
    lastCw = cw;
    if (stuck) return;
    const unsigned c = cw & 0x8F;
    switch (state) {
      case S::NotReadyToSwitchOn:
        state = S::SwitchOnDisabled;
        break;
      case S::SwitchOnDisabled:
        if ((c & 0x87) == 0x06) state = S::ReadyToSwitchOn;
        break;
      case S::ReadyToSwitchOn:
        if ((c & 0x87) == 0x07)
          state = S::SwitchedOn;
        else if ((c & 0x82) == 0x00)
          state = S::SwitchOnDisabled;
        break;
      case S::SwitchedOn:
        if ((c & 0x8F) == 0x0F)
          state = S::OperationEnabled;
        else if ((c & 0x87) == 0x06)
          state = S::ReadyToSwitchOn;
        else if ((c & 0x82) == 0x00)
          state = S::SwitchOnDisabled;
        break;
      case S::OperationEnabled:
        if ((c & 0x8F) == 0x07)
          state = S::SwitchedOn;
        else if ((c & 0x87) == 0x06)
          state = S::ReadyToSwitchOn;
        else if ((c & 0x82) == 0x00)
          state = S::SwitchOnDisabled;
        else if ((c & 0x86) == 0x02)
          state = S::QuickStopActive;
        break;
      case S::QuickStopActive:
        if ((c & 0x82) == 0x00) state = S::SwitchOnDisabled;
        break;
      case S::FaultReactionActive:
        state = S::Fault;
        break;
      case S::Fault:
        if (edge && !faultSticks) state = S::SwitchOnDisabled;
        break;
      default:
        break;
    }
    if (state == S::OperationEnabled) {
      jump = targetPosition - position;
      position = targetPosition;  // CSP: follows the target
    }
  }
  std::int32_t jump = 0;
};

struct Trace {
  std::vector<std::uint16_t> controlwords;
  std::vector<Cia402Drive::Output> outputs;
};

Trace run(Cia402Drive& drive, SimDrive& sim, int cycles, std::int32_t commanded,
          std::uint64_t& now) {
  Trace r;
  for (int i = 0; i < cycles; ++i) {
    const Cia402Drive::Output out = drive.step(sim.statusword(), sim.position, commanded, now);
    r.controlwords.push_back(out.controlword);
    r.outputs.push_back(out);
    sim.apply(out.controlword, out.targetPosition);
    now += 2'000'000;
  }
  return r;
}

TEST(Cia402Drive, EnablesFromEveryStartStateWithoutAJump) {
  for (S start : {S::NotReadyToSwitchOn, S::SwitchOnDisabled, S::ReadyToSwitchOn, S::SwitchedOn,
                  S::QuickStopActive, S::FaultReactionActive, S::Fault}) {
    SimDrive sim;
    sim.state = start;
    Cia402Drive drive(100'000'000);
    std::uint64_t now = 1'000'000'000;
    drive.setTarget(T::OperationEnabled, now);
    const Trace r = run(drive, sim, 12, 99999, now);
    EXPECT_EQ(sim.state, S::OperationEnabled) << toString(start);
    EXPECT_EQ(r.outputs.back().status, Cia402Drive::Status::Reached) << toString(start);
    // The first enabled cycle re-seeds from the measurement; the joint did not move before.
    int reseeds = 0;
    for (std::size_t i = 0; i < r.outputs.size(); ++i) {
      const auto& o = r.outputs[i];
      if (o.reseeded) {
        ++reseeds;
        EXPECT_EQ(o.targetPosition, 12345);
        EXPECT_EQ(drive.seedPosition(), 12345);
      }
      if (o.state != S::OperationEnabled) {
        EXPECT_EQ(o.targetPosition, 12345);
      }
    }
    EXPECT_EQ(reseeds, 1) << toString(start);
    EXPECT_EQ(r.outputs.back().targetPosition, 99999);  // commands pass through afterwards
  }
}

TEST(Cia402Drive, EnableSequenceIsShutdownSwitchOnEnable) {
  SimDrive sim;
  Cia402Drive drive;
  std::uint64_t now = 0;
  drive.setTarget(T::OperationEnabled, now);
  const Trace r = run(drive, sim, 4, 0, now);
  EXPECT_EQ(r.controlwords, (std::vector<std::uint16_t>{0x06, 0x07, 0x0F, 0x0F}));
}

TEST(Cia402Drive, FaultResetSendsARisingEdge) {
  SimDrive sim;
  Cia402Drive drive;
  std::uint64_t now = 0;
  drive.setTarget(T::OperationEnabled, now);
  run(drive, sim, 4, 12345, now);
  ASSERT_EQ(sim.state, S::OperationEnabled);
  sim.state = S::Fault;  // the drive faults while enabled (last controlword 0x0F)
  const Trace r = run(drive, sim, 6, 12345, now);
  // 0x00, then 0x80 (the edge) -> Switch on disabled -> shutdown, switch on, enable.
  EXPECT_EQ(r.controlwords, (std::vector<std::uint16_t>{0x00, 0x80, 0x06, 0x07, 0x0F, 0x0F}));
  EXPECT_EQ(sim.state, S::OperationEnabled);
}

TEST(Cia402Drive, ReturnsToSwitchOnDisabled) {
  SimDrive sim;
  Cia402Drive drive;
  std::uint64_t now = 0;
  drive.setTarget(T::OperationEnabled, now);
  run(drive, sim, 5, 12345, now);
  ASSERT_EQ(sim.state, S::OperationEnabled);
  drive.setTarget(T::SwitchOnDisabled, now);
  const Trace r = run(drive, sim, 4, 12345, now);
  EXPECT_EQ(r.controlwords, (std::vector<std::uint16_t>{0x07, 0x06, 0x00, 0x00}));
  EXPECT_EQ(sim.state, S::SwitchOnDisabled);
  EXPECT_EQ(r.outputs.back().status, Cia402Drive::Status::Reached);
}

TEST(Cia402Drive, ReenablingReseedsAgain) {
  SimDrive sim;
  Cia402Drive drive;
  std::uint64_t now = 0;
  drive.setTarget(T::OperationEnabled, now);
  run(drive, sim, 5, 12345, now);
  drive.setTarget(T::SwitchOnDisabled, now);
  run(drive, sim, 4, 12345, now);
  sim.position = 500;  // moved by hand while disabled
  drive.setTarget(T::OperationEnabled, now);
  const Trace r = run(drive, sim, 5, 777, now);
  int reseeds = 0;
  for (const auto& o : r.outputs) {
    if (o.reseeded) {
      ++reseeds;
      EXPECT_EQ(o.targetPosition, 500);
    }
  }
  EXPECT_EQ(reseeds, 1);
  EXPECT_EQ(drive.seedPosition(), 500);
}

TEST(Cia402Drive, StuckTransitionTimesOutAfterTheTimeout) {
  SimDrive sim;
  sim.stuck = true;
  Cia402Drive drive(10'000'000);  // 10 ms = 5 cycles
  std::uint64_t now = 0;
  drive.setTarget(T::OperationEnabled, now);
  const Trace r = run(drive, sim, 8, 0, now);
  for (std::size_t i = 0; i < r.outputs.size(); ++i) {
    // t = 2 ms * i; the timeout fires once more than 10 ms have passed in the same state.
    const auto expected = i == 6 ? Cia402Drive::Status::Timeout : Cia402Drive::Status::InProgress;
    EXPECT_EQ(r.outputs[i].status, expected) << i;
  }
  EXPECT_EQ(drive.timeouts(), 1u);
  EXPECT_EQ(drive.state(), S::SwitchOnDisabled);
}

TEST(Cia402Drive, PersistentFaultRetriesWithANewEdge) {
  SimDrive sim;
  sim.state = S::Fault;
  sim.faultSticks = true;
  Cia402Drive drive(10'000'000);
  std::uint64_t now = 0;
  drive.setTarget(T::OperationEnabled, now);
  const Trace r = run(drive, sim, 16, 0, now);
  int edges = 0;
  for (std::size_t i = 1; i < r.controlwords.size(); ++i) {
    if ((r.controlwords[i] & 0x80) != 0 && (r.controlwords[i - 1] & 0x80) == 0) ++edges;
  }
  if ((r.controlwords[0] & 0x80) != 0) ++edges;  // after the initial 0x00
  EXPECT_GE(edges, 2);
  EXPECT_GE(drive.timeouts(), 1u);
}

TEST(Cia402Drive, FaultWhileDisablingIsReportedNotReset) {
  SimDrive sim;
  sim.state = S::Fault;
  Cia402Drive drive;
  std::uint64_t now = 0;
  drive.setTarget(T::SwitchOnDisabled, now);
  const Trace r = run(drive, sim, 3, 0, now);
  for (const auto& o : r.outputs) {
    EXPECT_EQ(o.status, Cia402Drive::Status::Faulted);
    EXPECT_EQ(o.controlword & 0x80, 0);
  }
  EXPECT_EQ(sim.state, S::Fault);
}

TEST(Cia402Drive, StepDoesNotAllocate) {
  SimDrive sim;
  Cia402Drive drive;
  std::uint64_t now = 0;
  drive.setTarget(T::OperationEnabled, now);
  test::AllocGuard guard;
  for (int i = 0; i < 100; ++i) {
    const auto o = drive.step(sim.statusword(), sim.position, 0, now);
    sim.apply(o.controlword, o.targetPosition);
    now += 2'000'000;
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace mimetic::hal::canopen
