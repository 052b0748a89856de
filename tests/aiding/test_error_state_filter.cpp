// The filter's own contracts: the covariance stays symmetric positive definite through a run, the
// gyro scale/misalignment states learn what the stops make observable, and heading is never corrected
// by ZUPT or NHC (the held states).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "core/nav/rotation.hpp"
#include "tests/aiding/zupt_harness.hpp"

using namespace sd;

namespace {
// Runs the rectangle with an otherwise ideal IMU whose gyros have the given K, and calls `check` with
// the pipeline after every pushed sample.
template <typename Check>
void runRectangle(const Eigen::Matrix3d& k_true, AidingMode mode, int laps, Check check) {
  std::string error;
  sim::ScenarioOptions so;
  so.laps = laps;
  const auto scenario = sim::makeScenario("rectangle", so, error);
  sim::ImuErrorModel model = *sim::imuPreset("imu300cc");
  model.gyro.scale_factor = k_true.diagonal();
  model.gyro.misalignment = k_true;
  model.gyro.misalignment.diagonal().setZero();
  sim::Simulator simulator(*scenario, model, 3);
  PipelineOptions po;
  po.initial = simulator.initialTruth().nav;
  po.aiding = mode;
  po.noise = sim::noiseFromModel(model);
  po.noise->gyro_scale_misalignment = 0.01;
  Pipeline pipeline(po);
  sim::SimSample s;
  while (simulator.next(s)) {
    pipeline.push(s.imu);
    check(pipeline);
  }
}
}  // namespace

TEST(ErrorStateFilter, CovarianceStaysSymmetricPositiveDefinite) {
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
  k(2, 2) = 0.008;
  std::size_t n = 0;
  double worst_asymmetry = 0.0, smallest_eigen = 1.0;
  runRectangle(k, AidingMode::ZuptNhc, 2, [&](const Pipeline& p) {
    if (++n % 500) return;
    const ErrorCovariance& P = p.filter().covariance();
    worst_asymmetry = std::max(worst_asymmetry, (P - P.transpose()).cwiseAbs().maxCoeff());
    // Scale to unit diagonal so the eigenvalues compare states of different units.
    const ErrorVector d = P.diagonal().cwiseSqrt().cwiseInverse();
    const ErrorCovariance corr = d.asDiagonal() * P * d.asDiagonal();
    smallest_eigen = std::min(smallest_eigen, Eigen::SelfAdjointEigenSolver<ErrorCovariance>(corr).eigenvalues()(0));
  });
  EXPECT_LT(worst_asymmetry, 1e-18);  // symmetrised every epoch (P entries are up to ~1)
  EXPECT_GT(smallest_eigen, 0.0);
}

TEST(ErrorStateFilter, MisalignmentThatTurnsTiltIsEstimatedConsistently) {
  // Gyro x and y seeing 0.5 % / -0.4 % of the z rate tilt the solution at every corner (0.45 deg per
  // 90 deg); the stops after a corner show that tilt, partly confounded with the accelerometer biases,
  // so K(0,2) and K(1,2) are weakly observable: over five laps their sigma falls from the 1 % prior to
  // ~0.5-0.6 % and the estimate must stay within 3 sigma of the truth.
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
  k(0, 2) = 0.005;
  k(1, 2) = -0.004;
  Eigen::Matrix3d k_est;
  double sigma_02 = 0.0, sigma_12 = 0.0;
  runRectangle(k, AidingMode::ZuptNhc, 5, [&](const Pipeline& p) {
    k_est = p.filter().gyroScale();
    const ErrorCovariance& P = p.filter().covariance();
    sigma_02 = std::sqrt(P(es::kGyroScale + 2, es::kGyroScale + 2));
    sigma_12 = std::sqrt(P(es::kGyroScale + 5, es::kGyroScale + 5));
  });
  std::printf("K(0,2) %.4f (true 0.005, sigma %.4f), K(1,2) %.4f (true -0.004, sigma %.4f)\n", k_est(0, 2), sigma_02,
              k_est(1, 2), sigma_12);
  EXPECT_LT(sigma_02, 0.008);  // learnt something: below 0.8 x the 1 % prior
  EXPECT_LT(sigma_12, 0.008);
  EXPECT_NEAR(k_est(0, 2), 0.005, 3.0 * sigma_02);
  EXPECT_NEAR(k_est(1, 2), -0.004, 3.0 * sigma_12);
}

TEST(ErrorStateFilter, HeadingSigmaGrowsWithTheTurnedAngle) {
  // The z scale factor is unobservable without a heading reference: the heading sigma must grow by
  // about prior x turned angle (1 % of 2 laps x 360 deg = 7.2 deg) and never shrink at a stop.
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
  double first = -1.0, last = 0.0, worst_drop = 0.0;
  runRectangle(k, AidingMode::ZuptNhc, 2, [&](const Pipeline& p) {
    const double s = p.current().sigma_yaw_rad;
    if (!std::isfinite(s)) return;
    if (first < 0.0) first = s;
    worst_drop = std::max(worst_drop, last - s);
    last = s;
  });
  const double grown_deg = units::radToDeg(std::sqrt(last * last - first * first));
  std::printf("heading sigma %.2f -> %.2f deg (grown %.2f deg)\n", units::radToDeg(first), units::radToDeg(last), grown_deg);
  EXPECT_GT(grown_deg, 0.8 * 7.2);
  // ZARU may tighten heading through the z gyro bias: a little, not the collapse ZUPT/NHC would cause.
  EXPECT_LT(units::radToDeg(worst_drop), 0.5);
}

