#pragma once
// Streaming decoder for the Crossbow DMU scaled-sensor stream (core/io/dmu_protocol.hpp). The same
// class decodes live serial bytes and recorded raw byte files: feed() any chunk, next() pops samples.
//
// Synchronisation: a packet is a 0xFF header whose checksum matches. In sync, packets are taken back to
// back; a failed packet drops sync and the decoder slides one byte at a time. Out of sync, a candidate
// is accepted only when the byte after it is a header too (0xFF occurs inside packets), so the output
// never depends on how the stream was split into chunks.
//
// Interval: dt from the down-counting timer, ((previous - current) mod 2^16) * 0.79 us. A step above
// 1.5 nominal periods means lost packets (counted, kGap). Ten or more lost in a row cannot be told from
// the timer (it wraps every 10.7 periods at 207 Hz): when host time, or the number of skipped bytes,
// shows that many, dt falls back to them and the sample is flagged kGap (+ kHostTime for host time).
// Device time starts at 0 before the first packet, whose interval is the nominal period.

#include <cstddef>
#include <cstdint>
#include <Eigen/Core>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "core/io/dmu_protocol.hpp"
#include "core/io/input_problem.hpp"
#include "core/nav/imu_sample.hpp"

namespace sd {

class DmuDecoder {
 public:
  struct Options {
    double rate_range_deg_s = 100;
    double accel_range_g = 2;
    bool negate_accel = true;  // Crossbow reports -f: specific force = -(reading)
    double nominal_rate_hz = 207;
    double g_m_s2 = 9.80665;                // the g of the accelerometer counts
    std::string source_name = "dmu stream";  // file or port name used in problem messages
    // Sensor -> body axes (--axes, core/nav/axes_map.hpp) for a live device; files get theirs from
    // SampleReader like every other format.
    std::optional<Eigen::Matrix3d> C_body_sensor;
  };
  explicit DmuDecoder(Options options);

  // Appends bytes received at host time `host_time_s` and decodes every complete packet.
  void feed(const std::uint8_t* data, std::size_t n, double host_time_s);
  // Pops the next decoded sample (queue order = stream order).
  bool next(ImuSample& out);

  struct Counters {
    std::uint64_t bytes = 0, packets = 0, checksum_failures = 0, resyncs = 0, lost_packets = 0,
                  timestamp_anomalies = 0;
  };
  const Counters& counters() const { return counters_; }

  // Link lost: partial bytes are dropped and the next packet gets kGap with a host-time interval.
  void markGap();
  // Rejected bytes: one problem per loss of sync (byte offset of the first skipped byte, reason).
  const ProblemLog& problems() const { return problems_; }

  // Extensions beyond the live worker's interface:
  // Lost packets and timer anomalies (the samples are kept, flagged): warnings, not rejections.
  const ProblemLog& notes() const { return notes_; }
  // Stream byte offset of the packet last returned by next().
  std::uint64_t lastByteOffset() const { return last_offset_; }
  // End of stream: accepts a final packet still waiting for confirmation, reports leftover bytes.
  void finish();

 private:
  void decodeBuffered(bool at_end);
  void emit(const std::uint8_t* p, std::uint64_t offset);
  double intervalFor(std::uint16_t timer, std::uint64_t offset, std::uint32_t& flags);
  void skipByte(const std::uint8_t* p, std::uint64_t offset);
  void endSkip();

  struct Pending {
    ImuSample sample;
    std::uint64_t offset;
  };

  Options opt_;
  double period_s_;
  Counters counters_;
  ProblemLog problems_, notes_;
  std::vector<std::uint8_t> buf_;
  std::uint64_t buf_offset_ = 0;  // stream offset of buf_[0]
  std::deque<Pending> out_;
  std::uint64_t last_offset_ = 0;
  double host_time_s_ = 0.0;
  bool in_sync_ = false;
  // The open loss-of-sync episode.
  bool skipping_ = false;
  std::uint64_t skip_start_ = 0, skipped_ = 0;
  std::string skip_reason_;
  bool recovered_ = false;  // next packet ends a skip
  std::uint64_t bytes_skipped_before_next_ = 0;
  // Timing of the previous packet.
  bool have_last_ = false, gap_pending_ = false;
  std::uint16_t last_timer_ = 0;
  double last_host_s_ = 0.0, time_s_ = 0.0;
};

}  // namespace sd
