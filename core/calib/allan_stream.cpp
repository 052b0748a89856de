#include "core/calib/allan_stream.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

namespace sd {

namespace {
using Vec6 = Eigen::Matrix<double, 6, 1>;
constexpr std::size_t kChunk = 4096;  // theta values summed per sweep over the cluster sizes

// The exact median of the intervals and how many lie more than 5 % off it (allanDeviation's figures).
class IntervalCounts {
 public:
  void add(double dt) {
    if (!all_.empty() || counts_.size() >= kMaxDistinct) {
      if (all_.empty())
        for (const auto& [v, c] : counts_) all_.insert(all_.end(), c, v);
      counts_.clear();
      all_.push_back(dt);
      return;
    }
    ++counts_[dt];
  }
  // Median (the element of rank n / 2) and the fraction off by more than 5 %.
  std::pair<double, double> medianAndUneven(std::size_t n) {
    double median = 0.0;
    std::size_t off = 0;
    if (!all_.empty()) {
      std::nth_element(all_.begin(), all_.begin() + static_cast<std::ptrdiff_t>(n / 2), all_.end());
      median = all_[n / 2];
      for (double v : all_) off += std::abs(v - median) > 0.05 * median ? 1 : 0;
    } else {
      std::size_t seen = 0;
      for (const auto& [v, c] : counts_) {
        seen += c;
        if (seen > n / 2) {
          median = v;
          break;
        }
      }
      for (const auto& [v, c] : counts_) off += std::abs(v - median) > 0.05 * median ? c : 0;
    }
    return {median, static_cast<double>(off) / static_cast<double>(n)};
  }

 private:
  static constexpr std::size_t kMaxDistinct = 65536;
  std::map<double, std::size_t> counts_;
  std::vector<double> all_;
};

// The sums over k of (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2, theta fed in order (theta_0 first).
class ClusterSums {
 public:
  ClusterSums(const std::vector<std::size_t>& ms, std::size_t ring_samples) {
    const std::size_t exact_max = ring_samples > kChunk ? (ring_samples - kChunk) / 2 : 1;
    stride_ = 1;
    while (stride_ * 2 <= exact_max / 1024) stride_ *= 2;
    std::size_t top = 1;
    for (std::size_t m : ms) {
      if (m <= exact_max) {
        exact_.push_back({m, Vec6::Zero(), 0});
        top = m;
      } else {
        std::size_t mb = stride_ * static_cast<std::size_t>(std::llround(static_cast<double>(m) / static_cast<double>(stride_)));
        if (mb > m && ms.back() < mb) mb -= stride_;  // never past the longest cluster asked for
        coarse_.push_back({mb, Vec6::Zero(), 0});
      }
    }
    std::size_t cap = 1;
    while (cap < 2 * top + kChunk) cap *= 2;
    ring_.resize(cap);
  }

  void add(const Vec6& theta) {
    ring_[count_ & (ring_.size() - 1)] = theta;
    if (!coarse_.empty() && count_ % stride_ == 0) lattice_.push_back(theta);
    if (++count_ - swept_ == kChunk) sweep();
  }

  // The points at tau0: exact ones, then the strided ones.
  std::vector<AllanPoint> points(std::size_t n, double tau0) {
    sweep();
    for (auto& c : coarse_) {
      const std::size_t lag = c.m / stride_;
      for (std::size_t j = 2 * lag; j < lattice_.size(); ++j)
        c.acc += (lattice_[j] - 2.0 * lattice_[j - lag] + lattice_[j - 2 * lag]).cwiseAbs2(), ++c.summed;
    }
    std::vector<AllanPoint> out;
    for (const auto* list : {&exact_, &coarse_}) {
      for (const auto& c : *list) {
        AllanPoint p;
        p.m = c.m;
        p.tau_s = static_cast<double>(c.m) * tau0;
        p.terms = n + 1 - 2 * c.m;
        p.adev = (c.acc / (2.0 * p.tau_s * p.tau_s * static_cast<double>(c.summed))).cwiseSqrt();
        out.push_back(p);
      }
    }
    return out;
  }

