#pragma once
// Records a live session into a run folder without blocking the worker: the worker appends to an
// in-memory queue under a short lock; a writer thread swaps the queue out and writes it with RunWriter
// every `flush_interval_ms` (default 250 ms, so after kill -9 at most that much is lost; the brief's
// bound is 1 s). close() drains everything and marks the run closed.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/io/run_writer.hpp"

namespace sd::live {

class RunRecorder {
 public:
  // Opens the run folder (synchronously, so a bad path is reported at once). Check ok() / error().
  RunRecorder(const std::string& dir, const RunMetadata& metadata, int flush_interval_ms = 250);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  bool ok() const;
  std::string error() const;
  const std::string& dir() const { return dir_; }

  // Thread-safe, cheap (append under a mutex).
  void pushSample(const ImuSample& s, double host_time_s);
  void pushRaw(const std::uint8_t* data, std::size_t n, double host_time_s);
  void pushEvent(double host_time_s, double device_time_s, const std::string& kind, const std::string& detail);
  void addAnnotation(double time_s, const std::string& text);
  void setCounters(const RunCounters& c);  // decoder totals, saved with the metadata
  void setDeviceIdentity(const std::string& serial_number, const std::string& vid_pid);
  // A run.json section (JSON value text), replacing one of the same name; saved at the next flush.
  void setSection(const std::string& name, const std::string& json);

  // Samples pushed but not yet written to the kernel.
  std::uint64_t backlog() const { return backlog_.load(std::memory_order_relaxed); }
  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }

  // Drains, closes the writer (state "closed"), joins the thread. Idempotent. False on any failure.
  bool close();

 private:
  struct Pending {
    std::vector<std::pair<ImuSample, double>> samples;
    std::vector<std::uint8_t> raw;
    std::vector<std::pair<double, std::size_t>> raw_chunks;  // host time, length
    struct Event {
      double host, device;
      std::string kind, detail;
    };
    std::vector<Event> events;
    std::vector<RunAnnotation> annotations;
    bool has_counters = false;
    RunCounters counters;
    std::string serial_number, vid_pid;
    bool has_identity = false;
    std::vector<std::pair<std::string, std::string>> sections;
  };
  void run();
  void writePending(Pending& p);

  std::string dir_;
  std::unique_ptr<RunWriter> writer_;  // touched only by the writer thread after construction
  int flush_interval_ms_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  Pending pending_;
  bool stop_ = false;
  std::string error_;  // guarded by mutex_
  std::atomic<std::uint64_t> backlog_{0}, written_{0};
  std::thread thread_;
  bool closed_ = false;
};

}  // namespace sd::live
