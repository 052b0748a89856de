// Issue proof: filter consistency. The normalised estimation error squared (NEES) of the horizontal
// position (2 dof) and of the heading (1 dof), averaged over 20 Monte-Carlo seeds at every output
// sample, against its 95 % band (tests/aiding/zupt_harness.hpp: consistency()). The seeds draw what the
// filter's prior describes (initial attitude error, gyro scale factors and misalignments, biases).
//
// What is asserted: the time mean of the averaged NEES lies inside the band (for a consistent filter
// it is the number of dof), and the heading NEES stays inside the band nearly all the time. The share
// of time steps inside the band is printed: a perfectly consistent filter would have 95 %.

#include <gtest/gtest.h>

#include "tests/aiding/zupt_harness.hpp"

using namespace sd;

namespace {
constexpr int kSeeds = 20;

struct Nees {
  test::Consistency horizontal, yaw;
};

Nees runNees(test::ZuptConfig c) {
  c.monte_carlo = true;
  std::vector<std::vector<double>> h, y;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    c.seed = static_cast<std::uint64_t>(seed);
    test::ZuptRun r = test::runZupt(c);
    h.push_back(std::move(r.nees_horizontal));
    y.push_back(std::move(r.nees_yaw));
  }
  return {test::consistency(h, 2.0), test::consistency(y, 1.0)};
}

void print(const char* name, const Nees& n) {
  std::printf(
      "%s, NEES over %d seeds: horizontal mean %.2f (band %.2f..%.2f), inside %.0f %%, below %.0f %%, above "
      "%.0f %%; heading mean %.2f (band %.2f..%.2f), inside %.0f %%\n",
      name, kSeeds, n.horizontal.mean, n.horizontal.lower, n.horizontal.upper, 100 * n.horizontal.inside,
      100 * n.horizontal.below, 100 * n.horizontal.above, n.yaw.mean, n.yaw.lower, n.yaw.upper, 100 * n.yaw.inside);
}
}  // namespace

TEST(ZuptConsistency, RectangleLoopWithNonHolonomicConstraint) {
  // Noise figures from the start-of-run rest (an unknown IMU), as `--aiding zupt+nhc` runs by default.
  test::ZuptConfig c;
  c.scenario = "rectangle";
  c.aiding = AidingMode::ZuptNhc;
  const Nees n = runNees(c);
  print("rectangle zupt+nhc", n);
  EXPECT_GE(n.horizontal.mean, n.horizontal.lower);
  EXPECT_LE(n.horizontal.mean, n.horizontal.upper);
  EXPECT_GE(n.yaw.mean, n.yaw.lower);
  EXPECT_LE(n.yaw.mean, n.yaw.upper);
  EXPECT_GE(n.yaw.inside, 0.9);
}

TEST(ZuptConsistency, RectangleLoopZuptOnlyWithPresetNoise) {
  // Without NHC the legs' velocity error is only bounded at the stops; with the preset's noise figures
  // (`--imu imu300cc`) the filter knows how fast it grows.
  test::ZuptConfig c;
  c.scenario = "rectangle";
  c.aiding = AidingMode::Zupt;
  c.preset_noise = true;
  const Nees n = runNees(c);
  print("rectangle zupt, preset noise", n);
  EXPECT_GE(n.horizontal.mean, n.horizontal.lower);
  EXPECT_LE(n.horizontal.mean, n.horizontal.upper);
  EXPECT_GE(n.yaw.mean, n.yaw.lower);
  EXPECT_LE(n.yaw.mean, n.yaw.upper);
  EXPECT_GE(n.yaw.inside, 0.9);
}

TEST(ZuptConsistency, SeedPushIsNeverOverConfident) {
  // The seed's push: errors of a centimetre. The filter is conservative here (its bias walks and ZUPT
  // noise allow for more than a 2-second push shows), so the assertion is one-sided: never above the
  // band (over-confidence is what misleads an operator), and not more than 2x conservative in variance.
  for (const bool preset : {false, true}) {
    test::ZuptConfig c;
    c.scenario = "seed_push";
    c.preset_noise = preset;
    const Nees n = runNees(c);
    print(preset ? "seed_push zupt, preset noise" : "seed_push zupt, rest noise", n);
    EXPECT_LE(n.horizontal.above, 0.05);
    EXPECT_GE(n.horizontal.mean, 0.5 * n.horizontal.lower);
    EXPECT_GE(n.yaw.inside, 0.9);
  }
}
