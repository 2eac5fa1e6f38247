// RtSetup reports. They depend on the machine (root or not, container limits), so only their
// form is checked: every step present, a message naming it, an errno exactly on failure.
#include <gtest/gtest.h>

#include <sys/mman.h>

#include <cerrno>
#include <string>
#include <thread>

#include "mimetic/firmware/rt/periodic_thread.hpp"
#include "mimetic/firmware/rt/rt_setup.hpp"

namespace rt = mimetic::firmware::rt;

namespace {

void expectWellFormed(const rt::StepReport& step) {
  SCOPED_TRACE(step.message);
  EXPECT_FALSE(step.message.empty());
  if (step.outcome == rt::StepOutcome::kFailed) {
    EXPECT_NE(step.error, 0);
    EXPECT_EQ(step.message.find(": ok"), std::string::npos);
  } else {
    EXPECT_EQ(step.error, 0);
  }
  if (step.outcome == rt::StepOutcome::kSucceeded) {
    EXPECT_NE(step.message.find(": ok"), std::string::npos);
  }
  if (step.outcome == rt::StepOutcome::kSkipped) {
    EXPECT_NE(step.message.find("skipped"), std::string::npos);
  }
}

void expectWellFormed(const rt::SetupReport& report) {
  for (const rt::StepReport& step : report.steps) expectWellFormed(step);
  EXPECT_EQ(report.fatal(),
            report.policy == rt::SetupFailurePolicy::kFatal && !report.allSucceeded());
}

// Runs `body` on a fresh thread so SCHED_FIFO or pinning never sticks to the test runner.
template <typename Body>
void onScratchThread(Body body) {
  std::thread t(body);
  t.join();
}

}  // namespace

TEST(RtSetup, EveryStepHasAName) {
  for (auto step :
       {rt::SetupStep::kLockMemory, rt::SetupStep::kPrefaultStack, rt::SetupStep::kTimerSlack,
        rt::SetupStep::kSchedFifo, rt::SetupStep::kCpuAffinity, rt::SetupStep::kThreadAttributes,
        rt::SetupStep::kReserveCpu, rt::SetupStep::kKeepCpuAwake}) {
    EXPECT_STRNE(rt::toString(step), "unknown step");
  }
}

TEST(RtSetup, ThreadReportOnThisMachineIsWellFormed) {
  onScratchThread([] {
    rt::RtSetup setup;
    setup.fifoPriority = 10;
    setup.cpu = 0;
    const rt::SetupReport report = rt::setupCurrentThread(setup);
    ASSERT_EQ(report.steps.size(), 4U);
    EXPECT_EQ(report.steps[0].step, rt::SetupStep::kTimerSlack);
    EXPECT_EQ(report.steps[1].step, rt::SetupStep::kSchedFifo);
    EXPECT_NE(report.steps[1].message.find("SCHED_FIFO 10"), std::string::npos);
    EXPECT_EQ(report.steps[2].step, rt::SetupStep::kCpuAffinity);
    EXPECT_EQ(report.steps[3].step, rt::SetupStep::kPrefaultStack);
    expectWellFormed(report);
    EXPECT_FALSE(report.fatal());  // the default policy only warns
  });
}

TEST(RtSetup, ProcessReportOnThisMachineIsWellFormed) {
  rt::RtSetup setup;
  const rt::SetupReport report = rt::setupProcess(setup);
  ASSERT_EQ(report.steps.size(), 1U);
  EXPECT_EQ(report.steps[0].step, rt::SetupStep::kLockMemory);
  expectWellFormed(report);
  munlockall();  // do not keep the whole test binary locked
}

TEST(RtSetup, UnrequestedStepsAreSkipped) {
  onScratchThread([] {
    rt::RtSetup setup;
    setup.minimalTimerSlack = false;
    setup.prefaultStackBytes = 0;
    const rt::SetupReport report = rt::setupCurrentThread(setup);
    for (const rt::StepReport& step : report.steps) {
      EXPECT_EQ(step.outcome, rt::StepOutcome::kSkipped) << step.message;
    }
    EXPECT_TRUE(report.allSucceeded());
  });
}

