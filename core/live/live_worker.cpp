#include "core/live/live_worker.hpp"

#include <QCoreApplication>
#include <QThread>
#include <algorithm>
#include <type_traits>

#include "core/io/mount_header.hpp"
#include "core/live/pipeline_feed.hpp"
#include "core/live/replay_source.hpp"
#include "core/live/run_recorder.hpp"
#include "core/live/text_source.hpp"
#include "core/nav/axes_map.hpp"
#include "core/nav/units.hpp"
#ifdef STRAPDOWN_LIVE_HAVE_SERIAL
#include "core/live/serial_source.hpp"
#endif

namespace sd::live {

namespace {
// Health-only batches while nothing arrives (link lost, paused): twice a second is enough to show state.
constexpr std::int64_t kIdleHealthPeriodNs = 500'000'000;
// A replay must not run ahead of the UI by more than this many samples in one pending batch.
constexpr std::size_t kMaxPendingSamples = 65536;
// ... nor ahead of the disk by more than this many samples (a live device cannot be held; a file can).
constexpr std::uint64_t kMaxRecorderBacklog = 65536;

// A source's counters into the health report and, when recording, into the run's counters.
void takeCounters(const SourceCounters& c, LiveHealth& health, RunRecorder* recorder) {
  health.bytes = c.bytes;
  health.lost_packets = c.lost_packets;
  health.checksum_failures = c.checksum_failures;
  health.resyncs = c.resyncs;
  health.timestamp_anomalies = c.timestamp_anomalies;
  health.link_losses = c.link_losses;
  if (!recorder) return;
  RunCounters rc;
  rc.lost_packets = c.lost_packets;
  rc.checksum_failures = c.checksum_failures;
  rc.resyncs = c.resyncs;
  rc.timestamp_anomalies = c.timestamp_anomalies;
  rc.link_losses = c.link_losses;
  recorder->setCounters(rc);
}

}  // namespace

const char* linkStateName(LinkState s) {
  switch (s) {
    case LinkState::Idle: return "idle";
    case LinkState::Connecting: return "connecting";
    case LinkState::Streaming: return "streaming";
    case LinkState::LinkLost: return "link lost";
    case LinkState::Replaying: return "replaying";
    case LinkState::Paused: return "paused";
    case LinkState::Finished: return "finished";
  }
  return "?";
}

LiveWorker::LiveWorker(QObject* parent) : QObject(parent), publish_timer_(this) {
  publish_timer_.setTimerType(Qt::PreciseTimer);
  connect(&publish_timer_, &QTimer::timeout, this, [this] { publish(false); });
  host_origin_ns_ = steadyNowNs();
}

LiveWorker::~LiveWorker() { closeRecorder(); }

double LiveWorker::hostNowS() const { return static_cast<double>(steadyNowNs() - host_origin_ns_) * 1e-9; }

void LiveWorker::resetBatch() {
  batch_ = std::make_shared<LiveBatch>();
  batch_->job_id = job_;
  batch_->sequence = sequence_;
}

void LiveWorker::startSession(std::uint64_t job, const SessionRequest& request) {
  if (active_) stopSession();
  job_ = job;
  sequence_ = 0;
  request_ = request;
  pipeline_.reset();
  checkpoints_.clear();
  processed_ = 0;
  next_checkpoint_s_ = -1e300;
  health_ = LiveHealth{};
  recorder_failed_ = false;
  health_.replay_speed = request.speed;
  rate_window_ns_ = steadyNowNs();
  rate_window_count_ = 0;
  host_origin_ns_ = steadyNowNs();  // host_time_s of samples and events: seconds since session start
  resetBatch();

  const auto fail = [this](const std::string& message) {
    health_.message = message;
    health_.state = LinkState::Finished;
    Q_EMIT sessionError(job_, QString::fromStdString(message));  // before the final batch, always
    publish(true);
  };
  // The sensor axes of the session's samples: the device's (Serial, Text) or the replay reader's.
  const std::string& axes = request.kind == SessionRequest::Kind::Serial ? request.serial.axes
                            : request.kind == SessionRequest::Kind::Text ? request.text.axes
                                                                         : request.reader.axes;
  std::string axes_spec = "x,y,z";
  if (!axes.empty()) {
    std::string error;
    const auto C_body_sensor = parseAxesSpec(axes, error);
    if (!C_body_sensor) {
      fail(error);
      return;
    }
    axes_spec = axesSpecString(*C_body_sensor);
  }

  if (!request.record_dir.empty()) {
    RunMetadata meta = request.metadata;
    const NavState& init = request.pipeline.initial;
    meta.init_lat_deg = units::radToDeg(init.lat_rad);
    meta.init_lon_deg = units::radToDeg(init.lon_rad);
    meta.init_height_m = init.height_m;
    for (int i = 0; i < 3; ++i) meta.init_vel_n_m_s[i] = init.vel_n_m_s[i];
    const EulerAngles e = eulerFromDcm(init.C_n_b);
    meta.init_roll_deg = units::radToDeg(e.roll_rad);
    meta.init_pitch_deg = units::radToDeg(e.pitch_rad);
    meta.init_yaw_deg = units::radToDeg(e.yaw_rad);
    meta.sections.emplace_back("mount", mountJsonSection(request.pipeline.mount,
                                                         request.pipeline.aiding_options.estimate_mount));
    // The recorded samples are in body axes already; this says which map made them so.
    meta.sections.emplace_back("axes", "{\"spec\": \"" + axes_spec + "\"}");
    if (request.kind == SessionRequest::Kind::Serial) {
      meta.source = "serial";
      meta.device_port = request.serial.port.toStdString();
      meta.baud = request.serial.baud;
      meta.rate_range_deg_s = request.serial.rate_range_deg_s;
      meta.accel_range_g = request.serial.accel_range_g;
      meta.negate_accel = request.serial.negate_accel;
      meta.nominal_rate_hz = request.serial.nominal_rate_hz;
    } else if (request.kind == SessionRequest::Kind::Text) {
      const TextSettings& t = request.text;
      meta.source = t.transport == TextSettings::Transport::Udp ? "udp" : "serial";
      meta.device_port = textSourceName(t);
      meta.baud = t.transport == TextSettings::Transport::Udp ? 0 : t.baud;
      meta.protocol = t.protocol == "vectornav" ? "vectornav-ascii" : "text-lines";
      meta.negate_accel = t.negate_accel;
      meta.nominal_rate_hz = t.sample_rate_hz;
    } else {
      meta.source = "replay";
      meta.device_port = request.path;
    }
    recorder_ = std::make_unique<RunRecorder>(request.record_dir, meta);
    if (!recorder_->ok()) {
      const std::string err = recorder_->error();
      recorder_.reset();
      fail(err);
      return;
    }
  }

  if (request.kind == SessionRequest::Kind::Replay) {
    replay_ = new ReplaySource(*this, this);
    replay_->setHostOrigin(host_origin_ns_);
    std::string error;
    if (!replay_->open(request.path, request.reader, error)) {
      delete replay_;
      replay_ = nullptr;
      closeRecorder();
      fail(error);
      return;
    }
    replay_->setThrottle([this] {
      return in_flight_.load(std::memory_order_relaxed) >= kMaxBatchesInFlight ||
             (batch_ && batch_->samples.size() >= kMaxPendingSamples) ||
             (recorder_ && recorder_->backlog() >= kMaxRecorderBacklog);
    });
    replay_->setSpeed(request.speed);
    active_ = true;
    publish_timer_.start(kPublishPeriodMs);
    replay_->start();
    return;
  }
  if (request.kind == SessionRequest::Kind::Text) {
    health_.nominal_rate_hz = request.text.sample_rate_hz;
    text_ = new TextSource(*this, request.text, this);
    text_->setHostOrigin(host_origin_ns_);
    if (recorder_) recorder_->setSection("text_source", text_->sectionJson());
    active_ = true;
    publish_timer_.start(kPublishPeriodMs);
    text_->start();
    return;
  }
#ifdef STRAPDOWN_LIVE_HAVE_SERIAL
  health_.nominal_rate_hz = request.serial.nominal_rate_hz;
  serial_ = new SerialSource(*this, request.serial, this);
  serial_->setHostOrigin(host_origin_ns_);
  active_ = true;
  publish_timer_.start(kPublishPeriodMs);
  serial_->start();
#else
  closeRecorder();
  fail("this build has no serial support (the DMU decoder is missing)");
#endif
}

void LiveWorker::onSample(const ImuSample& s, double host_time_s, std::int64_t arrival_ns) {
  if (!active_) return;
  if (!pipeline_) {
    PipelineOptions options = request_.pipeline;
    if (request_.initial_time_from_first_sample) options.initial.time_s = s.time_s - s.dt_s;
    pipeline_ = std::make_unique<Pipeline>(options);
    next_checkpoint_s_ = s.time_s + request_.checkpoint_interval_s;  // before that: from the start
  }
  LiveBatch& b = *batch_;
  feedPipeline(*pipeline_, s, b.outputs);
  ++processed_;
  if (recorder_) recorder_->pushSample(s, host_time_s);

  // Pipeline snapshots for seeking in a replay (copy of the whole processing state).
  if constexpr (std::is_copy_constructible_v<Pipeline>) {
    if (replay_ && s.time_s >= next_checkpoint_s_) {
      checkpoints_.push_back({s.time_s, processed_, std::make_unique<Pipeline>(*pipeline_)});
      next_checkpoint_s_ = s.time_s + request_.checkpoint_interval_s;
    }
  }

  if (b.samples.empty()) b.oldest_arrival_ns = arrival_ns;
  b.newest_arrival_ns = arrival_ns;
  b.samples.push_back(s);
  b.host_time_s.push_back(host_time_s);
  b.arrival_ns.push_back(arrival_ns);
  ++health_.samples;
  ++rate_window_count_;
  if (s.has(sample_flags::kGap)) ++health_.gaps;
  if (replay_ && s.has(sample_flags::kOutOfOrder)) ++health_.timestamp_anomalies;
  health_.device_time_s = s.time_s;
  const double latency_ms = static_cast<double>(steadyNowNs() - arrival_ns) * 1e-6;
  health_.processing_latency_ms = std::max(health_.processing_latency_ms, latency_ms);
}

void LiveWorker::onRawBytes(const std::uint8_t* data, std::size_t n, double host_time_s) {
  if (recorder_) recorder_->pushRaw(data, n, host_time_s);
}

void LiveWorker::onSourceEvent(const std::string& kind, const std::string& detail) {
  health_.message = kind + (detail.empty() ? "" : ": " + detail);
  if (recorder_) recorder_->pushEvent(hostNowS(), health_.device_time_s, kind, detail);
#ifdef STRAPDOWN_LIVE_HAVE_SERIAL
  if (serial_ && recorder_ && kind == "streaming") {
    recorder_->setDeviceIdentity(serial_->serialNumber().toStdString(), serial_->vidPid().toStdString());
  }
#endif
}

void LiveWorker::onSourceState(LinkState state) {
  if (health_.state == state) return;
  health_.state = state;
  if (state == LinkState::Streaming || state == LinkState::Replaying) {
    // Measure the rate of the flow itself, not the handshake or the outage before it.
    rate_window_ns_ = steadyNowNs();
    rate_window_count_ = 0;
  }
  if (active_) publish(false);
}

void LiveWorker::onSourceFinished(const std::string& error) {
  if (!error.empty()) {
    health_.message = error;
    Q_EMIT sessionError(job_, QString::fromStdString(error));
  }
  if (replay_ && error.empty()) {
    // End of file: flush the pipeline's look-ahead; keep the reader, pipeline and checkpoints so the
    // user can still seek back.
    if (pipeline_) finishPipeline(*pipeline_, batch_->outputs);
    closeRecorder();
    health_.state = LinkState::Finished;
    publish(true);
    return;
  }
  finishSession(LinkState::Finished);
}

void LiveWorker::finishSession(LinkState end_state) {
  if (!active_) return;
  publish_timer_.stop();
#ifdef STRAPDOWN_LIVE_HAVE_SERIAL
  if (serial_) serial_->stop();
#endif
  const bool ended_by_itself = replay_ && health_.state == LinkState::Finished;  // finish() already done
  if (replay_) replay_->stop();
  if (text_) {
    text_->stop();
    publishTextCounters();  // the last counts into the run before it closes
  }
  if (pipeline_ && !ended_by_itself) finishPipeline(*pipeline_, batch_->outputs);
  closeRecorder();
  health_.state = end_state;
  publish(true);
  active_ = false;
  // Sources are deleted later, outside their own signal handlers.
  if (replay_) {
    replay_->deleteLater();
    replay_ = nullptr;
  }
  if (text_) {
    text_->deleteLater();
    text_ = nullptr;
  }
#ifdef STRAPDOWN_LIVE_HAVE_SERIAL
  if (serial_) {
    serial_->deleteLater();
    serial_ = nullptr;
  }
#endif
}

void LiveWorker::closeRecorder() {
  if (!recorder_) return;
  if (!recorder_->close()) health_.message = "recording failed: " + recorder_->error();
  recorder_.reset();
}

void LiveWorker::stopSession() { finishSession(LinkState::Finished); }

void LiveWorker::pause() {
  if (replay_) replay_->pause();
}

void LiveWorker::resume() {
  if (replay_) replay_->resume();
}

void LiveWorker::setSpeed(double speed) {
  health_.replay_speed = speed;
  if (replay_) replay_->setSpeed(speed);
}

void LiveWorker::seek(std::uint64_t job, double time_s) {
  if (!replay_) return;
  const bool was_paused = replay_->paused();
  replay_->pause();  // a batch under the old job id, dropped by the controller
  if (recorder_) {
    recorder_->pushEvent(hostNowS(), health_.device_time_s, "seek", "recording ends at a seek");
    closeRecorder();
  }
  // Last checkpoint at or before the target; none means from the start.
  const Checkpoint* cp = nullptr;
  for (const auto& c : checkpoints_) {
    if (c.time_s <= time_s) cp = &c;
  }
  std::string error;
  const std::uint64_t position = cp ? cp->position : 0;
  if (!replay_->rewind(position, error)) {
    Q_EMIT sessionError(job, QString::fromStdString(error));
    return;
  }
  if (cp) {
    pipeline_ = std::make_unique<Pipeline>(*cp->pipeline);
  } else {
    pipeline_.reset();
  }
  processed_ = position;
  // Later checkpoints are rebuilt as the replay passes them again (identical, as processing is).
  const auto keep = static_cast<std::size_t>(cp ? (cp - checkpoints_.data()) + 1 : 0);
  checkpoints_.resize(keep);
  next_checkpoint_s_ = cp ? cp->time_s + request_.checkpoint_interval_s : -1e300;
  job_ = job;
  sequence_ = 0;
  resetBatch();
  health_.device_time_s = cp ? cp->time_s : 0.0;
  // Re-process up to the target at once, then continue at the chosen pace (or stay paused).
  replay_->deliverUntil(time_s);
  publish(false);
  if (!was_paused) replay_->start();
}

void LiveWorker::annotate(double time_s, const QString& text) {
  if (recorder_) recorder_->addAnnotation(time_s, text.toStdString());
}

void LiveWorker::shutdown() {
  stopSession();
  if (QThread* t = thread(); t && t != QCoreApplication::instance()->thread()) t->quit();
}

void LiveWorker::publishTextCounters() {
  if (!text_) return;
  const SourceCounters c = text_->counters();
  takeCounters(c, health_, recorder_.get());
  health_.bad_lines = c.bad_lines;
  if (recorder_) recorder_->setSection("text_source", text_->sectionJson());
}

void LiveWorker::publish(bool final) {
  const std::int64_t now = steadyNowNs();
  const bool empty = batch_->samples.empty();
  if (!final && empty && now - last_publish_ns_ < kIdleHealthPeriodNs && sequence_ > 0) return;

  if (const double window_s = static_cast<double>(now - rate_window_ns_) * 1e-9; window_s >= 1.0) {
    health_.measured_rate_hz = static_cast<double>(rate_window_count_) / window_s;
    rate_window_ns_ = now;
    rate_window_count_ = 0;
  }
#ifdef STRAPDOWN_LIVE_HAVE_SERIAL
  if (serial_) {
    takeCounters(serial_->counters(), health_, recorder_.get());
  }
#endif
  publishTextCounters();
  if (recorder_) {
    health_.recorder_backlog = recorder_->backlog();
    if (!recorder_failed_ && !recorder_->ok()) {
      // Disk full, folder removed...: say so once; the live view goes on, the recording cannot.
      recorder_failed_ = true;
      health_.message = "recording failed: " + recorder_->error();
      Q_EMIT sessionError(job_, QString::fromStdString(health_.message));
    }
  }
  health_.queue_depth = in_flight_.load(std::memory_order_relaxed);

  batch_->final = final;
  batch_->health = health_;
  health_.processing_latency_ms = 0.0;  // per-batch worst case
  in_flight_.fetch_add(1, std::memory_order_relaxed);
  last_publish_ns_ = now;
  ++sequence_;
  LiveBatchPtr out = std::move(batch_);
  resetBatch();
  Q_EMIT batchReady(out);
}

}  // namespace sd::live
