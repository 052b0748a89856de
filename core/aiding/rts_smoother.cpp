#include "core/aiding/rts_smoother.hpp"

#include <Eigen/Cholesky>

namespace sd {

namespace {
// The states the smoother estimates: all but those the forward filter holds (headingHeld()). The held
// states are marginalised out of the backward regression, A = Cov(x_k, x_k+1) Cov(x_k+1)^-1 over the
// kept states only, the consider form of the RTS gain: the forward pass never corrected them, so a
// gain built for the full state (which "explains" part of the later corrections by heading) would be
// wrong for the rest.
constexpr int kHeld = 4;
constexpr int kKept = es::kStates - kHeld;
using KeptVector = Eigen::Matrix<double, kKept, 1>;
using KeptMatrix = Eigen::Matrix<double, kKept, kKept>;

const Eigen::PermutationMatrix<es::kStates>& keptFirst() {
  static const Eigen::PermutationMatrix<es::kStates> perm = [] {
    Eigen::Matrix<int, es::kStates, 1> order;  // order(new position) = old index
    int kept = 0, held = kKept;
    for (int i = 0; i < es::kStates; ++i) order(headingHeld()(i) != 0.0 ? kept++ : held++) = i;
    Eigen::PermutationMatrix<es::kStates> p;
    p.indices() = order;
    return Eigen::PermutationMatrix<es::kStates>(p.transpose());  // P^T x gathers x(order)
  }();
  return perm;
}

KeptMatrix keptBlock(const ErrorCovariance& m) { return (keptFirst() * m * keptFirst().transpose()).topLeftCorner<kKept, kKept>(); }
KeptVector kept(const ErrorVector& v) { return (keptFirst() * v).head<kKept>(); }
// The (e_r, phi) block with the smoothed kept part; heading, held, keeps its forward row. The kept
// states keep their order: position is kept 0-2 and roll/pitch kept 6-7.
PosAttCovariance smoothedPosAtt(const KeptMatrix& ps, const ErrorCovariance& forward) {
  PosAttCovariance b = posAttBlock(forward);
  b.topLeftCorner<3, 3>() = ps.topLeftCorner<3, 3>();
  b.block<3, 2>(0, 3) = ps.block<3, 2>(0, 6);
  b.block<2, 3>(3, 0) = ps.block<2, 3>(6, 0);
  b.block<2, 2>(3, 3) = ps.block<2, 2>(6, 6);
  return b;
}

ErrorVector scatter(const KeptVector& v) {
  ErrorVector full = ErrorVector::Zero();
  full.head<kKept>() = v;
  return keptFirst().transpose() * full;
}
}  // namespace

std::vector<SmoothedEpoch> RtsSmoother::smooth() const {
  const std::size_t n = records_.size();
  std::vector<SmoothedEpoch> out(outputs_);
  if (n == 0) return out;
  // Backward over the epochs: error just after each epoch's injection and its variances.
  std::vector<ErrorVector> e(n), var(n);
  std::vector<PositionUncertainty> pos(n);
  std::vector<bool> last_of_stretch(n, false);
  last_of_stretch[n - 1] = true;
  for (std::size_t s : starts_)
    if (s > 0) last_of_stretch[s - 1] = true;
  KeptMatrix ps_next;
  KeptVector e_next;
  for (std::size_t k = n; k-- > 0;) {
    if (last_of_stretch[k]) {  // the forward estimate is the smoothed one
      e_next.setZero();
      const ErrorCovariance p = records_[k].P_post.full();
      ps_next = keptBlock(p);
      e[k].setZero();
      var[k] = p.diagonal();
      pos[k] = positionUncertainty(posAttBlock(p), records_[k].r_n_m);
      continue;
    }
    const EpochPropagation& next = records_[k + 1];  // holds the propagation k -> k+1
    const ErrorCovariance p = records_[k].P_post.full();
    const ErrorCovariance phi_p = p + next.dt_s * applyErrorDynamics(next, p);  // Phi P = Cov(x_k+1, x_k)
    const KeptMatrix cross = keptBlock(phi_p);
    const KeptMatrix p_pred = keptBlock(propagateCovariance(next, p));
    // A = Cov(x_k, x_k+1) Cov(x_k+1)^-1 = (P_pred^-1 Phi P)^T, P_pred symmetric positive definite.
    const Eigen::LDLT<KeptMatrix> ldlt(p_pred);
    const KeptMatrix a = ldlt.solve(cross).transpose();
    const KeptVector ek = a * (e_next + kept(next.dx_injected));
    const KeptMatrix ps = keptBlock(p) + a * (ps_next - p_pred) * a.transpose();
    e[k] = scatter(ek);
    var[k] = p.diagonal();  // the held states keep their forward variance
    pos[k] = positionUncertainty(smoothedPosAtt(ps, p), records_[k].r_n_m);
    const ErrorVector vs = scatter(ps.diagonal());
    for (int i = 0; i < es::kStates; ++i)
      if (headingHeld()(i) != 0.0) var[k](i) = vs(i);
    e_next = ek;
    ps_next = ps;
  }
  // Spread over the outputs each epoch covers.
  std::size_t o = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t m = records_[k].samples;
    for (std::uint32_t j = 1; j <= m; ++j, ++o) {
      if (j == m || k == 0) {
        out[o].error = e[k];
        out[o].sigma = var[k].cwiseMax(0.0).cwiseSqrt();
        out[o].position = pos[k];
        continue;
      }
      const double w = static_cast<double>(j) / static_cast<double>(m);
      const ErrorVector before = e[k] + records_[k].dx_injected;
      out[o].error = (1.0 - w) * e[k - 1] + w * before;
      out[o].sigma = ((1.0 - w) * var[k - 1] + w * var[k]).cwiseMax(0.0).cwiseSqrt();
      out[o].position.sigma_ned_m =
          ((1.0 - w) * pos[k - 1].sigma_ned_m.cwiseAbs2() + w * pos[k].sigma_ned_m.cwiseAbs2()).cwiseSqrt();
      out[o].position.cov_ne_m2 = (1.0 - w) * pos[k - 1].cov_ne_m2 + w * pos[k].cov_ne_m2;
    }
  }
  return out;
}

}  // namespace sd
