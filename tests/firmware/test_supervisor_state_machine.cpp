// The supervisor state machine: every row of the transition table, every guard of every row,
// every (state, event) pair outside the table, a realistic session, the commands per state and
// the lock-free transition log.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <bit>
#include <thread>
#include <vector>

#include "alloc_guard.hpp"
#include "mimetic/firmware/supervisor/monitors.hpp"
#include "mimetic/firmware/supervisor/supervisor.hpp"

namespace sv = mimetic::firmware::supervisor;
using sv::Condition;
using sv::Event;
using sv::EventType;
using sv::OutcomeKind;
using sv::Reaction;
using sv::State;

namespace {

sv::Guards allTrue() {
  sv::Guards g;
  g.shellArmed = g.drivesEnabled = g.alarmsClear = g.mocapFresh = g.primitivesReady =
      g.faultsCleared = g.estopReleased = true;
  return g;
}

sv::Guards without(Condition c) {
  sv::Guards g = allTrue();
  switch (c) {
    case Condition::None:
      break;
    case Condition::ShellArmed:
      g.shellArmed = false;
      break;
    case Condition::DrivesEnabled:
      g.drivesEnabled = false;
      break;
    case Condition::AlarmsClear:
      g.alarmsClear = false;
      break;
    case Condition::MocapFresh:
      g.mocapFresh = false;
      break;
    case Condition::PrimitivesReady:
      g.primitivesReady = false;
      break;
    case Condition::FaultsCleared:
      g.faultsCleared = false;
      break;
    case Condition::EstopReleased:
      g.estopReleased = false;
      break;
  }
  return g;
}

Event eventOf(const sv::Transition& row) {
  return Event{row.event, row.severity, 0};
}

// Every distinct event the table can be asked about: each type, and Alarm at every severity.
std::vector<Event> allEvents() {
  std::vector<Event> events;
  for (std::size_t t = 0; t < sv::kEventTypeCount; ++t) {
    const auto type = static_cast<EventType>(t);
    if (type != EventType::Alarm) {
      events.push_back(Event::of(type));
      continue;
    }
    for (std::uint8_t s = 0; s < sv::kReactionCount; ++s) {
      events.push_back(Event::alarm(static_cast<Reaction>(s)));
    }
  }
  return events;
}

// Shortest event path from Boot to `target` through the table (BFS), replayed with every guard
// true. Returns false if the state is unreachable.
bool driveTo(sv::Supervisor& s, State target) {
  std::array<int, sv::kStateCount> viaRow{};
  viaRow.fill(-2);
  viaRow[static_cast<std::size_t>(State::Boot)] = -1;
  std::vector<State> queue{State::Boot};
  for (std::size_t head = 0; head < queue.size(); ++head) {
    for (std::size_t r = 0; r < sv::kTransitions.size(); ++r) {
      const auto& row = sv::kTransitions[r];
      if (row.from != queue[head] || viaRow[static_cast<std::size_t>(row.to)] != -2) continue;
      viaRow[static_cast<std::size_t>(row.to)] = static_cast<int>(r);
      queue.push_back(row.to);
    }
  }
  if (viaRow[static_cast<std::size_t>(target)] == -2) return false;
  std::vector<int> path;
  for (State at = target; viaRow[static_cast<std::size_t>(at)] >= 0;) {
    const int r = viaRow[static_cast<std::size_t>(at)];
    path.insert(path.begin(), r);
    at = sv::kTransitions[static_cast<std::size_t>(r)].from;
  }
  std::uint64_t tick = 1;
  for (const int r : path) {
    const auto o =
        s.handle(eventOf(sv::kTransitions[static_cast<std::size_t>(r)]), allTrue(), tick++);
    if (o.kind != OutcomeKind::Transitioned) return false;
  }
  return s.state() == target;
}

sv::LogEntry lastEntry(const sv::Supervisor& s) {
  sv::LogEntry e;
  EXPECT_GT(s.log().written(), 0U);
  EXPECT_TRUE(s.log().read(s.log().written() - 1, e));
  return e;
}

}  // namespace

TEST(SupervisorTable, EveryStateIsReachableFromBoot) {
  for (std::size_t i = 0; i < sv::kStateCount; ++i) {
    sv::Supervisor s;
    EXPECT_TRUE(driveTo(s, static_cast<State>(i))) << sv::toString(static_cast<State>(i));
  }
}

