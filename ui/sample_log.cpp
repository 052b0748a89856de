#include "ui/sample_log.hpp"

#include <algorithm>
#include <vector>

namespace sd::ui {

SharedSamples SharedSamples::copyOf(std::span<const ImuSample> samples) {
  auto copy = std::make_shared<const std::vector<ImuSample>>(samples.begin(), samples.end());
  const std::span<const ImuSample> view(*copy);
  return {std::move(copy), view};
}

std::size_t SampleLog::append(std::span<const ImuSample> samples) {
  const std::size_t n = std::min(samples.size(), kMaxSamples - std::min(size(), kMaxSamples));
  samples_.append(samples.data(), n);
  return n;
}

SharedSamples SampleLog::snapshot() const {
  const std::span<const ImuSample> view(samples_.data(), samples_.size());
  if (samples_.mapped() || view.empty()) return {shared_from_this(), view};
  return SharedSamples::copyOf(view);  // heap fallback: the next append may move the storage
}

}  // namespace sd::ui
