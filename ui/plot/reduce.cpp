#include "ui/plot/reduce.hpp"

#include <algorithm>
#include <cmath>

namespace sd::ui {

namespace {
constexpr std::size_t F = MinMaxPyramid::kFanout;

// Folds a later stretch into s (time order, strict comparisons: the first occurrence wins).
void fold(BlockSummary& s, float vmin, std::uint32_t imin, float vmax, std::uint32_t imax) {
  if (imin == BlockSummary::kNone) return;
  if (s.imin == BlockSummary::kNone) {
    s = {vmin, vmax, imin, imax};
    return;
  }
  if (vmin < s.min) { s.min = vmin; s.imin = imin; }
  if (vmax > s.max) { s.max = vmax; s.imax = imax; }
}

void foldSample(BlockSummary& s, const float* y, std::size_t k) {
  if (std::isnan(y[k])) return;
  const auto i = static_cast<std::uint32_t>(k);
  fold(s, y[k], i, y[k], i);
}

// Min/max over samples [a, b) in O(F x levels): up, finish each partial block of the next level
// with blocks of the current one until aligned; then down, whole blocks of each level that fit.
// k stays aligned to the current level's block size throughout.
BlockSummary minMax(const float* y, std::size_t a, std::size_t b, const MinMaxPyramid* p) {
  constexpr int kBits = MinMaxPyramid::kFanoutBits;
  BlockSummary s;
  const int levels = p ? p->levels() : 0;
  auto avail = [&](int l, std::size_t k) { return l == 0 || (k >> (kBits * l)) < p->level(l).size(); };
  auto take = [&](int l, std::size_t k) {
    if (l == 0) {
      foldSample(s, y, k);
    } else {
      const BlockSummary& c = p->level(l)[k >> (kBits * l)];
      fold(s, c.min, c.imin, c.max, c.imax);
    }
  };
  std::size_t k = a;
  int l = 0;
  while (l < levels) {
    const std::size_t size = std::size_t{1} << (kBits * l), up = size << kBits;
    while ((k & (up - 1)) != 0 && k + size <= b && avail(l, k)) {
      take(l, k);
      k += size;
    }
    if ((k & (up - 1)) != 0 || k + up > b || !avail(l + 1, k)) break;
    ++l;
  }
  for (;; --l) {
    const std::size_t size = std::size_t{1} << (kBits * l);
    while (k + size <= b && avail(l, k)) {
      take(l, k);
      k += size;
    }
    if (l == 0) break;
  }
  return s;
}

// First index in [i, n) with t >= t_end (t sorted), searched from the guess g: a column's end is
// close to where the mean sample spacing puts it, so this touches a few cache lines instead of the
// ~20 scattered ones of a binary search over the whole hour.
std::size_t gallop(const double* t, std::size_t i, std::size_t n, std::size_t g, double t_end) {
  g = std::clamp(g, i, n);
  std::size_t lo = g, hi = g;  // answer in (lo, hi]
  if (g < n && t[g] < t_end) {
    std::size_t step = 1;
    hi = g + 1;
    while (hi < n && t[hi] < t_end) {
      lo = hi;
      hi = std::min(n, hi + step);
      step *= 2;
    }
    return static_cast<std::size_t>(std::lower_bound(t + lo, t + hi, t_end) - t);
  }
  std::size_t step = 1;
  while (lo > i && t[lo - 1] >= t_end) {
    hi = lo;
    lo = lo > i + step ? lo - step : i;
    step *= 2;
  }
  return static_cast<std::size_t>(std::lower_bound(t + lo, t + hi, t_end) - t);
}
}  // namespace

void MinMaxPyramid::update(const float* y, std::size_t n) {
  if (levels_.empty()) levels_.emplace_back();
  while (levels_[0].size() < n / F) {
    const std::size_t b = levels_[0].size();
    BlockSummary s;
    for (std::size_t k = b * F; k < (b + 1) * F; ++k) foldSample(s, y, k);
    levels_[0].push_back(s);
    // A completed group of F blocks completes one block of the level above.
    for (std::size_t l = 0; levels_[l].size() % F == 0; ++l) {
      if (l + 1 == levels_.size()) levels_.emplace_back();
      BlockSummary up;
      const std::size_t c0 = levels_[l].size() - F;
      for (std::size_t c = c0; c < c0 + F; ++c) {
        const BlockSummary& child = levels_[l][c];
        fold(up, child.min, child.imin, child.max, child.imax);
      }
      levels_[l + 1].push_back(up);
    }
  }
}

std::size_t MinMaxPyramid::bytes() const {
  std::size_t b = 0;
  for (const auto& l : levels_) b += l.capacity() * sizeof(BlockSummary);
  return b;
}

void ColumnCache::clear() {
  entries_.clear();
  base_ = 0;
  w_ = 0.0;
}

std::size_t ColumnCache::columns() const {
  return static_cast<std::size_t>(
      std::count_if(entries_.begin(), entries_.end(), [](const Entry& e) { return e.begin != kEmpty; }));
}

ColumnCache::Entry* ColumnCache::slot(std::int64_t k) {
  if (entries_.empty()) {
    base_ = k;
    entries_.resize(1);
    return entries_.data();
  }
  if (k < base_) {
    entries_.insert(entries_.begin(), static_cast<std::size_t>(base_ - k), Entry{});
    base_ = k;
  }
  const auto i = static_cast<std::size_t>(k - base_);
  if (i >= entries_.size()) entries_.resize(i + 1);
  return &entries_[i];
}

// Keeps the window near the lattice columns [k_lo, k_hi] of this frame: a jump drops everything, a
// pan drops what slid out (the front only once it is a quarter of the window: amortised O(1)).
void ColumnCache::trim(std::int64_t k_lo, std::int64_t k_hi) {
  if (entries_.empty()) return;
  const std::int64_t end = base_ + static_cast<std::int64_t>(entries_.size());
  if (k_hi < base_ || k_lo >= end) {
    entries_.clear();
    return;
  }
  if (k_hi + 1 < end) entries_.resize(static_cast<std::size_t>(k_hi + 1 - base_));
  const std::int64_t stale = k_lo - base_;
  if (stale > 0 && static_cast<std::size_t>(stale) > entries_.size() / 4) {
    entries_.erase(entries_.begin(), entries_.begin() + stale);
    base_ = k_lo;
  }
}

double latticeWidth(double t0, double t1, int columns) {
  const double raw = (t1 - t0) / std::max(1, columns);
  if (!(raw > 0.0) || !std::isfinite(raw)) return raw;
  return std::exp2(std::floor(std::log2(raw) * 16.0) / 16.0);
}

void reduceToColumns(const double* t, const float* y, std::size_t n, double t0, double t1, int columns,
                     QList<QPointF>& out, YRange& visible, const MinMaxPyramid* pyramid) {
  if (columns < 1) return;
  reduceOnLattice(t, y, n, t0, t1, (t1 - t0) / columns, static_cast<double>(columns), out, visible, pyramid);
}

void reduceOnLattice(const double* t, const float* y, std::size_t n, double t0, double t1, double w,
                     double columns, QList<QPointF>& out, YRange& visible, const MinMaxPyramid* pyramid,
                     ColumnCache* cache, std::uint64_t generation) {
  if (n == 0 || !(t1 > t0) || !(w > 0.0) || !(columns > 0.0)) return;
  std::size_t i0 = static_cast<std::size_t>(std::lower_bound(t, t + n, t0) - t);
  std::size_t i1 = static_cast<std::size_t>(std::upper_bound(t, t + n, t1) - t);
  if (i0 > 0) --i0;
  if (i1 < n) ++i1;
  auto add = [&](const QPointF& p) {
    out.append(p);
    if (p.x() >= t0 && p.x() <= t1) visible.add(p.y());
  };
  auto point = [&](std::size_t i) { return QPointF(t[i], static_cast<double>(y[i])); };
  // Few samples: every one is drawn (4 points per column is what the reduction would emit anyway).
  if (static_cast<double>(i1 - i0) <= 4.0 * columns) {
    for (std::size_t i = i0; i < i1; ++i)
      if (!std::isnan(y[i])) add(point(i));
    return;
  }
  if (n >= ColumnCache::kEmpty) cache = nullptr;  // indices are 32 bits (9 months at 207 Hz)
  if (cache) {
    if (cache->w_ != w || cache->generation_ != generation) {
      cache->clear();
      cache->w_ = w;
      cache->generation_ = generation;
    }
    cache->trim(static_cast<std::int64_t>(std::floor(t[i0] / w)), static_cast<std::int64_t>(std::floor(t[i1 - 1] / w)));
  }
  const double rate = static_cast<double>(i1 - 1 - i0) / std::max(1e-300, t[i1 - 1] - t[i0]);  // samples/s
  // With a cache the column end is searched in all the data, not only the view's: a column is kept
  // only when it ends before the newest sample, and is used only when it ends inside the view.
  const std::size_t search_end = cache ? n : i1;
  std::size_t i = i0;
  while (i < i1) {
    const double k = std::floor(t[i] / w);
    ColumnCache::Entry* e = cache ? cache->slot(static_cast<std::int64_t>(k)) : nullptr;
    if (e && e->begin == i && e->end <= i1) {
      for (int p = 0; p < e->points; ++p) add(e->p[p]);
      i = e->end;
      continue;
    }
    const double column_end = (k + 1.0) * w;
    const double guess = static_cast<double>(i) + (column_end - t[i]) * rate;
    const std::size_t j =
        gallop(t, i, search_end, static_cast<std::size_t>(std::min(guess, static_cast<double>(search_end))), column_end);
    const std::size_t end_full = std::max(j, i + 1), end = std::min(end_full, i1);
    const BlockSummary s = minMax(y, i, end, pyramid);
    const std::size_t begin = i;
    i = end;
    QPointF pts[4];
    int count = 0;
    if (s.imin != BlockSummary::kNone) {  // else all NaN
      // First and last valid samples: next to the column's ends unless a NaN stretch intervenes.
      const std::size_t lo = s.imin, hi = s.imax;
      std::size_t first = begin, last = end - 1;
      while (std::isnan(y[first])) ++first;
      while (std::isnan(y[last])) --last;
      const std::size_t a = std::min(lo, hi), b = std::max(lo, hi);
      pts[count++] = point(first);
      if (a != first) pts[count++] = point(a);
      if (b != a && b != first) pts[count++] = point(b);
      if (last != b && last != first) pts[count++] = point(last);
      for (int p = 0; p < count; ++p) add(pts[p]);
    }
    // Final (a later sample exists, so appends cannot change it) and whole (not cut by the view).
    if (e && j < n && end_full <= i1) {
      e->begin = static_cast<std::uint32_t>(begin);
      e->end = static_cast<std::uint32_t>(end_full);
      e->points = count;
      std::copy(pts, pts + count, e->p);
    }
  }
}

}  // namespace sd::ui
