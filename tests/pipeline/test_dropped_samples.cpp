// Dropped samples shorter than a link gap (GapCheck::bridge): bridged by samples interpolated between
// their neighbours, integrated without outputs of their own. Holding the next row's rate over the
// whole interval instead errs by the rate's change over the hole, which on a foot's swing is mm per
// dropped sample.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/nav/rotation.hpp"
#include "core/pipeline/gap_guard.hpp"
#include "core/pipeline/pipeline.hpp"
#include "tests/sample_util.hpp"

using namespace sd;

namespace {
constexpr double kH = 0.0025;  // 400 Hz, as x-io's NGIMU logs
using test::rateSample;

// A yaw swing w(t) = A sin(2 pi f t) about body z, level (f_b along -z): rows are interval means over
// (t - h, t]. Two samples are dropped at each rising zero crossing of w, where its change is fastest
// and of one sign, so holding errs the same way every time.
constexpr double kA_rad_s = 5.0, kF_hz = 2.0, kDuration_s = 10.0, kG = 9.78;
constexpr int kPerCycle = static_cast<int>(1.0 / (kF_hz * kH));  // 200 samples

double angleAt(double t) { return kA_rad_s * (1.0 - std::cos(2.0 * std::numbers::pi * kF_hz * t)) / (2.0 * std::numbers::pi * kF_hz); }

struct Swing {
  std::vector<ImuSample> rows;
  double hold_error_rad = 0.0;  // what holding each row's rate over its whole interval would give
};

Swing swing(bool drop) {
  Swing s;
  const int n = static_cast<int>(kDuration_s / kH);
  double last_t = 0.0;
  for (int k = 1; k <= n; ++k) {
    const double t = k * kH;
    const int phase = k % kPerCycle;
    if (drop && k > kPerCycle && (phase == 1 || phase == 2)) continue;  // just after each crossing
    const double w = (angleAt(t) - angleAt(t - kH)) / kH;
    const double dt = t - last_t;
    s.hold_error_rad += w * dt - (angleAt(t) - angleAt(last_t));
    s.rows.push_back(rateSample(t, dt, Eigen::Vector3d(0.0, 0.0, w), Eigen::Vector3d(0.0, 0.0, -kG)));
    last_t = t;
  }
  return s;
}

struct SwingRun {
  double yaw_rad = 0.0;
  std::size_t outputs = 0;
  std::size_t bridged_samples = 0, holes = 0;
  double sigma_pos_m = 0.0;  // forward, horizontal (aided)
  bool smoothed = false;
};

SwingRun run(const std::vector<ImuSample>& rows, AidingMode aiding) {
  PipelineOptions o;
  o.aiding = aiding;
  o.record_for_smoothing = aiding != AidingMode::None;
  Pipeline p(o);
  std::vector<PipelineOutput> out{p.current()};
  for (const auto& r : rows)
    for (const auto& x : p.push(r)) out.push_back(x);
  for (const auto& x : p.finish()) out.push_back(x);
  SwingRun result;
  result.yaw_rad = eulerFromDcm(out.back().nav.C_n_b).yaw_rad;
  result.outputs = out.size();
  result.bridged_samples = p.bridgedSamples();
  result.holes = p.bridgedHoles();
  result.sigma_pos_m = std::hypot(out.back().sigma_pos_ned_m.x(), out.back().sigma_pos_ned_m.y());
  if (aiding != AidingMode::None) result.smoothed = p.smooth(out);
  return result;
}
}  // namespace