TEST(SupervisorTable, EveryRowTransitionsAndIsLogged) {
  for (std::size_t r = 0; r < sv::kTransitions.size(); ++r) {
    const auto& row = sv::kTransitions[r];
    SCOPED_TRACE(testing::Message() << "row " << r << ": " << sv::toString(row.from) << " --"
                                    << sv::toString(row.event) << "--> " << sv::toString(row.to));
    sv::Supervisor s;
    ASSERT_TRUE(driveTo(s, row.from));
    const std::uint64_t before = s.log().written();
    const auto o = s.handle(eventOf(row), allTrue(), 5000 + r);
    EXPECT_EQ(o.kind, OutcomeKind::Transitioned);
    EXPECT_EQ(o.from, row.from);
    EXPECT_EQ(o.to, row.to);
    EXPECT_EQ(o.row, static_cast<int>(r));
    EXPECT_EQ(o.failed, Condition::None);
    EXPECT_STREQ(o.why, row.why);
    EXPECT_EQ(s.state(), row.to);
    EXPECT_EQ(s.enteredAt(), 5000 + r);
    ASSERT_EQ(s.log().written(), before + 1);
    const auto e = lastEntry(s);
    EXPECT_EQ(e.tick, 5000 + r);
    EXPECT_EQ(e.from, row.from);
    EXPECT_EQ(e.to, row.to);
    EXPECT_EQ(e.event.type, row.event);
    EXPECT_EQ(e.event.severity, row.severity);
    EXPECT_EQ(e.kind, OutcomeKind::Transitioned);
    EXPECT_EQ(e.row, static_cast<int>(r));
    EXPECT_STREQ(e.why(), row.why);
  }
}

TEST(SupervisorTable, EveryGuardConditionOfEveryRowRejects) {
  int rejections = 0;
  for (std::size_t r = 0; r < sv::kTransitions.size(); ++r) {
    const auto& row = sv::kTransitions[r];
    for (std::size_t c = 1; c < sv::kConditionCount; ++c) {
      const auto cond = static_cast<Condition>(c);
      if (!sv::contains(row.guard, cond)) continue;
      SCOPED_TRACE(testing::Message() << "row " << r << " without " << sv::toString(cond));
      sv::Supervisor s;
      ASSERT_TRUE(driveTo(s, row.from));
      const std::uint64_t before = s.log().written();
      const auto o = s.handle(eventOf(row), without(cond), 77);
      EXPECT_EQ(o.kind, OutcomeKind::Rejected);
      EXPECT_EQ(o.failed, cond);
      EXPECT_EQ(o.row, static_cast<int>(r));
      EXPECT_EQ(o.to, row.from);
      EXPECT_STREQ(o.why, sv::failureText(cond));
      EXPECT_EQ(s.state(), row.from);
      ASSERT_EQ(s.log().written(), before + 1);  // refusals are logged
      const auto e = lastEntry(s);
      EXPECT_EQ(e.kind, OutcomeKind::Rejected);
      EXPECT_EQ(e.failed, cond);
      EXPECT_EQ(e.from, row.from);
      EXPECT_EQ(e.to, row.from);
      EXPECT_STREQ(e.why(), sv::failureText(cond));
      ++rejections;
    }
  }
  // One rejection per condition of every guard.
  int expected = 0;
  for (const auto& row : sv::kTransitions) expected += std::popcount(row.guard);
  EXPECT_EQ(rejections, expected);
  EXPECT_GT(rejections, 15);
}

TEST(SupervisorTable, FirstFailingConditionInEnumOrderIsReported) {
  sv::Supervisor s;
  ASSERT_TRUE(driveTo(s, State::Idle));
  sv::Guards g = allTrue();
  g.primitivesReady = false;
  g.mocapFresh = false;
  g.alarmsClear = false;
  const auto o = s.handle(Event::of(EventType::RequestInteraction), g, 9);
  EXPECT_EQ(o.kind, OutcomeKind::Rejected);
  EXPECT_EQ(o.failed, Condition::AlarmsClear);
}

