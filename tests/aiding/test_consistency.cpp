// Issue proof: filter consistency. The normalised estimation error squared (NEES) of the horizontal
// position (2 dof) and of the heading (1 dof), averaged over 20 Monte-Carlo seeds at every output
// sample, against its 95 % band (tests/aiding/zupt_harness.hpp: consistency()). The seeds draw what the
// filter's prior describes (initial position, velocity and attitude errors, gyro scale factors and
// misalignments, biases).
//
// What is asserted: the time mean of the averaged NEES lies inside the band (for a consistent filter
// it is the number of dof), and the heading NEES stays inside the band nearly all the time. The share
// of time steps inside the band is printed: a perfectly consistent filter would have 95 %, and the
// regression guards on it hold for the default 20 seeds (deterministic). STRAPDOWN_NEES_SEEDS=100 runs
// more seeds for a report (docs/aiding.md); the guards are then skipped, a narrower band being a
// different test. On 100 seeds: rectangle zupt+nhc 98 %, zupt 97 %, seed_push 92 % (rest noise) and
// 98 % (preset) inside, and never more than 2 % above.

#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/aiding/zupt_harness.hpp"
#include "tests/sanitizer_scale.hpp"

using namespace sd;

namespace {
constexpr int kDefaultSeeds = 20;
// Under the sanitizers 4 seeds: the runs still go through every line (what the sanitizers check), the
// band guards, tuned for 20 seeds, are skipped (kGuards).
const int kSeeds = [] {
  const char* s = std::getenv("STRAPDOWN_NEES_SEEDS");
  const int n = s ? std::atoi(s) : test::sanitizerScaled(kDefaultSeeds, 4);
  return n >= 2 ? n : kDefaultSeeds;
}();
const bool kGuards = kSeeds == kDefaultSeeds;

struct Nees {
  test::Consistency horizontal, yaw;
  // Final horizontal error per unit of the z gyro scale factor [m]: the truth's (least squares over the
  // seeds of error against the drawn scale factor) and the filter's (Cov(dr, dK_zz) / P(dK_zz), mean).
  Eigen::Vector2d scale_truth_m = Eigen::Vector2d::Zero(), scale_filter_m = Eigen::Vector2d::Zero();
};

Nees runNees(test::ZuptConfig c) {
  c.monte_carlo = true;
  std::vector<std::vector<double>> h, y;
  Eigen::Vector2d sum_es = Eigen::Vector2d::Zero(), gain = Eigen::Vector2d::Zero();
  double sum_ss = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    c.seed = static_cast<std::uint64_t>(seed);
    test::ZuptRun r = test::runZupt(c);
    const double s = r.drawn_gyro_scale_z;
    sum_es += r.err_ne_m.back() * s;
    sum_ss += s * s;
    const int k = es::kGyroScale + 8;  // dK(2, 2); Cov(dr, dK_zz) with dr = e_r + [r x] phi
    const Eigen::Vector3d cov_dr_k =
        r.final_P.block<3, 1>(es::kPos, k) + skew(r.final_r_n_m) * r.final_P.block<3, 1>(es::kAtt, k);
    gain += cov_dr_k.head<2>() / (r.final_P(k, k) * kSeeds);
    h.push_back(std::move(r.nees_horizontal));
    y.push_back(std::move(r.nees_yaw));
  }
  return {test::consistency(h, 2.0), test::consistency(y, 1.0), sum_es / sum_ss, gain};
}

void print(const char* name, const Nees& n) {
  std::printf(
      "%s, NEES over %d seeds: horizontal mean %.2f (band %.2f..%.2f), inside %.0f %%, below %.0f %%, above "
      "%.0f %%; heading mean %.2f (band %.2f..%.2f), inside %.0f %%\n",
      name, kSeeds, n.horizontal.mean, n.horizontal.lower, n.horizontal.upper, 100 * n.horizontal.inside,
      100 * n.horizontal.below, 100 * n.horizontal.above, n.yaw.mean, n.yaw.lower, n.yaw.upper, 100 * n.yaw.inside);
  std::printf("  final error per unit z scale factor: truth (%.0f, %.0f) m, filter (%.0f, %.0f) m\n", n.scale_truth_m.x(),
              n.scale_truth_m.y(), n.scale_filter_m.x(), n.scale_filter_m.y());
}
// The time means of the averaged NEES inside their bands (dof when consistent), heading nearly always.
void expectMeansInBand(const Nees& n) {
  EXPECT_GE(n.horizontal.mean, n.horizontal.lower);
  EXPECT_LE(n.horizontal.mean, n.horizontal.upper);
  EXPECT_GE(n.yaw.mean, n.yaw.lower);
  EXPECT_LE(n.yaw.mean, n.yaw.upper);
  EXPECT_GE(n.yaw.inside, 0.9);
}
}  // namespace

