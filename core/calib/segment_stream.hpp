#pragma once
// The trim and merge rules of the segment searches, one sample at a time, for segments found on an
// earlier pass (core/calib/sample_passes.hpp). Each keeps O(1) state (SegmentMerger: the current group).

#include <cstddef>
#include <functional>
#include <vector>

#include "core/calib/stationary_search.hpp"

namespace sd {

// Drops the samples of `seg` that end within margin_s of its start (t0) or of its end (t1): the first
// kept sample is the first with time - t0 >= margin, the last kept the last with t1 - time >= margin.
// Feed the samples of [seg.begin, seg.end) in order.
class SegmentTrim {
 public:
  enum class Verdict { Before, Kept, Tail };  // Tail: after the first kept, kept only if a later one is
  SegmentTrim(const StationarySegment& seg, double margin_s) : seg_(seg), margin_s_(margin_s) {}
  Verdict add(std::size_t index, const ImuSample& s);
  // The trimmed segment (t0, t1 of its first and last kept sample); begin == end when none is kept.
  StationarySegment result() const;

 private:
  StationarySegment seg_;
  double margin_s_;
  bool started_ = false, kept_ = false;
  std::size_t first_ = 0, last_ = 0;
  double t0_s_ = 0.0, t1_s_ = 0.0;
};

// mergeSegments: joins a segment to the group before it when the gap is at most max_gap_s and the gap's
// net rotation (its dtheta minus the group's mean rate x gap time) at most max_net_rotation_rad. Feed
// every sample of the recording in order (index 0, 1, ...) after giving the segments of an earlier pass.
class SegmentMerger {
 public:
  SegmentMerger(std::vector<StationarySegment> segments, double max_gap_s, double max_net_rotation_rad);
  void add(const ImuSample& s);
  const std::vector<StationarySegment>& merged() const { return out_; }  // complete after the last sample

 private:
  void decide();

  std::vector<StationarySegment> in_, out_;
  double max_gap_s_, max_rotation_rad_;
  std::size_t k_ = 0, next_ = 0;  // sample index, next segment to place
  // Sums from the group's first sample (running, and as of its last sample) and over the gap after it.
  Eigen::Vector3d run_angle_ = Eigen::Vector3d::Zero(), seg_angle_ = Eigen::Vector3d::Zero(),
                  gap_angle_ = Eigen::Vector3d::Zero();
  double run_dt_ = 0.0, seg_dt_ = 0.0, gap_dt_ = 0.0;
};

// One pass over the samples inside `segments` (sorted by begin, disjoint), stopping after the last:
// visit(segment index, sample index, sample).
void visitSegments(const SamplePasses& passes, const std::vector<StationarySegment>& segments,
                   const std::function<void(std::size_t, std::size_t, const ImuSample&)>& visit);

}  // namespace sd