// Ignored events are counted, not logged: they are routine (the daemon repeats an active alarm
// every tick) and would evict the transitions the black box needs.
TEST(SupervisorTable, EveryPairOutsideTheTableIsIgnoredAndNotLogged) {
  const auto events = allEvents();
  int ignoredPairs = 0;
  for (std::size_t i = 0; i < sv::kStateCount; ++i) {
    const auto state = static_cast<State>(i);
    for (const Event& ev : events) {
      if (sv::findRow(state, ev) >= 0) continue;
      SCOPED_TRACE(testing::Message() << sv::toString(state) << " + " << sv::toString(ev.type)
                                      << "(" << sv::toString(ev.severity) << ")");
      sv::Supervisor s;
      ASSERT_TRUE(driveTo(s, state));
      const std::uint64_t logged = s.log().written();
      const std::uint64_t ignored = s.ignoredEvents();
      const auto o = s.handle(ev, allTrue(), 42);
      EXPECT_EQ(o.kind, OutcomeKind::Ignored);
      EXPECT_EQ(o.row, -1);
      EXPECT_EQ(o.from, state);
      EXPECT_EQ(o.to, state);
      EXPECT_EQ(s.state(), state);
      EXPECT_EQ(s.log().written(), logged);
      EXPECT_EQ(s.ignoredEvents(), ignored + 1);
      ++ignoredPairs;
    }
  }
  EXPECT_EQ(ignoredPairs + static_cast<int>(sv::kTransitions.size()),
            static_cast<int>(sv::kStateCount * events.size()));
}

TEST(SupervisorTable, WarnAndDegradeAlarmsNeverChangeState) {
  for (std::size_t i = 0; i < sv::kStateCount; ++i) {
    const auto state = static_cast<State>(i);
    EXPECT_EQ(sv::findRow(state, Event::alarm(Reaction::Warn)), -1);
    EXPECT_EQ(sv::findRow(state, Event::alarm(Reaction::Degrade)), -1);
    EXPECT_EQ(sv::findRow(state, Event::alarm(Reaction::None)), -1);
  }
}

TEST(SupervisorTable, EveryStateWithDrivesEnabledStopsOnEstopAndFaultAlarm) {
  for (std::size_t i = 0; i < sv::kStateCount; ++i) {
    const auto state = static_cast<State>(i);
    if (!sv::commandsFor(state).drivesEnabled || state == State::Stopping) continue;
    SCOPED_TRACE(sv::toString(state));
    for (const Event ev : {Event::of(EventType::Estop), Event::alarm(Reaction::Fault)}) {
      const int r = sv::findRow(state, ev);
      ASSERT_GE(r, 0);
      EXPECT_EQ(sv::kTransitions[static_cast<std::size_t>(r)].to, State::Stopping);
      EXPECT_EQ(sv::kTransitions[static_cast<std::size_t>(r)].guard, sv::kNoGuard);
    }
  }
}

TEST(SupervisorCommands, StatesCommandWhatTheHeaderSays) {
  using sv::Controller;
  for (std::size_t i = 0; i < sv::kStateCount; ++i) {
    const auto& c = sv::commandsFor(static_cast<State>(i));
    // A controller runs exactly when the drives are enabled.
    EXPECT_EQ(c.drivesEnabled, c.controller != Controller::None) << i;
  }
  EXPECT_FALSE(sv::commandsFor(State::Boot).drivesEnabled);
  EXPECT_FALSE(sv::commandsFor(State::Configuring).drivesEnabled);
  EXPECT_FALSE(sv::commandsFor(State::Fault).drivesEnabled);
  EXPECT_EQ(sv::commandsFor(State::Homing).controller, Controller::HomingTrajectory);
  EXPECT_EQ(sv::commandsFor(State::Idle).controller, Controller::HoldPosition);
  EXPECT_EQ(sv::commandsFor(State::Imitation).controller, Controller::MarkerImitation);
  EXPECT_TRUE(sv::commandsFor(State::Imitation).usesMarkers);
  EXPECT_FALSE(sv::commandsFor(State::Imitation).softImpedance);
  EXPECT_EQ(sv::commandsFor(State::Interaction).controller, Controller::Interaction);
  EXPECT_TRUE(sv::commandsFor(State::Interaction).softImpedance);
  EXPECT_TRUE(sv::commandsFor(State::Interaction).usesForceTorque);
  EXPECT_TRUE(sv::commandsFor(State::Teaching).recordDemonstrations);
  EXPECT_TRUE(sv::commandsFor(State::Teaching).softImpedance);
  for (const State s : {State::SafeStop, State::Stopping}) {
    EXPECT_EQ(sv::commandsFor(s).controller, Controller::CompliantHold);
    EXPECT_TRUE(sv::commandsFor(s).softImpedance);
    EXPECT_TRUE(sv::commandsFor(s).drivesEnabled);
    EXPECT_FALSE(sv::commandsFor(s).usesMarkers);
  }
}

