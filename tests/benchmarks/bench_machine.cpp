// What this machine takes from a thread that never sleeps: the floor under the loop's tick
// compute histogram (issue 9). A thread spins on the vDSO clock for a second; every gap between
// two readings longer than a few microseconds is time the CPU spent elsewhere (an interrupt, the
// hypervisor, another task). A tick of T us is hit by a gap of at least G us with probability
// about rate(G) * T: that share of ticks reads at least G us slower, whatever the code does.
// Also the price of one system call, which the tick pays for every socket it reads or writes,
// and the compute histogram of a tick that does a fixed amount of work (in registers, or over a
// fixed set of pages) on the loop's own machinery: what the platform alone makes of a tick as
// long as the firmware's.
#include <benchmark/benchmark.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "mimetic/firmware/rt/cpu_keeper.hpp"
#include "mimetic/firmware/rt/periodic_thread.hpp"

namespace {

std::int64_t nowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // vDSO: no system call
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void BM_CpuTakenAway(benchmark::State& state) {
  constexpr std::array<std::int64_t, 4> kGapsUs{5, 10, 20, 50};
  std::array<std::int64_t, kGapsUs.size()> count{};
  std::int64_t longest = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const std::int64_t start = nowNs();
    std::int64_t last = start;
    for (std::int64_t t = start; t - start < 1'000'000'000; t = nowNs()) {
      const std::int64_t gap = t - last;
      last = t;
      for (std::size_t k = 0; k < kGapsUs.size(); ++k) count[k] += gap > kGapsUs[k] * 1000;
      if (gap > longest) longest = gap;
    }
    seconds += static_cast<double>(last - start) * 1e-9;
  }
  for (std::size_t k = 0; k < kGapsUs.size(); ++k) {
    state.counters["gaps>" + std::to_string(kGapsUs[k]) + "us/s"] =
        static_cast<double>(count[k]) / seconds;
  }
  state.counters["longest_us"] = static_cast<double>(longest) * 1e-3;
  // The share of 20 us ticks (the loop's median while performing) that a gap over 10 us hits.
  state.counters["20us_ticks_hit_by_10us_%"] =
      100.0 * static_cast<double>(count[1]) / seconds * 20e-6;
}
BENCHMARK(BM_CpuTakenAway)->Unit(benchmark::kMillisecond)->Iterations(5);

// getppid: the cheapest system call, the floor of every recv, send and clock read outside the
// vDSO (CLOCK_THREAD_CPUTIME_ID is one).
void BM_SystemCall(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(getppid());
}
BENCHMARK(BM_SystemCall);

void BM_ThreadCpuClock(benchmark::State& state) {
  timespec ts{};
  for (auto _ : state) {
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    benchmark::DoNotOptimize(ts);
  }
}
BENCHMARK(BM_ThreadCpuClock);

// The tick's work: `rounds` passes over `pages` pages of `memory`, one cache line of each page
// per pass, or with no pages arithmetic in registers only (a round is then 100 steps).
double tickWork(const std::vector<double>& memory, std::int64_t pages, std::int64_t rounds) {
  double x = 1.0;
  if (pages == 0) {
    for (std::int64_t i = 0; i < rounds * 100; ++i) x = x * 1.0000001 + 0.5;
    return x;
  }
  constexpr std::int64_t kDoublesPerPage = 4096 / sizeof(double), kDoublesPerLine = 8;
  for (std::int64_t r = 0; r < rounds; ++r) {
    const std::int64_t line = (r % (kDoublesPerPage / kDoublesPerLine)) * kDoublesPerLine;
    for (std::int64_t p = 0; p < pages; ++p) {
      x += memory[static_cast<std::size_t>(p * kDoublesPerPage + line)];
    }
  }
  return x;
}

// The rounds that take `us` microseconds here (the median of 200 timings, caches warm).
std::int64_t roundsFor(const std::vector<double>& memory, std::int64_t pages, double us) {
  constexpr std::int64_t kProbe = 1000;
  std::vector<std::int64_t> ns;
  for (int k = 0; k < 200; ++k) {
    const std::int64_t a = nowNs();
    benchmark::DoNotOptimize(tickWork(memory, pages, kProbe));
    ns.push_back(nowNs() - a);
  }
  std::nth_element(ns.begin(), ns.begin() + 100, ns.end());
  return std::max<std::int64_t>(
      1, static_cast<std::int64_t>(us * 1e3 / static_cast<double>(ns[100]) * kProbe));
}

class FixedWorkTick final : public mimetic::firmware::rt::TickHandler {
 public:
  FixedWorkTick(const std::vector<double>& memory, std::int64_t pages, std::int64_t rounds,
                std::uint64_t ticks)
      : memory_(memory), pages_(pages), rounds_(rounds), left_(ticks) {}
  mimetic::firmware::rt::TickVerdict tick(
      const mimetic::firmware::rt::TickTiming&) noexcept override {
    benchmark::DoNotOptimize(tickWork(memory_, pages_, rounds_));
    return --left_ == 0 ? mimetic::firmware::rt::TickVerdict::kStop
                        : mimetic::firmware::rt::TickVerdict::kContinue;
  }

 private:
  const std::vector<double>& memory_;
  std::int64_t pages_, rounds_;
  std::uint64_t left_;
};

// 30 s of 2 ms ticks doing a fixed `range(0)` us of work, set up as mimeticd sets up its loop
// (SCHED_FIFO 80 where permitted, pinned to CPU 1, the CPU keeper beside it): the compute
// percentiles are the platform's floor for a tick of that length. 8 us is the firmware's
// median tick, 18 us its median while performing a primitive. With `range(1)` pages the work
// reads the same that many pages every tick instead of staying in registers: on a VM whose
// host keeps the guest's page tables (PVM's virtual TLB here) the tail grows with the pages a
// tick touches, not only with its length.
void BM_FixedWorkTick(benchmark::State& state) {
  namespace rt = mimetic::firmware::rt;
  const std::int64_t pages = state.range(1);
  const std::vector<double> memory(static_cast<std::size_t>(std::max<std::int64_t>(pages, 1)) * 512,
                                   1.0);
  const std::int64_t rounds = roundsFor(memory, pages, static_cast<double>(state.range(0)));
  constexpr std::uint64_t kTicks = 15'000;
  rt::RtSetup setup;
  setup.fifoPriority = 80;
  setup.cpu = std::thread::hardware_concurrency() > 1 ? 1 : 0;
  setup.lockMemory = false;  // the process's pages are the benchmark's, all touched already
  setup.overrunFaultAfter = 1'000'000;
  for (auto _ : state) {
    FixedWorkTick work(memory, pages, rounds, kTicks);
    rt::PeriodicThread loop(work, setup);
    rt::CpuKeeper keeper;
    loop.start();
    keeper.start(setup.cpu, &loop);
    loop.join();
    keeper.stop();
    const rt::LatencyHistogram& c = loop.stats().compute;
    state.counters["p50_us"] = static_cast<double>(c.percentileUs(50));
    state.counters["p99_us"] = static_cast<double>(c.percentileUs(99));
    state.counters["p99.9_us"] = static_cast<double>(c.percentileUs(99.9));
    state.counters["max_us"] = static_cast<double>(c.maxNs()) * 1e-3;
    state.counters["over50us"] = static_cast<double>(c.countAboveUs(50));
  }
}
BENCHMARK(BM_FixedWorkTick)
    ->ArgNames({"us", "pages"})
    ->Args({8, 0})
    ->Args({18, 0})
    ->Args({18, 50})
    ->Args({18, 400})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
