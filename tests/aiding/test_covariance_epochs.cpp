// When a covariance epoch closes (ErrorStateFilter's header, "Covariance epochs"): the couplings are
// averaged over an epoch, so an epoch closes early where the average would not hold, at a fast turn and
// where the stop verdict changes. A foot is the case: a 0.1-0.3 s stance, a swing at up to 10 rad/s.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/aiding/error_state_filter.hpp"
#include "core/nav/rotation.hpp"
#include "core/nav/strapdown.hpp"
#include "tests/sample_util.hpp"

using namespace sd;

namespace {
constexpr double kRate_hz = 400.0;  // x-io's NGIMU
constexpr double kDt_s = 1.0 / kRate_hz;

NavState start() {
  NavState nav;
  nav.lat_rad = 0.9;
  nav.lon_rad = -0.05;
  nav.setAttitude(EulerAngles{0.0, 0.0, 0.0});
  return nav;
}

// A sample of a sensor turning at `w_b` with specific force `f_b` (body FRD).
ImuSample sample(double t_s, const Eigen::Vector3d& w_b, const Eigen::Vector3d& f_b) {
  return test::rateSample(t_s, kDt_s, w_b, f_b);
}

// A swing-like motion: a 10 rad/s pitch-over about a wobbling axis, with the specific force of a foot
// (gravity plus a few m/s^2), propagated without measurements. Returns the final covariance.
ErrorCovariance swingCovariance(const AidingOptions& options) {
  ErrorStateFilter filter(options, ImuNoise{}, InitialUncertainty{}, start().position(), 0.0);
  Strapdown strapdown(StrapdownOptions{}, start());
  NavState nav = start();
  for (int k = 1; k <= 200; ++k) {  // 0.5 s
    const double t = k * kDt_s;
    const Eigen::Vector3d w(2.0 * std::sin(9.0 * t), 10.0 * std::sin(2.0 * M_PI * t / 0.5), 3.0 * std::cos(7.0 * t));
    const Eigen::Vector3d f_b = nav.C_n_b.transpose() * Eigen::Vector3d(4.0 * std::sin(12.0 * t), 0.0, -9.81);
    nav = strapdown.step(sample(t, w, f_b));
    filter.step(nav, strapdown.lastEarth(), sample(t, w, f_b), false);
  }
  filter.close();
  return filter.covariance();
}

// Relative difference of the navigation block (position, velocity, attitude) of two covariances.
double navBlockDifference(const ErrorCovariance& a, const ErrorCovariance& b) {
  const Eigen::Matrix<double, 9, 9> da = a.topLeftCorner<9, 9>(), db = b.topLeftCorner<9, 9>();
  const Eigen::Matrix<double, 9, 1> s = db.diagonal().cwiseSqrt().cwiseInverse();
  return (s.asDiagonal() * (da - db) * s.asDiagonal()).cwiseAbs().maxCoeff();  // in correlation units
}
}  // namespace

// The reference is the covariance propagated sample by sample. The 20 ms epoch averages C_n_b over up to
// 0.2 rad of turn; closing at 0.01 rad keeps it close to the reference.
TEST(CovarianceEpochs, AFastTurnIsPropagatedAsIfSampleBySample) {
  AidingOptions per_sample;
  per_sample.covariance_interval_s = 0.0;
  const ErrorCovariance reference = swingCovariance(per_sample);
  AidingOptions turn_rule;  // the defaults: 20 ms, closed at 0.01 rad of turn
  AidingOptions averaged;
  averaged.epoch_turn_rad = std::numeric_limits<double>::infinity();
  const double with_rule = navBlockDifference(swingCovariance(turn_rule), reference);
  const double without = navBlockDifference(swingCovariance(averaged), reference);
  std::printf("navigation covariance vs per sample: %.4f with the turn rule, %.4f with 20 ms epochs\n", with_rule,
              without);
  EXPECT_LT(with_rule, 0.01);
  EXPECT_GT(without, 3.0 * with_rule);
}

// A 0.1 s stance (40 samples) that begins and ends inside 20 ms epochs: every stance sample after the
// first is in an epoch that gets a ZUPT, and the only moving sample in one is the stance's next.
TEST(CovarianceEpochs, AStanceIsAidedOverAllItsSamples) {
  AidingOptions o;
  o.zaru = false;  // ZUPT alone corrects
  ErrorStateFilter filter(o, ImuNoise{}, InitialUncertainty{}, start().position(), 0.0);
  Strapdown strapdown(StrapdownOptions{}, start());
  constexpr int kBefore = 5, kStance = 40, kAfter = 20;
  std::vector<bool> still(kBefore + kStance + kAfter, false);
  for (int k = kBefore; k < kBefore + kStance; ++k) still[k] = true;
  std::vector<bool> aided(still.size(), false);
  int epoch_begin = 0;
  NavState nav = start();
  for (int k = 0; k < static_cast<int>(still.size()); ++k) {
    const double t = (k + 1) * kDt_s;
    const ImuSample s = sample(t, Eigen::Vector3d::Zero(), nav.C_n_b.transpose() * Eigen::Vector3d(0.0, 0.0, -9.81));
    nav = strapdown.step(s);
    nav.vel_n_m_s = Eigen::Vector3d(0.01, 0.0, 0.0);  // a small velocity error for the ZUPT to see
    if (!filter.step(nav, strapdown.lastEarth(), s, still[k])) continue;
    for (int j = epoch_begin; j <= k; ++j) aided[j] = filter.corrected();
    epoch_begin = k + 1;
    strapdown.correct(nav);
  }
  int stance_aided = 0, moving_aided = 0;
  for (std::size_t k = 0; k < still.size(); ++k) (still[k] ? stance_aided : moving_aided) += aided[k] ? 1 : 0;
  EXPECT_EQ(stance_aided, kStance - 1);  // the first closes the moving epoch before it
  EXPECT_EQ(moving_aided, 1);
  EXPECT_TRUE(aided[kBefore + kStance]);
}