TEST(SupervisorSequence, BootToInteractionAlarmSafeStopResetHomingIdle) {
  sv::Supervisor s;
  EXPECT_EQ(s.state(), State::Boot);
  EXPECT_FALSE(s.commands().drivesEnabled);
  sv::Guards g;  // nothing holds yet
  g.estopReleased = true;
  std::uint64_t tick = 0;

  EXPECT_EQ(s.handle(Event::of(EventType::BootDone), g, tick += 10).to, State::Configuring);
  // The configure step reports done before the drives report Operation enabled: refused.
  auto o = s.handle(Event::of(EventType::DrivesConfigured), g, tick += 10);
  EXPECT_EQ(o.kind, OutcomeKind::Rejected);
  EXPECT_EQ(o.failed, Condition::DrivesEnabled);
  g.drivesEnabled = true;
  g.alarmsClear = g.faultsCleared = true;
  EXPECT_EQ(s.handle(Event::of(EventType::DrivesConfigured), g, tick += 10).to, State::Homing);
  EXPECT_EQ(s.commands().controller, sv::Controller::HomingTrajectory);
  EXPECT_EQ(s.handle(Event::of(EventType::HomingDone), g, tick += 500).to, State::Idle);

  // Operator asks for interaction: not armed, then no mocap, then no primitives, then ok.
  o = s.handle(Event::of(EventType::RequestInteraction), g, tick += 10);
  EXPECT_EQ(o.failed, Condition::ShellArmed);
  g.shellArmed = true;
  o = s.handle(Event::of(EventType::RequestInteraction), g, tick += 10);
  EXPECT_EQ(o.failed, Condition::MocapFresh);
  g.mocapFresh = true;
  o = s.handle(Event::of(EventType::RequestInteraction), g, tick += 10);
  EXPECT_EQ(o.failed, Condition::PrimitivesReady);
  g.primitivesReady = true;
  EXPECT_EQ(s.handle(Event::of(EventType::RequestInteraction), g, tick += 10).to,
            State::Interaction);
  EXPECT_TRUE(s.commands().softImpedance);

  // Mocap lost: a Degrade alarm first (ignored), then the SafeStop alarm, repeated each tick.
  const auto mocapLost = static_cast<std::uint8_t>(sv::AlarmCode::MocapLost);
  EXPECT_EQ(s.handle(Event::alarm(Reaction::Degrade, 6), g, tick += 1).kind, OutcomeKind::Ignored);
  g.alarmsClear = false;
  g.mocapFresh = false;
  const std::uint64_t alarmTick = tick += 50;
  EXPECT_EQ(s.handle(Event::alarm(Reaction::SafeStop, mocapLost), g, alarmTick).to,
            State::SafeStop);
  EXPECT_EQ(s.handle(Event::alarm(Reaction::SafeStop, mocapLost), g, tick += 1).kind,
            OutcomeKind::Ignored);
  EXPECT_EQ(s.commands().controller, sv::Controller::CompliantHold);
  o = s.handle(Event::of(EventType::Reset), g, tick += 100);
  EXPECT_EQ(o.failed, Condition::AlarmsClear);
  g.alarmsClear = true;  // SafeStop does not use markers: the mocap alarm clears
  EXPECT_EQ(s.handle(Event::of(EventType::Reset), g, tick += 10).to, State::Homing);
  EXPECT_EQ(s.handle(Event::of(EventType::HomingDone), g, tick += 500).to, State::Idle);

  // The log tells the story, oldest first.
  struct Expect {
    State from, to;
    EventType event;
    OutcomeKind kind;
  };
  const std::array<Expect, 12> story{{
      {State::Boot, State::Configuring, EventType::BootDone, OutcomeKind::Transitioned},
      {State::Configuring, State::Configuring, EventType::DrivesConfigured, OutcomeKind::Rejected},
      {State::Configuring, State::Homing, EventType::DrivesConfigured, OutcomeKind::Transitioned},
      {State::Homing, State::Idle, EventType::HomingDone, OutcomeKind::Transitioned},
      {State::Idle, State::Idle, EventType::RequestInteraction, OutcomeKind::Rejected},
      {State::Idle, State::Idle, EventType::RequestInteraction, OutcomeKind::Rejected},
      {State::Idle, State::Idle, EventType::RequestInteraction, OutcomeKind::Rejected},
      {State::Idle, State::Interaction, EventType::RequestInteraction, OutcomeKind::Transitioned},
      {State::Interaction, State::SafeStop, EventType::Alarm, OutcomeKind::Transitioned},
      {State::SafeStop, State::SafeStop, EventType::Reset, OutcomeKind::Rejected},
      {State::SafeStop, State::Homing, EventType::Reset, OutcomeKind::Transitioned},
      {State::Homing, State::Idle, EventType::HomingDone, OutcomeKind::Transitioned},
  }};
  ASSERT_EQ(s.log().written(), story.size());
  EXPECT_EQ(s.ignoredEvents(), 2U);
  for (std::size_t i = 0; i < story.size(); ++i) {
    sv::LogEntry e;
    ASSERT_TRUE(s.log().read(i, e));
    EXPECT_EQ(e.from, story[i].from) << i;
    EXPECT_EQ(e.to, story[i].to) << i;
    EXPECT_EQ(e.event.type, story[i].event) << i;
    EXPECT_EQ(e.kind, story[i].kind) << i;
  }
  sv::LogEntry alarm;
  ASSERT_TRUE(s.log().read(8, alarm));
  EXPECT_EQ(alarm.tick, alarmTick);
  EXPECT_EQ(alarm.event.severity, Reaction::SafeStop);
  EXPECT_EQ(alarm.event.alarmCode, mocapLost);
}

