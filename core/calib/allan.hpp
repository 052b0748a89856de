#pragma once
// Overlapping Allan deviation per axis (IEEE Std 952-1997, Annex C) from the increments, and the fit of
// the noise model sigma^2(tau) = 3Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2.
//   sigma^2(tau = m tau0) = sum_k (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2 / (2 tau^2 (n + 1 - 2m))
// with theta the cumulative sum of the increments (angle or velocity), n the sample count.
// The model is fitted by non-negative least squares on the squared deviation, each tau weighted by
// sqrt(EDF) / sigma^2 (relative error of that point), over all subsets of the five terms (exact NNLS).

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/nav/imu_sample.hpp"

namespace sd {

struct AllanOptions {
  int points_per_decade = 10;
  double max_tau_fraction = 0.25;  // longest tau = this fraction of the record (>= 2 clusters: n/2)
  std::size_t min_samples = 10000;  // refuse below
  double warn_below_s = 600.0;      // warn under 10 minutes
  // Terms the fit may use, bit i for Q, N, B, K, R (i = 0..4). All by default; on a few hours of data B
  // and K trade against each other, so restrict to the terms known to be present when that is known.
  unsigned fit_terms = 0x1f;
  // Uneven time stamps: when more than 1 % of the intervals are more than 5 % off their median, the
  // estimator (which assumes equal intervals) is wrong: on the gravity axis each interval's jitter
  // times g looks like noise (290x too large on a real record). Resample the integrated increments
  // onto a uniform grid (default), or refuse.
  bool resample_uneven = true;
};

inline constexpr unsigned kAllanQ = 1u, kAllanN = 2u, kAllanB = 4u, kAllanK = 8u, kAllanR = 16u;

struct AllanPoint {
  double tau_s = 0.0;
  std::size_t m = 0;
  std::size_t terms = 0;  // n + 1 - 2m overlapping terms
  Eigen::Matrix<double, 6, 1> adev = Eigen::Matrix<double, 6, 1>::Zero();  // gyro rad/s, accel m/s^2
};

// Continuous-density values, SI. Gyro: N rad/sqrt(s), B rad/s, K rad/s/sqrt(s). Accel: N m/s/sqrt(s),
// B m/s^2, K m/s^2/sqrt(s). Q and R are fitted but rarely meaningful over short records.
struct AllanFit {
  double Q = 0.0, N = 0.0, B = 0.0, K = 0.0, R = 0.0;
  // N is read on the -1/2 slope region (sigma(tau) sqrt(tau), log-mean over it) when there is one:
  // the five-term fit lets a neighbouring term take part of the white noise (N 7-10 % low on real
  // data). N_fit is the fit's own value; n_from_slope says which one N is.
  double N_fit = 0.0;
  bool n_from_slope = false;
  double n_tau_lo_s = 0.0, n_tau_hi_s = 0.0;  // the taus N came from
  // Per term Q, N, B, K, R: the tau range where that term is the largest part of the fitted sigma^2
  // (both 0 when it is nowhere the largest or was not fitted).
  std::array<double, 5> dominant_lo_s{}, dominant_hi_s{};
  double B_min = 0.0;       // min sigma(tau) / 0.664 (IEEE convention; the raw minimum is B_min * 0.664)
  double tau_at_min_s = 0.0;
  double rms_log_residual = 0.0;  // of the fit, in natural-log units of sigma
};

struct AllanResult {
  std::vector<AllanPoint> points;
  std::array<AllanFit, 6> fit{};
  double sample_interval_s = 0.0;  // mean dt
  double duration_s = 0.0;
  std::size_t samples = 0;
  std::string warning;  // non-empty when the record is short
  std::string note;     // non-empty when the time stamps were uneven and the series was resampled
  bool resampled = false;
  double dt_min_s = 0.0, dt_max_s = 0.0, dt_median_s = 0.0;
  double uneven_fraction = 0.0;  // intervals more than 5 % off the median
};

// nullopt with `error` set when the input is too short or has no time base.
std::optional<AllanResult> allanDeviation(const std::vector<ImuSample>& samples, const AllanOptions& options,
                                          std::string& error);

// The pieces allanDeviation and its streamed form (allan_stream.hpp) share. Given r's interval
// figures (duration, mean, min, max, median, uneven fraction): sets r.resampled, r.note and r.warning,
// or returns false with `error` when uneven intervals are refused.
bool describeAllanIntervals(AllanResult& r, const AllanOptions& options, std::string& error);
// The cluster sizes m: points_per_decade a decade from 1 to min(n/2, max_tau_fraction n).
std::vector<std::size_t> allanClusterSizes(std::size_t n, const AllanOptions& options);
// Fits the noise model to r.points, per axis.
void fitAllan(AllanResult& r, const AllanOptions& options);

// Least-squares slope of log sigma against log tau for one axis over [tau_lo, tau_hi].
double allanLogLogSlope(const std::vector<AllanPoint>& points, int axis, double tau_lo, double tau_hi);

}  // namespace sd
