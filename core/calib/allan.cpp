#include "core/calib/allan.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace sd {

namespace {
// The five basis functions of sigma^2(tau) and the coefficient -> parameter map.
constexpr int kTerms = 5;
double basis(int i, double tau) { return std::pow(tau, i - 2); }  // tau^-2, tau^-1, 1, tau, tau^2

AllanFit fitAxis(const std::vector<AllanPoint>& pts, int axis, unsigned allowed) {
  AllanFit f;
  const int n = static_cast<int>(pts.size());
  if (n < kTerms) return f;
  Eigen::MatrixXd A(n, kTerms);
  Eigen::VectorXd y(n);
  for (int r = 0; r < n; ++r) {
    const double s2 = pts[static_cast<std::size_t>(r)].adev(axis) * pts[static_cast<std::size_t>(r)].adev(axis);
    // Relative error, scaled by sqrt(EDF): the overlapping estimator at tau = m tau0 has about
    // (n + 1 - 2m) / m equivalent degrees of freedom, so its relative sd goes as sqrt(m / terms).
    const auto& pt = pts[static_cast<std::size_t>(r)];
    const double edf = static_cast<double>(pt.terms) / static_cast<double>(pt.m);
    const double w = s2 > 0 ? std::sqrt(edf) / s2 : 0.0;
    for (int c = 0; c < kTerms; ++c) A(r, c) = basis(c, pts[static_cast<std::size_t>(r)].tau_s) * w;
    y(r) = s2 * w;
  }
  // Exact NNLS for five unknowns: best non-negative solution over the 31 non-empty supports.
  Eigen::Matrix<double, kTerms, 1> best = Eigen::Matrix<double, kTerms, 1>::Zero();
  double best_res = 1e300;
  for (int mask = 1; mask < (1 << kTerms); ++mask) {
    if ((static_cast<unsigned>(mask) & ~allowed) != 0) continue;
    std::vector<int> cols;
    for (int c = 0; c < kTerms; ++c)
      if (mask & (1 << c)) cols.push_back(c);
    Eigen::MatrixXd As(n, static_cast<int>(cols.size()));
    for (std::size_t j = 0; j < cols.size(); ++j) As.col(static_cast<int>(j)) = A.col(cols[j]);
    const Eigen::VectorXd x = As.colPivHouseholderQr().solve(y);
    if ((x.array() < 0.0).any()) continue;
    const double res = (As * x - y).squaredNorm();
    if (res < best_res) {
      best_res = res;
      best.setZero();
      for (std::size_t j = 0; j < cols.size(); ++j) best(cols[j]) = x(static_cast<int>(j));
    }
  }
  f.Q = std::sqrt(best(0) / 3.0);
  f.N = std::sqrt(best(1));
  f.B = std::sqrt(best(2) * std::numbers::pi / (2.0 * std::numbers::ln2));
  f.K = std::sqrt(3.0 * best(3));
  f.R = std::sqrt(2.0 * best(4));
  double min_adev = 1e300, ss = 0.0;
  for (const auto& p : pts) {
    if (p.adev(axis) < min_adev) min_adev = p.adev(axis), f.tau_at_min_s = p.tau_s;
    double model = 0.0;
    for (int c = 0; c < kTerms; ++c) model += best(c) * basis(c, p.tau_s);
    if (model > 0 && p.adev(axis) > 0) ss += std::pow(0.5 * std::log(model) - std::log(p.adev(axis)), 2);
  }
  f.B_min = min_adev / 0.664;
  f.rms_log_residual = std::sqrt(ss / n);
  for (const auto& p : pts) {
    int top = -1;
    double top_v = 0.0;
    for (int c = 0; c < kTerms; ++c) {
      const double v = best(c) * basis(c, p.tau_s);
      if (v > top_v) top_v = v, top = c;
    }
    if (top < 0) continue;
    auto& lo = f.dominant_lo_s[static_cast<std::size_t>(top)];
    auto& hi = f.dominant_hi_s[static_cast<std::size_t>(top)];
    if (lo == 0.0 || p.tau_s < lo) lo = p.tau_s;
    if (p.tau_s > hi) hi = p.tau_s;
  }
  f.N_fit = f.N;
  // The -1/2 slope region: the longest run of points whose local slope (over the neighbours on each
  // side) is within 0.1 of -1/2; at least 3 points. N = sigma sqrt(tau) there (white noise: exact).
  std::size_t best_b = 0, best_len = 0;
  for (std::size_t b = 1; b + 1 < pts.size();) {
    auto slope = [&](std::size_t i) {
      const double y0 = pts[i - 1].adev(axis), y1 = pts[i + 1].adev(axis);
      if (!(y0 > 0) || !(y1 > 0)) return 0.0;
      return std::log(y1 / y0) / std::log(pts[i + 1].tau_s / pts[i - 1].tau_s);
    };
    if (std::abs(slope(b) + 0.5) > 0.1) {
      ++b;
      continue;
    }
    std::size_t e = b;
    while (e + 1 < pts.size() - 1 && std::abs(slope(e + 1) + 0.5) <= 0.1) ++e;
    if (e - b + 1 > best_len) best_len = e - b + 1, best_b = b;
    b = e + 1;
  }
  if (best_len >= 3) {
    double sum = 0.0;
    for (std::size_t i = best_b; i < best_b + best_len; ++i) sum += std::log(pts[i].adev(axis) * std::sqrt(pts[i].tau_s));
    f.N = std::exp(sum / static_cast<double>(best_len));
    f.n_from_slope = true;
    f.n_tau_lo_s = pts[best_b].tau_s;
    f.n_tau_hi_s = pts[best_b + best_len - 1].tau_s;
  } else {
    f.n_tau_lo_s = f.dominant_lo_s[1];
    f.n_tau_hi_s = f.dominant_hi_s[1];
  }
  return f;
}
}  // namespace

