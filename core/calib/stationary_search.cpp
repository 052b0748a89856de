#include "core/calib/stationary_search.hpp"

#include <algorithm>

#include "core/calib/axis_stats.hpp"
#include "core/calib/segment_stream.hpp"

namespace sd {

QuietestBlockSearch::QuietestBlockSearch(std::size_t block_samples) : block_(std::max<std::size_t>(block_samples, 2)) {}

void QuietestBlockSearch::add(const ImuSample& s) {
  st_.add(sampleRates(s));
  if (st_.count() < block_) return;
  var_.push_back(st_.variance());
  st_ = RunningStats<6>();
}

std::size_t QuietestBlockSearch::quietest() const {
  const std::size_t blocks = var_.size();
  if (blocks == 0) return 0;
  Eigen::Matrix<double, 6, 1> median;
  std::vector<double> col(blocks);
  for (int i = 0; i < 6; ++i) {
    for (std::size_t b = 0; b < blocks; ++b) col[b] = var_[b](i);
    std::nth_element(col.begin(), col.begin() + static_cast<std::ptrdiff_t>(blocks / 2), col.end());
    median(i) = std::max(col[blocks / 2], 1e-300);
  }
  std::size_t best = 0;
  double best_score = 1e300;
  for (std::size_t b = 0; b < blocks; ++b) {
    const double score = var_[b].cwiseQuotient(median).sum();
    if (score < best_score) best_score = score, best = b;
  }
  return best;
}

DetectorOptions optionsFromQuietestBlock(const std::vector<ImuSample>& samples, const DetectorOptions& base,
                                         std::size_t block_samples) {
  return optionsFromQuietestBlock(passesOver(samples), base, block_samples);
}

DetectorOptions optionsFromQuietestBlock(const SamplePasses& passes, const DetectorOptions& base,
                                         std::size_t block_samples) {
  QuietestBlockSearch search(block_samples);
  passes([&](const ImuSample& s) { return search.add(s), true; });
  return optionsFromQuietestBlock(passes, base, search);
}

DetectorOptions optionsFromQuietestBlock(const SamplePasses& passes, const DetectorOptions& base,
                                         const QuietestBlockSearch& search) {
  // No full block: the whole (short) recording is the rest.
  const std::size_t first = search.blocks() == 0 ? 0 : search.quietest() * search.blockSamples();
  const std::size_t end = search.blocks() == 0 ? static_cast<std::size_t>(-1) : first + search.blockSamples();
  std::vector<ImuSample> block;
  std::size_t k = 0;
  passes([&](const ImuSample& s) {
    if (k >= first) block.push_back(s);
    return ++k < end;
  });
  return optionsFromRest(block, base);
}

SegmentFinder::SegmentFinder(const DetectorOptions& options, double min_duration_s)
    : lookback_(static_cast<std::size_t>(options.kind == DetectorKind::Seed ? options.seed_range : options.window - 1)),
      min_duration_s_(min_duration_s),
      start_s_(lookback_ + 1, 0.0) {}

void SegmentFinder::close() {
  cur_.end = k_;
  cur_.t1_s = last_time_s_;
  if (cur_.t1_s - cur_.t0_s >= min_duration_s_) out_.push_back(cur_);
  floor_index_ = k_;
  in_ = false;
}

void SegmentFinder::add(const ImuSample& s, bool stationary) {
  start_s_[k_ % start_s_.size()] = s.time_s - s.dt_s;
  if (stationary && !in_) {
    in_ = true;
    cur_.begin = std::max(floor_index_, k_ >= lookback_ ? k_ - lookback_ : 0);
    cur_.t0_s = start_s_[cur_.begin % start_s_.size()];
  } else if (!stationary && in_) {
    close();
  }
  last_time_s_ = s.time_s;
  ++k_;
}

void SegmentFinder::finish() {
  if (in_) close();
}

std::vector<StationarySegment> findStationarySegments(const std::vector<ImuSample>& samples,
                                                      const DetectorOptions& options, double min_duration_s,
                                                      std::vector<DetectorOutput>* flags) {
  StationaryDetector detector(options);
  SegmentFinder finder(options, min_duration_s);
  if (flags) flags->resize(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const DetectorOutput o = detector.update(samples[k]);
    if (flags) (*flags)[k] = o;
    finder.add(samples[k], o.stationary);
  }
  finder.finish();
  return finder.segments();
}

std::vector<StationarySegment> findStationarySegments(const SamplePasses& passes, const DetectorOptions& options,
                                                      double min_duration_s) {
  StationaryDetector detector(options);
  SegmentFinder finder(options, min_duration_s);
  passes([&](const ImuSample& s) { return finder.add(s, detector.update(s).stationary), true; });
  finder.finish();
  return finder.segments();
}

}  // namespace sd

namespace sd {

std::vector<StationarySegment> mergeSegments(const std::vector<ImuSample>& samples,
                                             const std::vector<StationarySegment>& segments, double max_gap_s,
                                             double max_net_rotation_rad) {
  return mergeSegments(passesOver(samples), segments, max_gap_s, max_net_rotation_rad);
}

std::vector<StationarySegment> mergeSegments(const SamplePasses& passes, const std::vector<StationarySegment>& segments,
                                             double max_gap_s, double max_net_rotation_rad) {
  if (segments.empty()) return {};
  SegmentMerger merger(segments, max_gap_s, max_net_rotation_rad);
  const std::size_t end = segments.back().end;
  std::size_t k = 0;
  passes([&](const ImuSample& s) { return merger.add(s), ++k < end; });
  return merger.merged();
}

}  // namespace sd
