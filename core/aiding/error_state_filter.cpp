#include "core/aiding/error_state_filter.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "core/nav/earth.hpp"
#include "core/nav/rotation.hpp"

namespace sd {

namespace {
using es::kAccelBias;
using es::kAtt;
using es::kGyroBias;
using es::kGyroScale;
using es::kPos;
using es::kVel;

ErrorRow unitRow(int i) {
  ErrorRow h = ErrorRow::Zero();
  h(i) = 1.0;
  return h;
}

// Heading is unobservable from zero velocity and from the non-holonomic constraint, but the filter's
// velocity-heading correlations are built around the estimated velocity: a stop reached with 0.2 m/s of
// velocity error would "see" heading (the linearisation error of an EKF), and the solution would turn
// over-confident in heading after every leg. So ZUPT and NHC leave heading and the gyro z-row
// scale/misalignment alone (consider states, Schmidt 1966): their gain is zeroed and only their
// covariance follows.
}  // namespace

const ErrorVector& headingHeld() {
  static const ErrorVector mask = [] {
    ErrorVector m = ErrorVector::Ones();
    m(kAtt + 2) = 0.0;
    m.segment<3>(kGyroScale + 6).setZero();
    return m;
  }();
  return mask;
}

namespace {
// With the mount estimated the NHC must move heading: the operator gave the vehicle's heading, so the
// IMU's heading error is the mount's yaw error (initMountPrior), and learning one is learning the
// other. The cost is the velocity-heading path the hold closes (docs/aiding.md, Filter).
const ErrorVector& mountHeadingFree() {
  static const ErrorVector mask = [] {
    ErrorVector m = headingHeld();
    m(kAtt + 2) = 1.0;
    return m;
  }();
  return mask;
}

void resetScalePrior(ErrorCovariance& P, double sigma) {
  P.middleRows<9>(kGyroScale).setZero();
  P.middleCols<9>(kGyroScale).setZero();
  P.block<9, 9>(kGyroScale, kGyroScale).diagonal().setConstant(sigma * sigma);
}

// F * X for the F of a record (rows of sensor states are zero), for any number of columns: the
// 24x24 covariance and the 24x2 cross-covariance with the mount.
template <int Cols>
Eigen::Matrix<double, es::kStates, Cols> errorDynamics(const EpochPropagation& r,
                                                       const Eigen::Matrix<double, es::kStates, Cols>& X) {
  Eigen::Matrix<double, es::kStates, Cols> y;
  // The gyro error rate C_n_b (dbg + dK w_b): it turns the attitude, and the rotated-frame velocity
  // error with it.
  Eigen::Matrix<double, 3, Cols> gyro;
  gyro.noalias() = r.C_n_b * X.template middleRows<3>(kGyroBias);
  gyro.noalias() += r.scale_coupling * X.template middleRows<9>(kGyroScale);
  const Eigen::Matrix<double, 3, Cols> earth_turn = r.w_in_cross * X.template middleRows<3>(kAtt);
  y.template middleRows<3>(kPos) = X.template middleRows<3>(kVel);
  y.template middleRows<3>(kPos).noalias() += r.r_cross * (earth_turn + gyro);
  y.template middleRows<3>(kVel).noalias() = r.vel_att * X.template middleRows<3>(kAtt);
  y.template middleRows<3>(kVel).noalias() += r.C_n_b * X.template middleRows<3>(kAccelBias);
  y.template middleRows<3>(kVel).noalias() -= r.coriolis * X.template middleRows<3>(kVel);
  y.template middleRows<3>(kVel).noalias() += r.v_cross * gyro;
  y.template middleRows<3>(kAtt) = -earth_turn - gyro;
  y.template bottomRows<es::kStates - kGyroBias>().setZero();
  return y;
}
}  // namespace

ErrorStateFilter::ErrorStateFilter(const AidingOptions& options, const ImuNoise& noise,
                                   const InitialUncertainty& init, const Geodetic& origin, double hold_height_m)
    : options_(options), noise_(noise), origin_(origin), hold_height_m_(hold_height_m) {
  ErrorVector sigma = ErrorVector::Zero();
  sigma.segment<3>(kPos).setConstant(init.position_m);
  sigma.segment<3>(kVel).setConstant(init.velocity_m_s);
  sigma.segment<3>(kAtt) << init.roll_pitch_rad, init.roll_pitch_rad, init.yaw_rad;
  sigma.segment<3>(kGyroBias).setConstant(init.gyro_bias_rad_s);
  sigma.segment<3>(kAccelBias).setConstant(init.accel_bias_m_s2);
  P_ = sigma.cwiseAbs2().asDiagonal();
  resetScalePrior(P_, noise_.gyro_scale_misalignment);
  if (options_.estimate_mount) P_mm_ = Eigen::Matrix2d::Identity() * options_.mount_sigma_rad * options_.mount_sigma_rad;
  record_.P_post = P_;
  record_.vel_att.setZero();
  record_.v_cross.setZero();
  record_.r_cross.setZero();
  record_.C_n_b.setIdentity();
  record_.coriolis.setZero();
  record_.w_in_cross.setZero();
  record_.scale_coupling.setZero();
  record_.samples = 1;  // the initial output
}

void ErrorStateFilter::setBiases(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2) {
  gyro_bias_ = gyro_rad_s;
  accel_bias_ = accel_m_s2;
}

void ErrorStateFilter::setGyroBiasSigma(const Eigen::Vector3d& sigma_rad_s) {
  P_.middleRows<3>(kGyroBias).setZero();
  P_.middleCols<3>(kGyroBias).setZero();
  P_.block<3, 3>(kGyroBias, kGyroBias) = sigma_rad_s.cwiseAbs2().asDiagonal();
  P_xm_.middleRows<3>(kGyroBias).setZero();
  record_.P_post = P_;
}

void ErrorStateFilter::levelledTiltPrior(const Eigen::Matrix3d& C_n_b, double gravity_m_s2, double sigma_rad) {
  // Still and level: 0 = -[g_n x] phi + C_n_b dba in north and east, i.e. g phi_y = -(C dba)_N and
  // g phi_x = (C dba)_E.
  Eigen::Matrix<double, 2, 3> a = Eigen::Matrix<double, 2, 3>::Zero();
  a(0, 1) = 1.0 / gravity_m_s2;
  a(1, 0) = -1.0 / gravity_m_s2;
  const Eigen::Matrix<double, 2, 3> m = a * C_n_b;
  P_.middleRows<2>(kAtt).setZero();
  P_.middleCols<2>(kAtt).setZero();
  const Eigen::Matrix<double, 2, es::kStates> cross = m * P_.middleRows<3>(kAccelBias);
  P_.middleRows<2>(kAtt) = cross;
  P_.middleCols<2>(kAtt) = cross.transpose();
  P_.block<2, 2>(kAtt, kAtt) = m * P_.block<3, 3>(kAccelBias, kAccelBias) * m.transpose() +
                               sigma_rad * sigma_rad * Eigen::Matrix2d::Identity();
  P_xm_.middleRows<2>(kAtt).setZero();
  record_.P_post = P_;
}

void ErrorStateFilter::setNoise(const ImuNoise& noise) {
  setNoise(noise, noise.gyro_white_rad_s_sqrt_hz);
}

void ErrorStateFilter::setNoise(const ImuNoise& noise,
                                const Eigen::Vector3d& still_gyro_white_rad_s_sqrt_hz) {
  still_gyro_white_rad_s_sqrt_hz_ = still_gyro_white_rad_s_sqrt_hz;
  if (noise.gyro_scale_misalignment != noise_.gyro_scale_misalignment) {
    resetScalePrior(P_, noise.gyro_scale_misalignment);
    P_xm_.middleRows<9>(kGyroScale).setZero();
  }
  noise_ = noise;
}

void ErrorStateFilter::compensate(ImuSample& s) const {
  s.dtheta_rad -= gyro_bias_ * s.dt_s;
  s.dtheta_rad -= gyro_scale_ * s.dtheta_rad;  // (I + K)^-1 to first order
  s.dvel_m_s -= accel_bias_ * s.dt_s;
}

ErrorCovariance applyErrorDynamics(const EpochPropagation& r, const ErrorCovariance& X) {
  return errorDynamics<es::kStates>(r, X);
}

ErrorCovariance propagateCovariance(const EpochPropagation& r, const ErrorCovariance& P) {
  const ImuNoise& noise = r.noise;
  const double dt = r.dt_s;
  // Phi P Phi^T with Phi = I + F dt, as M = Phi P, then M Phi^T = M + dt (F M^T)^T.
  const ErrorCovariance m = P + dt * applyErrorDynamics(r, P);
  const ErrorCovariance mt = m.transpose();
  ErrorCovariance out = m + dt * applyErrorDynamics(r, mt).transpose();
  // Discrete process noise: white sensor noise resolved into NED, random walks of the sensor states.
  const Eigen::Matrix3d qa = r.C_n_b * noise.accel_white_m_s2_sqrt_hz.cwiseAbs2().asDiagonal() * r.C_n_b.transpose();
  const Eigen::Matrix3d qg = r.C_n_b * noise.gyro_white_rad_s_sqrt_hz.cwiseAbs2().asDiagonal() * r.C_n_b.transpose();
  // Gyro noise w turns phi by -w, and so e_v by +[v x] w and e_r by +[r x] w: noise gain G = ([r x];
  // [v x]; -I) on (e_r, e_v, phi), Q = G qg G^T ([a x]^T = -[a x]).
  const Eigen::Matrix3d vqg = r.v_cross * qg;
  const Eigen::Matrix3d rqg = r.r_cross * qg;
  out.block<3, 3>(kPos, kPos) -= rqg * r.r_cross * dt;
  out.block<3, 3>(kPos, kVel) -= rqg * r.v_cross * dt;
  out.block<3, 3>(kVel, kPos) -= (rqg * r.v_cross).transpose() * dt;
  out.block<3, 3>(kPos, kAtt) -= rqg * dt;
  out.block<3, 3>(kAtt, kPos) -= rqg.transpose() * dt;
  out.block<3, 3>(kVel, kVel) += (qa - vqg * r.v_cross) * dt;
  out.block<3, 3>(kVel, kAtt) -= vqg * dt;
  out.block<3, 3>(kAtt, kVel) -= vqg.transpose() * dt;
  out.block<3, 3>(kAtt, kAtt) += qg * dt;
  out.block<3, 3>(kGyroBias, kGyroBias).diagonal() += noise.gyro_bias_walk_rad_s_sqrt_s.cwiseAbs2() * dt;
  out.block<3, 3>(kAccelBias, kAccelBias).diagonal() += noise.accel_bias_walk_m_s2_sqrt_s.cwiseAbs2() * dt;
  const double qk = noise.gyro_scale_walk_per_sqrt_s * noise.gyro_scale_walk_per_sqrt_s * dt;
  out.block<9, 9>(kGyroScale, kGyroScale).diagonal().array() += qk;
  return 0.5 * (out + out.transpose());
}

void ErrorStateFilter::beginEpoch() {
  acc_dt_s_ = 0.0;
  acc_C_dt_.setZero();
  acc_v_dt_.setZero();
  acc_scale_.setZero();
  acc_dtheta_b_.setZero();
  acc_samples_ = 0;
  acc_all_zupt_ = true;
  acc_turn_rad_ = 0.0;
}

void ErrorStateFilter::stepWithin(const NavState& nav, const ImuSample& s) {
  const double dt = s.dt_s;
  acc_dt_s_ += dt;
  acc_C_dt_ += nav.C_n_b * dt;
  acc_v_dt_ += nav.vel_n_m_s * dt;
  // C_n_b Omega(dtheta): column 3i + j couples dK(i, j), i.e. C_n_b column i times dtheta_j.
  for (int i = 0; i < 3; ++i) acc_scale_.middleCols<3>(3 * i) += nav.C_n_b.col(i) * s.dtheta_rad.transpose();
  acc_dtheta_b_ += s.dtheta_rad;
  acc_turn_rad_ += s.dtheta_rad.norm();
}

bool ErrorStateFilter::step(NavState& nav, const EpochEarth& earth, const ImuSample& s, bool zupt) {
  corrected_ = false;
  const double dt = s.dt_s;
  stepWithin(nav, s);
  ++acc_samples_;
  // A changed verdict closes the epoch, which keeps the verdict of its earlier samples.
  const bool verdict_changed = acc_samples_ > 1 && zupt != last_zupt_;
  last_zupt_ = zupt;
  if (!verdict_changed) acc_all_zupt_ = acc_all_zupt_ && zupt;
  last_earth_ = earth;
  // Close the epoch at the sample nearest the interval, or sooner (the header's "Covariance epochs").
  if (acc_dt_s_ + 0.5 * dt < options_.covariance_interval_s && acc_turn_rad_ < options_.epoch_turn_rad &&
      !verdict_changed)
    return false;
  predict(earth);
  measure(nav, earth);
  r_begin_n_m_ = positionFromOrigin(nav, origin_, earth);
  record_.r_n_m = r_begin_n_m_;
  beginEpoch();
  return true;
}

bool ErrorStateFilter::close() {
  if (acc_samples_ == 0) return false;
  predict(last_earth_);
  r_begin_n_m_ += acc_v_dt_;
  record_.r_n_m = r_begin_n_m_;
  record_.dx_injected.setZero();
  record_.P_post = P_;
  corrected_ = false;
  beginEpoch();
  return true;
}

void ErrorStateFilter::restart(const ErrorCovariance& P, const NavState& nav, const EpochEarth& earth) {
  P_ = P;
  // The new P was made outside the mount's blocks (a gap's growth, a re-levelling's tilt update): their
  // cross-covariance no longer matches it. Dropping it keeps the joint covariance positive semi-definite.
  P_xm_.setZero();
  record_.P_post = P_;
  r_begin_n_m_ = positionFromOrigin(nav, origin_, earth);
  record_.r_n_m = r_begin_n_m_;
  stop_time_s_ = 0.0;
  corrected_ = false;
  beginEpoch();
}

void ErrorStateFilter::predict(const EpochEarth& earth) {
  const double dt = acc_dt_s_;
  record_.dt_s = dt;
  record_.C_n_b = acc_C_dt_ / dt;
  record_.v_cross = skew(acc_v_dt_ / dt);
  record_.r_cross = skew(r_begin_n_m_ + 0.5 * acc_v_dt_);  // mean over the interval
  record_.coriolis = skew(2.0 * earth.omega_ie_n + earth.omega_en_n);
  record_.w_in_cross = skew(earth.omega_ie_n + earth.omega_en_n);
  // d(e_v)/dt per phi, from e_v = dv - [v x] phi with dv' = [f x] phi - coriolis dv and
  // v' = f + g - coriolis v: the specific force cancels, -[g x] is left, plus earth-rate terms of
  // ~1e-4 v that keep the form exact to first order.
  const Eigen::Vector3d v = acc_v_dt_ / dt;
  record_.vel_att = -skew(Eigen::Vector3d(0.0, 0.0, earth.gravity_m_s2)) + record_.v_cross * record_.w_in_cross -
                    record_.coriolis * record_.v_cross + skew(record_.coriolis * v);
  record_.scale_coupling = acc_scale_ / dt;
  record_.noise = noise_;
  record_.samples = acc_samples_;
  P_ = propagateCovariance(record_, P_);
  // The mount is constant: its cross-covariance propagates as Phi P_xm, its own block not at all.
  if (options_.estimate_mount) P_xm_ += dt * errorDynamics<2>(record_, P_xm_);
}

void ErrorStateFilter::initMountPrior(const Eigen::Matrix3d& C_n_v) {
  if (!options_.estimate_mount) return;
  const Eigen::Matrix<double, 3, 2> g = C_n_v.rightCols<2>();  // phi = C_n_v (0, mu_pitch, mu_yaw)
  P_.block<3, 3>(kAtt, kAtt) += g * P_mm_ * g.transpose();
  P_xm_.middleRows<3>(kAtt) = g * P_mm_;
  vehicle_yaw_row_ = C_n_v.row(2).tail<2>();
  record_.P_post = P_;
}

double ErrorStateFilter::vehicleYawVariance() const {
  if (!options_.estimate_mount) return P_(kAtt + 2, kAtt + 2);
  // C_n_v = C_n_b C_b_v of the estimate; phi_v,z = phi_z - g mu with g the z row of C_n_v's y and z columns.
  const Eigen::RowVector2d& g = vehicle_yaw_row_;
  return P_(kAtt + 2, kAtt + 2) - 2.0 * g.dot(P_xm_.row(kAtt + 2)) + g * P_mm_ * g.transpose();
}

Eigen::Vector2d ErrorStateFilter::mountSigma_rad() const {
  if (!options_.estimate_mount) return Eigen::Vector2d::Constant(std::nan(""));
  return P_mm_.diagonal().cwiseMax(0.0).cwiseSqrt();
}

void ErrorStateFilter::augmentedUpdate(const ErrorRow& h, const Eigen::Vector2d& h_mount, double z, double r,
                                       const ErrorVector* gain_mask) {
  // The scalar update of the 26-state filter written in blocks: x (24), m (2).
  const ErrorVector pht_x = P_ * h.transpose() + P_xm_ * h_mount;
  const Eigen::Vector2d pht_m = P_xm_.transpose() * h.transpose() + P_mm_ * h_mount;
  const double s = h.dot(pht_x) + h_mount.dot(pht_m) + r;
  if (!(s > 0.0)) return;
  ErrorVector k_x = pht_x / s;
  if (gain_mask) k_x = k_x.cwiseProduct(*gain_mask);
  const Eigen::Vector2d k_m = pht_m / s;
  // Joseph form for a rank-one update (exact for the optimal gain too): P -= k pht^T + pht k^T - s k k^T.
  P_.noalias() -= k_x * pht_x.transpose();
  P_.noalias() -= pht_x * k_x.transpose();
  P_.noalias() += (s * k_x) * k_x.transpose();
  P_xm_.noalias() -= k_x * pht_m.transpose();
  P_xm_.noalias() -= pht_x * k_m.transpose();
  P_xm_.noalias() += (s * k_x) * k_m.transpose();
  P_mm_ -= k_m * pht_m.transpose() + pht_m * k_m.transpose() - (s * k_m) * k_m.transpose();
  const double innovation = z - h.dot(dx_) - h_mount.dot(dm_);
  dx_ += k_x * innovation;
  dm_ += k_m * innovation;
}

void ErrorStateFilter::scalarUpdate(const ErrorRow& h, double z, double r, const ErrorVector* gain_mask,
                                    const Eigen::Vector2d& h_mount) {
  if (options_.estimate_mount) return augmentedUpdate(h, h_mount, z, r, gain_mask);
  const ErrorVector pht = P_ * h.transpose();
  const double s = h.dot(pht) + r;
  if (!(s > 0.0)) return;
  ErrorVector k = pht / s;
  if (gain_mask) {
    // A sub-optimal gain (some states held): the Joseph form (I - k h) P (I - k h)^T + r k k^T,
    // expanded for a rank-one update, keeps P the covariance of the error actually left.
    k = k.cwiseProduct(*gain_mask);
    P_.noalias() -= k * pht.transpose();
    P_.noalias() -= pht * k.transpose();
    P_.noalias() += (s * k) * k.transpose();
  } else {
    P_.noalias() -= k * pht.transpose();
  }
  dx_ += k * (z - h.dot(dx_));
}

void ErrorStateFilter::measure(NavState& nav, const EpochEarth& earth) {
  dx_.setZero();
  dm_.setZero();
  if (options_.estimate_mount) vehicle_yaw_row_ = (nav.C_n_b * C_v_b_.transpose()).row(2).tail<2>();
  bool measured = false;
  bool stationary = acc_all_zupt_;
  const double onset = options_.zupt_onset_sigma_m_s;
  const double r_zupt = options_.zupt_sigma_m_s * options_.zupt_sigma_m_s +
                        onset * onset * std::exp(-2.0 * stop_time_s_ / options_.zupt_onset_time_s);
  if (stationary && options_.zupt) {
    const Eigen::Matrix3d s_zupt = P_.block<3, 3>(kVel, kVel) + r_zupt * Eigen::Matrix3d::Identity();
    if (nav.vel_n_m_s.dot(s_zupt.ldlt().solve(nav.vel_n_m_s)) >= options_.zupt_gate_chi2) {
      ++rejected_zupts_;
      stationary = false;  // a rejected stop gets no ZARU either
    }
  }
  stop_time_s_ = stationary ? stop_time_s_ + acc_dt_s_ : 0.0;  // a rejected stop starts over
  if (stationary && options_.zupt) {
    for (int i = 0; i < 3; ++i) scalarUpdate(unitRow(kVel + i), nav.vel_n_m_s(i), r_zupt, &headingHeld());
    measured = true;
  }
  if (stationary && options_.zaru && stop_time_s_ >= options_.zaru_after_s) {
    // A still body turns with the earth: expected rate C_b_n w_ie. The mean rate over the epoch has
    // the still sensor's white-noise variance N^2 / dt (dK w_ie is below 1e-6 rad/s and left out of
    // H); not the swing errors a foot's time update adds, which a still foot does not have.
    const Eigen::Vector3d rate = acc_dtheta_b_ / acc_dt_s_;
    const Eigen::Vector3d expected = nav.C_n_b.transpose() * earth.omega_ie_n;
    const double floor2 = options_.zaru_floor_rad_s * options_.zaru_floor_rad_s;
    const Eigen::Vector3d r =
        still_gyro_white_rad_s_sqrt_hz_.cwiseAbs2() / acc_dt_s_ + Eigen::Vector3d::Constant(floor2);
    // Stops called at once (the cart's) come from the residual detector, which tested this very
    // residual over its window; a stop after zaru_after_s comes from a stance detector that allows
    // motion, so its rate is tested here.
    if (options_.zaru_after_s <= 0.0 || zaruGatePasses(rate - expected, r)) {
      for (int i = 0; i < 3; ++i) {
        // The x/y rates see heading only through correlations that the held ZUPT/NHC updates leave
        // one-sided: let them move it and a 1.5 s stop turned the heading by up to 2.7 deg (rectangle,
        // seed 16). The z rate keeps its heading correction: heading error is the z bias integrated
        // since the last stop.
        scalarUpdate(unitRow(kGyroBias + i), rate(i) - expected(i), r(i), i < 2 ? &headingHeld() : nullptr);
      }
      measured = true;
    }
  }
  if (!stationary && options_.nhc) {
    // v_v = C_v_b C_b_n v_n: the constraint holds in the vehicle frame (the IMU may sit turned on it);
    // its lateral (y) and vertical (z) parts vanish for a wheeled cart. The estimate's
    // v_b_est = C_b_n_est v_est = C_b_n_true (I + [phi x]) (e_v + (I - [phi x]) v_true) = v_b_true +
    // C_b_n e_v to first order: no attitude term in the rotated-frame velocity error. With the mount
    // error mu, v_v_est = (I - [mu x]) C_v_b (v_b_true + C_b_n e_v) = v_v_true + [v_v x] mu + C_v_n e_v.
    const Eigen::Matrix3d c_v_n = C_v_b_ * nav.C_n_b.transpose();
    const Eigen::Vector3d v_v = c_v_n * nav.vel_n_m_s;
    const Eigen::Matrix3d v_v_cross = skew(v_v);
    const double r = options_.nhc_sigma_m_s * options_.nhc_sigma_m_s;
    for (int i = 1; i < 3; ++i) {
      ErrorRow h = ErrorRow::Zero();
      h.segment<3>(kVel) = c_v_n.row(i);
      scalarUpdate(h, v_v(i), r, options_.estimate_mount ? &mountHeadingFree() : &headingHeld(),
                   v_v_cross.row(i).tail<2>().transpose());
    }
    measured = true;
  }
  if (options_.height_hold) {
    // Height error -dr_d, dr = e_r + [r x] phi: the tilt turns a point away from the origin up or down.
    ErrorRow h = -unitRow(kPos + 2);
    h.segment<3>(kAtt) = -skew(positionFromOrigin(nav, origin_, earth)).row(2);
    scalarUpdate(h, nav.height_m - hold_height_m_, options_.height_sigma_m * options_.height_sigma_m);
    measured = true;
  }
  P_ = 0.5 * (P_ + P_.transpose());
  record_.dx_injected.setZero();
  if (measured) {
    inject(nav, earth);
    record_.dx_injected = dx_;
    corrected_ = true;
  }
  record_.P_post = P_;
}

bool ErrorStateFilter::zaruGatePasses(const Eigen::Vector3d& residual_rad_s, const Eigen::Vector3d& r) const {
  // A "stop" that still turns (a foot shuffling in place, which a stance detector allows) is not at
  // zero rate: the residual left after the bias estimate must fit the still noise and the bias's
  // uncertainty, or the stop gets no ZARU (it keeps its ZUPT).
  const Eigen::Vector3d e = residual_rad_s - dx_.segment<3>(kGyroBias);
  Eigen::Matrix3d s = P_.block<3, 3>(kGyroBias, kGyroBias);
  s.diagonal() += r;
  return e.dot(s.ldlt().solve(e)) < options_.zupt_gate_chi2;
}

Eigen::Matrix3d ErrorStateFilter::stillAccelFilterCov(const NavState& nav, double gravity_m_s2) const {
  // r_f = dba - C_b_n [g x] phi: H = [-C_b_n [g x] | I] on (phi, dba).
  Eigen::Matrix<double, 3, 6> h;
  h.leftCols<3>() = -nav.C_n_b.transpose() * skew(Eigen::Vector3d(0.0, 0.0, gravity_m_s2));
  h.rightCols<3>().setIdentity();
  Eigen::Matrix<double, 6, 6> p;
  p << P_.block<3, 3>(kAtt, kAtt), P_.block<3, 3>(kAtt, kAccelBias), P_.block<3, 3>(kAccelBias, kAtt),
      P_.block<3, 3>(kAccelBias, kAccelBias);
  return h * p * h.transpose();
}

Eigen::Matrix3d ErrorStateFilter::stillGyroFilterCov() const { return P_.block<3, 3>(kGyroBias, kGyroBias); }

void ErrorStateFilter::inject(NavState& nav, const EpochEarth& earth) {
  applyCorrection(nav, dx_, earth, origin_);
  gyro_bias_ += dx_.segment<3>(kGyroBias);
  accel_bias_ += dx_.segment<3>(kAccelBias);
  gyro_scale_ += Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(dx_.data() + kGyroScale);
  // C_v_b_true = (I + [mu x]) C_v_b_est.
  if (options_.estimate_mount) C_v_b_ = dcmFromRotationVector(Eigen::Vector3d(0.0, dm_(0), dm_(1))) * C_v_b_;
}

Eigen::Vector3d positionFromOrigin(const NavState& nav, const Geodetic& origin, const EpochEarth& earth) {
  return {(nav.lat_rad - origin.lat_rad) * (earth.meridian_radius_m + nav.height_m),
          (nav.lon_rad - origin.lon_rad) * (earth.prime_vertical_radius_m + nav.height_m) * std::cos(nav.lat_rad),
          origin.height_m - nav.height_m};
}

void applyCorrection(NavState& nav, const ErrorVector& dx, const EpochEarth& earth, const Geodetic& origin) {
  // Errors are estimate - truth: remove them. The NED position error is dr = e_r + [r x] phi (a single
  // epoch's phi is small: first order is exact enough).
  const Eigen::Vector3d phi = dx.segment<3>(kAtt);
  const Eigen::Vector3d dr = dx.segment<3>(kPos) + positionFromOrigin(nav, origin, earth).cross(phi);
  nav.lat_rad -= dr(0) / (earth.meridian_radius_m + nav.height_m);
  nav.lon_rad -= dr(1) / ((earth.prime_vertical_radius_m + nav.height_m) * std::cos(nav.lat_rad));
  nav.height_m += dr(2);
  // C_true = (I + [phi x]) C_est, to first order exp(phi) C_est; v_true = exp(phi) (v_est - e_v).
  const Eigen::Matrix3d turn = dcmFromRotationVector(phi);
  nav.vel_n_m_s = turn * (nav.vel_n_m_s - dx.segment<3>(kVel));
  nav.q_n_b = (quatFromRotationVector(phi) * nav.q_n_b).normalized();
  nav.C_n_b = turn * nav.C_n_b;
}

PosAttCovariance posAttBlock(const ErrorCovariance& P) {
  PosAttCovariance b;
  b << P.block<3, 3>(kPos, kPos), P.block<3, 3>(kPos, kAtt), P.block<3, 3>(kAtt, kPos), P.block<3, 3>(kAtt, kAtt);
  return b;
}

PositionUncertainty positionUncertainty(const PosAttCovariance& p_pos_att, const Eigen::Vector3d& r_n_m) {
  Eigen::Matrix<double, 3, 6> t;
  t << Eigen::Matrix3d::Identity(), skew(r_n_m);
  const Eigen::Matrix3d p_dr = t * p_pos_att * t.transpose();
  PositionUncertainty u;
  u.sigma_ned_m = p_dr.diagonal().cwiseMax(0.0).cwiseSqrt();
  u.cov_ne_m2 = p_dr(0, 1);
  const double s2 = p_pos_att(5, 5);
  if (!(s2 > 0.0)) return u;
  const Eigen::Vector2d l = (t * p_pos_att.col(5)).head<2>() / s2;  // horizontal error per unit phi_z
  const Eigen::Vector2d d(-l.y(), l.x());                            // J l
  const Eigen::Matrix2d rest = p_dr.topLeftCorner<2, 2>() - s2 * l * l.transpose();
  const double round = 0.5 * rest.trace();
  const double a = 1.5 - 2.0 * std::exp(-0.5 * s2) + 0.5 * std::exp(-2.0 * s2);
  const double b = 0.5 * (1.0 - std::exp(-2.0 * s2));
  const Eigen::Matrix2d h = round * Eigen::Matrix2d::Identity() +
                            std::exp(-2.0 * s2) * (rest - round * Eigen::Matrix2d::Identity()) +
                            b * l * l.transpose() + a * d * d.transpose();
  u.sigma_ned_m.head<2>() = h.diagonal().cwiseMax(0.0).cwiseSqrt();
  u.cov_ne_m2 = h(0, 1);
  return u;
}

}  // namespace sd
