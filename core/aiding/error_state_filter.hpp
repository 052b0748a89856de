#pragma once
// Error-state (indirect) Kalman filter on top of the strapdown mechanization, 24 states:
//   [0..2] position error NED [m] and [3..5] velocity error NED [m/s], both in the rotated frame (below),
//   [6..8] attitude error phi [rad] (C_est = (I - [phi x]) C_true), [9..11] gyro bias error [rad/s],
//   [12..14] accel bias error [m/s^2], [15..23] gyro scale-factor and misalignment error dK [-],
//   row-major (the gyro reads (I + K) w + b).
// Errors are estimate minus truth; biases and dK truth minus estimate, so a compensated gyro reads
// w + dbg + dK w. Closed loop: every update is injected into the navigation state and the sensor
// estimates, and the error state returns to zero.
//
// The velocity and position errors are the invariant ones (Barrau & Bonnabel 2017, right-invariant on
// SE_2(3)): the estimate against the truth turned by the attitude error,
//   e_v = v_est - (I - [phi x]) v_true = dv - [v x] phi,   e_r = r_est - (I - [phi x]) r_true = dr - [r x] phi,
// with r the position from the origin (the run's start; NED metres). A cart with zero-velocity and
// non-holonomic aiding only has no heading reference, and its whole future turns with any heading
// error about where that error arose. In these coordinates a heading error is a rotation of the
// solution about the origin, so what the measurements teach about e_r and e_v stays true under it.
// The error dynamics lose the specific force and the velocity (Groves 2013, Eq. 14.63-14.65,
// local-navigation-frame form, curvature couplings of a metre-scale cart dropped; the
// scale/misalignment term from Eq. 14.7); with g = C_n_b (dbg + dK w_b) the gyro error in NED:
//   d(e_r)/dt = e_v + [r x] ([w_in x] phi + g)
//   d(e_v)/dt = -[g_n x] phi + C_n_b dba + [v x] g - (2 w_ie + w_en) x dv
//   d(phi)/dt = -w_in x phi - g
// In the classic form d(dv)/dt = [f_n x] phi + ..., [f_n x] evaluated at the *estimated* specific force
// couples heading into velocity wherever the estimate's horizontal force is its tilt and bias error (a
// cart standing still or turning on the spot): the ZUPTs then "observed" heading and the z scale
// factor and wiped the position's correlation with them. Here heading never enters velocity (the
// [g_n x] column of a vertical g is zero), and a ZUPT (e_v = v_est when v_true = 0) and the
// non-holonomic constraint (C_b_n e_v) measure e_v alone. With the classic position error a ZUPT that
// moved the position along the track left its heading sensitivity behind (rotation about the wrong
// point); e_r moves both together.
// dK matters because a cart turns one way: a 0.8 % z scale factor is 14 deg of heading after five
// laps, an error that grows with the turned angle, not as a random walk.
//
// Covariance epochs: the mechanization runs at the sample rate; the covariance is propagated, and the
// measurements applied, once per `covariance_interval_s` over the accumulated interval (the couplings
// averaged over it). A cart's error dynamics are slow against 20 ms, and it cuts the cost per sample
// by the number of samples per epoch. An epoch closes sooner where that average would not hold:
//  - once the sensor has turned `epoch_turn_rad` in it: the mean C_n_b of a turning interval is not a
//    rotation, and a foot's swing turns up to 10 rad/s, 0.2 rad in 20 ms;
//  - where the stop verdict changes: an epoch counts as a stop only if all its samples are, so a
//    stance's first and last 20 ms got no ZUPT, a third of a 0.1-0.3 s stance. The epoch then closes at
//    the first sample of the new verdict and keeps the old one (a ZUPT at a stance's end includes the
//    first moving sample, 2.5 ms at 400 Hz).
// x-io's walks (docs/validation.md): 0.151 / 0.374 m without either, 0.116 / 0.283 m with both.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "core/aiding/imu_noise.hpp"
#include "core/nav/geodesy.hpp"
#include "core/nav/imu_sample.hpp"
#include "core/nav/nav_state.hpp"
#include "core/nav/strapdown.hpp"

