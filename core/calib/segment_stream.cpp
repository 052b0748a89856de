#include "core/calib/segment_stream.hpp"

#include <utility>

namespace sd {

SegmentTrim::Verdict SegmentTrim::add(std::size_t index, const ImuSample& s) {
  if (!started_) {
    if (s.time_s - seg_.t0_s < margin_s_) return Verdict::Before;
    started_ = true;
    first_ = index;
    t0_s_ = s.time_s - s.dt_s;
  }
  if (seg_.t1_s - s.time_s < margin_s_) return Verdict::Tail;
  kept_ = true;
  last_ = index;
  t1_s_ = s.time_s;
  return Verdict::Kept;
}

StationarySegment SegmentTrim::result() const {
  StationarySegment r = seg_;
  if (!started_) {
    r.begin = r.end;
    return r;
  }
  r.begin = first_;
  r.end = kept_ ? last_ + 1 : first_;
  if (kept_) r.t0_s = t0_s_, r.t1_s = t1_s_;
  return r;
}

SegmentMerger::SegmentMerger(std::vector<StationarySegment> segments, double max_gap_s, double max_net_rotation_rad)
    : in_(std::move(segments)), max_gap_s_(max_gap_s), max_rotation_rad_(max_net_rotation_rad) {}

// At the first sample of the next segment: the group's and the gap's sums are complete.
void SegmentMerger::decide() {
  const StationarySegment& seg = in_[next_++];
  if (!out_.empty() && seg.t0_s - out_.back().t1_s <= max_gap_s_) {
    const Eigen::Vector3d mean_rate = seg_dt_ > 0 ? Eigen::Vector3d(seg_angle_ / seg_dt_) : Eigen::Vector3d::Zero();
    if ((gap_angle_ - mean_rate * gap_dt_).norm() <= max_rotation_rad_) {
      out_.back().end = seg.end;
      out_.back().t1_s = seg.t1_s;
      return;  // the running sums go on over the gap into the segment
    }
  }
  out_.push_back(seg);
  run_angle_.setZero();
  run_dt_ = 0.0;
}

void SegmentMerger::add(const ImuSample& s) {
  while (next_ < in_.size() && in_[next_].begin == k_) decide();
  if (!out_.empty()) {
    if (k_ < out_.back().end) {
      run_angle_ += s.dtheta_rad, run_dt_ += s.dt_s;
      if (k_ + 1 == out_.back().end) {
        seg_angle_ = run_angle_, seg_dt_ = run_dt_;
        gap_angle_.setZero(), gap_dt_ = 0.0;
      }
    } else {
      run_angle_ += s.dtheta_rad, run_dt_ += s.dt_s;
      gap_angle_ += s.dtheta_rad, gap_dt_ += s.dt_s;
    }
  }
  ++k_;
}

void visitSegments(const SamplePasses& passes, const std::vector<StationarySegment>& segments,
                   const std::function<void(std::size_t, std::size_t, const ImuSample&)>& visit) {
  if (segments.empty()) return;
  std::size_t k = 0, cur = 0;
  passes([&](const ImuSample& s) {
    while (cur < segments.size() && k >= segments[cur].end) ++cur;
    if (cur == segments.size()) return false;
    if (k >= segments[cur].begin) visit(cur, k, s);
    ++k;
    return true;
  });
}

}  // namespace sd
