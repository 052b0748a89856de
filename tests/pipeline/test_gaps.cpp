// Link gaps (core/pipeline/gap_guard.hpp): found, never integrated as one step, the uncertainty grown
// by the motion bounds, and a still unit re-levelled and ZUPTed at once after the gap.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "core/nav/geodesy.hpp"
#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/gap_guard.hpp"
#include "core/pipeline/pipeline.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/scenarios.hpp"
#include "core/sim/simulate.hpp"
#include "tests/sample_util.hpp"

using namespace sd;

namespace {
constexpr double kT = 1.0 / 207.0;

using test::rateSample;

struct StillRun {
  std::vector<PipelineOutput> outputs;
  NavState truth;
  std::size_t gaps = 0;
  std::vector<PipelineOutput> pushed, smoothed;  // with `smooth`: the forward outputs and their smoothing
  bool smooth_ok = false;
};

// A still imu300cc for `duration_s`; the samples in (gap_from_s, gap_from_s + gap_s] are dropped and
// the next one covers the whole hole (as the DMU decoder reports it after a replug), flagged or not.
StillRun stillWithGap(double duration_s, double gap_from_s, double gap_s, bool flagged, AidingMode aiding,
                      std::uint64_t seed = 5, bool smooth = false) {
  std::string error;
  sim::ScenarioOptions so;
  so.duration_s = duration_s;
  const auto scenario = sim::makeScenario("static", so, error);
  const auto model = sim::imuPreset("imu300cc");
  sim::Simulator simulator(*scenario, *model, seed);
  PipelineOptions po;
  po.initial = simulator.initialTruth().nav;
  po.aiding = aiding;
  po.record_for_smoothing = smooth;
  Pipeline pipeline(po);
  StillRun run;
  run.truth = po.initial;
  run.outputs.push_back(pipeline.current());
  sim::SimSample s;
  double last_kept_s = po.initial.time_s;
  while (simulator.next(s)) {
    ImuSample x = s.imu;
    const double t = x.time_s - po.initial.time_s;
    if (t > gap_from_s && t <= gap_from_s + gap_s) continue;
    if (x.time_s - x.dt_s > last_kept_s + 1e-9) {
      x.dt_s = x.time_s - last_kept_s;  // the sample after the hole spans it
      if (flagged) x.flags |= sample_flags::kGap;
    }
    last_kept_s = x.time_s;
    for (const auto& o : pipeline.push(x)) run.outputs.push_back(o);
  }
  for (const auto& o : pipeline.finish()) run.outputs.push_back(o);
  run.gaps = pipeline.gaps();
  if (smooth) {
    run.pushed = run.outputs;  // the start output first, as the smoother counts it
    run.smoothed = run.pushed;
    run.smooth_ok = pipeline.smooth(run.smoothed);
  }
  return run;
}

double horizontalOffset(const NavState& a, const NavState& b) {
  const Eigen::Vector3d ned = nedFromGeodetic(a.position(), b.position());
  return std::hypot(ned.x(), ned.y());
}
}  // namespace

TEST(GapGuard, FewDroppedSamplesAreNoGap) {
  // Shorter than min_gap_s (0.05 s): no restart (bridged: tests/pipeline/test_dropped_samples.cpp).
  GapGuard g{GapOptions{}};
  const Eigen::Vector3d w(0.01, -0.02, 0.03), f(0.1, 0.2, -9.8);
  double t = 0.0;
  for (int k = 0; k < 50; ++k) g.check(rateSample(t += kT, kT, w, f));
  EXPECT_FALSE(g.check(rateSample(t += 6 * kT, 6 * kT, w, f, sample_flags::kGap)).gap());
  EXPECT_TRUE(g.check(rateSample(t += 0.2, 0.2, w, f, sample_flags::kGap)).gap());
}