TEST(ErrorStateFilter, PositionUncertaintyTakesHeadingThroughExactly) {
  // The reported horizontal covariance is the second moment of e = r_est - exp(phi) (r_est - e_r) for
  // phi_z ~ N(0, s^2) and e_r ~ N(0, P_rr) (the filter's error definition), at a heading sigma of
  // 15 deg, 10 m from the origin. Monte Carlo with 400k draws: the sampling error of a variance is
  // sqrt(2 / N) = 0.2 % for a Gaussian; the banana's tails are heavier, so 1.5 % is the tolerance.
  const Eigen::Vector3d r_n_m(8.0, 6.0, 0.0);
  PosAttCovariance p = PosAttCovariance::Zero();
  p.topLeftCorner<3, 3>() << 0.04, 0.01, 0.0, 0.01, 0.02, 0.0, 0.0, 0.0, 0.01;
  const double s = units::degToRad(15.0);
  p(5, 5) = s * s;
  const PositionUncertainty u = positionUncertainty(p, r_n_m);

  sim::NormalRng rng(7, 1);
  const Eigen::LLT<Eigen::Matrix2d> chol(p.topLeftCorner<2, 2>());
  Eigen::Matrix2d mse = Eigen::Matrix2d::Zero();
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d e_r = chol.matrixL() * Eigen::Vector2d(rng.next(), rng.next());
    const Eigen::Matrix3d turn = dcmFromRotationVector(Eigen::Vector3d(0.0, 0.0, s * rng.next()));
    const Eigen::Vector3d r_true = turn * (r_n_m - Eigen::Vector3d(e_r.x(), e_r.y(), 0.0));
    const Eigen::Vector2d e = (r_n_m - r_true).head<2>();
    mse += e * e.transpose() / n;
  }
  EXPECT_NEAR(u.sigma_ned_m.x() * u.sigma_ned_m.x(), mse(0, 0), 0.015 * mse(0, 0));
  EXPECT_NEAR(u.sigma_ned_m.y() * u.sigma_ned_m.y(), mse(1, 1), 0.015 * mse(1, 1));
  EXPECT_NEAR(u.cov_ne_m2, mse(0, 1), 0.015 * std::sqrt(mse(0, 0) * mse(1, 1)));
  // The first-order covariance misses the radial spread: along r (the minor axis) it is well short.
  const Eigen::Vector2d radial = r_n_m.head<2>().normalized();
  Eigen::Matrix2d linear = p.topLeftCorner<2, 2>() + s * s * Eigen::Vector2d(-r_n_m.y(), r_n_m.x()) *
                                                          Eigen::Vector2d(-r_n_m.y(), r_n_m.x()).transpose();
  Eigen::Matrix2d reported;
  reported << u.sigma_ned_m.x() * u.sigma_ned_m.x(), u.cov_ne_m2, u.cov_ne_m2, u.sigma_ned_m.y() * u.sigma_ned_m.y();
  std::printf("radial variance: Monte Carlo %.4f, reported %.4f, first order %.4f m^2\n", radial.dot(mse * radial),
              radial.dot(reported * radial), radial.dot(linear * radial));
  EXPECT_LT(radial.dot(linear * radial), 0.8 * radial.dot(mse * radial));
  // At a small heading sigma it is the first-order covariance.
  p(5, 5) = 1e-8;
  const PositionUncertainty small = positionUncertainty(p, r_n_m);
  EXPECT_NEAR(small.sigma_ned_m.x(), std::sqrt(0.04 + 1e-8 * 36.0), 1e-9);
  EXPECT_NEAR(small.cov_ne_m2, 0.01 - 1e-8 * 48.0, 1e-9);
}

// Levelling makes the rest's mean specific force vertical, so the tilt took up the horizontal
// accelerometer bias: after levelledTiltPrior a still, level unit's horizontal velocity error rate
// -[g x] phi + C_n_b dba has only the levelling noise left, and the tilt sigma is the bias's through g.
TEST(ErrorStateFilter, LevelledTiltPriorIsTheAccelBiasSeenThroughGravity) {
  const InitialUncertainty init;
  ErrorStateFilter f(AidingOptions{}, ImuNoise{}, init, Geodetic{0.9, -0.05, 0.0}, 0.0);
  const Eigen::Matrix3d c_n_b = dcmFromEuler(EulerAngles{0.28, -0.51, 0.7});
  const double g = 9.81, level_sigma = 1e-4;
  f.levelledTiltPrior(c_n_b, g, level_sigma);
  const ErrorCovariance& p = f.covariance();
  ErrorRow h_n = ErrorRow::Zero(), h_e = ErrorRow::Zero();
  const Eigen::Matrix3d g_cross = skew(Eigen::Vector3d(0.0, 0.0, g));
  h_n.segment<3>(es::kAtt) = -g_cross.row(0);
  h_n.segment<3>(es::kAccelBias) = c_n_b.row(0);
  h_e.segment<3>(es::kAtt) = -g_cross.row(1);
  h_e.segment<3>(es::kAccelBias) = c_n_b.row(1);
  const double noise = g * level_sigma;
  EXPECT_NEAR(std::sqrt(h_n.dot(p * h_n.transpose())), noise, 1e-9);
  EXPECT_NEAR(std::sqrt(h_e.dot(p * h_e.transpose())), noise, 1e-9);
  const double tilt = std::hypot(init.accel_bias_m_s2 / g, level_sigma);
  EXPECT_NEAR(std::sqrt(p(es::kAtt, es::kAtt)), tilt, 1e-12);
  EXPECT_NEAR(std::sqrt(p(es::kAtt + 1, es::kAtt + 1)), tilt, 1e-12);
  EXPECT_NEAR(std::sqrt(p(es::kAtt + 2, es::kAtt + 2)), init.yaw_rad, 1e-15);  // heading untouched
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<ErrorCovariance>(p).eigenvalues().minCoeff(), -1e-15);
}