namespace sd {

namespace es {  // error-state layout
constexpr int kPos = 0, kVel = 3, kAtt = 6, kGyroBias = 9, kAccelBias = 12, kGyroScale = 15;
constexpr int kStates = 24;
}  // namespace es

using ErrorVector = Eigen::Matrix<double, es::kStates, 1>;
using ErrorCovariance = Eigen::Matrix<double, es::kStates, es::kStates>;
using ErrorRow = Eigen::Matrix<double, 1, es::kStates>;

struct AidingOptions {
  bool zupt = true;          // velocity = 0 while stationary
  bool zaru = true;          // angular rate = earth rate while stationary
  // ZARU only once a stop has lasted this long (0: at once). A foot rolls over its contact point in
  // a stance, but a foot still for longer than any stance is planted: standing, not stepping.
  double zaru_after_s = 0.0;
  bool nhc = false;          // body lateral and vertical velocity = 0 while moving (wheeled carts)
  bool height_hold = false;  // height = start height (level floor)
  // ZUPT noise: sigma^2 = zupt_sigma^2 + onset^2 exp(-2 t / onset_time), t the time since the stop
  // began. The detector calls a stop while the cart may still creep at a few mm/s (it cannot see that
  // through the IMU's noise): on the rectangle, 20 seeds, the true speed at the ZUPTs has an RMS of
  // 4.1, 1.9 and 0.6 mm/s in the stops' first three 0.1 s, i.e. 6.8 mm/s e^(-t / 0.1 s); one creep
  // spans ~10 epochs, so its per-epoch sigma is sqrt(10) larger, 20 mm/s. A settled stop is still;
  // the floor only keeps the updates from being taken as exact.
  double zupt_sigma_m_s = 0.0003;
  double zupt_onset_sigma_m_s = 0.02;
  double zupt_onset_time_s = 0.1;
  double nhc_sigma_m_s = 0.05;
  double height_sigma_m = 0.01;
  // ZARU noise: the gyro white noise over the epoch plus this floor for unmodelled motion.
  double zaru_floor_rad_s = 1e-5;
  // Innovation gate for ZUPT, and for ZARU on the rate residual (3-dof chi-square): a "stop" whose
  // velocity the filter cannot explain (a detector false alarm mid-push) is rejected instead of
  // wrecking attitude and biases.
  double zupt_gate_chi2 = 21.1;  // chi2(3) 99.99 %
  double covariance_interval_s = 0.02;  // 0: every sample
  double epoch_turn_rad = 0.01;         // an epoch also closes once the sensor turned this far in it
  // The IMU's pitch and yaw on the vehicle as two more error states (`--mount-rpy auto`), observed
  // through the NHC: a yaw offset puts V dpsi into the lateral velocity the constraint sees, a pitch
  // offset V dtheta into the vertical. Roll on the vehicle is not observable that way and stays as
  // given. Prior 1-sigma: real units sit a few degrees off (one car: 6.7 deg yaw, 3 deg pitch).
  bool estimate_mount = false;
  double mount_sigma_rad = 0.1745;  // 10 deg
};

// 1-sigma of the initial errors.
struct InitialUncertainty {
  double position_m = 1e-3;
  double velocity_m_s = 0.01;
  double roll_pitch_rad = 0.0087;   // 0.5 deg
  double yaw_rad = 0.035;           // 2 deg
  double gyro_bias_rad_s = 0.0175;  // 1 deg/s
  double accel_bias_m_s2 = 0.5;     // 50 mg
};

// What one covariance epoch's propagation used (couplings averaged over the interval) and the
// correction injected at its end: the error dynamics of the filter and of the RTS smoother.
struct EpochPropagation {
  Eigen::Matrix3d vel_att;     // d(e_v)/dt per phi: -[g_n x] and the earth-rate terms
  Eigen::Matrix3d v_cross;     // [v_n x], mean over the interval
  Eigen::Matrix3d r_cross;     // [r_n x], position from the origin, mean over the interval
  Eigen::Vector3d r_n_m = Eigen::Vector3d::Zero();  // position from the origin after the epoch
  Eigen::Matrix3d C_n_b;       // mean over the interval
  Eigen::Matrix3d coriolis;    // [(2 w_ie + w_en) x]
  Eigen::Matrix3d w_in_cross;  // [w_in x]
  Eigen::Matrix<double, 3, 9> scale_coupling;  // mean of C_n_b Omega(w_b): d(phi)/dt = -this * dK
  double dt_s = 0.0;
  ImuNoise noise;              // process noise in force over the interval
  std::uint32_t samples = 0;   // outputs the epoch covers (the last is the one corrected)
  ErrorVector dx_injected = ErrorVector::Zero();  // the correction applied at this epoch
};

// The record of one covariance epoch, kept for the RTS smoother: its propagation and the covariance
// after its updates.
struct FilterRecord : EpochPropagation {
  ErrorCovariance P_post;
};

class ErrorStateFilter {
 public:
  // `origin`: where the run starts, the point heading errors turn the solution about.
  ErrorStateFilter(const AidingOptions& options, const ImuNoise& noise, const InitialUncertainty& init,
                   const Geodetic& origin, double hold_height_m);

