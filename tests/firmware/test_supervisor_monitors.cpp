// The monitors: the nominal input raises nothing; each row of the reaction table raised on its
// own, with its documented reaction and mask; debouncing; configuration validation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "alloc_guard.hpp"
#include "mimetic/firmware/supervisor/monitors.hpp"

namespace sv = mimetic::firmware::supervisor;
using sv::AlarmCode;
using sv::Reaction;

namespace {

// A healthy robot in Interaction: 6 drives and joints, live mocap, 20 usable markers.
sv::MonitorInputs nominal() {
  sv::MonitorInputs in;
  in.driveCount = 6;
  in.jointCount = 6;
  for (std::size_t j = 0; j < in.jointCount; ++j) {
    in.q[j] = 0.1 * static_cast<double>(j) - 0.2;
    in.qd[j] = 0.5;
    in.qMin[j] = -1.0;
    in.qMax[j] = 1.0;
    in.qdMax[j] = 2.0;
  }
  in.mocapAgeMs = 8.0;
  in.markersUsable = 20;
  in.dampingAgeMs = 40.0;
  in.staleFeedbackCycles[0] = 1;  // one missed PDO is normal
  in.markersInUse = true;
  in.ftInUse = true;
  return in;
}

struct Case {
  const char* name;
  std::function<void(sv::MonitorInputs&)> mutate;
  int ticks;  ///< consecutive ticks needed (debounce); fewer must raise nothing
  AlarmCode code;
  Reaction reaction;
  std::uint64_t mask;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class MonitorRow : public testing::TestWithParam<Case> {};

}  // namespace

TEST(Monitors, NominalInputRaisesNothing) {
  const sv::MonitorConfig config;
  ASSERT_EQ(sv::validate(config), nullptr);
  sv::MonitorState state;
  const auto in = nominal();
  for (int t = 0; t < 1000; ++t) {
    const auto alarms = sv::evaluateMonitors(config, in, state);
    ASSERT_FALSE(alarms.any()) << "tick " << t << ": " << sv::toString(alarms.worstCode());
    EXPECT_EQ(alarms.worst(), Reaction::None);
  }
}

TEST_P(MonitorRow, RaisesExactlyThisAlarmWithItsReaction) {
  const Case& c = GetParam();
  const sv::MonitorConfig config;
  sv::MonitorState state;
  auto in = nominal();
  c.mutate(in);
  for (int t = 1; t < c.ticks; ++t) {
    EXPECT_FALSE(sv::evaluateMonitors(config, in, state).any()) << "debounce: tick " << t;
  }
  const auto alarms = sv::evaluateMonitors(config, in, state);
  ASSERT_EQ(alarms.count(), 1U) << "raised mask " << alarms.raisedMask();
  ASSERT_TRUE(alarms.has(c.code));
  EXPECT_EQ(alarms.get(c.code).code, c.code);
  EXPECT_EQ(alarms.get(c.code).reaction, c.reaction);
  EXPECT_EQ(alarms.get(c.code).mask, c.mask);
  EXPECT_EQ(alarms.worst(), c.reaction);
  EXPECT_EQ(alarms.worstCode(), c.code);
  // The alarm persists while the condition does (no latching, no re-debouncing).
  EXPECT_TRUE(sv::evaluateMonitors(config, in, state).has(c.code));
  // And clears with the nominal input (debounced alarms reset their count).
  EXPECT_FALSE(sv::evaluateMonitors(config, nominal(), state).any());
  if (c.ticks > 1) {
    for (int t = 1; t < c.ticks; ++t) {
      EXPECT_FALSE(sv::evaluateMonitors(config, in, state).any()) << "re-debounce: tick " << t;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    ReactionTable, MonitorRow,
    testing::Values(Case{"DriveFault", [](auto& in) { in.driveFaultMask = 0b100; }, 1,
                         AlarmCode::DriveFault, Reaction::Fault, 0b100},
                    Case{"DriveEmcy", [](auto& in) { in.emcyMask = 0b10; }, 1, AlarmCode::DriveEmcy,
                         Reaction::Warn, 0b10},
                    Case{"HeartbeatLost", [](auto& in) { in.heartbeatLostMask = 0b1; }, 1,
                         AlarmCode::HeartbeatLost, Reaction::Fault, 0b1},
                    Case{"StaleFeedback", [](auto& in) { in.staleFeedbackCycles[3] = 3; }, 1,
                         AlarmCode::StaleFeedback, Reaction::Fault, 0b1000},
                    Case{"FtSaturatedInUse", [](auto& in) { in.ftSaturated[0] = true; }, 2,
                         AlarmCode::FtSaturated, Reaction::SafeStop, 0b1},
                    Case{"FtSaturatedNotInUse",
                         [](auto& in) {
                           in.ftSaturated[1] = true;
                           in.ftInUse = false;
                         },
                         2, AlarmCode::FtSaturated, Reaction::Warn, 0b10},
                    Case{"FtSilentInUse", [](auto& in) { in.ftSilent[1] = true; }, 5,
                         AlarmCode::FtSilent, Reaction::SafeStop, 0b10},
                    Case{"FtSilentNotInUse",
                         [](auto& in) {
                           in.ftSilent[0] = true;
                           in.ftInUse = false;
                         },
                         5, AlarmCode::FtSilent, Reaction::Warn, 0b1},
                    Case{"MocapDegraded", [](auto& in) { in.mocapAgeMs = 50.0; }, 1,
                         AlarmCode::MocapDegraded, Reaction::Degrade, 0},
                    Case{"MocapLost", [](auto& in) { in.mocapAgeMs = 250.0; }, 1,
                         AlarmCode::MocapLost, Reaction::SafeStop, 0},
                    Case{"MocapAgeNotANumber",
                         [](auto& in) { in.mocapAgeMs = std::numeric_limits<double>::quiet_NaN(); },
                         1, AlarmCode::MocapLost, Reaction::SafeStop, 0},
                    Case{"MarkersExcluded",
                         [](auto& in) {
                           in.markerExcludedMask = 0b101;
                           in.markersUsable = 18;
                         },
                         1, AlarmCode::MarkersExcluded, Reaction::Degrade, 0b101},
                    Case{"TooFewMarkers", [](auto& in) { in.markersUsable = 5; }, 25,
                         AlarmCode::TooFewMarkers, Reaction::SafeStop, 0},
                    Case{"LoopOverrun", [](auto& in) { in.loopOverrunFault = true; }, 1,
                         AlarmCode::LoopOverrun, Reaction::Fault, 0},
                    Case{"DampingStale", [](auto& in) { in.dampingAgeMs = 200.0; }, 1,
                         AlarmCode::DampingStale, Reaction::Degrade, 0},
                    Case{"JointNearLimit", [](auto& in) { in.q[2] = 0.97; }, 1,
                         AlarmCode::JointNearLimit, Reaction::Warn, 0b100},
                    Case{"JointNearLowerLimit", [](auto& in) { in.q[5] = -0.96; }, 1,
                         AlarmCode::JointNearLimit, Reaction::Warn, 0b100000},
                    Case{"JointBeyondLimit", [](auto& in) { in.q[2] = 1.2; }, 2,
                         AlarmCode::JointBeyondLimit, Reaction::SafeStop, 0b100},
                    Case{"JointOverspeed", [](auto& in) { in.qd[1] = -2.5; }, 3,
                         AlarmCode::JointOverspeed, Reaction::SafeStop, 0b10},
                    Case{"InvalidJointPosition",
                         [](auto& in) { in.q[0] = std::numeric_limits<double>::quiet_NaN(); }, 1,
                         AlarmCode::InvalidFeedback, Reaction::Fault, 0b1},
                    Case{"InvalidJointLimits",
                         [](auto& in) {
                           in.qMin[4] = 0.5;
                           in.qMax[4] = -0.5;
                         },
                         1, AlarmCode::InvalidFeedback, Reaction::Fault, 0b10000},
                    Case{"InvalidVelocityLimit", [](auto& in) { in.qdMax[3] = 0.0; }, 1,
                         AlarmCode::InvalidFeedback, Reaction::Fault, 0b1000},
                    Case{"TooManyJoints", [](auto& in) { in.jointCount = sv::kMaxJoints + 1; }, 1,
                         AlarmCode::InvalidFeedback, Reaction::Fault, 0},
                    Case{"TooManyDrives", [](auto& in) { in.driveCount = sv::kMaxDrives + 1; }, 1,
                         AlarmCode::InvalidFeedback, Reaction::Fault, 0}),
    [](const testing::TestParamInfo<Case>& p) { return std::string(p.param.name); });

TEST(Monitors, MarkerMonitorsAreSilentWhenNoControllerUsesMarkers) {
  const sv::MonitorConfig config;
  sv::MonitorState state;
  auto in = nominal();
  in.markersInUse = false;
  in.mocapAgeMs = 1e9;
  in.markersUsable = 0;
  in.markerExcludedMask = ~0ULL;
  in.dampingAgeMs = 1e9;
  for (int t = 0; t < 100; ++t) EXPECT_FALSE(sv::evaluateMonitors(config, in, state).any());
}

TEST(Monitors, DriveBitsBeyondTheDriveCountAreIgnored) {
  const sv::MonitorConfig config;
  sv::MonitorState state;
  auto in = nominal();
  in.driveFaultMask = 1U << 10;  // only 6 drives
  in.heartbeatLostMask = 1U << 31;
  in.staleFeedbackCycles[20] = 100;
  EXPECT_FALSE(sv::evaluateMonitors(config, in, state).any());
}

TEST(Monitors, ASingleGlitchSampleBetweenGoodOnesNeverTrips) {
  const sv::MonitorConfig config;
  sv::MonitorState state;
  for (int t = 0; t < 200; ++t) {
    auto in = nominal();
    if (t % 2 == 0) {
      in.q[1] = 1.5;   // beyond the limit every other sample
      in.qd[2] = 9.0;  // overspeed every other sample
      in.ftSaturated[0] = true;
      in.ftSilent[1] = true;
      in.markersUsable = 2;
    }
    EXPECT_FALSE(sv::evaluateMonitors(config, in, state).any()) << t;
  }
}

TEST(Monitors, SeveralAlarmsAtOnceReportTheWorst) {
  const sv::MonitorConfig config;
  sv::MonitorState state;
  auto in = nominal();
  in.emcyMask = 1;           // Warn
  in.mocapAgeMs = 50.0;      // Degrade
  in.heartbeatLostMask = 2;  // Fault
  const auto a = sv::evaluateMonitors(config, in, state);
  EXPECT_EQ(a.count(), 3U);
  EXPECT_EQ(a.worst(), Reaction::Fault);
  EXPECT_EQ(a.worstCode(), AlarmCode::HeartbeatLost);
}

TEST(Monitors, RaisingTwiceMergesMaskAndKeepsTheWorseReaction) {
  sv::Alarms a;
  a.raise(AlarmCode::FtSilent, Reaction::Warn, 1);
  a.raise(AlarmCode::FtSilent, Reaction::SafeStop, 2);
  a.raise(AlarmCode::FtSilent, Reaction::Degrade, 0);
  EXPECT_EQ(a.count(), 1U);
  EXPECT_EQ(a.get(AlarmCode::FtSilent).mask, 3U);
  EXPECT_EQ(a.get(AlarmCode::FtSilent).reaction, Reaction::SafeStop);
}

TEST(Monitors, StateResetForgetsDebounceCounts) {
  const sv::MonitorConfig config;
  sv::MonitorState state;
  auto in = nominal();
  in.qd[0] = 5.0;
  EXPECT_FALSE(sv::evaluateMonitors(config, in, state).any());
  EXPECT_FALSE(sv::evaluateMonitors(config, in, state).any());
  state.reset();
  EXPECT_FALSE(sv::evaluateMonitors(config, in, state).any());
  EXPECT_FALSE(sv::evaluateMonitors(config, in, state).any());
  EXPECT_TRUE(sv::evaluateMonitors(config, in, state).has(AlarmCode::JointOverspeed));
}

TEST(Monitors, EvaluateIsAllocationFree) {
  const sv::MonitorConfig config;
  sv::MonitorState state;
  auto in = nominal();
  in.jointCount = sv::kMaxJoints;
  in.driveCount = sv::kMaxDrives;
  for (std::size_t j = 0; j < sv::kMaxJoints; ++j) {
    in.qMin[j] = -1.0;
    in.qMax[j] = 1.0;
    in.qdMax[j] = 1.0;
    in.qd[j] = j % 3 == 0 ? 3.0 : 0.0;
  }
  in.driveFaultMask = 0xF0F0F0F0U;
  in.mocapAgeMs = 500.0;
  mimetic::test::AllocGuard guard;
  std::size_t raised = 0;
  for (int t = 0; t < 100; ++t) raised += sv::evaluateMonitors(config, in, state).count();
  EXPECT_EQ(guard.allocations(), 0U);
  EXPECT_GT(raised, 0U);
}

TEST(Monitors, AlarmCodesHaveNames) {
  for (std::size_t i = 0; i < sv::kAlarmCodeCount; ++i) {
    EXPECT_STRNE(sv::toString(static_cast<AlarmCode>(i)), "?") << i;
  }
}

// One test per validation branch: each names its field.
TEST(MonitorConfig, EveryInvalidFieldIsNamed) {
  struct Bad {
    std::function<void(sv::MonitorConfig&)> mutate;
    const char* field;
  };
  const Bad cases[] = {
      {[](auto& c) { c.mocapDegradeMs = 0.0; }, "mocapDegradeMs"},
      {[](auto& c) { c.mocapDegradeMs = std::nan(""); }, "mocapDegradeMs"},
      {[](auto& c) { c.mocapLossLimitMs = 10.0; }, "mocapLossLimitMs"},
      {[](auto& c) { c.mocapLossLimitMs = INFINITY; }, "mocapLossLimitMs"},
      {[](auto& c) { c.staleDampingLimitMs = -1.0; }, "staleDampingLimitMs"},
      {[](auto& c) { c.staleFeedbackCycles = 0; }, "staleFeedbackCycles"},
      {[](auto& c) { c.jointLimitMarginRad = -0.1; }, "jointLimitMarginRad"},
      {[](auto& c) { c.velocityLimitFactor = 0.0; }, "velocityLimitFactor"},
      {[](auto& c) { c.minUsableMarkers = 65; }, "minUsableMarkers"},
      {[](auto& c) { c.jointLimitDebounceTicks = 0; }, "jointLimitDebounceTicks"},
      {[](auto& c) { c.velocityDebounceTicks = 0; }, "velocityDebounceTicks"},
      {[](auto& c) { c.ftSaturatedDebounceTicks = 0; }, "ftSaturatedDebounceTicks"},
      {[](auto& c) { c.ftSilentDebounceTicks = 0; }, "ftSilentDebounceTicks"},
      {[](auto& c) { c.markerDebounceTicks = 0; }, "markerDebounceTicks"},
  };
  for (const auto& bad : cases) {
    sv::MonitorConfig c;
    bad.mutate(c);
    const char* error = sv::validate(c);
    ASSERT_NE(error, nullptr) << bad.field;
    EXPECT_EQ(std::string(error).rfind(bad.field, 0), 0U) << error;
  }
}
