// Issue proofs for zero-velocity aided navigation on simulated imu300cc-grade cart runs (truth known).
// Every number asserted here is also printed so a CI log carries the figures.

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/aiding/zupt_harness.hpp"
#include "tests/sanitizer_scale.hpp"

using namespace sd;

namespace {
// The first 5 seeds under the sanitizers: every bound below is a worst case or a median, which the
// subset must meet as well.
constexpr int kSeeds = test::sanitizerScaled(20, 5);

struct Summary {
  std::vector<double> final_m, nees, mean_m, mean_sigma_m;
  double path_m = 0.0;
  double max_stop_yaw_drift_deg = 0.0;
  double max_stop_yaw_growth_deg = 0.0;
};

Summary runSeeds(test::ZuptConfig c) {
  Summary s;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    c.seed = static_cast<std::uint64_t>(seed);
    const test::ZuptRun r = test::runZupt(c);
    s.final_m.push_back(r.final_horizontal_m);
    s.nees.push_back(r.mean_nees_position);
    s.mean_m.push_back(r.mean_horizontal_m);
    s.mean_sigma_m.push_back(r.mean_sigma_horizontal_m);
    s.path_m = r.path_length_m;
    s.max_stop_yaw_drift_deg = std::max(s.max_stop_yaw_drift_deg, r.max_stop_yaw_drift_deg);
    s.max_stop_yaw_growth_deg = std::max(s.max_stop_yaw_growth_deg, r.max_stop_yaw_growth_deg);
  }
  return s;
}
}  // namespace

TEST(ZuptProof, SeedPushReturnsToStartWithinCentimetres) {
  // The seed's run: 1 m north, stop, 1 m back. Targets: median <= 5 cm, worst <= 15 cm.
  test::ZuptConfig c;
  c.scenario = "seed_push";
  const Summary aided = runSeeds(c);
  c.aiding = AidingMode::None;
  const Summary free = runSeeds(c);
  const double med = test::median(aided.final_m);
  const double worst = *std::max_element(aided.final_m.begin(), aided.final_m.end());
  std::printf("seed_push, %d seeds: ZUPT median %.4f m, worst %.4f m; no aiding median %.1f m, best %.1f m\n", kSeeds, med,
              worst, test::median(free.final_m), *std::min_element(free.final_m.begin(), free.final_m.end()));
  EXPECT_LE(med, 0.05);
  EXPECT_LE(worst, 0.15);
  // Without aiding the same runs drift by metres (the seed's finding).
  EXPECT_GT(*std::min_element(free.final_m.begin(), free.final_m.end()), 1.0);
}

TEST(ZuptProof, SeedPushWithTheSmootherAndPresetNoise) {
  test::ZuptConfig c;
  c.scenario = "seed_push";
  c.smooth = true;
  c.preset_noise = true;
  const Summary s = runSeeds(c);
  const double med = test::median(s.final_m);
  const double worst = *std::max_element(s.final_m.begin(), s.final_m.end());
  std::printf("seed_push smoothed, preset noise: median %.4f m, worst %.4f m, mean NEES %.2f\n", med, worst,
              test::median(s.nees));
  EXPECT_LE(med, 0.05);
  EXPECT_LE(worst, 0.15);
}

namespace {
// 5 stop-and-go laps of 10 m x 5 m (150 m, ~5 min). Targets: median <= 2 %, 95th percentile <= 4 % of
// the distance travelled; heading drift during stops bounded by ZARU.
void rectangleProof(AidingMode aiding, const char* name) {
  test::ZuptConfig c;
  c.scenario = "rectangle";
  c.aiding = aiding;
  const Summary s = runSeeds(c);
  const double path_m = s.path_m;
  const double med = test::median(s.final_m) / path_m, p95 = test::percentile(s.final_m, 0.95) / path_m;
  std::printf(
      "rectangle %s, %d seeds: median %.2f %%, p95 %.2f %%, worst %.2f %% of %.0f m; mean NEES median %.1f; "
      "heading across a 1.5 s stop: largest change %.2f deg, largest growth of |error| %.2f deg\n",
      name, kSeeds, 100 * med, 100 * p95, 100 * *std::max_element(s.final_m.begin(), s.final_m.end()) / path_m, path_m,
      test::median(s.nees), s.max_stop_yaw_drift_deg, s.max_stop_yaw_growth_deg);
  EXPECT_LE(med, 0.02);
  EXPECT_LE(p95, 0.04);
  // A stop's ZARU may correct heading by the z bias integrated over the leg before it (1 sigma ~0.5 deg:
  // 14 s at the 0.037 deg/s a 1 s ZARU leaves on this gyro's 0.54 deg/s per-sample noise), but must not
  // turn it away from truth: |heading error| may grow by no more than 2 sigma of that.
  EXPECT_LE(s.max_stop_yaw_growth_deg, 1.0);
}
}  // namespace

