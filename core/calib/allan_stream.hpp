#pragma once
// allanDeviation on a recording read twice (core/calib/sample_passes.hpp) in bounded memory. Pass 1:
// the count, the intervals and the mean increment; pass 2: the cumulative sums theta, which are never
// held whole. The overlapping estimator at cluster size m needs theta at k, k + m and k + 2m:
//  - m <= exact_m_max: from a ring of the last 2 exact_m_max + 4096 theta values (48 B each), summed in
//    the same order as allanDeviation: the same bits;
//  - larger m (only on records longer than 4 exact_m_max samples): m is rounded to a multiple of a
//    stride b <= exact_m_max / 1024 (tau moves by < 0.05 %) and the sum runs over every b-th k, from
//    theta kept at every b-th sample (48 B / b a sample). Neighbouring terms at m >> b differ by a
//    few increments out of 2m. On a 6.4 M-sample record (b = 512) the five strided points moved by at
//    most 0.032 % (tau by 0.016 %), against the estimate's own scatter there of sqrt(m / n) = 30-50 %
//    (docs/validation.md); tests/calib/test_allan_stream.cpp bounds it. `terms` stays n + 1 - 2m.
// With the default ring (2^20 theta, 48 MB) this is exact up to m = 522,240 (42 min at 207 Hz) and a
// 10 M-sample (about 1.5 GB of text) record holds under 60 MB. The intervals' median counts distinct
// values (a handful on a real clock); past 65,536 distinct values it keeps every interval (8 B each).

#include <cstddef>
#include <optional>
#include <string>

#include "core/calib/allan.hpp"
#include "core/calib/sample_passes.hpp"

namespace sd {

inline constexpr std::size_t kAllanRingSamples = std::size_t{1} << 20;

std::optional<AllanResult> allanDeviation(const SamplePasses& passes, const AllanOptions& options, std::string& error,
                                          std::size_t ring_samples = kAllanRingSamples);

}  // namespace sd
