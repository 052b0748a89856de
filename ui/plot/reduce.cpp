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

void reduceToColumns(const double* t, const float* y, std::size_t n, double t0, double t1, int columns,
                     QList<QPointF>& out, YRange& visible, const MinMaxPyramid* pyramid) {
  if (n == 0 || !(t1 > t0) || columns < 1) return;
  std::size_t i0 = static_cast<std::size_t>(std::lower_bound(t, t + n, t0) - t);
  std::size_t i1 = static_cast<std::size_t>(std::upper_bound(t, t + n, t1) - t);
  if (i0 > 0) --i0;
  if (i1 < n) ++i1;
  auto emit = [&](std::size_t i) {
    out.append(QPointF(t[i], static_cast<double>(y[i])));
    if (t[i] >= t0 && t[i] <= t1) visible.add(static_cast<double>(y[i]));
  };
  // Few samples: every one is drawn (4 points per column is what the reduction would emit anyway).
  if (i1 - i0 <= 4 * static_cast<std::size_t>(columns)) {
    for (std::size_t i = i0; i < i1; ++i)
      if (!std::isnan(y[i])) emit(i);
    return;
  }
  const double w = (t1 - t0) / columns;
  const double rate = static_cast<double>(i1 - 1 - i0) / std::max(1e-300, t[i1 - 1] - t[i0]);  // samples/s
  std::size_t i = i0;
  while (i < i1) {
    const double column_end = (std::floor(t[i] / w) + 1.0) * w;
    const double guess = static_cast<double>(i) + (column_end - t[i]) * rate;
    const std::size_t j = gallop(t, i, i1, static_cast<std::size_t>(std::min(guess, static_cast<double>(i1))), column_end);
    const std::size_t end = std::max(j, i + 1);
    const BlockSummary s = minMax(y, i, end, pyramid);
    const std::size_t begin = i;
    i = end;
    if (s.imin == BlockSummary::kNone) continue;  // all NaN
    // First and last valid samples: next to the column's ends unless a NaN stretch intervenes.
    const std::size_t lo = s.imin, hi = s.imax;
    std::size_t first = begin, last = end - 1;
    while (std::isnan(y[first])) ++first;
    while (std::isnan(y[last])) --last;
    const std::size_t a = std::min(lo, hi), b = std::max(lo, hi);
    emit(first);
    if (a != first) emit(a);
    if (b != a && b != first) emit(b);
    if (last != b && last != first) emit(last);
  }
}

}  // namespace sd::ui