TEST(ZuptProof, RectangleLoopWithNonHolonomicConstraint) {
  // A wheeled cart: ZUPT + ZARU at stops, NHC while rolling.
  rectangleProof(AidingMode::ZuptNhc, "zupt+nhc");
}

TEST(ZuptProof, RectangleLoopZuptOnly) {
  // Stops alone, for a cart whose wheels may slip sideways.
  rectangleProof(AidingMode::Zupt, "zupt");
}

TEST(ZuptProof, RectangleLoopSmoothed) {
  test::ZuptConfig c;
  c.scenario = "rectangle";
  c.aiding = AidingMode::ZuptNhc;
  const Summary forward = runSeeds(c);
  c.smooth = true;
  const Summary s = runSeeds(c);
  const double med = test::median(s.final_m) / s.path_m, p95 = test::percentile(s.final_m, 0.95) / s.path_m;
  std::printf(
      "rectangle zupt+nhc smoothed, %d seeds: final median %.2f %%, p95 %.2f %% of %.0f m; mean error over "
      "the run, median of seeds: %.3f m smoothed vs %.3f m forward; mean 1-sigma %.3f m vs %.3f m\n",
      kSeeds, 100 * med, 100 * p95, s.path_m, test::median(s.mean_m), test::median(forward.mean_m),
      test::median(s.mean_sigma_m), test::median(forward.mean_sigma_m));
  EXPECT_LE(med, 0.02);
  EXPECT_LE(p95, 0.04);
  // The end of a run that stops is the same forward and smoothed. Heading error (unobservable without
  // an absolute reference) dominates the error along the run and no smoother removes it, so the mean
  // error is reported, not required to shrink; what the smoother must do is shrink the uncertainty.
  EXPECT_LT(test::median(s.mean_sigma_m), test::median(forward.mean_sigma_m));
}

TEST(ZuptProof, SmoothPushWithoutVibrationGetsNoZuptMidLeg) {
  // Without wheel vibration a GLRT calls a smooth push "still" for seconds; the pipeline's second
  // opinion must not turn that into ZUPTs at the creeping ends of each leg (2-50 cm/s, too slow for the
  // ZUPT gate to reject). Without the joint hold of both detectors it gave 4.7-7.7 % of those samples a
  // ZUPT (seeds 1-6), with it 0-1.1 %.
  test::ZuptConfig c;
  c.scenario = "rectangle";
  c.aiding = AidingMode::ZuptNhc;
  c.vibration = false;
  const test::ZuptRun r = test::runZupt(c);
  std::printf("rectangle zupt+nhc, no vibration: ZUPT at %.1f %% of the creeping samples, max vertical error %.3f m, "
              "final horizontal %.2f %%\n",
              100 * r.creep_zupt, r.max_vertical_m, 100 * r.final_horizontal_m / r.path_length_m);
  EXPECT_LT(r.creep_zupt, 0.025);
  EXPECT_LT(r.final_horizontal_m / r.path_length_m, 0.04);
  // No height aid: the vertical error is the pitch error carried along each leg. The filter's pitch
  // 1-sigma on the legs is ~0.45 deg (1.5 s stops leave the gyro bias at ~0.03 deg/s), which over the
  // 150 m path is 1.2 m; seeds 1-6 give 0.24-1.39 m.
  EXPECT_LT(r.max_vertical_m, 1.5);
}

TEST(ZuptProof, StationaryHourStaysWithinHalfAMetre) {
  test::ZuptConfig c;
  c.scenario = "static";
  c.duration_s = 3600.0;
  c.seed = 7;
  const test::ZuptRun r = test::runZupt(c);
  std::printf("static 1 h imu300cc with ZUPT/ZARU: max horizontal %.4f m, final %.4f m, heading error %.3f deg\n",
              r.max_horizontal_m, r.final_horizontal_m, r.final_yaw_error_deg);
  EXPECT_LT(r.max_horizontal_m, 0.5);
  // ZARU bounds heading: a 0.5 deg/s-class gyro bias left alone turns the heading by 1800 deg in the
  // hour, and even a perfectly known bias leaves the white noise's random walk, 2.25 deg (1 sigma) for
  // the imu300cc's ARW. ZARU must beat both (0.5 deg seen).
  EXPECT_LT(std::abs(r.final_yaw_error_deg), 2.25);
}