TEST(GapGuard, FindsFlaggedGapsAndTimeJumpsAndTrimsTheSampleAfter) {
  GapOptions no_minimum;
  no_minimum.min_gap_s = 0.0;  // the classification by intervals alone
  GapGuard g{no_minimum};
  const Eigen::Vector3d w(0.01, -0.02, 0.03), f(0.1, 0.2, -9.8);
  double t = 0.0;
  for (int k = 0; k < 50; ++k) {
    t += kT * (k % 2 ? 1.02 : 0.98);  // jitter is no gap
    EXPECT_FALSE(g.check(rateSample(t, kT * (k % 2 ? 1.02 : 0.98), w, f)).gap()) << k;
  }
  EXPECT_NEAR(g.typicalInterval_s(), kT, 0.03 * kT);
  // The replug sample: 18.5 s of interval from host time.
  t += 18.5;
  const GapCheck c = g.check(rateSample(t, 18.5, w, f, sample_flags::kGap | sample_flags::kHostTime));
  ASSERT_TRUE(c.gap());
  EXPECT_NEAR(c.missing_s, 18.5 - g.typicalInterval_s(), 1e-12);
  EXPECT_DOUBLE_EQ(c.sample.dt_s, g.typicalInterval_s());
  EXPECT_DOUBLE_EQ(c.sample.time_s, t);
  EXPECT_TRUE((c.sample.dtheta_rad - w * c.sample.dt_s).norm() < 1e-15);
  EXPECT_TRUE((c.sample.dvel_m_s - f * c.sample.dt_s).norm() < 1e-15);
  // Two lost packets (flagged): a gap of two periods. An unflagged 2.5-period interval is not a jump;
  // an unflagged 4-period one is (a file's time stamps skip). Increments-only samples scale.
  const double T = g.typicalInterval_s();
  EXPECT_NEAR(g.check(rateSample(t + 3 * T, 3 * T, w, f, sample_flags::kGap)).missing_s, 2 * T, 1e-12);
  EXPECT_FALSE(g.check(rateSample(t + 5.5 * T, 2.5 * T, w, f)).gap());
  ImuSample inc;
  inc.time_s = t + 9.5 * T;
  inc.dt_s = 4 * T;
  inc.dvel_m_s = f * inc.dt_s;
  const GapCheck j = g.check(inc);
  ASSERT_TRUE(j.gap());
  EXPECT_NEAR((j.sample.dvel_m_s / j.sample.dt_s - f).norm(), 0.0, 1e-12);
  EXPECT_TRUE(j.sample.has(sample_flags::kGap));
  // A logger that restarted its counts: the increments cover one period only, and are kept.
  ImuSample one = inc;
  one.time_s += 30.0;
  one.dt_s = 30.0;
  one.dvel_m_s = f * T;
  const GapCheck o = g.check(one);
  ASSERT_TRUE(o.gap());
  EXPECT_NEAR((o.sample.dvel_m_s - f * T).norm(), 0.0, 1e-12);
}