TEST(RtSetup, InvalidRequestsFailWithReasons) {
  onScratchThread([] {
    const rt::StepReport badPriority = rt::setFifoPriority(1000);
    EXPECT_EQ(badPriority.outcome, rt::StepOutcome::kFailed);
    EXPECT_NE(badPriority.message.find("SCHED_FIFO 1000: "), std::string::npos);
    expectWellFormed(badPriority);

    const rt::StepReport badCpu = rt::pinToCpu(100'000);
    EXPECT_EQ(badCpu.outcome, rt::StepOutcome::kFailed);
    EXPECT_EQ(badCpu.error, EINVAL);
    EXPECT_NE(badCpu.message.find("CPU affinity 100000"), std::string::npos);

    const rt::StepReport hugeStack = rt::prefaultStack(std::size_t{1} << 40);
    EXPECT_EQ(hugeStack.outcome, rt::StepOutcome::kFailed);
    EXPECT_EQ(hugeStack.error, EINVAL);
    EXPECT_NE(hugeStack.message.find("stack left"), std::string::npos);
  });
}

TEST(RtSetup, FifoFailureHintNamesTheLimitOnEperm) {
  const std::string hint = rt::fifoFailureHint(80, EPERM);
  EXPECT_EQ(hint.rfind(" (RLIMIT_RTPRIO is ", 0), 0U) << hint;
  EXPECT_EQ(hint.back(), ')');
  EXPECT_EQ(rt::fifoFailureHint(80, EINVAL).find("priority must be"), 2U);
  EXPECT_EQ(rt::fifoFailureHint(80, EAGAIN), "");
}

TEST(RtSetup, FatalPolicyMakesAFailedStepFatalAndDescribesItAsError) {
  rt::SetupReport report;
  report.policy = rt::SetupFailurePolicy::kFatal;
  report.steps.push_back({rt::SetupStep::kSchedFifo, rt::StepOutcome::kSucceeded, 0, "x: ok"});
  EXPECT_FALSE(report.fatal());
  report.steps.push_back(
      {rt::SetupStep::kLockMemory, rt::StepOutcome::kFailed, ENOMEM, "mlockall: nope"});
  EXPECT_TRUE(report.fatal());
  EXPECT_NE(report.describe().find("error: mlockall: nope\n"), std::string::npos);
  report.policy = rt::SetupFailurePolicy::kWarning;
  EXPECT_FALSE(report.fatal());
  EXPECT_NE(report.describe().find("warning: mlockall: nope\n"), std::string::npos);
}

namespace {
class Idle final : public rt::TickHandler {
 public:
  rt::TickVerdict tick(const rt::TickTiming&) noexcept override { return rt::TickVerdict::kStop; }
};
}  // namespace

TEST(RtSetup, PeriodicThreadStartReportsAttributesAndThreadSteps) {
  Idle handler;
  rt::RtSetup setup;
  setup.periodNs = 1'000'000;
  setup.fifoPriority = 5;
  setup.cpu = 0;
  rt::PeriodicThread loop(handler, setup);
  const rt::SetupReport report = loop.start();
  loop.join();
  ASSERT_FALSE(report.steps.empty());
  EXPECT_EQ(report.steps.front().step, rt::SetupStep::kThreadAttributes);
  expectWellFormed(report);
  ASSERT_FALSE(report.fatal());
  EXPECT_EQ(loop.ticksCompleted(), 1U);  // the handler stopped after its first tick
}

TEST(RtSetup, FatalPolicyWithAnImpossibleStepRunsNoTick) {
  Idle handler;
  rt::RtSetup setup;
  setup.periodNs = 1'000'000;
  setup.prefaultStackBytes = std::size_t{1} << 40;  // fails everywhere, root or not
  setup.onFailure = rt::SetupFailurePolicy::kFatal;
  rt::PeriodicThread loop(handler, setup);
  const rt::SetupReport report = loop.start();
  EXPECT_TRUE(report.fatal()) << report.describe();
  EXPECT_FALSE(loop.joinable());
  EXPECT_EQ(loop.ticksCompleted(), 0U);
}
