#include "core/live/replay_source.hpp"

#include "core/io/reader_factory.hpp"
#include "core/io/run_format.hpp"
#include "core/io/run_reader.hpp"

namespace sd::live {

namespace {
// Timer period while pacing: 5 ms keeps the delivery jitter well under the 33 ms batch period.
constexpr int kPacedTickMs = 5;
// As fast as possible: at most this many samples per event-loop turn, so commands stay responsive.
constexpr int kFastSlice = 2048;
// While held back by the consumer, look again this often.
constexpr int kThrottledPollMs = 2;
}  // namespace

ReplaySource::ReplaySource(SampleSink& sink, QObject* parent) : QObject(parent), sink_(sink), timer_(this) {
  timer_.setTimerType(Qt::PreciseTimer);
  connect(&timer_, &QTimer::timeout, this, &ReplaySource::tick);
  host_origin_ns_ = steadyNowNs();
}

bool ReplaySource::open(const std::string& path, const ReaderOptions& reader, std::string& error) {
  path_ = path;
  reader_options_ = reader;
  return rewind(0, error);
}

bool ReplaySource::rewind(std::uint64_t skip_count, std::string& error) {
  timer_.stop();
  reader_ = openReader(path_, reader_options_, error);  // a run folder too
  if (!reader_) return false;
  position_ = 0;
  finished_ = false;
  have_next_ = false;
  ImuSample skipped;
  while (position_ < skip_count && reader_->next(skipped)) ++position_;
  if (position_ < skip_count) {
    error = path_ + ": fewer samples than before (" + std::to_string(position_) + ")";
    return false;
  }
  have_next_ = fetch();
  return true;
}

bool ReplaySource::fetch() { return reader_ && reader_->next(next_); }

void ReplaySource::setSpeed(double speed) {
  speed_ = speed < 0.0 ? 0.0 : speed;
  restartClock();
  if (timer_.isActive()) timer_.start(speed_ == 0.0 ? 0 : kPacedTickMs);
}

void ReplaySource::restartClock() {
  clock_.start();
  clock_device_start_s_ = have_next_ ? next_.time_s : 0.0;
}

void ReplaySource::start() {
  paused_ = false;
  restartClock();
  sink_.onSourceState(LinkState::Replaying);
  timer_.start(speed_ == 0.0 ? 0 : kPacedTickMs);
}

void ReplaySource::pause() {
  if (finished_) return;
  paused_ = true;
  timer_.stop();
  sink_.onSourceState(LinkState::Paused);
}

void ReplaySource::resume() {
  if (finished_ || !paused_) return;
  start();
}

void ReplaySource::stop() {
  timer_.stop();
  reader_.reset();
  have_next_ = false;
}

void ReplaySource::deliverUntil(double time_s) {
  while (have_next_ && next_.time_s <= time_s) {
    const double host_s = static_cast<double>(steadyNowNs() - host_origin_ns_) * 1e-9;
    sink_.onSample(next_, host_s, steadyNowNs());
    ++position_;
    have_next_ = fetch();
  }
  restartClock();
}

void ReplaySource::tick() {
  if (throttled_ && throttled_()) {
    // The consumer is behind: hold delivery (memory stays flat), and poll gently rather than spin.
    if (timer_.interval() == 0) timer_.setInterval(kThrottledPollMs);
    return;
  }
  if (speed_ == 0.0 && timer_.interval() != 0) timer_.setInterval(0);
  const double due_device_s = clock_device_start_s_ + static_cast<double>(clock_.nsecsElapsed()) * 1e-9 * speed_;
  int delivered = 0;
  while (have_next_) {
    if (speed_ > 0.0 && next_.time_s > due_device_s) break;
    if (speed_ == 0.0 && delivered >= kFastSlice) break;
    const double host_s = static_cast<double>(steadyNowNs() - host_origin_ns_) * 1e-9;
    sink_.onSample(next_, host_s, steadyNowNs());
    ++position_;
    ++delivered;
    have_next_ = fetch();
  }
  if (!have_next_ && !finished_) {
    finished_ = true;
    timer_.stop();
    std::string error;
    if (reader_ && reader_->stoppedOnError() && !reader_->problems().kept().empty()) {
      error = reader_->problems().kept().back().message();
    }
    sink_.onSourceFinished(error);
  }
}

}  // namespace sd::live
