// MainWindow, calibration: the Calibrate dock (capture from the live stream or the loaded recording,
// apply, save, load) and the Level / Gyrocompass buttons of the settings panel (core/calib alignment on
// the capture window or the still start).
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QScrollArea>
#include <QSpinBox>
#include <QStatusBar>
#include <cmath>

#include "core/calib/alignment.hpp"
#include "core/nav/units.hpp"
#include "ui/calibrate_panel.hpp"
#include "ui/main_window.hpp"
#include "ui/session_journal.hpp"
#include "ui/settings_panel.hpp"

namespace sd::ui {

void MainWindow::buildCalibrateDock() {
  calibrate_ = new CalibratePanel;
  auto* dock = new QDockWidget(QStringLiteral("Calibrate"), this);
  dock->setObjectName(QStringLiteral("CalibrateDock"));
  auto* scroll = new QScrollArea;
  scroll->setWidget(calibrate_);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  dock->setWidget(scroll);
  dock->setMinimumWidth(350);  // the statistics table's five columns; the tabbed docks share it
  // A third tab beside Settings and Source, so the plots keep their space.
  addDockWidget(Qt::LeftDockWidgetArea, dock);
  tabifyDockWidget(findChild<QDockWidget*>(QStringLiteral("SourceDock")), dock);

  connect(calibrate_, &CalibratePanel::captureRequested, this, &MainWindow::startCapture);
  connect(calibrate_, &CalibratePanel::applyRequested, this, &MainWindow::applyCapture);
  connect(calibrate_, &CalibratePanel::captureFinished, this, [this](bool done) {
    if (done) {
      if (const auto o = panel_->options()) {
        const CaptureBiases b = biasesFromCapture(calibrate_->capture()->result, o->initial);
        calibrate_->setBiases(b);
        journal_writer_->noteCapture(calibrate_->capture()->result, b);
      }
    }
    statusBar()->showMessage(QStringLiteral("calibrate: ") + calibrate_->message(), 8000);
  });
  connect(calibrate_, &CalibratePanel::saveRequested, this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, QStringLiteral("Save bias capture"), defaultCapturePath(),
                                                   QStringLiteral("JSON (*.json);;CSV table (*.csv)"));
    QString error;
    if (!p.isEmpty() && !saveCapture(p, error)) reportError(QStringLiteral("calibrate: ") + error);
  });
  connect(calibrate_, &CalibratePanel::loadRequested, this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, QStringLiteral("Load bias capture"),
                                                   QFileInfo(defaultCapturePath()).path(), QStringLiteral("JSON (*.json)"));
    QString error;
    if (!p.isEmpty() && !loadCapture(p, error)) reportError(QStringLiteral("calibrate: ") + error);
  });
  connect(panel_, &SettingsPanel::levelRequested, this, [this] { alignFromStill(false); });
  connect(panel_, &SettingsPanel::gyrocompassRequested, this, [this] { alignFromStill(true); });
}

void MainWindow::showCalibrateDock() {
  if (auto* dock = findChild<QDockWidget*>(QStringLiteral("CalibrateDock"))) dock->raise();
}

void MainWindow::startCapture() {
  if (calibrate_->capturing()) return;
  const auto options = panel_->options();
  if (!options) {
    reportError(QStringLiteral("calibrate: fix the settings first (") + panel_->invalidReason() + QStringLiteral(")"));
    return;
  }
  CaptureSettings s;
  s.samples = calibrate_->samplesWanted();
  s.window = panel_->windowBox()->value();
  s.gyro_var_threshold_rad2_s2 = panel_->gyroVarThreshold_rad2_s2();
  s.accel_var_threshold_m2_s4 = panel_->accelVarThreshold_m2_s4();
  const CalibratePanel::Mode mode = calibrate_->mode();
  if (mode == CalibratePanel::Mode::Live) {
    if (source_mode_ == Source::Offline) {
      reportError(QStringLiteral("calibrate: no live session (Source: Connect, Start emulator or Play), or capture "
                                 "from the recording"));
      return;
    }
    calibrate_->begin(s);  // onLiveBatch feeds it from now on
    return;
  }
  const SharedSamples samples = sessionSamples();
  if (samples.empty()) {
    reportError(QStringLiteral("calibrate: no recording loaded (File > Open) and no live samples"));
    return;
  }
  std::size_t begin = 0, end = samples.size();
  if (mode == CalibratePanel::Mode::Range) std::tie(begin, end) = indexRange(samples.span(), calibrate_->rangeFrom_s(), calibrate_->rangeTo_s());
  calibrate_->begin(s);
  // Synchronous: the detector and the running sums cost ~0.1 us a sample, an hour's file ~0.1 s.
  calibrate_->feed(samples.data() + begin, end - begin);
  calibrate_->endOfData();  // no-op when the capture completed or aborted
}