TEST(SupervisorSequence, FaultPathStopsThenDisablesAndNeedsClearedFaults) {
  sv::Supervisor s;
  ASSERT_TRUE(driveTo(s, State::Imitation));
  sv::Guards g = allTrue();
  g.faultsCleared = g.alarmsClear = false;
  EXPECT_EQ(s.handle(Event::alarm(Reaction::Fault), g, 100).to, State::Stopping);
  EXPECT_TRUE(s.commands().drivesEnabled);  // the controlled stop needs them
  EXPECT_EQ(s.handle(Event::of(EventType::Estop), g, 101).kind, OutcomeKind::Ignored);
  EXPECT_EQ(s.handle(Event::of(EventType::Reset), g, 102).kind, OutcomeKind::Ignored);
  EXPECT_EQ(s.handle(Event::of(EventType::ControlledStopDone), g, 400).to, State::Fault);
  EXPECT_FALSE(s.commands().drivesEnabled);
  EXPECT_EQ(s.handle(Event::of(EventType::Reset), g, 500).failed, Condition::FaultsCleared);
  g.faultsCleared = true;
  g.estopReleased = false;
  EXPECT_EQ(s.handle(Event::of(EventType::Reset), g, 501).failed, Condition::EstopReleased);
  g.estopReleased = true;
  EXPECT_EQ(s.handle(Event::of(EventType::Reset), g, 502).to, State::Configuring);
}

TEST(SupervisorSequence, MonitorHelpersFeedTheGuardsAndTheAlarmEvent) {
  sv::Alarms a;
  EXPECT_TRUE(sv::alarmsClear(a));
  EXPECT_TRUE(sv::faultsCleared(a));
  a.raise(sv::AlarmCode::DriveEmcy, Reaction::Warn);
  a.raise(sv::AlarmCode::JointOverspeed, Reaction::SafeStop, 4);
  EXPECT_FALSE(sv::alarmsClear(a));
  EXPECT_TRUE(sv::faultsCleared(a));
  const Event ev = sv::alarmEvent(a);
  EXPECT_EQ(ev.type, EventType::Alarm);
  EXPECT_EQ(ev.severity, Reaction::SafeStop);
  EXPECT_EQ(ev.alarmCode, static_cast<std::uint8_t>(sv::AlarmCode::JointOverspeed));
  a.raise(sv::AlarmCode::HeartbeatLost, Reaction::Fault, 1);
  EXPECT_FALSE(sv::faultsCleared(a));
  EXPECT_EQ(sv::alarmEvent(a).severity, Reaction::Fault);
}

TEST(SupervisorSequence, HandleIsAllocationFree) {
  sv::Supervisor s;
  const auto events = allEvents();
  mimetic::test::AllocGuard guard;
  std::uint64_t tick = 0;
  for (int round = 0; round < 20; ++round) {
    for (const Event& ev : events) {
      (void)s.handle(ev, allTrue(), ++tick);
      (void)s.commands();
    }
  }
  EXPECT_EQ(guard.allocations(), 0U);
  EXPECT_GT(s.log().written(), 20U);
}

