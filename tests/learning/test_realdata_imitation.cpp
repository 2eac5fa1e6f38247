// Real people imitated by the default robot and JVRC-1 (sec. 3, sec. 6.1): the HDM05 wave/clap
// take and the CMU 02_05 punches, mapped to the marker set, with and without 10 % of the markers
// dropped: no NaN, joint limits kept, soles fixed to 1e-6 m, COG over its target within 1 cm
// (measured: below 0.5 mm on the default robot, 1 mm on JVRC-1). JVRC-1's hips allow only 20 deg
// of adduction and 30 deg of inward yaw, so on the punches the base rotation the person makes is
// held short of those limits and the legs only compensate the COG.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mimetic/learning/imitation/imitation.hpp"
#include "mimetic/learning/mocap/c3d.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "paths.hpp"

namespace mimetic {
namespace {

struct Case {
  const char* clip;
  const char* robot;
  double dropout;
  double seconds;   // how much of the clip (the wave/clap take is 49 s)
  double cogBound;  // [m]
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.clip << " on " << c.robot << " dropout " << c.dropout;
}

class RealImitation : public ::testing::TestWithParam<Case> {};

TEST_P(RealImitation, KeepsLimitsBalanceAndTracks) {
  const Case c = GetParam();
  const std::string rel = std::string("mocap/") + c.clip;
  if (const std::string missing = test::missingData(rel); !missing.empty()) GTEST_SKIP() << missing;
  setenv("MIMETIC_DATA_DIR", test::dataDir().c_str(), 1);
  const RobotModel robot = loadRobot(test::source(std::string("config/robots/") + c.robot));
  const mocap::MarkerSet set = mocap::loadMarkerSet(mocap::defaultMarkerSetPath());
  mocap::MarkerSequence raw = mocap::readC3d(test::dataDir() + "/" + rel);
  mocap::MarkerSequence seq = mocap::applyMapping(raw, set, mocap::mapLabels(set, raw.labels));
  seq.keepFirstFrames(static_cast<int>(c.seconds * seq.rateHz));

  ImitationOptions options;
  options.dropout = c.dropout;
  const ImitationResult r = imitate(robot, seq, set, options);
  EXPECT_TRUE(r.finite);
  double worstMargin = 1e9;
  for (double m : r.jointMargin) worstMargin = std::min(worstMargin, m);
  EXPECT_GE(worstMargin, 0.0) << "a joint passed its hardware limit";
  EXPECT_LT(r.worstCogDeviation, c.cogBound);
  EXPECT_LT(r.worstSoleDrift, 1e-6);
  std::printf(
      "%s on %s, dropout %.0f %%: %d ticks, COG within %.2f mm, soles %.1e m, closest limit %.3f "
      "rad\n",
      c.clip, c.robot, 100 * c.dropout, r.ticks, 1e3 * r.worstCogDeviation, r.worstSoleDrift,
      worstMargin);
  std::printf("  tracking RMS [cm]:");
  for (std::size_t i = 0; i < r.markerNames.size(); ++i)
    std::printf(" %s %.1f", r.markerNames[i].c_str(), 100 * r.markerRms[i]);
  std::printf("\n");
  // The robot is not the person (sec. 6.1): errors cannot vanish, but a broken controller would
  // leave the markers metres away.
  for (std::size_t i = 0; i < r.markerNames.size(); ++i)
    EXPECT_LT(r.markerRms[i], 0.35) << r.markerNames[i];
}

INSTANTIATE_TEST_SUITE_P(
    Clips, RealImitation,
    ::testing::Values(Case{"hdm05_bd_05-01_01_wave_clap.c3d", "default.yaml", 0.0, 49.0, 0.01},
                      Case{"hdm05_bd_05-01_01_wave_clap.c3d", "default.yaml", 0.1, 49.0, 0.01},
                      Case{"cmu_02_05_punch_strike.c3d", "default.yaml", 0.0, 15.5, 0.01},
                      Case{"cmu_02_05_punch_strike.c3d", "default.yaml", 0.1, 15.5, 0.01},
                      Case{"hdm05_bd_05-01_01_wave_clap.c3d", "jvrc1.yaml", 0.0, 49.0, 0.01},
                      Case{"hdm05_bd_05-01_01_wave_clap.c3d", "jvrc1.yaml", 0.1, 49.0, 0.01},
                      Case{"cmu_02_05_punch_strike.c3d", "jvrc1.yaml", 0.0, 15.5, 0.01},
                      Case{"cmu_02_05_punch_strike.c3d", "jvrc1.yaml", 0.1, 15.5, 0.01}));

}  // namespace
}  // namespace mimetic