void MainWindow::feedCapture(const ImuSample* first, std::size_t count) {
  if (calibrate_->capturing() && calibrate_->mode() == CalibratePanel::Mode::Live) calibrate_->feed(first, count);
}

void MainWindow::applyCapture() {
  const auto& c = calibrate_->capture();
  const auto options = panel_->options();
  if (!c || !options) return;
  // With the attitude entered now (the operator may have levelled since the capture).
  const CaptureBiases b = biasesFromCapture(c->result, options->initial);
  calibrate_->setBiases(b);
  panel_->setCalibration(calibrate_->applyGyro() ? b.gyro_rad_s : Eigen::Vector3d::Zero(),
                         calibrate_->applyAccel() ? b.accel_m_s2 : Eigen::Vector3d::Zero());
  journal_writer_->noteSettings();  // at once, not after the re-run's pause
  statusBar()->showMessage(QStringLiteral("calibration applied: re-running"), 4000);
}

QString MainWindow::defaultCapturePath() const {
  if (!last_run_dir_.isEmpty() && live_samples_shown_)
    return last_run_dir_ + QStringLiteral("/bias_capture.json");
  if (!path_.isEmpty()) {
    const QFileInfo fi(path_);
    return fi.isDir() ? path_ + QStringLiteral("/bias_capture.json")
                      : fi.path() + QLatin1Char('/') + fi.completeBaseName() + QStringLiteral("_bias.json");
  }
  return QStringLiteral("bias_capture.json");
}

bool MainWindow::saveCapture(const QString& path, QString& error) {
  auto c = calibrate_->capture();
  if (!c) {
    error = QStringLiteral("no capture to save");
    return false;
  }
  c->source = live_source_.isEmpty() || source_mode_ == Source::Offline ? path_ : live_source_;
  if (!::sd::ui::saveCapture(path, *c, error)) return false;
  statusBar()->showMessage(QStringLiteral("bias capture saved to ") + path, 5000);
  return true;
}

bool MainWindow::loadCapture(const QString& path, QString& error) {
  const auto f = ::sd::ui::loadCapture(path, error);
  if (!f) return false;
  calibrate_->setCapture(*f);
  statusBar()->showMessage(QStringLiteral("bias capture loaded from ") + path, 5000);
  return true;
}

bool MainWindow::alignFromStill(bool gyrocompass) {
  const auto options = panel_->options();
  const SharedSamples samples = sessionSamples();
  if (!options || samples.empty()) {
    panel_->setAlignmentMessage(options ? QStringLiteral("no samples: open a recording or connect first")
                                        : QStringLiteral("fix the settings first"),
                                true);
    return false;
  }
  // The capture window when there is one inside these samples, else the still start.
  std::size_t begin = 0, end = 0;
  QString where;
  if (const auto& c = calibrate_->capture(); c && c->result.samples > 0) {
    std::tie(begin, end) = indexRange(samples.span(), c->result.t0_s, c->result.t1_s);
    where = QStringLiteral("capture window %1 .. %2 s").arg(c->result.t0_s, 0, 'f', 2).arg(c->result.t1_s, 0, 'f', 2);
  }
  if (end <= begin + 1) {
    const double t0 = samples.front().time_s - samples.front().dt_s;
    std::tie(begin, end) = indexRange(samples.span(), t0, t0 + options->rest_capture_s);
    where = QStringLiteral("still start %1 .. %2 s").arg(t0, 0, 'f', 2).arg(t0 + options->rest_capture_s, 0, 'f', 2);
  }
  const EulerAngles now = eulerFromDcm(options->initial.C_n_b);
  AlignmentOptions ao;
  ao.lat_rad = options->initial.lat_rad;
  ao.height_m = options->initial.height_m;
  ao.user_yaw_rad = now.yaw_rad;
  ao.gyrocompass = gyrocompass;
  const AlignmentResult r = alignWindow(samples.span(), begin, end, ao);
  const QString verdict = QString::fromStdString(r.verdict);
  if (!r.level_ok) {
    panel_->setAlignmentMessage(where + QStringLiteral(": ") + verdict, true);
    return false;
  }
  const double yaw_deg = units::radToDeg(r.gyrocompass_used ? r.euler.yaw_rad : now.yaw_rad);
  panel_->setInitialAttitude(units::radToDeg(r.euler.roll_rad), units::radToDeg(r.euler.pitch_rad), yaw_deg);
  panel_->setAlignmentMessage(QStringLiteral("%1, %2 samples: %3 (tilt 1-sigma %4 deg)")
                                  .arg(where)
                                  .arg(r.samples)
                                  .arg(verdict)
                                  .arg(units::radToDeg(r.tilt_sigma_rad), 0, 'g', 2),
                              gyrocompass && !r.gyrocompass_used);
  return true;
}

}  // namespace sd::ui