 private:
  struct Cluster {
    std::size_t m;
    Vec6 acc;
    std::size_t summed;
  };
  // The theta values since the last sweep, for each cluster size in turn (sequential in the ring).
  void sweep() {
    const std::size_t mask = ring_.size() - 1;
    for (auto& c : exact_) {
      for (std::size_t j = std::max(swept_, 2 * c.m); j < count_; ++j)
        c.acc += (ring_[j & mask] - 2.0 * ring_[(j - c.m) & mask] + ring_[(j - 2 * c.m) & mask]).cwiseAbs2();
      c.summed = count_ > 2 * c.m ? count_ - 2 * c.m : 0;
    }
    swept_ = count_;
  }

  std::vector<Cluster> exact_, coarse_;
  std::size_t stride_ = 1, count_ = 0, swept_ = 0;
  std::vector<Vec6> ring_, lattice_;
};
}  // namespace

std::optional<AllanResult> allanDeviation(const SamplePasses& passes, const AllanOptions& o, std::string& error,
                                          std::size_t ring_samples) {
  // Pass 1: as allanDeviation's first loops.
  std::size_t n = 0;
  double sum_dt = 0.0, t0 = 0.0;
  Vec6 mean_inc = Vec6::Zero();
  double dt_min = 0.0, dt_max = 0.0;
  IntervalCounts intervals;
  passes([&](const ImuSample& s) {
    if (n == 0) t0 = s.time_s - s.dt_s, dt_min = dt_max = s.dt_s;
    ++n;
    sum_dt += s.dt_s;
    mean_inc.head<3>() += s.dtheta_rad;
    mean_inc.tail<3>() += s.dvel_m_s;
    dt_min = s.dt_s < dt_min ? s.dt_s : dt_min;
    dt_max = dt_max < s.dt_s ? s.dt_s : dt_max;
    intervals.add(s.dt_s);
    return true;
  });
  if (n < o.min_samples) {
    error = "Allan deviation needs at least " + std::to_string(o.min_samples) + " samples, got " + std::to_string(n);
    return std::nullopt;
  }
  AllanResult r;
  r.samples = n;
  if (!(sum_dt > 0)) {
    error = "Allan deviation: samples carry no time intervals (dt = 0)";
    return std::nullopt;
  }
  mean_inc /= static_cast<double>(n);
  r.duration_s = sum_dt;
  r.sample_interval_s = sum_dt / static_cast<double>(n);
  r.dt_min_s = dt_min;
  r.dt_max_s = dt_max;
  std::tie(r.dt_median_s, r.uneven_fraction) = intervals.medianAndUneven(n);
  if (!describeAllanIntervals(r, o, error)) return std::nullopt;

  // Pass 2: theta_0 .. theta_n as allanDeviation builds them, straight into the sums.
  ClusterSums sums(allanClusterSizes(n, o), ring_samples);
  if (!r.resampled) {
    Vec6 theta = Vec6::Zero();
    sums.add(theta);
    passes([&](const ImuSample& s) {
      Vec6 inc;
      inc << s.dtheta_rad, s.dvel_m_s;
      theta = theta + (inc - mean_inc);
      sums.add(theta);
      return true;
    });
  } else {
    // The uniform grid t0 + j tau0 read off the piecewise-linear integral: theta_j is due as soon as
    // the samples so far reach t_j (allanDeviation's inner loop, turned inside out).
    const Vec6 mean_rate = mean_inc * static_cast<double>(n) / sum_dt;
    Vec6 cum_prev = Vec6::Zero(), cum = cum_prev;
    double t_prev = t0, t_end = t0;
    std::size_t j = 0;
    auto emitDue = [&](bool all) {
      for (; j <= n; ++j) {
        const double tj = t0 + static_cast<double>(j) * r.sample_interval_s;
        if (!all && t_end < tj) return;
        const double span = t_end - t_prev;
        const double a = span > 0.0 ? std::clamp((tj - t_prev) / span, 0.0, 1.0) : 1.0;
        sums.add(cum_prev + a * (cum - cum_prev) - mean_rate * (tj - t0));
      }
    };
    passes([&](const ImuSample& s) {
      emitDue(false);
      Vec6 inc;
      inc << s.dtheta_rad, s.dvel_m_s;
      cum_prev = cum;
      t_prev = t_end;
      cum += inc;
      t_end += s.dt_s;
      return true;
    });
    emitDue(true);
  }
  r.points = sums.points(n, r.sample_interval_s);
  fitAllan(r, o);
  return r;
}

}  // namespace sd