TEST(GapGuard, UncertaintyGrowsByTheMotionBounds) {
  const MotionBounds b = MotionBounds::cart();
  const ImuNoise noise;
  ErrorCovariance P = ErrorCovariance::Identity() * 1e-6;
  const Eigen::Vector3d r(3.0, 4.0, 0.0), v(0.5, 0.0, 0.0);
  // 18 s: velocity unknown (2 m/s^2 reach 2 m/s in 1 s), position by speed x time.
  const ErrorCovariance L = covarianceAcrossGap(P, 18.0, b, noise, r, v, true);
  EXPECT_NEAR(std::sqrt(L(es::kVel, es::kVel)), b.speed_m_s, 1e-9);
  EXPECT_NEAR(std::sqrt(L(es::kVel + 2, es::kVel + 2)), b.vertical_speed_m_s, 1e-9);
  EXPECT_DOUBLE_EQ(L(es::kVel, es::kPos), 0.0);
  // The position about the estimate: dr = e_r + [r x] phi, so the heading noise (which moves no past
  // position) must not show in dr: dr's horizontal sigma is speed x time (plus the old 1 mm).
  const PositionUncertainty u = positionUncertainty(posAttBlock(L), r);
  // Heading is capped at a uniform heading's sigma, pi / sqrt(3); the exact reporting then spreads the
  // ellipse's eccentric part, not its size: the trace is what matters.
  const double h2 = u.sigma_ned_m.x() * u.sigma_ned_m.x() + u.sigma_ned_m.y() * u.sigma_ned_m.y();
  EXPECT_NEAR(std::sqrt(h2 / 2.0), b.speed_m_s * 18.0, 0.01);
  EXPECT_NEAR(std::sqrt(L(es::kAtt + 2, es::kAtt + 2)), M_PI / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(std::sqrt(L(es::kAtt, es::kAtt)), std::sqrt(1e-6 + b.tilt_rad * b.tilt_rad), 1e-9);
  // 20 ms (four lost packets): coasted, tiny growth; the velocity error carries into position.
  P(es::kVel, es::kVel) = 0.01 * 0.01;
  const ErrorCovariance S = covarianceAcrossGap(P, 0.02, b, noise, r, v, false);
  const double dv = b.accel_m_s2 * 0.02, dr = 0.5 * b.accel_m_s2 * 0.02 * 0.02;
  EXPECT_NEAR(S(es::kVel, es::kVel), 1e-4 + dv * dv, 1e-12);
  // The position about the estimate, dr = e_r + [r x] phi, grows by e_v t and the acceleration bound;
  // the attitude noise of the gap leaves it alone.
  const auto drCov = [&](const ErrorCovariance& c) {
    Eigen::Matrix<double, 3, 6> t;
    t << Eigen::Matrix3d::Identity(), skew(r);
    return Eigen::Matrix3d(t * posAttBlock(c) * t.transpose());
  };
  const Eigen::Matrix3d grown = drCov(S) - drCov(P);
  EXPECT_NEAR(grown(1, 1), dr * dr + 0.02 * 0.02 * 1e-6, 1e-12);
  EXPECT_NEAR(grown(0, 0), dr * dr + 0.02 * 0.02 * 1e-4, 1e-12);
  EXPECT_NEAR(S(es::kPos, es::kVel), 0.02 * 1e-4, 1e-12);
  const double turn = b.turn_rate_rad_s * 0.02;
  EXPECT_NEAR(S(es::kAtt + 2, es::kAtt + 2), 1e-6 + turn * turn, 1e-12);
}

TEST(GapGuard, StillTestHoldsItsFalseAlarmRateAndSeesMotion) {
  ImuNoise noise;
  noise.accel_white_m_s2_sqrt_hz.setConstant(0.036 * std::sqrt(kT));  // imu300cc per-sample sigmas
  noise.gyro_white_rad_s_sqrt_hz.setConstant(0.0094 * std::sqrt(kT));
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  const auto window = [&](double accel_amp, double rate) {
    std::vector<ImuSample> w;
    for (int k = 0; k < 104; ++k) {
      const Eigen::Vector3d f(0.1 + 0.036 * n01(rng) + accel_amp * std::sin(0.2 * k), 0.036 * n01(rng),
                              -9.8 + 0.036 * n01(rng));
      const Eigen::Vector3d g(0.0094 * n01(rng), 0.0094 * n01(rng), rate + 0.0094 * n01(rng));
      w.push_back(rateSample(k * kT, kT, g, f));
    }
    return w;
  };
  int false_alarms = 0;
  const int trials = 3000;
  for (int i = 0; i < trials; ++i) false_alarms += stillWindow(window(0.0, 0.0), noise, Eigen::Vector3d::Zero(), 9.8005, 1e-3) ? 0 : 1;
  // 1e-3 of 3000 is 3: Poisson, P(X > 12) < 1e-4.
  EXPECT_LE(false_alarms, 12);
  // A push of 0.1 m/s^2 amplitude and a 2 deg/s turn are motion.
  EXPECT_FALSE(stillWindow(window(0.1, 0.0), noise, Eigen::Vector3d::Zero(), 9.8005, 1e-3));
  EXPECT_FALSE(stillWindow(window(0.0, units::degToRad(2.0)), noise, Eigen::Vector3d::Zero(), 9.8005, 1e-3));
}

TEST(PipelineGaps, StillUnitThroughAn18sGapEndsWhereItStood) {
  // 30 s still, 18 s without samples from t = 20 s, then 12 s still (the unplug).
  const StillRun run = stillWithGap(50.0, 20.0, 18.0, true, AidingMode::Zupt);
  ASSERT_EQ(run.gaps, 1u);
  std::size_t marked = 0;
  for (const auto& o : run.outputs) {
    if (o.gap_before_s > 0.0) {
      ++marked;
      EXPECT_NEAR(o.gap_before_s, 18.0, 2 * kT);
      // The first output after the gap: still known to be still, ZUPTed at once.
      EXPECT_TRUE(o.zupt);
    }
  }
  EXPECT_EQ(marked, 1u);
  const PipelineOutput& last = run.outputs.back();
  const double offset = horizontalOffset(last.nav, run.truth);
  const double speed = last.nav.vel_n_m_s.norm();
  const EulerAngles e = eulerFromDcm(last.nav.C_n_b), e0 = eulerFromDcm(run.truth.C_n_b);
  std::printf("18 s gap, zupt: offset %.4f m, speed %.5f m/s, pitch error %.4f deg, 1-sigma N %.2f E %.2f m\n", offset,
              speed, units::radToDeg(e.pitch_rad - e0.pitch_rad), last.sigma_pos_ned_m.x(), last.sigma_pos_ned_m.y());
  // A still unit: the gap added no motion. What is left is the ZUPT-held drift of 50 s at rest
  // (mm) and the levelling error (the accelerometer noise over the 0.5 s window: 0.036 / sqrt(104) / g
  // = 0.02 deg, plus the bias the rest taught).
  EXPECT_LT(offset, 0.05);
  EXPECT_LT(speed, 0.005);
  EXPECT_LT(std::abs(units::radToDeg(e.pitch_rad - e0.pitch_rad)), 0.2);
  EXPECT_LT(std::abs(units::radToDeg(e.roll_rad - e0.roll_rad)), 0.2);
  // ... and inside its 1-sigma, which the gap grew by the cart's 2 m/s over 18 s.
  EXPECT_LT(offset, std::hypot(last.sigma_pos_ned_m.x(), last.sigma_pos_ned_m.y()));
  EXPECT_GT(last.sigma_pos_ned_m.x(), 0.5 * 2.0 * 18.0);
  // Every output after the gap starts at or after its end: nothing was integrated across it.
  for (std::size_t k = 1; k < run.outputs.size(); ++k) {
    EXPECT_LE(run.outputs[k].nav.time_s - run.outputs[k - 1].nav.time_s, 18.0 + 2 * kT);
  }
}

TEST(PipelineGaps, SmoothingWorksOnEachStretchBetweenGaps) {
  // The backward pass cannot run through the covariance reset at a gap; each stretch is smoothed on
  // its own. Smoothing adds information, so no smoothed 1-sigma exceeds the forward one (to rounding);
  // the last output of each stretch is the forward one (its smoothed error is zero); and the still
  // unit still ends where it stood.
  const StillRun run = stillWithGap(50.0, 20.0, 18.0, true, AidingMode::Zupt, 5, true);
  ASSERT_EQ(run.gaps, 1u);
  ASSERT_TRUE(run.smooth_ok);
  ASSERT_EQ(run.smoothed.size(), run.pushed.size());
  std::size_t after_gap = 0;
  for (std::size_t k = 0; k < run.pushed.size(); ++k) {
    if (run.pushed[k].gap_before_s > 0.0) after_gap = k;
    // At the outputs that close a covariance epoch (where the forward 1-sigma changes); between them the
    // smoothed variance is interpolated over the 20 ms epoch.
    const bool epoch = k > 0 && run.pushed[k].sigma_pos_ned_m != run.pushed[k - 1].sigma_pos_ned_m;
    for (int i = 0; epoch && i < 3; ++i)
      ASSERT_LE(run.smoothed[k].sigma_pos_ned_m[i], run.pushed[k].sigma_pos_ned_m[i] * (1.0 + 1e-9)) << k;
  }
  ASSERT_GT(after_gap, 0u);
  // The stretch before the gap was smoothed (its ZUPTs moved the solution back in time) up to its
  // last output, which is the forward one: nothing from after the gap reached back across it.
  double moved_m_s = 0.0;
  for (std::size_t k = 1; k + 1 < after_gap; ++k)
    moved_m_s = std::max(moved_m_s, (run.smoothed[k].nav.vel_n_m_s - run.pushed[k].nav.vel_n_m_s).norm());
  std::printf("smoothed before the gap: largest velocity change %.3g m/s\n", moved_m_s);
  EXPECT_GT(moved_m_s, 1e-5);
  EXPECT_EQ(run.smoothed[after_gap - 1].nav.vel_n_m_s, run.pushed[after_gap - 1].nav.vel_n_m_s);
  EXPECT_EQ(run.smoothed[after_gap - 1].nav.lat_rad, run.pushed[after_gap - 1].nav.lat_rad);
  const PipelineOutput& last = run.smoothed.back();
  EXPECT_LT(horizontalOffset(last.nav, run.truth), 0.05);
  EXPECT_LT(last.nav.vel_n_m_s.norm(), 0.005);
  for (const auto& o : run.smoothed) ASSERT_TRUE(std::isfinite(o.nav.lat_rad) && o.nav.vel_n_m_s.allFinite());
}

TEST(PipelineGaps, AFileWithATimeJumpGivesTheSameAsAFlaggedGap) {
  const StillRun flagged = stillWithGap(40.0, 15.0, 18.0, true, AidingMode::Zupt);
  const StillRun jump = stillWithGap(40.0, 15.0, 18.0, false, AidingMode::Zupt);
  ASSERT_EQ(flagged.outputs.size(), jump.outputs.size());
  EXPECT_EQ(jump.gaps, 1u);
  for (std::size_t k = 0; k < flagged.outputs.size(); ++k) {
    ASSERT_EQ(flagged.outputs[k].nav.lat_rad, jump.outputs[k].nav.lat_rad) << k;
    ASSERT_EQ(flagged.outputs[k].nav.vel_n_m_s, jump.outputs[k].nav.vel_n_m_s) << k;
  }
}

TEST(PipelineGaps, WithoutAidingTheGapAddsNoMotion) {
  // Pure INS drifts at rest anyway (imu300cc: metres in 30 s), but the gap itself adds nothing: the
  // position does not move across it (the velocity is unknown, so not coasted) and the velocity
  // starts again from zero (one-step integration gave ~100 m and -21 m/s here).
  const StillRun run = stillWithGap(30.0, 10.0, 18.0, true, AidingMode::None);
  std::size_t k = 1;
  while (k < run.outputs.size() && !(run.outputs[k].gap_before_s > 0.0)) ++k;
  ASSERT_LT(k, run.outputs.size());
  const PipelineOutput &before = run.outputs[k - 1], &after = run.outputs[k];
  EXPECT_LT(horizontalOffset(after.nav, before.nav), 9.81 * kT * kT);  // one sample from rest
  EXPECT_LT(after.nav.vel_n_m_s.norm(), 9.81 * kT);
  EXPECT_GT(before.nav.vel_n_m_s.norm(), 10.0 * after.nav.vel_n_m_s.norm());  // the drift before did not carry over
}
