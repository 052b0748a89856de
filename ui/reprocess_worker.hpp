#pragma once
// Offline processing of a recorded file off the GUI thread: the whole session goes through core's
// Pipeline and reaches the SessionModel as value batches (4096 samples each, at most two in flight:
// the worker waits for the GUI thread rather than queueing an hour of output). Every request carries a
// job id; a newer request makes the worker abandon the older one between chunks, and anything an old
// job still emits is dropped before it reaches the model. The decoded samples of the last file are
// kept, so a re-run after a settings change does not parse the file again.
//
// Live re-run ("follow"): a request may carry samples instead of a path (a live session's samples so
// far) and `follow`: the worker processes them, keeps its Pipeline, and then processes every live batch
// handed to feed() until endFollow(), so a settings change restarts the live solution from the start
// of the session while the live source (and its recording) goes on untouched.

#include <QObject>
#include <QString>
#include <QStringList>
#include <QThread>
#include <atomic>
#include <limits>
#include <memory>

#include "core/io/reader_factory.hpp"
#include "core/live/live_types.hpp"
#include "core/pipeline/pipeline.hpp"
#include "ui/sample_log.hpp"
#include "ui/session_model.hpp"

namespace sd::ui {

struct RunRequest {
  QString path;
  ReaderOptions reader;  // how to read path (the import preview's choice; default: as detected)
  PipelineOptions options;
  double limit_s = std::numeric_limits<double>::infinity();  // seconds of data from the start
  // Instead of path: these samples (a live session's so far, shared with its SampleLog, not copied);
  // path then only names the source.
  SharedSamples samples;
  bool follow = false;  // keep the pipeline for feed() after the samples
};

struct LoadedFile;

// Lives on the worker thread.
class ReprocessWorker : public QObject {
  Q_OBJECT
 public:
  ReprocessWorker(std::shared_ptr<std::atomic<quint64>> latest, std::shared_ptr<std::atomic<int>> in_flight)
      : latest_(std::move(latest)), in_flight_(std::move(in_flight)) {}
  ~ReprocessWorker() override;
  void run(quint64 job, const RunRequest& request);
  void feed(quint64 job, const live::LiveBatchPtr& batch);
  void endFollow(quint64 job);

 Q_SIGNALS:
  // problems: the reader's messages, only the first time a file is read (so they are shown once).
  void started(quint64 job, sd::ui::RunInfo info, QStringList problems);
  // The decoded samples of the file (shared, immutable), with started() of a file run.
  void samplesLoaded(quint64 job, sd::ui::SharedSamples samples);
  void batch(quint64 job, std::shared_ptr<const sd::ui::SessionBatch> batch);
  void finished(quint64 job);
  void failed(quint64 job, QString error);

 private:
  bool superseded(quint64 job) const { return latest_->load() != job; }
  // Emits a batch; with wait, first waits (false: superseded meanwhile) until the GUI thread has
  // taken all but kMaxInFlight - 1 of those emitted before.
  bool deliver(quint64 job, std::shared_ptr<SessionBatch> b, bool wait);
  std::shared_ptr<std::atomic<quint64>> latest_;
  std::shared_ptr<std::atomic<int>> in_flight_;  // batches emitted and not yet taken by the GUI thread
  std::shared_ptr<const LoadedFile> file_;
  // Follow mode: the pipeline of job follow_job_, kept between feed() calls.
  std::unique_ptr<Pipeline> follow_;
  quint64 follow_job_ = 0;
  bool follow_started_ = false;  // the start state went out (it waits for the start rest)
};

// GUI-side owner: a worker thread, job ids, and the connection to the model.
class Reprocessor : public QObject {
  Q_OBJECT
 public:
  explicit Reprocessor(SessionModel* model, QObject* parent = nullptr);
  ~Reprocessor() override;
  // Starts a job (superseding any running one); returns its id.
  quint64 submit(const RunRequest& request);
  quint64 latest() const { return latest_->load(); }
  // Follow mode (RunRequest::follow): the live session's next samples, and its end.
  void feed(quint64 job, const live::LiveBatchPtr& batch);
  void endFollow(quint64 job);
  // Abandons the running job (its remaining output is dropped), e.g. when a live source takes over.
  void cancel() {
    latest_->store(latest_->load() + 1);
    busy_ = false;
  }
  bool busy() const { return busy_; }

 Q_SIGNALS:
  void loaded(sd::ui::RunInfo info, QStringList problems);
  void samplesLoaded(sd::ui::SharedSamples samples);
  void finished(quint64 job);
  void failed(quint64 job, QString error);

 private:
  SessionModel* model_;
  QThread thread_;
  ReprocessWorker* worker_;
  std::shared_ptr<std::atomic<quint64>> latest_ = std::make_shared<std::atomic<quint64>>(0);
  std::shared_ptr<std::atomic<int>> in_flight_ = std::make_shared<std::atomic<int>>(0);
  bool busy_ = false;
};

}  // namespace sd::ui

Q_DECLARE_METATYPE(sd::ui::RunInfo)
Q_DECLARE_METATYPE(std::shared_ptr<const sd::ui::SessionBatch>)
Q_DECLARE_METATYPE(sd::ui::SharedSamples)
