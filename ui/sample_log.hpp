#pragma once
// A session's decoded samples in memory (a serial session's so far, or a loaded file's), and read-only
// views of them that other threads may hold.
//
// Why not a std::vector: a serial session appends for hours (160 B a sample, 119 MB an hour at
// 207 Hz). A vector doubles by copying (peaks of 1.5-2x) and a re-run on the worker thread needed a
// copy of it all, because the window goes on appending. SampleLog stores into a StableArray, whose
// storage never moves: a view of the first n samples stays valid while the log grows, so a re-run, an
// export and the Calibrate dock share the samples instead of copying them. Where the address-space
// reservation is refused (StableArray's heap fallback, which moves on growth) a view is a copy.

#include <cstddef>
#include <memory>
#include <span>

#include "core/nav/imu_sample.hpp"
#include "ui/stable_array.hpp"

namespace sd::ui {

// Immutable samples with shared ownership: cheap to copy and to pass to another thread.
class SharedSamples {
 public:
  SharedSamples() = default;
  SharedSamples(std::shared_ptr<const void> owner, std::span<const ImuSample> samples)
      : owner_(std::move(owner)), samples_(samples) {}
  static SharedSamples copyOf(std::span<const ImuSample> samples);

  // False for "no samples given" (a default-constructed value), true for a view, even of zero samples.
  explicit operator bool() const { return owner_ != nullptr; }
  std::span<const ImuSample> span() const { return samples_; }
  std::size_t size() const { return samples_.size(); }
  bool empty() const { return samples_.empty(); }
  const ImuSample* data() const { return samples_.data(); }
  const ImuSample& operator[](std::size_t i) const { return samples_[i]; }
  const ImuSample& front() const { return samples_.front(); }
  const ImuSample& back() const { return samples_.back(); }
  auto begin() const { return samples_.begin(); }
  auto end() const { return samples_.end(); }

 private:
  std::shared_ptr<const void> owner_;
  std::span<const ImuSample> samples_;
};

// Append-only, owned through a shared_ptr (the views keep it alive). One writer thread; views taken on
// that thread may be read anywhere.
class SampleLog : public std::enable_shared_from_this<SampleLog> {
 public:
  // 2^26 samples: 3.7 days at 207 Hz. Beyond it a mapped log would have to move, which its views
  // forbid, so it keeps no more (append returns how many it kept).
  static constexpr std::size_t kMaxSamples = StableArray<ImuSample>::kMaxElements;

  static std::shared_ptr<SampleLog> create() { return std::shared_ptr<SampleLog>(new SampleLog); }
  std::size_t append(std::span<const ImuSample> samples);
  std::size_t size() const { return samples_.size(); }
  // The samples so far: shared while the storage cannot move, else copied.
  SharedSamples snapshot() const;

 private:
  SampleLog() = default;
  StableArray<ImuSample> samples_;
};

}  // namespace sd::ui
