#pragma once
// Rauch-Tung-Striebel backward pass for the closed-loop error-state filter of a recorded run.
//
// The forward filter resets its error state after every injection, so the smoothed error of the
// corrected nominal state at covariance epoch k is (Groves 2013, Sec. 3.4.2, in error-state form)
//   e_k = A_k (e_{k+1} + dx_{k+1}),  A_k = P_k Phi_k^T (Phi_k P_k Phi_k^T + Q_k)^-1,  e_N = 0,
// where dx_{k+1} is the correction the forward filter injected at k+1. The smoothed covariance is
//   P^s_k = P_k + A_k (P^s_{k+1} - P^-_{k+1}) A_k^T.
// Outputs between two epochs were published before the next injection: their error runs from e_k
// (just after epoch k) to e_{k+1} + dx_{k+1} (just before the injection at k+1), interpolated linearly
// in sample count over the 20 ms epoch.
// Memory: one record (~3.5 kB, its covariance packed) per covariance epoch; at 50 epochs/s (a
// cart) a 5-minute run is ~50 MB. A foot's swings close an epoch every sample or two.

#include <array>
#include <vector>

#include "core/aiding/error_state_filter.hpp"

namespace sd {

// A covariance stored as its upper triangle (2.4 kB, not 4.6): the smoother keeps one per epoch, and
// a foot's swings close an epoch every sample or two.
class PackedCovariance {
 public:
  void pack(const ErrorCovariance& P) {
    std::size_t k = 0;
    for (int j = 0; j < es::kStates; ++j)
      for (int i = 0; i <= j; ++i) upper_[k++] = P(i, j);
  }
  ErrorCovariance full() const {
    ErrorCovariance P;
    std::size_t k = 0;
    for (int j = 0; j < es::kStates; ++j)
      for (int i = 0; i <= j; ++i) P(i, j) = P(j, i) = upper_[k++];
    return P;
  }

 private:
  std::array<double, es::kStates * (es::kStates + 1) / 2> upper_{};
};

struct SmoothedEpoch {
  ErrorVector error = ErrorVector::Zero();  // apply with applyCorrection (and add the sensor parts)
  ErrorVector sigma = ErrorVector::Zero();  // smoothed 1-sigma of each error state
  PositionUncertainty position;             // smoothed, in NED about the estimate (positionUncertainty)
};

class RtsSmoother {
 public:
  void reserve(std::size_t n) { records_.reserve(n); }
  // Records in epoch order; the first is the epoch the filter started at.
  void add(const FilterRecord& r) {
    records_.push_back(stored(r));
    outputs_ += r.samples;
  }
  // The filter restarted at a link gap (ErrorStateFilter::restart; `r` is its lastRecord() then, holding
  // the new covariance). The backward pass cannot follow a covariance reset, so each stretch between
  // restarts is smoothed on its own: its last epoch is terminal, and the next epoch propagates from `r`.
  void restart(FilterRecord r) {
    r.samples = 0;
    r.dx_injected.setZero();
    if (!records_.empty() && starts_.back() == records_.size() - 1) {
      records_.back() = stored(r);  // no epoch since the stretch began (a gap, then re-levelling at once)
      return;
    }
    if (!records_.empty()) starts_.push_back(records_.size());
    records_.push_back(stored(r));
  }
  // The start epoch's covariance changed before any step (a start rest measured a sensor error).
  void setStartCovariance(const ErrorCovariance& P) {
    if (records_.size() == 1) records_.front().P_post.pack(P);
  }
  std::size_t epochs() const { return records_.size(); }
  // Outputs the records cover (the sum of their sample counts).
  std::size_t outputs() const { return outputs_; }
  // One entry per covered output, in order.
  std::vector<SmoothedEpoch> smooth() const;

 private:
  struct Stored : EpochPropagation {
    PackedCovariance P_post;
  };
  static Stored stored(const FilterRecord& r) {
    Stored s{r, {}};
    s.P_post.pack(r.P_post);
    return s;
  }
  std::vector<Stored> records_;
  std::vector<std::size_t> starts_{0};  // first record of each stretch between restarts
  std::size_t outputs_ = 0;
};

}  // namespace sd