  // Removes the estimated gyro/accel biases and gyro scale/misalignment from a sample's increments.
  void compensate(ImuSample& s) const;

  // One mechanization step of a compensated sample (`nav` the state after it). Accumulates the
  // interval; when a covariance epoch completes, propagates and applies the measurements (ZUPT/ZARU
  // when every sample of the epoch had `zupt`, NHC otherwise), correcting `nav` in place. Returns true
  // when an epoch completed (lastRecord() is then new); corrected() says whether nav changed.
  bool step(NavState& nav, const EpochEarth& earth, const ImuSample& compensated, bool zupt);
  // A step that is no output (a bridged dropped sample, GapCheck::bridge): accumulated into the
  // epoch, which only the next step() can close.
  void stepWithin(const NavState& nav, const ImuSample& compensated);
  // Completes a partial epoch by propagation only (end of input), so the records cover every output.
  bool close();
  bool corrected() const { return corrected_; }
  // Starts over from `P` at `nav` (after a link gap, core/pipeline/gap_guard.hpp): call close() first;
  // the next epoch begins here.
  void restart(const ErrorCovariance& P, const NavState& nav, const EpochEarth& earth);

  const Eigen::Vector3d& gyroBias_rad_s() const { return gyro_bias_; }
  const Eigen::Vector3d& accelBias_m_s2() const { return accel_bias_; }
  const Eigen::Matrix3d& gyroScale() const { return gyro_scale_; }
  void setBiases(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2);
  // The gyro bias error's 1-sigma per axis once a rest has measured the bias (its correlations cleared).
  void setGyroBiasSigma(const Eigen::Vector3d& sigma_rad_s);
  // After levelling from a rest: the tilt took up the horizontal accelerometer bias (the rest's mean
  // specific force is vertical by construction), so the tilt error is the bias error seen through
  // gravity, phi_h = A C_n_b dba, plus the levelling's own noise `sigma_rad`. Rewrites the tilt rows.
  void levelledTiltPrior(const Eigen::Matrix3d& C_n_b, double gravity_m_s2, double sigma_rad);
  // New noise figures (e.g. from the start-of-run rest); resets the dK prior when its sigma changed.
  // `still_gyro_white` is the gyro's white noise at rest, for ZARU, when `noise` also carries what
  // motion adds (a foot's swing errors); by default the same as noise's.
  void setNoise(const ImuNoise& noise);
  void setNoise(const ImuNoise& noise, const Eigen::Vector3d& still_gyro_white_rad_s_sqrt_hz);
  const ImuNoise& noise() const { return noise_; }
  const ErrorCovariance& covariance() const { return P_; }
  const AidingOptions& options() const { return options_; }
  const Geodetic& origin() const { return origin_; }

