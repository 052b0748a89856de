#include "ui/plot/history.hpp"

#include <algorithm>

namespace sd::ui {

void History::reset(int channels) {
  time_.clear();
  channels_.assign(static_cast<std::size_t>(channels), {});
  pyramids_.assign(static_cast<std::size_t>(channels), {});
  ++revision_;
  ++generation_;
}

void History::reserve(std::size_t n) {
  time_.reserve(n);
  for (auto& c : channels_) c.reserve(n);
}

void History::append(double t_s, std::span<const float> values) {
  time_.push_back(t_s);
  for (std::size_t c = 0; c < channels_.size(); ++c) channels_[c].push_back(values[c]);
  // A pyramid block completes every kFanout samples; only then is there anything to summarise.
  if (time_.size() % MinMaxPyramid::kFanout == 0)
    for (std::size_t c = 0; c < channels_.size(); ++c) pyramids_[c].update(channels_[c].data(), time_.size());
  ++revision_;
}

std::size_t History::nearest(double t_s) const {
  if (time_.empty()) return 0;
  const auto it = std::lower_bound(time_.begin(), time_.end(), t_s);
  if (it == time_.end()) return time_.size() - 1;
  const auto i = static_cast<std::size_t>(it - time_.begin());
  if (i > 0 && t_s - time_[i - 1] < time_[i] - t_s) return i - 1;
  return i;
}

std::size_t History::bytes() const {
  std::size_t b = time_.bytes();
  for (const auto& c : channels_) b += c.bytes();
  for (const auto& p : pyramids_) b += p.bytes();
  return b;
}

}  // namespace sd::ui
