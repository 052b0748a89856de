#pragma once
// A recording read as often as an algorithm needs, start to end, instead of held in memory: a file of
// 10 M samples is 1.6 GB as ImuSample but a few MB read sample by sample. A pass calls `visit` with
// every sample in order until `visit` returns false (the rest of that pass is skipped). The batch
// helpers (stationary_search, multi_position, alignment, allan) take passes; their vector overloads
// run the same code over passesOver(vector), so a file read in passes gives the same bits.

#include <functional>
#include <vector>

#include "core/nav/imu_sample.hpp"

namespace sd {

using SampleVisit = std::function<bool(const ImuSample&)>;
using SamplePasses = std::function<void(const SampleVisit&)>;

inline SamplePasses passesOver(const std::vector<ImuSample>& samples) {
  return [&samples](const SampleVisit& visit) {
    for (const auto& s : samples)
      if (!visit(s)) return;
  };
}

}  // namespace sd
