#pragma once
// Replays a file (any openReader format, or a run folder) into a SampleSink, paced by device time:
// at speed k the sample with device time t is delivered when (t - t_start) / k of wall time has passed
// since the (re)start; speed 0 delivers as fast as the worker processes, in slices that keep the event
// loop responsive. Lives on the worker thread.

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <functional>
#include <memory>
#include <string>

#include "core/io/reader_factory.hpp"
#include "core/io/sample_reader.hpp"
#include "core/live/sample_sink.hpp"

namespace sd::live {

class ReplaySource : public QObject {
  Q_OBJECT
 public:
  ReplaySource(SampleSink& sink, QObject* parent = nullptr);

  // Opens `path` (a run folder or a file); false with `error` set.
  bool open(const std::string& path, const ReaderOptions& reader, std::string& error);
  // Reopens from the first sample and skips `count` samples without delivering them (seek support).
  bool rewind(std::uint64_t skip_count, std::string& error);

  // Host clock origin (steady ns) shared with the worker, so samples and events use one clock.
  void setHostOrigin(std::int64_t origin_ns) { host_origin_ns_ = origin_ns; }
  void setSpeed(double speed);
  double speed() const { return speed_; }
  void start();
  void pause();
  void resume();
  void stop();
  // Delivers at once every sample with device time <= time_s (the re-processing part of a seek).
  void deliverUntil(double time_s);
  bool paused() const { return paused_; }
  bool running() const { return timer_.isActive(); }

  // Samples delivered (or skipped) since the first one: the index of the next sample.
  std::uint64_t position() const { return position_; }
  // Delivery is held (not the clock) while this returns true: back-pressure from the worker.
  void setThrottle(std::function<bool()> throttled) { throttled_ = std::move(throttled); }

 private:
  void tick();
  bool fetch();  // reads the next sample into next_; false at the end
  void restartClock();

  SampleSink& sink_;
  std::unique_ptr<SampleReader> reader_;
  std::string path_;
  ReaderOptions reader_options_;
  QTimer timer_;
  QElapsedTimer clock_;
  double speed_ = 1.0;
  double clock_device_start_s_ = 0.0;  // device time at clock_ start
  std::int64_t host_origin_ns_ = 0;
  ImuSample next_{};
  bool have_next_ = false;
  bool paused_ = false;
  bool finished_ = false;
  std::uint64_t position_ = 0;
  std::function<bool()> throttled_;
};

}  // namespace sd::live
