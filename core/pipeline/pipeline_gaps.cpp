// The Pipeline across link gaps: the calls into its state that core/pipeline/gap_guard.hpp describes.
// Kept apart from pipeline.cpp so the detector and filter paths there stay as they are.

#include <cmath>

#include "core/nav/earth.hpp"
#include "core/pipeline/pipeline.hpp"

namespace sd {

namespace {
// Radii at the solution's own position (lastEarth() is empty before the first step).
EpochEarth earthAt(const NavState& nav, const EpochEarth& last) {
  EpochEarth e = last;
  const EarthRadii r = earthRadii(std::sin(nav.lat_rad));
  e.meridian_radius_m = r.meridian_m;
  e.prime_vertical_radius_m = r.prime_vertical_m;
  if (!(e.gravity_m_s2 > 0.0)) e.gravity_m_s2 = 9.80665;
  return e;
}
}  // namespace

void Pipeline::admit(const ImuSample& raw) {
  const GapCheck c = gap_guard_.check(raw);
  if (c.gap()) {
    releaseHeld();  // a gap inside the window after the last one: decide on what came
    crossGap(c);
    if (gap_guard_.velocityUnknown(c.missing_s)) {
      held_gap_s_ = c.missing_s;
      held_.push_back(c);
      return;
    }
    pushOne(c, c.missing_s, false);
    return;
  }
  if (!held_.empty()) {
    held_.push_back(c);
    const double span_s = c.sample.time_s - (held_.front().sample.time_s - held_.front().sample.dt_s);
    if (span_s >= options_.gaps.still_window_s) releaseHeld();
    return;
  }
  pushOne(c, 0.0, false);
}

void Pipeline::crossGap(const GapCheck& gap) {
  ++gap_count_;
  // What came before the gap is final: no look-ahead reaches across it, and a start-of-run rest ends.
  drain(true);
  if (!rest_done_) finishRest();
  const bool aided = options_.aiding != AidingMode::None;
  const bool velocity_unknown = gap_guard_.velocityUnknown(gap.missing_s);
  NavState nav = strapdown_.state();
  const EpochEarth earth = earthAt(nav, strapdown_.lastEarth());
  ErrorCovariance P;
  if (aided) {
    if (filter_.close() && smoother_) smoother_->add(filter_.lastRecord());
    P = covarianceAcrossGap(filter_.covariance(), gap.missing_s, options_.gaps.bounds, filter_.noise(),
                            positionFromOrigin(nav, filter_.origin(), earth), nav.vel_n_m_s, velocity_unknown);
  }
  if (velocity_unknown) {
    nav.vel_n_m_s.setZero();  // the middle of what the speed bound allows
  } else {
    const double t = gap.missing_s;
    nav.lat_rad += nav.vel_n_m_s.x() * t / (earth.meridian_radius_m + nav.height_m);
    nav.lon_rad += nav.vel_n_m_s.y() * t / ((earth.prime_vertical_radius_m + nav.height_m) * std::cos(nav.lat_rad));
    nav.height_m -= nav.vel_n_m_s.z() * t;
  }
  nav.time_s = gap.sample.time_s - gap.sample.dt_s;
  strapdown_.setState(nav);  // also forgets the coning/sculling history, which the gap broke
  if (aided) {
    filter_.restart(P, nav, earth);
    if (smoother_) smoother_->restart(filter_.lastRecord());
  }
  // The detectors' windows hold samples from before the gap.
  residual_.reset();
  if (detector_) detector_->reset();
  if (second_opinion_) second_opinion_->reset();
  second_still_ = false;
  out_.nav = vehicleNav(nav);  // the vehicle's attitude with a mount
  if (aided) fillSigmas();
}

void Pipeline::releaseHeld() {
  if (held_.empty()) return;
  std::vector<GapCheck> held;
  held.swap(held_);
  std::vector<ImuSample> cal;
  cal.reserve(held.size());
  for (const GapCheck& c : held) cal.push_back(calibrated(c.sample, true));
  const bool aided = options_.aiding != AidingMode::None;
  NavState nav = strapdown_.state();
  const EpochEarth earth = earthAt(nav, strapdown_.lastEarth());
  const Eigen::Vector3d gyro_bias_var = filter_.covariance().block<3, 3>(es::kGyroBias, es::kGyroBias).diagonal();
  const bool still = stillWindow(cal, filter_.noise(), gyro_bias_var, earth.gravity_m_s2,
                                 options_.gaps.still_false_alarm);
  if (still) {
    relevel(nav, cal);
    nav.vel_n_m_s.setZero();
    strapdown_.setState(nav);
    if (aided) {
      filter_.restart(covarianceAfterRelevel(filter_.covariance(), nav, earth.gravity_m_s2, filter_.noise(),
                                             gap_guard_.typicalInterval_s(), cal.size(),
                                             positionFromOrigin(nav, filter_.origin(), earth)),
                      nav, earth);
      if (smoother_) smoother_->restart(filter_.lastRecord());
    }
  }
  for (std::size_t i = 0; i < held.size(); ++i) pushOne(held[i], i == 0 ? held_gap_s_ : 0.0, still);
  held_gap_s_ = 0.0;
}

}  // namespace sd
