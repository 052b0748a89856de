#include "ui/reprocess_worker.hpp"

#include <QFileInfo>
#include <QDateTime>
#include <vector>

#include "core/calib/stationary_detector.hpp"
#include "core/io/reader_factory.hpp"

namespace sd::ui {

struct LoadedFile {
  QString path;
  QDateTime modified;
  SharedSamples samples;
  quint64 rejected = 0;
  double rate_hz = 0.0;
  std::string reader_key;  // the reader options it was read with (readerKey)
};

namespace {
// Samples per batch (and between cancellation checks): ~5 ms of pipeline work, 1.5 MB of output.
constexpr std::size_t kBatch = 4096;
// Back-pressure: a re-run outpaces the model's appends on the GUI thread, and a batch holds 360 B a
// sample (output + rates). Queued without a bound, 40 ms batches raised an hour's re-run peak by
// 61 MB (bench_session); at most two in flight (and the one being filled) hold ~4.5 MB.
constexpr int kMaxInFlight = 2;

std::shared_ptr<SessionBatch> newBatch() {
  auto b = std::make_shared<SessionBatch>();
  b->outputs.reserve(kBatch + 64);  // the look-ahead may release a few more outputs than samples
  b->rates.reserve(kBatch);
  return b;
}

// The options that change what a file reads as: a changed mapping re-reads it.
std::string readerKey(const ReaderOptions& o) {
  return o.format + "|" + o.columns + "|" + o.time_unit + "|" + o.gyro_unit + "|" + o.accel_unit + "|" +
         std::to_string(o.sample_rate_hz) + "|" + o.axes;
}

std::shared_ptr<const LoadedFile> load(const QString& path, const ReaderOptions& ro, QStringList& problems,
                                       QString& error) {
  std::string err;
  auto reader = openReader(path.toStdString(), ro, err);
  if (!reader) {
    error = QString::fromStdString(err);
    return nullptr;
  }
  auto f = std::make_shared<LoadedFile>();
  f->path = path;
  f->modified = QFileInfo(path).lastModified();
  f->reader_key = readerKey(ro);
  const auto log = SampleLog::create();  // grows without doubling copies (an hour is 119 MB)
  ImuSample s;
  bool truncated = false;
  while (!truncated && reader->next(s)) truncated = log->append({&s, 1}) == 0;
  // At most 10 in full, then one line per kind (input_problem.hpp), warnings too.
  for (const auto& line : summarise(reader->problems())) problems << QString::fromStdString(line);
  for (const auto& line : summarise(reader->warnings())) problems << QStringLiteral("warning: ") + QString::fromStdString(line);
  f->rejected = reader->problems().count();
  if (truncated)
    problems << path + QStringLiteral(": longer than %1 samples; the rest is not loaded").arg(SampleLog::kMaxSamples);
  f->samples = log->snapshot();
  if (reader->stoppedOnError() || f->samples.empty()) {
    error = problems.isEmpty() ? path + QStringLiteral(": no samples") : problems.front();
    return nullptr;
  }
  const double span = f->samples.back().time_s - f->samples.front().time_s;
  if (span > 0.0) f->rate_hz = static_cast<double>(f->samples.size() - 1) / span;
  return f;
}
}  // namespace

ReprocessWorker::~ReprocessWorker() = default;

void ReprocessWorker::run(quint64 job, const RunRequest& request) {
  follow_.reset();
  if (superseded(job)) return;
  QStringList problems;
  SharedSamples samples = request.samples;
  if (!samples) {
    if (!file_ || file_->path != request.path || file_->modified != QFileInfo(request.path).lastModified() ||
        file_->reader_key != readerKey(request.reader)) {
      QString error;
      file_ = load(request.path, request.reader, problems, error);
      if (!file_) {
        Q_EMIT failed(job, error);
        return;
      }
    }
    samples = file_->samples;
  } else if (samples.empty() && !request.follow) {
    Q_EMIT failed(job, request.path + QStringLiteral(": no samples yet"));
    return;
  }
  PipelineOptions options = request.options;
  if (!samples.empty()) options.initial.time_s = samples.front().time_s - samples.front().dt_s;
  RunInfo info;
  info.source = request.path;
  info.origin = options.initial.position();
  info.aided = options.aiding != AidingMode::None;
  info.rate_hz = request.samples ? 0.0 : file_->rate_hz;
  info.samples = samples.size();
  info.rejected = request.samples ? 0 : file_->rejected;
  Q_EMIT started(job, info, problems);
  if (!request.samples) Q_EMIT samplesLoaded(job, samples);

  auto owned = std::make_unique<Pipeline>(options);
  Pipeline& pipeline = *owned;
  auto b = newBatch();
  // The start state first, as a solution file's first row: levelled once the start rest has ended
  // (outputs wait for it), so it goes out with the first outputs.
  bool started = false;
  auto take = [&](const std::vector<PipelineOutput>& outs) {
    if (!started && !outs.empty()) {
      started = true;
      b->outputs.push_back(pipeline.initialOutput());
    }
    for (const PipelineOutput& o : outs) b->outputs.push_back(o);
  };
  const double t_end = options.initial.time_s + request.limit_s;  // the limit counts from the run's start
  for (std::size_t i = 0; i < samples.size(); ++i) {
    ImuSample s = samples[i];
    if (s.time_s > t_end) break;
    take(pipeline.push(s));
    const auto r = sampleRates(s);
    b->rates.push_back({s.time_s, r.head<3>(), r.tail<3>()});
    if (i % kBatch == kBatch - 1) {
      if (superseded(job) || !deliver(job, std::move(b), true)) return;
      b = newBatch();
    }
  }
  if (request.follow) {
    deliver(job, std::move(b), false);
    follow_ = std::move(owned);
    follow_job_ = job;
    follow_started_ = started;
    return;
  }
  take(pipeline.finish());
  if (!started) b->outputs.push_back(pipeline.initialOutput());  // no sample at all: the start alone
  deliver(job, std::move(b), false);
  Q_EMIT finished(job);
}

bool ReprocessWorker::deliver(quint64 job, std::shared_ptr<SessionBatch> b, bool wait) {
  while (wait && in_flight_->load() >= kMaxInFlight) {
    if (superseded(job)) return false;
    QThread::msleep(1);
  }
  in_flight_->fetch_add(1);
  Q_EMIT batch(job, std::move(b));
  return true;
}

void ReprocessWorker::feed(quint64 job, const live::LiveBatchPtr& live) {
  if (!follow_ || follow_job_ != job || superseded(job)) return;
  auto b = std::make_shared<SessionBatch>();
  for (const ImuSample& s : live->samples) {
    const auto& outs = follow_->push(s);
    if (!follow_started_ && !outs.empty()) {  // the start state first (see run())
      follow_started_ = true;
      b->outputs.push_back(follow_->initialOutput());
    }
    for (const PipelineOutput& o : outs) b->outputs.push_back(o);
    const auto r = sampleRates(s);
    b->rates.push_back({s.time_s, r.head<3>(), r.tail<3>()});
  }
  deliver(job, std::move(b), false);  // live batches are small; the live stream must not wait
}

void ReprocessWorker::endFollow(quint64 job) {
  if (!follow_ || follow_job_ != job) return;
  auto b = std::make_shared<SessionBatch>();
  const auto& outs = follow_->finish();
  if (!follow_started_) b->outputs.push_back(follow_->initialOutput());
  for (const PipelineOutput& o : outs) b->outputs.push_back(o);
  follow_.reset();
  if (superseded(job)) return;
  deliver(job, std::move(b), false);
  Q_EMIT finished(job);
}

Reprocessor::Reprocessor(SessionModel* model, QObject* parent) : QObject(parent), model_(model) {
  qRegisterMetaType<sd::ui::RunInfo>();
  qRegisterMetaType<std::shared_ptr<const sd::ui::SessionBatch>>();
  qRegisterMetaType<sd::ui::SharedSamples>();
  worker_ = new ReprocessWorker(latest_, in_flight_);
  worker_->moveToThread(&thread_);
  connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
  // Queued: the slots run on the GUI thread; anything of a superseded job is dropped here.
  connect(worker_, &ReprocessWorker::started, this, [this](quint64 job, RunInfo info, QStringList problems) {
    if (job != latest()) return;
    model_->beginRun(job, info);
    Q_EMIT loaded(info, problems);
  });
  connect(worker_, &ReprocessWorker::samplesLoaded, this, [this](quint64 job, SharedSamples samples) {
    if (job == latest()) Q_EMIT samplesLoaded(std::move(samples));
  });
  connect(worker_, &ReprocessWorker::batch, this, [this](quint64 job, std::shared_ptr<const SessionBatch> b) {
    if (job == latest()) model_->append(job, *b);
    in_flight_->fetch_sub(1);
  });
  connect(worker_, &ReprocessWorker::finished, this, [this](quint64 job) {
    if (job != latest()) return;
    busy_ = false;
    model_->endRun(job);
    Q_EMIT finished(job);
  });
  connect(worker_, &ReprocessWorker::failed, this, [this](quint64 job, QString error) {
    if (job != latest()) return;
    busy_ = false;
    Q_EMIT failed(job, error);
  });
  thread_.setObjectName(QStringLiteral("reprocess"));
  thread_.start();
}

void Reprocessor::feed(quint64 job, const live::LiveBatchPtr& batch) {
  QMetaObject::invokeMethod(worker_, [w = worker_, job, batch] { w->feed(job, batch); }, Qt::QueuedConnection);
}

void Reprocessor::endFollow(quint64 job) {
  QMetaObject::invokeMethod(worker_, [w = worker_, job] { w->endFollow(job); }, Qt::QueuedConnection);
}

Reprocessor::~Reprocessor() {
  latest_->store(0);  // makes a running job stop at its next check
  thread_.quit();
  thread_.wait(5000);
}

quint64 Reprocessor::submit(const RunRequest& request) {
  const quint64 job = latest_->load() + 1;
  latest_->store(job);
  busy_ = true;
  QMetaObject::invokeMethod(worker_, [w = worker_, job, request] { w->run(job, request); }, Qt::QueuedConnection);
  return job;
}

}  // namespace sd::ui
