#pragma once
// Columnar in-memory history for plots: one absolute time column [s] and float value channels in
// display units. Appends are amortised O(1); lookups by time are binary searches (time is sorted).
// Values are float: 24 bits are far finer than a pixel (a plot is < 2^11 pixels high) and halve the
// memory of a 1-hour 207 Hz run. Time stays double: an hour at float resolution (0.24 ms at 3600 s)
// would blur the 4.8 ms sample spacing that cursor lookups and the column lattice rely on.
// Columns are StableArrays: growing never copies or moves them (no reallocation spikes in a long
// live session), and the pointers reduce works on stay valid between appends.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ui/plot/reduce.hpp"
#include "ui/stable_array.hpp"

namespace sd::ui {

class History {
 public:
  explicit History(int channels = 0) { reset(channels); }
  void reset(int channels);
  void reserve(std::size_t n);
  // values.size() must equal channels().
  void append(double t_s, std::span<const float> values);

  std::size_t size() const { return time_.size(); }
  bool empty() const { return time_.empty(); }
  int channels() const { return static_cast<int>(channels_.size()); }
  // Changes with every reset and append: a plot whose inputs kept their revisions need not redraw.
  std::uint64_t revision() const { return revision_; }
  // Changes with every reset only: data up to a size seen before is unchanged while it holds.
  std::uint64_t generation() const { return generation_; }
  const StableArray<double>& time() const { return time_; }
  const StableArray<float>& channel(int c) const { return channels_[static_cast<std::size_t>(c)]; }
  // Min/max pyramid of channel c (kept up to date by append).
  const MinMaxPyramid& pyramid(int c) const { return pyramids_[static_cast<std::size_t>(c)]; }
  // Index of the sample nearest t_s (size() when empty).
  std::size_t nearest(double t_s) const;
  // Bytes held (pages written, or heap capacity), for the memory benchmark.
  std::size_t bytes() const;

 private:
  StableArray<double> time_;
  std::vector<StableArray<float>> channels_;
  std::vector<MinMaxPyramid> pyramids_;
  std::uint64_t revision_ = 0, generation_ = 0;
};

}  // namespace sd::ui