std::optional<AllanResult> allanDeviation(const std::vector<ImuSample>& samples, const AllanOptions& o,
                                          std::string& error) {
  const std::size_t n = samples.size();
  if (n < o.min_samples) {
    error = "Allan deviation needs at least " + std::to_string(o.min_samples) + " samples, got " + std::to_string(n);
    return std::nullopt;
  }
  AllanResult r;
  r.samples = n;
  double sum_dt = 0.0;
  Eigen::Matrix<double, 6, 1> mean_inc = Eigen::Matrix<double, 6, 1>::Zero();
  for (const auto& s : samples) {
    sum_dt += s.dt_s;
    mean_inc.head<3>() += s.dtheta_rad;
    mean_inc.tail<3>() += s.dvel_m_s;
  }
  if (!(sum_dt > 0)) {
    error = "Allan deviation: samples carry no time intervals (dt = 0)";
    return std::nullopt;
  }
  mean_inc /= static_cast<double>(n);
  r.duration_s = sum_dt;
  r.sample_interval_s = sum_dt / static_cast<double>(n);
  // How even the intervals are.
  {
    std::vector<double> dts(n);
    for (std::size_t k = 0; k < n; ++k) dts[k] = samples[k].dt_s;
    const auto [mn, mx] = std::minmax_element(dts.begin(), dts.end());
    r.dt_min_s = *mn;
    r.dt_max_s = *mx;
    std::nth_element(dts.begin(), dts.begin() + static_cast<std::ptrdiff_t>(n / 2), dts.end());
    r.dt_median_s = dts[n / 2];
    std::size_t off = 0;
    for (const auto& smp : samples) off += std::abs(smp.dt_s - r.dt_median_s) > 0.05 * r.dt_median_s ? 1 : 0;
    r.uneven_fraction = static_cast<double>(off) / static_cast<double>(n);
  }
  if (!describeAllanIntervals(r, o, error)) return std::nullopt;
  const bool uneven = r.resampled;
  // Cumulative sums with the mean increment removed (a linear trend: second differences ignore it; it
  // only keeps the numbers small).
  std::vector<Eigen::Matrix<double, 6, 1>> theta(n + 1, Eigen::Matrix<double, 6, 1>::Zero());
  if (!uneven) {
    for (std::size_t k = 0; k < n; ++k) {
      Eigen::Matrix<double, 6, 1> inc;
      inc << samples[k].dtheta_rad, samples[k].dvel_m_s;
      theta[k + 1] = theta[k] + (inc - mean_inc);
    }
  } else {
    // Integrated angle and velocity at the true sample ends (a piecewise-linear function of time, since
    // each rate is its interval's mean), read at t0 + j tau0: the increments a uniform sampler would
    // have given. The mean rate is removed as a trend in time, as above per sample.
    const double t0 = samples.front().time_s - samples.front().dt_s;
    const Eigen::Matrix<double, 6, 1> mean_rate = mean_inc * static_cast<double>(n) / sum_dt;
    Eigen::Matrix<double, 6, 1> cum_prev = Eigen::Matrix<double, 6, 1>::Zero(), cum = cum_prev;
    double t_prev = t0, t_end = t0;
    std::size_t k = 0;
    for (std::size_t j = 0; j <= n; ++j) {
      const double tj = t0 + static_cast<double>(j) * r.sample_interval_s;
      while (k < n && t_end < tj) {
        Eigen::Matrix<double, 6, 1> inc;
        inc << samples[k].dtheta_rad, samples[k].dvel_m_s;
        cum_prev = cum;
        t_prev = t_end;
        cum += inc;
        t_end += samples[k].dt_s;
        ++k;
      }
      const double span = t_end - t_prev;
      const double a = span > 0.0 ? std::clamp((tj - t_prev) / span, 0.0, 1.0) : 1.0;
      theta[j] = cum_prev + a * (cum - cum_prev) - mean_rate * (tj - t0);
    }
  }
  const std::vector<std::size_t> ms = allanClusterSizes(n, o);
  const double tau0 = r.sample_interval_s;
  for (const std::size_t m : ms) {
    AllanPoint p;
    p.m = m;
    p.tau_s = static_cast<double>(m) * tau0;
    p.terms = n + 1 - 2 * m;
    Eigen::Matrix<double, 6, 1> acc = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t k = 0; k + 2 * m <= n; ++k) acc += (theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k]).cwiseAbs2();
    p.adev = (acc / (2.0 * p.tau_s * p.tau_s * static_cast<double>(p.terms))).cwiseSqrt();
    r.points.push_back(p);
  }
  fitAllan(r, o);
  return r;
}