TEST(TransitionLog, RingKeepsTheNewestAndRefusesOverwrittenOrUnwritten) {
  sv::TransitionLog log;
  sv::LogEntry e;
  EXPECT_EQ(log.size(), 0U);
  EXPECT_FALSE(log.read(0, e));
  const std::size_t total = sv::TransitionLog::kCapacity + 44;
  for (std::size_t i = 0; i < total; ++i) {
    sv::LogEntry in;
    in.tick = 1000 + i;
    in.from = static_cast<State>(i % sv::kStateCount);
    in.to = static_cast<State>((i + 1) % sv::kStateCount);
    in.event = Event::alarm(Reaction::Fault, static_cast<std::uint8_t>(i & 0xFF));
    in.kind = OutcomeKind::Rejected;
    in.failed = Condition::EstopReleased;
    in.row = static_cast<std::int16_t>(i % sv::kTransitions.size());
    log.append(in);
  }
  EXPECT_EQ(log.written(), total);
  EXPECT_EQ(log.size(), sv::TransitionLog::kCapacity);
  EXPECT_EQ(log.oldest(), 44U);
  EXPECT_FALSE(log.read(43, e));     // overwritten
  EXPECT_FALSE(log.read(total, e));  // not yet written
  ASSERT_TRUE(log.read(44, e));
  EXPECT_EQ(e.tick, 1044U);
  EXPECT_EQ(e.from, static_cast<State>(44 % sv::kStateCount));
  EXPECT_EQ(e.to, static_cast<State>(45 % sv::kStateCount));
  EXPECT_EQ(e.event.alarmCode, 44U);
  EXPECT_EQ(e.failed, Condition::EstopReleased);
  EXPECT_EQ(e.row, static_cast<int>(44 % sv::kTransitions.size()));
  EXPECT_STREQ(e.why(), sv::failureText(Condition::EstopReleased));
  ASSERT_TRUE(log.read(total - 1, e));
  EXPECT_EQ(e.tick, 1000 + total - 1);
}

// One writer at full speed, one reader: every entry read is internally consistent (its fields
// were all written for the same sequence number), never torn.
TEST(TransitionLog, ConcurrentReaderNeverSeesATornEntry) {
  sv::TransitionLog log;
  constexpr std::uint64_t kEntries = 200000;
  std::atomic<bool> done{false};
  std::uint64_t consistent = 0;
  std::uint64_t torn = 0;
  std::atomic<bool> started{false};
  std::thread reader([&] {
    sv::LogEntry e;
    const auto pass = [&] {
      const std::uint64_t n = log.written();
      for (std::uint64_t k = n > 8 ? n - 8 : 0; k < n; ++k) {
        if (!log.read(k, e)) continue;
        const bool ok = e.tick == k && e.event.alarmCode == (k & 0xFF) &&
                        e.from == static_cast<State>(k % sv::kStateCount) &&
                        e.row == static_cast<int>(k % 100);
        ok ? ++consistent : ++torn;
      }
    };
    started.store(true, std::memory_order_release);
    while (!done.load(std::memory_order_acquire)) pass();
    pass();  // quiescent: every retained entry reads
  });
  while (!started.load(std::memory_order_acquire)) std::this_thread::yield();
  for (std::uint64_t k = 0; k < kEntries; ++k) {
    sv::LogEntry in;
    in.tick = k;
    in.from = static_cast<State>(k % sv::kStateCount);
    in.event = Event::alarm(Reaction::SafeStop, static_cast<std::uint8_t>(k & 0xFF));
    in.row = static_cast<std::int16_t>(k % 100);
    log.append(in);
  }
  done.store(true, std::memory_order_release);
  reader.join();
  EXPECT_EQ(torn, 0U);
  EXPECT_GT(consistent, 0U);
}

TEST(SupervisorNames, EveryEnumeratorHasADistinctStaticName) {
  std::vector<const char*> names;
  for (std::size_t i = 0; i < sv::kStateCount; ++i)
    names.push_back(sv::toString(static_cast<State>(i)));
  for (std::size_t i = 0; i < sv::kEventTypeCount; ++i) {
    names.push_back(sv::toString(static_cast<EventType>(i)));
  }
  for (const char* n : names) EXPECT_STRNE(n, "?");
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (std::size_t j = i + 1; j < names.size(); ++j) {
      EXPECT_STRNE(names[i], names[j]);
    }
  }
  for (std::size_t i = 0; i < sv::kConditionCount; ++i) {
    EXPECT_STRNE(sv::failureText(static_cast<Condition>(i)), "?");
    EXPECT_STRNE(sv::toString(static_cast<Condition>(i)), "?");
  }
  for (std::uint8_t i = 0; i < sv::kReactionCount; ++i) {
    EXPECT_STRNE(sv::toString(static_cast<Reaction>(i)), "?");
  }
}
