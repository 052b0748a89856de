#pragma once
// The "Source" dock: where the samples come from. A device (protocol: Crossbow DMU, text lines or
// VectorNav sentences; link: a serial port, from the list or a typed path since pseudo-terminals are not
// listed, with its baud rate, or a local UDP port; the DMU's sensor ranges; the text mapping: columns
// and sample rate, as for files), the bundled emulator, or a replay of the open file with play / pause /
// speed / seek. Always shows the session state and the link health of the
// newest batch. Only widgets and signals: MainWindow turns the signals into LiveController calls.

#include <QWidget>

#include "core/live/live_types.hpp"

class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;
class QSpinBox;

namespace sd::ui {

class ElidedLabel;

class SourcePanel : public QWidget {
  Q_OBJECT
 public:
  explicit SourcePanel(QWidget* parent = nullptr);

  // The serial settings the operator entered (the typed path wins over the list).
  live::SerialSettings serial() const;
  // True when the protocol is text lines or VectorNav (then text() holds the session settings).
  bool textProtocol() const;
  live::TextSettings text() const;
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
  QComboBox* protocolBox() const { return protocol_; }
  QComboBox* linkBox() const { return link_; }
  QLineEdit* columnsEdit() const { return columns_; }
  QSpinBox* udpPortBox() const { return udp_port_; }
  QDoubleSpinBox* sampleRateBox() const { return sample_rate_; }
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
  void showProtocolRows();

  QComboBox* protocol_;
  QComboBox* link_;
  QSpinBox* udp_port_;
  QLineEdit* columns_;
  QDoubleSpinBox* sample_rate_;
  QFormLayout* device_form_;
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