TEST(DroppedSamples, AreBridgedBetweenTheirNeighbours) {
  GapGuard g{GapOptions{}};
  const Eigen::Vector3d w0(0.1, -0.2, 0.3), f0(0.5, 0.2, -9.8), w1(1.0, 0.4, -0.3), f1(2.0, -1.0, -7.0);
  double t = 0.0;
  for (int k = 0; k < 50; ++k) EXPECT_TRUE(g.check(rateSample(t += kH, kH, w0, f0)).bridge.empty());
  // Two samples dropped: the next row spans three intervals.
  const GapCheck c = g.check(rateSample(t + 3 * kH, 3 * kH, w1, f1));
  ASSERT_FALSE(c.gap());
  ASSERT_EQ(c.bridge.size(), 2u);
  for (int j = 0; j < 2; ++j) {
    const double a = (j + 1) / 3.0;
    const ImuSample& b = c.bridge[static_cast<std::size_t>(j)];
    EXPECT_NEAR(b.time_s, t + (j + 1) * kH, 1e-12);
    EXPECT_NEAR(b.dt_s, kH, 1e-15);
    EXPECT_NEAR((b.gyro_rad_s - ((1 - a) * w0 + a * w1)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((b.dvel_m_s - ((1 - a) * f0 + a * f1) * kH).norm(), 0.0, 1e-12);
  }
  // The row itself covers its own share.
  EXPECT_NEAR(c.sample.dt_s, kH, 1e-15);
  EXPECT_NEAR((c.sample.dtheta_rad - w1 * kH).norm(), 0.0, 1e-15);
  t += 3 * kH;
  // Jitter is no hole; increments only (an integrating logger) cover their interval and are kept.
  EXPECT_TRUE(g.check(rateSample(t += 1.3 * kH, 1.3 * kH, w1, f1)).bridge.empty());
  ImuSample inc;
  inc.time_s = t + 3 * kH;
  inc.dt_s = 3 * kH;
  inc.dvel_m_s = f1 * inc.dt_s;
  const GapCheck i = g.check(inc);
  EXPECT_TRUE(i.bridge.empty());
  EXPECT_DOUBLE_EQ(i.sample.dt_s, 3 * kH);
  // A logger that halves its rate for good: bridged at first, then the typical interval follows.
  GapGuard halved{GapOptions{}};
  t = 0.0;
  for (int k = 0; k < 50; ++k) halved.check(rateSample(t += kH, kH, w1, f1));
  std::size_t bridged = 0;
  for (int k = 0; k < 200; ++k) bridged += halved.check(rateSample(t += 2 * kH, 2 * kH, w1, f1)).bridge.size();
  // A hole counts as 1.5 intervals in the running mean: +2.5 % a sample until 2h is under 1.5 typical
  // ones (1.025^n > 4/3: 12 samples), then it settles on 2h.
  EXPECT_NEAR(halved.typicalInterval_s(), 2 * kH, 0.01 * kH);
  EXPECT_GE(bridged, 10u);
  EXPECT_LE(bridged, 14u);
}

TEST(DroppedSamples, HolesCloseTogetherAreEachBridgedWhole) {
  GapGuard g{GapOptions{}};
  const Eigen::Vector3d w(0.1, 0.2, 0.3), f(0.0, 0.0, -9.8);
  double t = 0.0;
  for (int k = 0; k < 50; ++k) g.check(rateSample(t += kH, kH, w, f));
  const int holes[] = {7, 1, 3, 7, 2};  // intervals, in typical ones
  for (int m : holes) EXPECT_EQ(g.check(rateSample(t += m * kH, m * kH, w, f)).bridge.size(), static_cast<std::size_t>(m - 1)) << m;
  // Host time says when a sample arrived, not when it was taken: a late arrival is no hole.
  EXPECT_TRUE(g.check(rateSample(t += 3 * kH, 3 * kH, w, f, sample_flags::kHostTime)).bridge.empty());
}

TEST(DroppedSamples, ASwingThroughHolesKeepsItsAttitude) {
  const Swing full = swing(false), holed = swing(true);
  ASSERT_EQ(full.rows.size() - holed.rows.size(), 2u * (static_cast<std::size_t>(kDuration_s * kF_hz) - 1));
  // Holding would err by 3h x the rate's change over h at each hole (A 2 pi f h = 0.16 rad/s), 1.2e-3
  // rad a hole: 19 holes, 0.022 rad (1.3 deg), all one way.
  EXPECT_GT(holed.hold_error_rad, 0.02);
  const double yaw_full = run(full.rows, AidingMode::None).yaw_rad;
  const SwingRun bridged = run(holed.rows, AidingMode::None);
  // A line through the neighbours' interval means errs by ~ w'' (3h)^2 h / 8 per hole (w'' up to
  // A (2 pi f)^2 = 790 rad/s^3): 1e-5 rad each, 2e-4 rad for 19.
  EXPECT_NEAR(bridged.yaw_rad, yaw_full, 2e-4);
  EXPECT_EQ(bridged.holes, 19u);
  EXPECT_EQ(bridged.bridged_samples, 38u);
  // Under aiding too, one output per row (and the initial one), and the smoother takes them.
  const SwingRun aided = run(holed.rows, AidingMode::Zupt);
  EXPECT_EQ(aided.outputs, holed.rows.size() + 1);
  EXPECT_TRUE(aided.smoothed);
  // The filter propagates over the bridged time too (ErrorStateFilter::stepWithin): the uncertainty
  // grows as over the full record. Without it the 95 ms bridged of 10 s go missing, and the
  // position sigma, growing faster than t, ends 2.4 % low.
  const SwingRun aided_full = run(full.rows, AidingMode::Zupt);
  EXPECT_NEAR(aided.sigma_pos_m, aided_full.sigma_pos_m, 1e-3 * aided_full.sigma_pos_m);
}