TEST(ZuptConsistency, RectangleLoopWithNonHolonomicConstraint) {
  // Noise figures from the start-of-run rest (an unknown IMU), as `--aiding zupt+nhc` runs by default.
  test::ZuptConfig c;
  c.scenario = "rectangle";
  c.aiding = AidingMode::ZuptNhc;
  const Nees n = runNees(c);
  print("rectangle zupt+nhc", n);
  expectMeansInBand(n);
  // Regression guard (deterministic seeds): 88 % of the steps inside, 12 % below (these 20 seeds drew
  // small z scale factors), none above; on 100 seeds 98 % inside. With a constant 3 mm/s ZUPT noise
  // (no creep at a stop's onset) 97 % here but 8 % above on 100 seeds; with the classic position error
  // and first-order reporting too 91 % and 5 % above (on 100 seeds 41 % and 56 %); with the classic
  // velocity error as well, whose NHC updates acted on a velocity-attitude covariance built from the
  // estimated specific force, 69 % and 9 %.
  if (kGuards) {
    EXPECT_GE(n.horizontal.inside, 0.85);
    EXPECT_LE(n.horizontal.above, 0.02);
  }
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
  expectMeansInBand(n);
  // The z scale factor is never observed (heading is held), so the position error it causes must stay
  // in the covariance as a correlation with dK_zz: five laps of 90 deg right turns leave (78, -157) m
  // per unit scale factor by geometry (each lap adds sum_j j d_j x pi/2 over its sides). When velocity
  // "saw" heading through [f_n x] built from the estimated specific force (at stops and in the turns on
  // the spot, where it is only tilt and bias error), the ZUPTs wiped the filter's to (3, -3) m while the
  // truth's was (47, -194) m: a position sigma too large for the error it carried (NEES inside 58 % of
  // the time). With the rotated-frame errors it is (73, -151) m against the truth's (101, -169) m.
  // The truth's regression over 20 seeds has a 1-sigma of ~35 m per axis (1 m of other
  // errors / sqrt(sum of squared draws) = 0.03), so a third of its length is a bound the filter passes
  // with margin and the old one failed by 20x.
  EXPECT_GE(n.scale_filter_m.norm(), n.scale_truth_m.norm() / 3.0);
  EXPECT_GT(n.scale_filter_m.dot(n.scale_truth_m), 0.0);
  // Regression guard (deterministic seeds): 96 % of the steps inside, none above (on 100 seeds 97 %
  // and 2 %; 78 % and 19 % with the classic position error and first-order reporting). 85 % with the
  // classic velocity error and its heading column zeroed at stops, 58 % before that.
  if (kGuards) {
    EXPECT_GE(n.horizontal.inside, 0.88);
    EXPECT_LE(n.horizontal.above, 0.02);
  }
}

TEST(ZuptConsistency, SeedPushIsNeverOverConfident) {
  // The seed's push: errors of a centimetre, crisp stops (the cart does not creep into them). Never
  // above the band (over-confidence is what misleads an operator), not more than 2x conservative in
  // variance. Guard: 97 % (rest noise) and 100 % (preset) of the steps inside. With a constant 3 mm/s
  // ZUPT noise 70 %: the position wandered at rest in the filter, not in the truth (a stopped cart is
  // still); 58 % and 30 % when the seeds also started exact while the filter's prior said 1 mm and
  // 1 cm/s.
  for (const bool preset : {false, true}) {
    test::ZuptConfig c;
    c.scenario = "seed_push";
    c.preset_noise = preset;
    const Nees n = runNees(c);
    print(preset ? "seed_push zupt, preset noise" : "seed_push zupt, rest noise", n);
    EXPECT_LE(n.horizontal.above, 0.05);
    EXPECT_GE(n.horizontal.mean, 0.5 * n.horizontal.lower);
    EXPECT_GE(n.yaw.inside, 0.9);
    if (kGuards) {
      EXPECT_GE(n.horizontal.inside, 0.9);
    }
  }
}

TEST(ZuptConsistency, AnInitialHeadingErrorTurnsTheSolutionAboutTheStart) {
  // A pure initial heading error of 14 deg (1 sigma), scale factors drawn at 1e-4 so nothing else
  // turns the track: the truth is the solution turned about the start by the drawn error, which the
  // rotated-frame position error describes exactly and the reported covariance takes through the
  // rotation exactly (positionUncertainty). With the classic position error the ZUPTs moved the
  // position along each leg and left its heading sensitivity behind; with first-order reporting the
  // banana's radial spread was missing: mean 3.06, 48 % of the steps above the band.
  test::ZuptConfig c;
  c.scenario = "rectangle";
  c.aiding = AidingMode::Zupt;
  c.preset_noise = true;
  ImuNoise noise = sim::noiseFromModel(*sim::imuPreset("imu300cc"));
  noise.gyro_scale_misalignment = 1e-4;
  c.noise_override = noise;
  c.yaw_sigma_rad = units::degToRad(14.3);
  const Nees n = runNees(c);
  print("rectangle zupt, initial heading sigma 14 deg", n);
  expectMeansInBand(n);
  EXPECT_LE(n.horizontal.above, 0.02);
}