  const FilterRecord& lastRecord() const { return record_; }

  // The IMU's attitude on the vehicle, C_v_b (vehicle FRD <- IMU body): the frame the NHC acts in.
  // Identity for an aligned unit. With AidingOptions::estimate_mount it is corrected by the NHC.
  void setMount(const Eigen::Matrix3d& C_v_b) { C_v_b_ = C_v_b; }
  const Eigen::Matrix3d& mount() const { return C_v_b_; }
  // With estimate_mount: the start's attitude error as the mount prior makes it. The operator gives the
  // vehicle's attitude (C_n_v); the IMU's is C_n_v C_v_b, so an error mu in the mount is an IMU
  // attitude error phi = C_n_v mu, fully correlated with mu. Call once, before the first step.
  void initMountPrior(const Eigen::Matrix3d& C_n_v);
  // Variance of the vehicle's heading error, phi_v = phi - C_n_v mu (phi_z alone without estimation).
  double vehicleYawVariance() const;
  // 1-sigma of the mount's pitch and yaw errors [rad] (small rotations about the vehicle's y and z);
  // NaN when the mount is not estimated.
  Eigen::Vector2d mountSigma_rad() const;

  // The filter's part of the covariances of the still-sensor residuals r_f = f + C_b_n g_n and
  // r_w = w - C_b_n w_ie: its tilt/bias uncertainty, the same for every sample of a short window (the
  // white part is noise() squared over dt, per sample).
  Eigen::Matrix3d stillAccelFilterCov(const NavState& nav, double gravity_m_s2) const;
  Eigen::Matrix3d stillGyroFilterCov() const;
  std::uint64_t rejectedZupts() const { return rejected_zupts_; }

 private:
  void beginEpoch();
  void predict(const EpochEarth& earth);
  void measure(NavState& nav, const EpochEarth& earth);
  // gain_mask: 0 for states this measurement must not correct (their gain is zeroed).
  void scalarUpdate(const ErrorRow& h, double z, double r, const ErrorVector* gain_mask = nullptr,
                    const Eigen::Vector2d& h_mount = Eigen::Vector2d::Zero());
  // The same over the 24 states and the two mount states (estimate_mount only).
  void augmentedUpdate(const ErrorRow& h, const Eigen::Vector2d& h_mount, double z, double r,
                       const ErrorVector* gain_mask);
  void inject(NavState& nav, const EpochEarth& earth);

  // Whether a stop's rate residual fits a still sensor (ZARU's gate).
  bool zaruGatePasses(const Eigen::Vector3d& residual_rad_s, const Eigen::Vector3d& r) const;

  AidingOptions options_;
  ImuNoise noise_;
  Eigen::Vector3d still_gyro_white_rad_s_sqrt_hz_ = noise_.gyro_white_rad_s_sqrt_hz;
  Geodetic origin_;
  double hold_height_m_;
  ErrorCovariance P_;
  ErrorVector dx_ = ErrorVector::Zero();
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d gyro_scale_ = Eigen::Matrix3d::Zero();
  FilterRecord record_;
  bool corrected_ = false;
  std::uint64_t rejected_zupts_ = 0;
  double stop_time_s_ = 0.0;  // time since the current run of ZUPT epochs began

  // Mount: C_v_b and, when estimated, the error mu = (pitch, yaw) about the vehicle's y and z axes
  // (C_v_b_est = (I - [mu x]) C_v_b_true, estimate minus truth like phi). Kept beside the 24x24 P as
  // its cross-covariance and own block, so the default path pays nothing for it. mu is constant.
  Eigen::Matrix3d C_v_b_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, es::kStates, 2> P_xm_ = Eigen::Matrix<double, es::kStates, 2>::Zero();
  Eigen::Matrix2d P_mm_ = Eigen::Matrix2d::Zero();
  Eigen::Vector2d dm_ = Eigen::Vector2d::Zero();
  Eigen::RowVector2d vehicle_yaw_row_ = Eigen::RowVector2d::Zero();  // z row of C_n_v's y, z columns

