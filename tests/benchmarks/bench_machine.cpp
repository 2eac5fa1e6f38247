// What this machine takes from a thread that never sleeps: the floor under the loop's tick
// compute histogram (issue 9). A thread spins on the vDSO clock for a second; every gap between
// two readings longer than a few microseconds is time the CPU spent elsewhere (an interrupt, the
// hypervisor, another task). A tick of T us is hit by a gap of at least G us with probability
// about rate(G) * T: that share of ticks reads at least G us slower, whatever the code does.
// Also the price of one system call, which the tick pays for every socket it reads or writes.
#include <benchmark/benchmark.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <string>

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

}  // namespace

BENCHMARK_MAIN();
