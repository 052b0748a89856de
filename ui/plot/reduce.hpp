#pragma once
// Pixel-column reduction of a time series: per column keep the first, min, max and last sample (in
// time order), so every spike survives and a line through the points covers exactly the pixels the
// full series would. Columns lie on a lattice anchored to absolute time (column k covers
// [k w, (k+1) w), w = span / columns), so panning at a fixed zoom does not move samples between
// columns and the trace does not shimmer. NaN samples are skipped.
//
// A MinMaxPyramid (min/max of aligned blocks of 16, 256, 4096, ... samples, built on append) makes a
// column cost O(16 x levels) instead of O(its samples): a whole-hour view of 745,200 samples reduces
// in O(pixels x levels).

#include <QList>
#include <QPointF>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sd::ui {

struct YRange {
  double min = 0.0, max = 0.0;
  bool valid = false;
  void add(double y) {
    if (!valid) { min = max = y; valid = true; return; }
    if (y < min) min = y;
    if (y > max) max = y;
  }
};

// Min/max of one block and where they are (the first occurrence in time order, as a sample-by-sample
// scan with strict comparisons finds it). imin == kNone: the block is all NaN.
struct BlockSummary {
  static constexpr std::uint32_t kNone = 0xffffffffu;
  float min = 0.0f, max = 0.0f;
  std::uint32_t imin = kNone, imax = kNone;
};

class MinMaxPyramid {
 public:
  static constexpr int kFanoutBits = 4;
  static constexpr std::size_t kFanout = std::size_t{1} << kFanoutBits;  // 16
  void clear() { levels_.clear(); }
  // y now holds n samples (one more than at the last call, or any number after clear()): summarise
  // every block completed since.
  void update(const float* y, std::size_t n);
  int levels() const { return static_cast<int>(levels_.size()); }
  // Level l >= 1: block b covers samples [b 16^l, (b+1) 16^l).
  const std::vector<BlockSummary>& level(int l) const { return levels_[static_cast<std::size_t>(l - 1)]; }
  std::size_t bytes() const;

 private:
  std::vector<std::vector<BlockSummary>> levels_;
};

// Appends the reduced points of samples in [t0, t1] (plus one either side, so lines reach the edges)
// to `out`; widens `visible` with the values inside [t0, t1].
// `pyramid` (optional) summarises y; the output is the same with or without.
void reduceToColumns(const double* t, const float* y, std::size_t n, double t0, double t1, int columns,
                     QList<QPointF>& out, YRange& visible, const MinMaxPyramid* pyramid = nullptr);

}  // namespace sd::ui
