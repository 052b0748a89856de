// MainWindow, the live-session controller: the Source dock's buttons as LiveController calls (serial,
// emulator, replay with pause / speed / seek), LiveBatches into the SessionModel, and the live re-run
// when a settings change arrives mid-session (docs/gui.md "Live and replay sessions").
#include <QCoreApplication>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QProcess>
#include <QScrollArea>
#include <QStatusBar>
#include <QTimer>

#include "core/calib/stationary_detector.hpp"
#include "core/live/live_controller.hpp"
#include "ui/window_terms.hpp"
#include "core/live/text_source.hpp"
#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"
#include "ui/calibrate_panel.hpp"
#include "ui/main_window.hpp"
#include "ui/reprocess_worker.hpp"
#include "ui/session_journal.hpp"
#include "ui/session_model.hpp"
#include "ui/settings_panel.hpp"
#include "ui/source_panel.hpp"

namespace sd::ui {

void MainWindow::buildSourceDock() {
  source_panel_ = new SourcePanel;
  auto* dock = new QDockWidget(QStringLiteral("Source"), this);
  dock->setObjectName(QStringLiteral("SourceDock"));
  auto* scroll = new QScrollArea;
  scroll->setWidget(source_panel_);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  dock->setWidget(scroll);
  dock->setMinimumWidth(290);
  // Tabbed with Settings (raised by default, so the recorded-file layout is unchanged); the state
  // itself is always visible in the status bar.
  auto* settings = findChild<QDockWidget*>(QStringLiteral("SettingsDock"));
  addDockWidget(Qt::LeftDockWidgetArea, dock);
  tabifyDockWidget(settings, dock);
  settings->raise();
  state_chip_ = new QLabel;
  state_chip_->setObjectName(QStringLiteral("StateChip"));
  connect(source_panel_, &SourcePanel::stateShown, state_chip_, [this](const QString& text, const QString& style) {
    state_chip_->setText(text);
    state_chip_->setStyleSheet(style);
  });
  source_panel_->setState(live::LinkState::Idle);
  connect(source_panel_, &SourcePanel::connectRequested, this, &MainWindow::connectSerial);
  connect(source_panel_, &SourcePanel::disconnectRequested, this, &MainWindow::stopLive);
  connect(source_panel_, &SourcePanel::emulatorRequested, this, [this] {
    QString error;
    if (!startEmulator(error)) reportError(error);
  });
  connect(source_panel_, &SourcePanel::playRequested, this, &MainWindow::playReplay);
  connect(source_panel_, &SourcePanel::pauseRequested, this, &MainWindow::pauseReplay);
  connect(source_panel_, &SourcePanel::speedChanged, this, &MainWindow::setReplaySpeed);
  connect(source_panel_, &SourcePanel::seekRequested, this, &MainWindow::seekReplay);
  connect(live_, &live::LiveController::batchReady, this, &MainWindow::onLiveBatch);
  connect(live_, &live::LiveController::sessionError, this, &MainWindow::reportError);
}

void MainWindow::startLive(const live::SessionRequest& request, Source mode) {
  reprocessor_->cancel();  // one source at a time: the offline re-run's output is dropped from now on
  follow_job_ = 0;
  live_samples_ = SampleLog::create();
  live_samples_shown_ = mode == Source::Serial;
  source_mode_ = mode;
  samples_axes_ = QString::fromStdString(request.kind == live::SessionRequest::Kind::Text     ? request.text.axes
                                         : request.kind == live::SessionRequest::Kind::Replay ? request.reader.axes
                                                                                             : request.serial.axes);
  replay_finished_ = false;
  live_->start(request);
  updateAxesField();
  source_panel_->setState(mode == Source::Serial ? live::LinkState::Connecting : live::LinkState::Replaying);
  run_state_ = mode == Source::Serial ? QStringLiteral("live") : QStringLiteral("replay");
  updateStatus();
}

void MainWindow::connectSerial() {
  const auto options = panel_->options();
  if (!options) {
    statusBar()->showMessage(QStringLiteral("fix the settings before connecting"), 5000);
    return;
  }
  live::SessionRequest r;
  r.kind = live::SessionRequest::Kind::Serial;
  r.serial = source_panel_->serial();
  r.serial.axes = panel_->axesSpec().toStdString();  // Settings' sensor axes, applied by the source
  if (source_panel_->textProtocol()) {
    r.kind = live::SessionRequest::Kind::Text;
    r.text = source_panel_->text();
    r.text.axes = r.serial.axes;
    const TextStreamDecoder check(live::textDecoderOptions(r.text));
    if (!check.ok()) {
      statusBar()->showMessage(inWindowTerms(QString::fromStdString(check.error())), 8000);
      return;
    }
  }
  if (r.kind == live::SessionRequest::Kind::Serial || r.text.transport == live::TextSettings::Transport::Serial) {
    if (r.serial.port.isEmpty()) {
      statusBar()->showMessage(QStringLiteral("no serial port: pick one or type its path"), 5000);
      return;
    }
  }
  r.pipeline = *options;
  last_options_ = options;
  // A fresh run folder per connection, named by the local start time.
  last_run_dir_ = QDir(runs_root_).filePath(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss-zzz")));
  QDir().mkpath(runs_root_);
  r.record_dir = last_run_dir_.toStdString();
  // The journal first: everything entered from now on is on disk before the first sample arrives.
  QString why;
  if (!journal_writer_->attach(last_run_dir_, false, why)) {
    reportError(QStringLiteral("cannot connect: the run folder cannot be written (%1)").arg(why));
    return;
  }
  // run.json starts with the settings in force at Connect; the journal has every change after.
  const EulerAngles e0 = eulerFromDcm(options->initial.C_n_b);
  r.metadata.init_lat_deg = units::radToDeg(options->initial.lat_rad);
  r.metadata.init_lon_deg = units::radToDeg(options->initial.lon_rad);
  r.metadata.init_height_m = options->initial.height_m;
  r.metadata.init_roll_deg = units::radToDeg(e0.roll_rad);
  r.metadata.init_pitch_deg = units::radToDeg(e0.pitch_rad);
  r.metadata.init_yaw_deg = units::radToDeg(e0.yaw_rad);
  live_source_ = r.kind == live::SessionRequest::Kind::Text ? QString::fromStdString(live::textSourceName(r.text))
                                                             : r.serial.port;
  journal_writer_->noteSession(live_source_, r.serial.baud);
  startLive(r, Source::Serial);
}

void MainWindow::stopLive() {
  if (source_mode_ == Source::Offline) return;
  live_->stop();
  source_mode_ = Source::Offline;
  updateAxesField();
  // The emulator serves only this window: end it once the worker has sent G and closed the port.
  if (emulator_) {
    QTimer::singleShot(300, this, [this, p = emulator_] {
      if (emulator_ == p && source_mode_ == Source::Offline) stopEmulator();
    });
  }
  run_state_ = QStringLiteral("stopped");
  updateStatus();
}

QString MainWindow::cliPath() const {
  if (!cli_path_.isEmpty()) return cli_path_;
  return QDir(QCoreApplication::applicationDirPath()).filePath(QStringLiteral("strapdown"));
}

bool MainWindow::startEmulator(QString& error) {
  stopEmulator();
  QString input = path_;
  if (input.isEmpty()) {
    // The bundled demo run: installed next to the binaries' share folder, or in the source tree.
    for (const QString& c : {QCoreApplication::applicationDirPath() + QStringLiteral("/../share/strapdown/demo"),
                             QStringLiteral(STRAPDOWN_DEMO_DIR)}) {
      const QString f = c + QStringLiteral("/cart_rectangle_gyroview.txt");
      if (QFileInfo::exists(f)) {
        input = f;
        break;
      }
    }
  }
  if (input.isEmpty()) {
    error = QStringLiteral("emulator: no file open and the demo run was not found");
    return false;
  }
  const QString cli = cliPath();
  if (!QFileInfo(cli).isExecutable()) {
    error = QStringLiteral("emulator: %1 not found or not executable").arg(cli);
    return false;
  }
  // The emulator speaks the protocol chosen in the Source panel; over UDP the window listens first (a
  // datagram sent before the socket is bound is gone, the header line with it).
  const bool text = source_panel_->textProtocol();
  const live::TextSettings ts = source_panel_->text();
  const bool udp = text && ts.transport == live::TextSettings::Transport::Udp;
  QStringList args{QStringLiteral("emulate"), QStringLiteral("--input"), input, QStringLiteral("--loop"),
                   QStringLiteral("--baud"), QString::number(source_panel_->serial().baud)};
  if (text) args << QStringLiteral("--protocol") << QString::fromStdString(ts.protocol);
  if (udp) args << QStringLiteral("--udp") << QString::number(ts.udp_port);
  emulator_ = new QProcess(this);
  emulator_->setProcessChannelMode(QProcess::SeparateChannels);
  connect(emulator_, &QProcess::readyReadStandardOutput, this, [this, udp, p = emulator_] {
    if (!p->canReadLine() || p->property("connected").toBool()) return;
    const QString device = QString::fromLocal8Bit(p->readLine()).trimmed();
    p->setProperty("connected", true);
    statusBar()->showMessage(QStringLiteral("emulator on %1").arg(device), 5000);
    if (udp) return;  // already listening
    source_panel_->pathEdit()->setText(device);
    connectSerial();
  });
  if (udp) connectSerial();
  connect(emulator_, &QProcess::finished, this, [this, p = emulator_](int code, QProcess::ExitStatus) {
    if (p != emulator_) return;
    const QString err = QString::fromLocal8Bit(p->readAllStandardError()).trimmed();
    if (code != 0 && !err.isEmpty()) reportError(err);
  });
  emulator_->start(cli, args);
  if (!emulator_->waitForStarted(3000)) {
    error = QStringLiteral("emulator: ") + emulator_->errorString();
    stopEmulator();
    return false;
  }
  return true;
}

bool MainWindow::emulatorRunning() const { return emulator_ && emulator_->state() != QProcess::NotRunning; }

qint64 MainWindow::emulatorPid() const { return emulatorRunning() ? emulator_->processId() : 0; }

void MainWindow::stopEmulator() {
  if (!emulator_) return;
  QProcess* p = emulator_;
  emulator_ = nullptr;
  if (p->state() != QProcess::NotRunning) {
    p->terminate();  // SIGTERM: the emulator removes its link and exits
    if (!p->waitForFinished(2000)) {
      p->kill();
      p->waitForFinished(1000);
    }
  }
  p->deleteLater();
}

void MainWindow::playReplay() {
  if (source_mode_ == Source::Replay && !replay_finished_) {
    live_->resume();
    return;
  }
  if (path_.isEmpty()) {
    statusBar()->showMessage(QStringLiteral("open a recording to replay it"), 5000);
    return;
  }
  const auto options = panel_->options();
  if (!options) return;
  last_options_ = options;
  live::SessionRequest r;
  r.kind = live::SessionRequest::Kind::Replay;
  r.path = path_.toStdString();
  r.reader = readerOptions();
  r.speed = source_panel_->speed();
  r.pipeline = *options;
  live_source_ = QFileInfo(path_).fileName();
  startLive(r, Source::Replay);
}

void MainWindow::pauseReplay() {
  if (source_mode_ == Source::Replay) live_->pause();
}

void MainWindow::setReplaySpeed(double speed) {
  if (source_mode_ == Source::Replay) live_->setSpeed(speed);
}

void MainWindow::seekReplay(double t_s) {
  if (source_mode_ != Source::Replay) {
    if (path_.isEmpty()) return;
    playReplay();
    if (source_mode_ != Source::Replay) return;
  }
  replay_finished_ = false;
  live_->seek(t_s);
}

void MainWindow::onLiveBatch(const live::LiveBatchPtr& b) {
  const quint64 job = kLiveJobBase + b->job_id;
  if (b->sequence == 0 && source_mode_ != Source::Offline) {
    RunInfo info;
    info.source = live_source_;
    info.origin = last_options_ ? last_options_->initial.position() : Geodetic{};
    info.aided = last_options_ && last_options_->aiding != AidingMode::None;
    info.rate_hz = b->health.nominal_rate_hz;
    if (!follow_job_) session_->beginRun(job, info);
    cursor_set_ = false;
  }
  // A serial session's samples are kept for a re-run, the Calibrate dock and export (160 B a sample).
  // (also the tail that arrives after Disconnect: the recording has it too).
  if (live_samples_shown_ && b->job_id == live_->currentJob() && live_samples_->append(b->samples) < b->samples.size())
    reportError(QStringLiteral("session longer than %1 samples: re-runs and exports cover the first %1; the recording "
                               "has all of it").arg(SampleLog::kMaxSamples));
  feedCapture(b->samples.data(), b->samples.size());
  if (follow_job_) {
    // Re-running with new settings: the worker processes this batch with the new pipeline.
    reprocessor_->feed(follow_job_, b);
  } else {
    SessionBatch sb;
    sb.outputs = b->outputs;  // may lag their samples (look-ahead): the model keys them by nav.time_s
    sb.rates.reserve(b->samples.size());
    for (const ImuSample& s : b->samples) {
      const auto r = sampleRates(s);
      sb.rates.push_back({s.time_s, r.head<3>(), r.tail<3>()});
    }
    session_->append(job, sb);
    if (session_->job() != job) return;  // a stopped session's tail after another source took over
  }
  last_health_ = b->health;
  source_panel_->setHealth(b->health);
  source_panel_->setState(b->health.state);
  if (source_mode_ == Source::Replay) {
    if (!b->samples.empty() && file_end_s_ <= file_start_s_) file_start_s_ = b->samples.front().time_s;
    file_end_s_ = std::max(file_end_s_, b->health.device_time_s);
    source_panel_->setReplaySpan(file_start_s_, file_end_s_);
    source_panel_->setReplayPosition(b->health.device_time_s);
  }
  updateStatus();
  if (b->final) {
    if (follow_job_) {
      reprocessor_->endFollow(follow_job_);
      follow_job_ = 0;
    } else {
      session_->endRun(job);
    }
    if (source_mode_ == Source::Replay) {
      replay_finished_ = true;
      source_panel_->showReplayFinished();
      run_state_ = QStringLiteral("replay finished");
      statusBar()->showMessage(QStringLiteral("replay finished at %1 s: Play starts it again, the seek bar jumps")
                                   .arg(b->health.device_time_s, 0, 'f', 3),
                               8000);
    } else {
      source_mode_ = Source::Offline;
      updateAxesField();
      run_state_ = QStringLiteral("finished");
    }
    if (calibrate_->capturing() && calibrate_->mode() == CalibratePanel::Mode::Live) calibrate_->endOfData();
    updateStatus();
  }
}

void MainWindow::rerunLive(const PipelineOptions& options) {
  last_options_ = options;
  if (source_mode_ == Source::Replay) {
    // Restart the replay with the new settings at its position: the seek re-processes from the start
    // at once, so the solution there is the new settings' uninterrupted run; pause is kept.
    const double t = last_health_.device_time_s;
    const bool paused = last_health_.state == live::LinkState::Paused || replay_finished_;
    live::SessionRequest r;
    r.kind = live::SessionRequest::Kind::Replay;
    r.path = path_.toStdString();
    r.reader = readerOptions();
    r.speed = source_panel_->speed();
    r.pipeline = options;
    startLive(r, Source::Replay);
    if (t > file_start_s_) live_->seek(t);
    if (paused) live_->pause();
    statusBar()->showMessage(QStringLiteral("replay restarted at %1 s with the new settings").arg(t, 0, 'f', 3), 5000);
    return;
  }
  // Serial: re-run the samples so far with the new settings, then follow the stream. The device, its
  // worker pipeline and the recording go on untouched (the run folder keeps the raw samples).
  RunRequest r;
  r.path = live_source_;
  r.options = options;
  r.samples = live_samples_->snapshot();
  r.follow = true;
  follow_job_ = reprocessor_->submit(r);
  run_state_ = QStringLiteral("live, re-run with new settings");
  statusBar()->showMessage(
      QStringLiteral("re-running %1 samples with the new settings; recording goes on").arg(r.samples.size()), 5000);
  updateStatus();
}

}  // namespace sd::ui
