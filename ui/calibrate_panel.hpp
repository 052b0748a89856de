#pragma once
// The "Calibrate" dock: capture the stationary bias window (progress bar, live per-axis window variance
// against the thresholds, abort on motion), review mean / min / max / standard error per axis (deg/s
// and m/s^2, biases in deg/s and mg), apply the biases to the pipeline, save and reload the capture.
// Widgets and one CaptureRun; MainWindow supplies the samples (live batches, or the loaded recording)
// and turns Apply into the pipeline's calibration.

#include <QWidget>
#include <memory>
#include <optional>

#include "ui/calibration.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace sd::ui {

class CalibratePanel : public QWidget {
  Q_OBJECT
 public:
  // Where the samples come from: the live stream from now on, the recording's first still window,
  // or a chosen time range of the recording (every sample in it must be still).
  enum class Mode { Live, FirstStill, Range };
  explicit CalibratePanel(QWidget* parent = nullptr);

  Mode mode() const;
  void setMode(Mode m);
  double rangeFrom_s() const;
  double rangeTo_s() const;
  void setRange(double from_s, double to_s);
  std::size_t samplesWanted() const;

  // Starts a capture (clears the tables); feed samples; the panel shows progress and stops itself.
  void begin(const CaptureSettings& settings);
  void feed(const ImuSample* first, std::size_t count);
  // Ends a capture that ran out of samples (range or recording ended first).
  void endOfData();
  void abort(const QString& why);
  bool capturing() const { return run_ && !run_->finished(); }
  const CaptureRun* run() const { return run_.get(); }
  // The last completed capture (or a loaded one).
  const std::optional<CaptureFile>& capture() const { return capture_; }
  void setCapture(const CaptureFile& f);
  // The biases the capture implies (shown in the table, used by Apply).
  void setBiases(const CaptureBiases& b);
  QString message() const;

  bool applyGyro() const;
  bool applyAccel() const;

  QPushButton* captureButton() const { return capture_button_; }
  QPushButton* abortButton() const { return abort_button_; }
  QPushButton* applyButton() const { return apply_; }
  QPushButton* saveButton() const { return save_; }
  QPushButton* loadButton() const { return load_; }
  QProgressBar* progressBar() const { return progress_; }
  QTableWidget* varianceTable() const { return variance_; }
  QTableWidget* resultTable() const { return result_; }
  QComboBox* modeBox() const { return mode_; }
  QSpinBox* samplesBox() const { return samples_; }
  QCheckBox* applyAccelBox() const { return apply_accel_; }

 Q_SIGNALS:
  void captureRequested();
  void applyRequested();
  void saveRequested();
  void loadRequested();
  // A capture ended (done: true; aborted or short: false).
  void captureFinished(bool done);

 private:
  void showVariance();
  void showResult();
  void setMessage(const QString& text, bool error);
  void finish(bool done);

  QComboBox* mode_;
  QDoubleSpinBox *from_, *to_;
  QSpinBox* samples_;
  QPushButton *capture_button_, *abort_button_, *apply_, *save_, *load_;
  QCheckBox *apply_gyro_, *apply_accel_;
  QProgressBar* progress_;
  QLabel* message_;
  QTableWidget* variance_;
  QTableWidget* result_;
  std::unique_ptr<CaptureRun> run_;
  std::optional<CaptureFile> capture_;
};

}  // namespace sd::ui
