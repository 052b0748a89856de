#pragma once
// The values that cross from the worker thread to the UI: batches of processed samples with health.
// A batch is immutable once published and shared by pointer (LiveBatchPtr), so one queued signal carries
// ~33 ms of samples at the cost of one pointer copy.

#include <QMetaType>
#include <QString>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/io/reader_factory.hpp"
#include "core/io/run_format.hpp"
#include "core/nav/imu_sample.hpp"
#include "core/pipeline/pipeline.hpp"

namespace sd::live {

// The one clock for latency: steady, shared by all threads.
inline std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

enum class LinkState {
  Idle,        // no session
  Connecting,  // opening the port / handshake
  Streaming,   // serial data flowing
  LinkLost,    // serial link lost, retrying
  Replaying,   // file replay running
  Paused,      // file replay paused
  Finished,    // session over (end of file, stop, or fatal error)
};
const char* linkStateName(LinkState s);

// Health of the session at the time of the batch. Counters are totals since the session started.
struct LiveHealth {
  LinkState state = LinkState::Idle;
  double nominal_rate_hz = 0.0;
  double measured_rate_hz = 0.0;  // samples per second of host time, over the last second
  std::uint64_t samples = 0;
  std::uint64_t gaps = 0;  // samples flagged kGap
  std::uint64_t lost_packets = 0;
  std::uint64_t checksum_failures = 0;
  std::uint64_t resyncs = 0;
  std::uint64_t timestamp_anomalies = 0;
  std::uint64_t link_losses = 0;
  std::uint64_t bad_lines = 0;  // text sources: rejected lines (garbage, cut, non-text, bad checksum...)
  std::uint64_t bytes = 0;
  int queue_depth = 0;                  // batches published but not yet taken by the UI
  std::uint64_t recorder_backlog = 0;   // samples handed to the recorder, not yet on disk
  double processing_latency_ms = 0.0;   // arrival -> Pipeline::step done, worst sample in the batch
  double device_time_s = 0.0;           // time of the newest sample
  double replay_speed = 0.0;            // replay only; 0 means as fast as possible
  std::string message;                  // last notable event (human readable)
};

struct LiveBatch {
  std::uint64_t job_id = 0;    // the session or re-run this belongs to
  std::uint64_t sequence = 0;  // 0 for the first batch of a job: the UI clears its history then
  bool final = false;          // last batch of the job
  std::vector<ImuSample> samples;
  // The outputs that became final while this batch filled, in sample order. One per sample over a
  // job, but a Pipeline with a ZUPT look-ahead publishes them later than their samples (the rest come
  // with the final batch): align by outputs[i].nav.time_s, not by index.
  std::vector<PipelineOutput> outputs;
  std::vector<double> host_time_s;      // host clock at arrival, per sample
  std::vector<std::int64_t> arrival_ns;  // steadyNowNs() at arrival, per sample (latency measurements)
  std::int64_t oldest_arrival_ns = 0;   // steadyNowNs() at arrival of samples[0]
  std::int64_t newest_arrival_ns = 0;
  LiveHealth health;
};
using LiveBatchPtr = std::shared_ptr<const LiveBatch>;

struct SerialSettings {
  QString port;  // a path (/dev/ttyUSB0, /tmp/imu-link) or a QSerialPortInfo name (ttyUSB0)
  int baud = 38400;
  double rate_range_deg_s = 100.0;
  double accel_range_g = 2.0;
  bool negate_accel = true;
  std::string axes;  // --axes SPEC, sensor -> body; empty: none (the DMU itself is forward-right-down)
  double nominal_rate_hz = 207.0;
  bool polled = false;             // ask for each packet with G instead of continuous mode
  int handshake_timeout_ms = 300;  // per try
  int ping_tries = 5;              // R -> H
  int mode_tries = 3;              // c -> C
  int retry_interval_ms = 250;     // reopen attempts after link loss
  int silence_timeout_ms = 1500;   // streaming without a byte this long counts as link loss
};

// A device that streams lines of text (numbers under a header, or VectorNav sentences) over a serial
// port or UDP (core/live/text_source.hpp). The mapping options are the file readers' (ReaderOptions).
struct TextSettings {
  enum class Transport { Serial, Udp };
  Transport transport = Transport::Serial;
  QString port;            // serial: a path or a QSerialPortInfo name
  int baud = 115200;       // serial
  quint16 udp_port = 0;    // UDP: the local port the device sends to
  std::string protocol = "text";  // text | vectornav
  std::string columns;     // empty: from the device's header line
  std::string time_unit, gyro_unit, accel_unit;
  double g_m_s2 = 9.80665;
  bool negate_accel = false;
  double sample_rate_hz = 0.0;  // times rows without a time column (VectorNav: required)
  std::string axes;             // --axes SPEC, sensor -> body; empty: none
  int retry_interval_ms = 250;
  int silence_timeout_ms = 1500;
  int max_line_bytes = 1024;
};

struct SessionRequest {
  enum class Kind { Replay, Serial, Text };
  Kind kind = Kind::Replay;
  // Replay: any openReader format, or a run folder, read as the offline run reads it (columns, units,
  // axes).
  std::string path;
  ReaderOptions reader;
  double speed = 1.0;  // 1, 2, 5, 10, ... ; 0 = as fast as possible
  // Serial (Crossbow DMU).
  SerialSettings serial;
  // Text lines (serial or UDP).
  TextSettings text;
  // Both.
  PipelineOptions pipeline;
  bool initial_time_from_first_sample = true;  // as `strapdown process`: t0 = first time - first dt
  std::string record_dir;                       // empty: no recording
  RunMetadata metadata;                         // base metadata for the recording
  double checkpoint_interval_s = 10.0;          // replay: pipeline snapshots for seeking
};

}  // namespace sd::live

Q_DECLARE_METATYPE(sd::live::LiveBatchPtr)
Q_DECLARE_METATYPE(sd::live::SessionRequest)