  // The epoch being accumulated.
  double acc_dt_s_ = 0.0;
  Eigen::Matrix3d acc_C_dt_ = Eigen::Matrix3d::Zero();     // sum of C_n_b dt
  Eigen::Vector3d acc_v_dt_ = Eigen::Vector3d::Zero();     // sum of v_n dt
  Eigen::Matrix<double, 3, 9> acc_scale_ = Eigen::Matrix<double, 3, 9>::Zero();  // sum of C_n_b Omega(dtheta)
  Eigen::Vector3d acc_dtheta_b_ = Eigen::Vector3d::Zero();  // compensated body rotation
  Eigen::Vector3d r_begin_n_m_ = Eigen::Vector3d::Zero();  // position from the origin at the epoch's start
  std::uint32_t acc_samples_ = 0;
  bool acc_all_zupt_ = true;
  double acc_turn_rad_ = 0.0;  // sum of |dtheta|: how far the sensor turned in the epoch
  bool last_zupt_ = false;     // the previous sample's stop verdict
  EpochEarth last_earth_;
};

// Sparse F * X for the F of a record (rows of sensor states are zero).
ErrorCovariance applyErrorDynamics(const EpochPropagation& r, const ErrorCovariance& X);
// Phi P Phi^T + Q over the record's interval, with Phi = I + F dt.
ErrorCovariance propagateCovariance(const EpochPropagation& r, const ErrorCovariance& P);

// 1 for every state, 0 for heading and the gyro z-row dK: the states no ZUPT, NHC or x/y ZARU corrects
// (see the comments in the source); the smoother holds them too.
const ErrorVector& headingHeld();

// NED position of `nav` from `origin` [m], in the local (flat) form the corrections use: exact to r^2/R
// (below a millimetre over a cart's run); as the lever of [r x] phi a relative r/R even over kilometres.
Eigen::Vector3d positionFromOrigin(const NavState& nav, const Geodetic& origin, const EpochEarth& earth);

// Convert an error-state correction into a corrected navigation state (the closed-loop injection).
void applyCorrection(NavState& nav, const ErrorVector& dx, const EpochEarth& earth, const Geodetic& origin);

// The position's uncertainty about the estimate, in NED, from the (e_r, phi) block of the covariance
// and the position from the origin. dr = e_r + [r x] phi; its horizontal part is then taken through the
// heading error exactly instead of to first order: the part of the error that heading explains
// (regression L phi_z) is a rotation about r - d, d = J L (J the 2-D quarter turn), and for psi ~ N(0, s^2)
//   E[(I - R(psi)) d d^T (I - R(psi))^T] = A d d^T + B (J d)(J d)^T,
//   A = E[(1 - cos psi)^2] = 3/2 - 2 e^(-s^2/2) + e^(-2 s^2)/2,  B = E[sin^2 psi] = (1 - e^(-2 s^2))/2,
// and the rest of the error turns with it (its ellipse's eccentric part shrinks by e^(-2 s^2)). To first
// order this is the linear covariance; at the 10-20 deg of heading sigma of an unaided cart after a few
// laps the A term (~3/4 s^4 |d|^2) is what the banana-shaped error puts across the track.
struct PositionUncertainty {
  Eigen::Vector3d sigma_ned_m = Eigen::Vector3d::Zero();
  double cov_ne_m2 = 0.0;
};
using PosAttCovariance = Eigen::Matrix<double, 6, 6>;  // (e_r, phi)
PositionUncertainty positionUncertainty(const PosAttCovariance& p_pos_att, const Eigen::Vector3d& r_n_m);
PosAttCovariance posAttBlock(const ErrorCovariance& P);

}  // namespace sd
