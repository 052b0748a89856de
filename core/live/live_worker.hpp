#pragma once
// The worker: a QObject living on its own QThread (LiveController puts it there). It owns the source,
// the Pipeline and the recorder. Every sample goes source -> Pipeline::step -> recorder + pending batch;
// a 33 ms timer publishes the pending batch as one immutable value (batchReady). Commands arrive as
// queued calls from the controller; nothing here is called from another thread except the atomic
// batchConsumed().

#include <QObject>
#include <QString>
#include <QTimer>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/live/live_types.hpp"
#include "core/live/sample_sink.hpp"
#include "core/pipeline/pipeline.hpp"

namespace sd::live {

class ReplaySource;
class SerialSource;
class TextSource;
class RunRecorder;

class LiveWorker : public QObject, private SampleSink {
  Q_OBJECT
 public:
  // Publication period: the UI gets at most ~30 batches a second (the brief's ~33 ms).
  static constexpr int kPublishPeriodMs = 33;
  // Replay holds delivery while this many batches wait for the UI: memory stays flat.
  static constexpr int kMaxBatchesInFlight = 8;

  explicit LiveWorker(QObject* parent = nullptr);
  ~LiveWorker() override;

  // Thread-safe: the controller acknowledges each batch it took off the queue.
  void batchConsumed() { in_flight_.fetch_sub(1, std::memory_order_relaxed); }
  int batchesInFlight() const { return in_flight_.load(std::memory_order_relaxed); }

  // Commands (call through queued invocation from other threads).
  void startSession(std::uint64_t job, const sd::live::SessionRequest& request);
  void stopSession();
  void pause();
  void resume();
  void setSpeed(double speed);
  // Replay only: the solution at `time_s` identical to an uninterrupted run (restores the last pipeline
  // checkpoint at or before time_s and re-processes from there). Batches after this carry `job`.
  void seek(std::uint64_t job, double time_s);
  void annotate(double time_s, const QString& text);
  // Stops the session and quits the worker thread's event loop.
  void shutdown();

 Q_SIGNALS:
  void batchReady(sd::live::LiveBatchPtr batch);
  void sessionError(quint64 job, QString message);

 private:
  // SampleSink
  void onSample(const ImuSample& s, double host_time_s, std::int64_t arrival_ns) override;
  void onRawBytes(const std::uint8_t* data, std::size_t n, double host_time_s) override;
  void onSourceEvent(const std::string& kind, const std::string& detail) override;
  void onSourceState(LinkState state) override;
  void onSourceFinished(const std::string& error) override;

  void publish(bool final);
  void publishTextCounters();  // text source counters -> health and the run
  void finishSession(LinkState end_state);
  void closeRecorder();
  void resetBatch();
  double hostNowS() const;

  struct Checkpoint {
    double time_s;           // device time of the last sample processed
    std::uint64_t position;  // samples processed
    std::unique_ptr<Pipeline> pipeline;
  };

  QTimer publish_timer_;
  std::atomic<int> in_flight_{0};

  std::uint64_t job_ = 0;
  std::uint64_t sequence_ = 0;
  bool active_ = false;
  SessionRequest request_;
  std::unique_ptr<Pipeline> pipeline_;
  ReplaySource* replay_ = nullptr;  // child QObject, on this thread
  SerialSource* serial_ = nullptr;  // child QObject, on this thread
  TextSource* text_ = nullptr;      // child QObject, on this thread
  std::unique_ptr<RunRecorder> recorder_;
  bool recorder_failed_ = false;
  std::vector<Checkpoint> checkpoints_;
  double next_checkpoint_s_ = 0.0;
  std::uint64_t processed_ = 0;

  std::shared_ptr<LiveBatch> batch_;
  LiveHealth health_;
  std::int64_t last_publish_ns_ = 0;
  std::int64_t rate_window_ns_ = 0;
  std::uint64_t rate_window_count_ = 0;
  std::int64_t host_origin_ns_ = 0;
};

}  // namespace sd::live
