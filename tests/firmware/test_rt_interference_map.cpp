// InterferenceMap: where the keeper saw interruptions over the loop's period, and where it asks
// the loop to move. Synthetic interruptions on plain numbers, the shapes measured on the 2-core
// VM: the host's, once a millisecond (so twice a 2 ms period), and the kernel's tick.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>

#include "mimetic/firmware/rt/interference_map.hpp"

namespace rt = mimetic::firmware::rt;

namespace {

constexpr std::int64_t kMapPeriod = 2'000'000;

// `perSecond` interruptions at phase `phaseNs` of the period, over `seconds` evaluations (each
// followed by a halving, as the keeper does).
void interrupt(rt::InterferenceMap& map, std::int64_t phaseNs, int perSecond) {
  for (int i = 0; i < perSecond; ++i)
    map.record(std::int64_t{1'000'000'000} * 7 + phaseNs + i * kMapPeriod);
}

// No noisy bin within the default guard (100 us before, 150 us after) of a wake-up at `phase`.
bool guardIsQuiet(const rt::InterferenceMap& map, std::int64_t phase, std::uint32_t noisy) {
  const std::int64_t bin = map.binNs();
  for (std::int64_t t = phase - 100'000; t <= phase + 150'000; t += bin / 5) {
    const std::int64_t p = ((t % kMapPeriod) + kMapPeriod) % kMapPeriod;
    if (map.count(static_cast<int>(p / bin)) >= noisy) return false;
  }
  return true;
}

}  // namespace

TEST(InterferenceMap, AQuietPeriodOrNoiseFarFromTheWakeUpMovesNothing) {
  rt::InterferenceMap map(kMapPeriod);
  EXPECT_EQ(map.shiftAwayNs(500'000), 0);
  interrupt(map, 1'200'000, 500);  // 0.7 ms after the wake-up
  interrupt(map, 0, 250);          // the kernel's tick, 0.5 ms before it
  EXPECT_EQ(map.shiftAwayNs(500'000), 0);
  // Background: a few a bin everywhere is not noise.
  for (std::int64_t p = 0; p < kMapPeriod; p += 25'000) interrupt(map, p, 20);
  EXPECT_EQ(map.shiftAwayNs(500'000), 0);
}

TEST(InterferenceMap, NoiseNearTheWakeUpMovesItToTheMiddleOfTheLongestQuietStretch) {
  rt::InterferenceMap map(kMapPeriod);
  const rt::InterferenceParams params;
  // The host's interruptions at 0.45 and 1.45 ms (2 bins wide), the kernel's tick at 0.
  for (const std::int64_t at : {450'000, 470'000, 1'450'000, 1'470'000}) interrupt(map, at, 600);
  interrupt(map, 10'000, 250);
  const std::int64_t wake = 500'000;  // 50 us after the host's: inside the guard
  ASSERT_FALSE(guardIsQuiet(map, wake, params.noisyCount));
  const std::int64_t shift = map.shiftAwayNs(wake);
  ASSERT_NE(shift, 0);
  EXPECT_LE(std::abs(shift), kMapPeriod / 2);
  const std::int64_t moved = wake + shift;
  EXPECT_TRUE(guardIsQuiet(map, moved, params.noisyCount)) << "moved to " << moved;
  // The longest quiet stretch is 0.5-1.45 ms (0.95 ms; 0.025-0.45 is 0.425 ms): the guard
  // centred in it.
  const std::int64_t phase = ((moved % kMapPeriod) + kMapPeriod) % kMapPeriod;
  EXPECT_GT(phase, 500'000 + 100'000);
  EXPECT_LT(phase, 1'450'000 - 150'000);
  // There, nothing moves it again.
  EXPECT_EQ(map.shiftAwayNs(moved), 0);
}

TEST(InterferenceMap, TheGuardWrapsRoundThePeriod) {
  rt::InterferenceMap map(kMapPeriod);
  interrupt(map, kMapPeriod - 30'000, 600);             // 30 us before the end of the period ...
  EXPECT_NE(map.shiftAwayNs(20'000), 0);                // ... is 50 us before a wake-up at 20 us
  EXPECT_NE(map.shiftAwayNs(kMapPeriod - 150'000), 0);  // and 120 us after one at 1.85 ms
  EXPECT_EQ(map.shiftAwayNs(1'000'000), 0);
}

TEST(InterferenceMap, HalvingForgetsInterruptionsThatStopped) {
  rt::InterferenceMap map(kMapPeriod);
  interrupt(map, 520'000, 600);
  EXPECT_NE(map.shiftAwayNs(500'000), 0);
  for (int i = 0; i < 4; ++i) map.halve();  // 600 -> 37: under the noisy count
  EXPECT_EQ(map.shiftAwayNs(500'000), 0);
}

TEST(InterferenceMap, NoiseEverywhereLeavesTheLoopWhereItIs) {
  rt::InterferenceMap map(kMapPeriod);
  for (std::int64_t p = 0; p < kMapPeriod; p += map.binNs()) interrupt(map, p, 200);
  EXPECT_EQ(map.shiftAwayNs(500'000), 0);
}
