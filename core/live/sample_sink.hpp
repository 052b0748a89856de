#pragma once
// What a source pushes into (the worker). Called on the worker thread only.

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/live/live_types.hpp"
#include "core/nav/imu_sample.hpp"

namespace sd::live {

struct SourceCounters {
  std::uint64_t bytes = 0, lost_packets = 0, checksum_failures = 0, resyncs = 0, timestamp_anomalies = 0,
                link_losses = 0, bad_lines = 0;
};

class SampleSink {
 public:
  virtual ~SampleSink() = default;
  // One decoded sample; arrival_ns is the steady clock when its bytes (or its turn in a replay) arrived.
  virtual void onSample(const ImuSample& s, double host_time_s, std::int64_t arrival_ns) = 0;
  // Bytes exactly as read from the device (serial only), before decoding.
  virtual void onRawBytes(const std::uint8_t* data, std::size_t n, double host_time_s) = 0;
  // A notable event: kind is one word (link_lost, reconnected, handshake, error...), detail is free text.
  virtual void onSourceEvent(const std::string& kind, const std::string& detail) = 0;
  virtual void onSourceState(LinkState state) = 0;
  // The source ended (end of file, or a fatal error when `error` is set).
  virtual void onSourceFinished(const std::string& error) = 0;
};

}  // namespace sd::live