bool describeAllanIntervals(AllanResult& r, const AllanOptions& o, std::string& error) {
  const bool uneven = r.uneven_fraction > 0.01;
  if (uneven) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "time stamps are uneven: intervals %.4g-%.4g s, %.1f %% of them more than 5 %% off the median %.4g s",
                  r.dt_min_s, r.dt_max_s, 100.0 * r.uneven_fraction, r.dt_median_s);
    if (!o.resample_uneven) {
      error = std::string(buf) + "; the Allan deviation assumes equal intervals (resample to compute it anyway)";
      return false;
    }
    char more[200];
    std::snprintf(more, sizeof more,
                  "; angle and velocity were integrated over the true intervals and resampled onto a uniform "
                  "%.6g s grid (linear interpolation) before the Allan deviation",
                  r.sample_interval_s);
    r.note = std::string(buf) + more;
    r.resampled = true;
  }
  if (r.duration_s < o.warn_below_s) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "record is %.1f s, under %.0f s: long-tau terms (bias instability, rate random walk) are unreliable",
                  r.duration_s, o.warn_below_s);
    r.warning = buf;
  }
  return true;
}

std::vector<std::size_t> allanClusterSizes(std::size_t n, const AllanOptions& o) {
  const std::size_t m_max = std::max<std::size_t>(
      1, std::min<std::size_t>(n / 2, static_cast<std::size_t>(o.max_tau_fraction * static_cast<double>(n))));
  std::vector<std::size_t> ms;
  for (double e = 0.0;; e += 1.0 / std::max(1, o.points_per_decade)) {
    const auto m = static_cast<std::size_t>(std::llround(std::pow(10.0, e)));
    if (m > m_max) break;
    if (ms.empty() || m != ms.back()) ms.push_back(m);
  }
  return ms;
}

void fitAllan(AllanResult& r, const AllanOptions& o) {
  for (int i = 0; i < 6; ++i) r.fit[static_cast<std::size_t>(i)] = fitAxis(r.points, i, o.fit_terms);
}

double allanLogLogSlope(const std::vector<AllanPoint>& points, int axis, double tau_lo, double tau_hi) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& p : points) {
    if (p.tau_s < tau_lo || p.tau_s > tau_hi || !(p.adev(axis) > 0)) continue;
    const double x = std::log(p.tau_s), yv = std::log(p.adev(axis));
    sx += x, sy += yv, sxx += x * x, sxy += x * yv, ++n;
  }
  if (n < 2) return 0.0;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace sd
