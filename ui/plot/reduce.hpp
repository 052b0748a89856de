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

// The reduced columns of one series from earlier frames, by lattice index. A column is kept once a
// later sample exists (appends cannot change it); the column holding the newest sample and columns
// cut by the view's edges are reduced afresh. Valid for one column width and one History
// generation (data up to a size seen before unchanged); anything else clears it. With a width that
// stays put between frames (latticeWidth) a streaming or panning frame reduces only its new columns.
class ColumnCache {
 public:
  void clear();
  std::size_t columns() const;  // columns held (for tests)

 private:
  friend void reduceOnLattice(const double*, const float*, std::size_t, double, double, double, double,
                              QList<QPointF>&, YRange&, const MinMaxPyramid*, ColumnCache*, std::uint64_t);
  static constexpr std::uint32_t kEmpty = 0xffffffffu;
  struct Entry {
    std::uint32_t begin = kEmpty, end = 0;  // sample range [begin, end)
    int points = 0;
    QPointF p[4];  // what the column emits (data coordinates)
  };
  Entry* slot(std::int64_t k);  // grows the window to hold lattice column k
  void trim(std::int64_t k_lo, std::int64_t k_hi);
  double w_ = 0.0;
  std::uint64_t generation_ = 0;
  std::int64_t base_ = 0;  // lattice index of entries_[0]
  std::vector<Entry> entries_;
};

// The column width for `columns` pixel columns over [t0, t1]: the largest power of 2^(1/16) not
// above (t1 - t0) / columns. It changes in steps of 4.4 %, so the lattice (and a ColumnCache) stays
// fixed while a full view grows with the data, and columns are never wider than a pixel (up to
// 4.4 % more columns than pixels: the same coverage, a few more points).
double latticeWidth(double t0, double t1, int columns);

// reduceToColumns with the column width w given (columns = (t1 - t0) / w, possibly fractional) and
// an optional cache of earlier frames' columns (`generation`: the History's); the output is the same
// with or without the cache.
void reduceOnLattice(const double* t, const float* y, std::size_t n, double t0, double t1, double w,
                     double columns, QList<QPointF>& out, YRange& visible, const MinMaxPyramid* pyramid,
                     ColumnCache* cache = nullptr, std::uint64_t generation = 0);

}  // namespace sd::ui
