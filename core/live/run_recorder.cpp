#include "core/live/run_recorder.hpp"

#include <algorithm>
#include <chrono>

namespace sd::live {

RunRecorder::RunRecorder(const std::string& dir, const RunMetadata& metadata, int flush_interval_ms)
    : dir_(dir), writer_(std::make_unique<RunWriter>(dir, metadata)), flush_interval_ms_(flush_interval_ms) {
  if (!writer_->ok()) {
    error_ = writer_->error();
    return;
  }
  thread_ = std::thread([this] { run(); });
}

RunRecorder::~RunRecorder() { close(); }

bool RunRecorder::ok() const {
  std::lock_guard lock(mutex_);
  return error_.empty();
}

std::string RunRecorder::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

void RunRecorder::pushSample(const ImuSample& s, double host_time_s) {
  std::lock_guard lock(mutex_);
  pending_.samples.emplace_back(s, host_time_s);
  backlog_.fetch_add(1, std::memory_order_relaxed);
}

void RunRecorder::pushRaw(const std::uint8_t* data, std::size_t n, double host_time_s) {
  std::lock_guard lock(mutex_);
  pending_.raw.insert(pending_.raw.end(), data, data + n);
  pending_.raw_chunks.emplace_back(host_time_s, n);
}

void RunRecorder::pushEvent(double host_time_s, double device_time_s, const std::string& kind,
                            const std::string& detail) {
  std::lock_guard lock(mutex_);
  pending_.events.push_back({host_time_s, device_time_s, kind, detail});
}

void RunRecorder::addAnnotation(double time_s, const std::string& text) {
  std::lock_guard lock(mutex_);
  pending_.annotations.push_back({time_s, text});
}

void RunRecorder::setCounters(const RunCounters& c) {
  std::lock_guard lock(mutex_);
  pending_.counters = c;
  pending_.has_counters = true;
}

void RunRecorder::setDeviceIdentity(const std::string& serial_number, const std::string& vid_pid) {
  std::lock_guard lock(mutex_);
  pending_.serial_number = serial_number;
  pending_.vid_pid = vid_pid;
  pending_.has_identity = true;
}

void RunRecorder::setSection(const std::string& name, const std::string& json) {
  std::lock_guard lock(mutex_);
  for (auto& [n, j] : pending_.sections) {
    if (n == name) {
      j = json;
      return;
    }
  }
  pending_.sections.emplace_back(name, json);
}

void RunRecorder::writePending(Pending& p) {
  for (const auto& [s, host] : p.samples) writer_->writeSample(s, host);
  std::size_t offset = 0;
  for (const auto& [host, n] : p.raw_chunks) {
    writer_->writeRaw(p.raw.data() + offset, n, host);
    offset += n;
  }
  for (const auto& e : p.events) writer_->writeEvent(e.host, e.device, e.kind, e.detail);
  if (!p.annotations.empty() || p.has_counters || p.has_identity || !p.sections.empty()) {
    RunMetadata& m = writer_->metadata();
    for (auto& [name, json] : p.sections) {
      auto it = std::find_if(m.sections.begin(), m.sections.end(), [&](const auto& x) { return x.first == name; });
      if (it != m.sections.end()) it->second = std::move(json);
      else m.sections.emplace_back(name, std::move(json));
    }
    for (auto& a : p.annotations) m.annotations.push_back(std::move(a));
    if (p.has_counters) {
      // The writer counts samples, bytes and gaps itself; the decoder totals come from the source.
      m.counters.lost_packets = p.counters.lost_packets;
      m.counters.checksum_failures = p.counters.checksum_failures;
      m.counters.resyncs = p.counters.resyncs;
      m.counters.timestamp_anomalies = p.counters.timestamp_anomalies;
      m.counters.link_losses = p.counters.link_losses;
    }
    if (p.has_identity) {
      m.device_serial_number = p.serial_number;
      m.device_vid_pid = p.vid_pid;
    }
  }
  writer_->flush();
  written_.fetch_add(p.samples.size(), std::memory_order_relaxed);
  backlog_.fetch_sub(p.samples.size(), std::memory_order_relaxed);
}

void RunRecorder::run() {
  Pending local;
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait_for(lock, std::chrono::milliseconds(flush_interval_ms_), [this] { return stop_; });
    const bool stopping = stop_;
    std::swap(local, pending_);
    lock.unlock();
    writePending(local);
    local = Pending{};
    const std::string err = writer_->ok() ? std::string() : writer_->error();
    lock.lock();
    if (!err.empty() && error_.empty()) error_ = err;
    if (stopping) break;
  }
}

bool RunRecorder::close() {
  if (closed_) return ok();
  closed_ = true;
  if (thread_.joinable()) {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  if (writer_ && !writer_->close()) {
    std::lock_guard lock(mutex_);
    if (error_.empty()) error_ = writer_->error();
  }
  return ok();
}

}  // namespace sd::live
