#pragma once
// Batch helpers around StationaryDetector for recordings: thresholds from the quietest block when no
// rest was captured, and the list of stationary segments.

#include <cstddef>
#include <vector>

#include "core/calib/axis_stats.hpp"
#include "core/calib/sample_passes.hpp"
#include "core/calib/stationary_detector.hpp"

namespace sd {

// Treats the quietest block of `block_samples` (smallest sum over axes of variance / median variance
// of that axis across blocks) as the rest capture and calls optionsFromRest on it. The automatic
// version of "capture a rest, then multiplier x rest variance"; it assumes some block is at rest.
DetectorOptions optionsFromQuietestBlock(const std::vector<ImuSample>& samples, const DetectorOptions& base,
                                         std::size_t block_samples);
DetectorOptions optionsFromQuietestBlock(const SamplePasses& passes, const DetectorOptions& base,
                                         std::size_t block_samples);
// The same once `search` has seen every sample: one more pass, up to the end of the quietest block.
class QuietestBlockSearch;
DetectorOptions optionsFromQuietestBlock(const SamplePasses& passes, const DetectorOptions& base,
                                         const QuietestBlockSearch& search);

// optionsFromQuietestBlock's search, one sample at a time (a file read sample by sample): the
// variance of every full block of `block_samples`, 48 B a block (10 s blocks: 170 kB a day at 207 Hz).
class QuietestBlockSearch {
 public:
  explicit QuietestBlockSearch(std::size_t block_samples);
  void add(const ImuSample& s);
  std::size_t blockSamples() const { return block_; }
  std::size_t blocks() const { return var_.size(); }
  // The full block with the smallest sum over axes of variance / median variance (0 with no block):
  // its samples are [quietest() * blockSamples(), (quietest() + 1) * blockSamples()).
  std::size_t quietest() const;

 private:
  std::size_t block_;
  RunningStats<6> st_;
  std::vector<Eigen::Matrix<double, 6, 1>> var_;
};

struct StationarySegment {
  std::size_t begin = 0, end = 0;  // sample indices [begin, end)
  double t0_s = 0.0, t1_s = 0.0;   // start of the first interval, end of the last
};

// findStationarySegments' segment rule, one sample at a time: feed each sample (index 0, 1, ...) with
// the detector's output for it, then finish(). Holds the last W interval starts only (a segment starts
// W - 1 samples before its first flag) and the segments found.
class SegmentFinder {
 public:
  SegmentFinder(const DetectorOptions& options, double min_duration_s);
  void add(const ImuSample& s, bool stationary);
  void finish();  // closes a segment still open at the last sample
  const std::vector<StationarySegment>& segments() const { return out_; }

 private:
  void close();

  std::size_t lookback_;
  double min_duration_s_;
  std::vector<double> start_s_;  // ring: interval start (time - dt) of the last lookback + 1 samples
  std::size_t k_ = 0;            // samples seen
  double last_time_s_ = 0.0;
  bool in_ = false;
  StationarySegment cur_;
  std::size_t floor_index_ = 0;  // a segment never reaches back into the previous one
  std::vector<StationarySegment> out_;
};

// Runs the detector over the samples. A segment starts at the first sample of the window that made the
// detector say stationary (W - 1 samples before the flag) and ends at the last flagged sample.
// Segments shorter than min_duration_s are dropped. `flags`, when given, receives the per-sample outputs.
std::vector<StationarySegment> findStationarySegments(const std::vector<ImuSample>& samples,
                                                      const DetectorOptions& options, double min_duration_s,
                                                      std::vector<DetectorOutput>* flags = nullptr);
std::vector<StationarySegment> findStationarySegments(const SamplePasses& passes, const DetectorOptions& options,
                                                      double min_duration_s);

}  // namespace sd

namespace sd {

// Joins neighbouring segments separated by at most max_gap_s when the gap's net rotation (sum of
// dtheta over the gap minus the earlier segment's mean rate x gap time: vibration integrates to ~0, a
// real turn or tilt step does not) stays below max_net_rotation_rad. The merged segment spans the gap.
std::vector<StationarySegment> mergeSegments(const std::vector<ImuSample>& samples,
                                             const std::vector<StationarySegment>& segments, double max_gap_s,
                                             double max_net_rotation_rad);
std::vector<StationarySegment> mergeSegments(const SamplePasses& passes, const std::vector<StationarySegment>& segments,
                                             double max_gap_s, double max_net_rotation_rad);

}  // namespace sd
