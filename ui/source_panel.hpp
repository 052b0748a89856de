#pragma once
// The "Source" dock: where the samples come from. A serial device (port list plus a typed path, since
// pseudo-terminals are not listed; baud; sensor ranges), the bundled emulator, or a replay of the open
// file with play / pause / speed / seek. Always shows the session state and the link health of the
// newest batch. Only widgets and signals: MainWindow turns the signals into LiveController calls.

#include <QWidget>

#include "core/live/live_types.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;

namespace sd::ui {

class ElidedLabel;

class SourcePanel : public QWidget {
  Q_OBJECT
 public:
  explicit SourcePanel(QWidget* parent = nullptr);

  // The serial settings the operator entered (the typed path wins over the list).
  live::SerialSettings serial() const;
  // 1, 2, 5, 10 or 0 (= as fast as possible).
  double speed() const;
  void refreshPorts();

  // The state label: idle / connecting / live / link lost / replay / replay paused.
  void setState(live::LinkState state);
  QString stateText() const;
  // A replay reached the end of the file: "replay finished" until the next state.
  void showReplayFinished();
  void setHealth(const live::LiveHealth& h);
  // Seek bar span and position, device time [s].
  void setReplaySpan(double start_s, double end_s);
  void setReplayPosition(double t_s);
  void setReplayAvailable(bool available);

  QLineEdit* pathEdit() const { return path_; }
  QComboBox* speedBox() const { return speed_; }
  QSlider* seekSlider() const { return seek_; }
  QLabel* healthLabel() const { return health_; }
  QLabel* messageLabel() const;
  QPushButton* connectButton() const { return connect_; }
  QPushButton* disconnectButton() const { return disconnect_; }
  QPushButton* emulatorButton() const { return emulator_; }
  QPushButton* playButton() const { return play_; }
  QPushButton* pauseButton() const { return pause_; }

 Q_SIGNALS:
  void connectRequested();
  void disconnectRequested();
  void emulatorRequested();
  void playRequested();
  void pauseRequested();
  void speedChanged(double speed);
  void seekRequested(double t_s);
  // The state label changed (text and style sheet), for copies elsewhere (the status bar).
  void stateShown(const QString& text, const QString& style);

 private:
  double sliderTime(int v) const;

  QComboBox* ports_;
  QLineEdit* path_;
  QComboBox* baud_;
  QDoubleSpinBox* rate_range_;
  QDoubleSpinBox* accel_range_;
  QPushButton* connect_;
  QPushButton* disconnect_;
  QPushButton* emulator_;
  QPushButton* play_;
  QPushButton* pause_;
  QComboBox* speed_;
  QSlider* seek_;
  QLabel* seek_label_;
  QLabel* state_;
  QLabel* health_;
  ElidedLabel* message_;
  double span_start_s_ = 0.0;
  double span_end_s_ = 0.0;
  live::LinkState state_value_ = live::LinkState::Idle;
};

}  // namespace sd::ui
