#include "ui/source_panel.hpp"

#include "ui/elided_label.hpp"
#include "ui/window_terms.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSerialPortInfo>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace sd::ui {

namespace {
constexpr int kSeekSteps = 1000;
}

SourcePanel::SourcePanel(QWidget* parent) : QWidget(parent) {
  auto* top = new QVBoxLayout(this);
  top->setContentsMargins(4, 4, 4, 4);

  state_ = new QLabel;
  state_->setObjectName(QStringLiteral("SourceState"));
  state_->setAlignment(Qt::AlignCenter);
  top->addWidget(state_);

  auto* dev = new QGroupBox(QStringLiteral("Device"));
  auto* form = new QFormLayout(dev);
  device_form_ = form;
  protocol_ = new QComboBox;
  protocol_->addItem(QStringLiteral("Crossbow DMU"), QStringLiteral("dmu"));
  protocol_->addItem(QStringLiteral("Text lines"), QStringLiteral("text"));
  protocol_->addItem(QStringLiteral("VectorNav ($VNIMU, $VNYMR)"), QStringLiteral("vectornav"));
  protocol_->setToolTip(QStringLiteral("Text lines: numbers under a header the device sends, or named by "
                                       "Columns, as for files (docs/formats.md)"));
  form->addRow(QStringLiteral("Protocol"), protocol_);
  link_ = new QComboBox;
  link_->addItem(QStringLiteral("Serial port"));
  link_->addItem(QStringLiteral("UDP port"));
  form->addRow(QStringLiteral("Link"), link_);
  udp_port_ = new QSpinBox;
  udp_port_->setRange(1, 65535);
  udp_port_->setValue(5005);
  udp_port_->setToolTip(QStringLiteral("the local UDP port the device sends its lines to"));
  form->addRow(QStringLiteral("UDP port"), udp_port_);
  columns_ = new QLineEdit;
  columns_->setPlaceholderText(QStringLiteral("from the device's header line"));
  columns_->setToolTip(QStringLiteral("comma-separated names with units, e.g. t_ms,gx [deg/s],gy [deg/s],gz "
                                      "[deg/s],ax [g],ay [g],az [g]"));
  form->addRow(QStringLiteral("Columns"), columns_);
  sample_rate_ = new QDoubleSpinBox;
  sample_rate_->setRange(0.0, 10000.0);
  sample_rate_->setDecimals(1);
  sample_rate_->setSuffix(QStringLiteral(" Hz"));
  sample_rate_->setSpecialValueText(QStringLiteral("from the time column"));
  sample_rate_->setToolTip(QStringLiteral("times rows without a time column; VectorNav: the unit's output rate"));
  form->addRow(QStringLiteral("Sample rate"), sample_rate_);
  ports_ = new QComboBox;
  auto* refresh = new QPushButton(QStringLiteral("Rescan"));
  auto* port_row = new QHBoxLayout;
  port_row->addWidget(ports_, 1);
  port_row->addWidget(refresh);
  form->addRow(QStringLiteral("Port"), port_row);
  path_ = new QLineEdit;
  path_->setPlaceholderText(QStringLiteral("/dev/ttyUSB0 or a pty path"));
  form->addRow(QStringLiteral("Path"), path_);
  baud_ = new QComboBox;
  for (int b : {9600, 38400, 57600, 115200, 230400, 460800, 921600}) baud_->addItem(QString::number(b), b);
  baud_->setCurrentIndex(1);
  form->addRow(QStringLiteral("Baud"), baud_);
  rate_range_ = new QDoubleSpinBox;
  rate_range_->setRange(1.0, 2000.0);
  rate_range_->setValue(100.0);
  rate_range_->setSuffix(QStringLiteral(" deg/s"));
  form->addRow(QStringLiteral("Rate range"), rate_range_);
  accel_range_ = new QDoubleSpinBox;
  accel_range_->setRange(0.5, 50.0);
  accel_range_->setValue(2.0);
  accel_range_->setSuffix(QStringLiteral(" g"));
  form->addRow(QStringLiteral("Accel range"), accel_range_);
  connect_ = new QPushButton(QStringLiteral("Connect"));
  disconnect_ = new QPushButton(QStringLiteral("Disconnect"));
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(connect_);
  buttons->addWidget(disconnect_);
  form->addRow(buttons);
  emulator_ = new QPushButton(QStringLiteral("Start emulator"));
  emulator_->setToolTip(QStringLiteral("plays the open file (or the bundled demo run) in a loop through a "
                                      "simulated DMU on a pseudo-terminal, and connects to it"));
  form->addRow(emulator_);
  top->addWidget(dev);

  auto* rep = new QGroupBox(QStringLiteral("Replay of the open file"));
  auto* rl = new QVBoxLayout(rep);
  play_ = new QPushButton(QStringLiteral("Play"));
  pause_ = new QPushButton(QStringLiteral("Pause"));
  speed_ = new QComboBox;
  for (const auto& [label, s] : {std::pair{"1x", 1.0}, {"2x", 2.0}, {"5x", 5.0}, {"10x", 10.0}, {"max", 0.0}})
    speed_->addItem(QString::fromLatin1(label), s);
  auto* row = new QHBoxLayout;
  row->addWidget(play_);
  row->addWidget(pause_);
  row->addWidget(speed_);
  rl->addLayout(row);
  seek_ = new QSlider(Qt::Horizontal);
  seek_->setRange(0, kSeekSteps);
  seek_label_ = new QLabel(QStringLiteral("0.0 s"));
  seek_label_->setMinimumWidth(60);
  auto* srow = new QHBoxLayout;
  srow->addWidget(seek_, 1);
  srow->addWidget(seek_label_);
  rl->addLayout(srow);
  top->addWidget(rep);

  auto* hb = new QGroupBox(QStringLiteral("Link health"));
  auto* hl = new QVBoxLayout(hb);
  health_ = new QLabel;
  health_->setObjectName(QStringLiteral("SourceHealth"));
  health_->setTextFormat(Qt::RichText);
  hl->addWidget(health_);
  message_ = new ElidedLabel;
  message_->setObjectName(QStringLiteral("SourceMessage"));
  hl->addWidget(message_);
  top->addWidget(hb);
  top->addStretch(1);

  connect(refresh, &QPushButton::clicked, this, &SourcePanel::refreshPorts);
  connect(ports_, &QComboBox::activated, this,
          [this](int i) { path_->setText(ports_->itemData(i).toString()); });
  connect(connect_, &QPushButton::clicked, this, &SourcePanel::connectRequested);
  connect(disconnect_, &QPushButton::clicked, this, &SourcePanel::disconnectRequested);
  connect(emulator_, &QPushButton::clicked, this, &SourcePanel::emulatorRequested);
  connect(play_, &QPushButton::clicked, this, &SourcePanel::playRequested);
  connect(pause_, &QPushButton::clicked, this, &SourcePanel::pauseRequested);
  connect(speed_, &QComboBox::currentIndexChanged, this, [this] { Q_EMIT speedChanged(speed()); });
  // A drag seeks once, at release; clicks and keys seek at once.
  connect(seek_, &QSlider::sliderReleased, this,
          [this] { Q_EMIT seekRequested(sliderTime(seek_->value())); });
  connect(seek_, &QSlider::valueChanged, this, [this](int v) {
    seek_label_->setText(QStringLiteral("%1 s").arg(sliderTime(v), 0, 'f', 1));
    if (!seek_->isSliderDown()) Q_EMIT seekRequested(sliderTime(v));
  });

  connect(protocol_, &QComboBox::currentIndexChanged, this, [this] {
    // Each protocol's usual speed: the DMU's fixed 38400, text devices 115200 (the VectorNav default).
    baud_->setCurrentIndex(baud_->findData(protocol_->currentData() == QStringLiteral("dmu") ? 38400 : 115200));
    showProtocolRows();
  });
  connect(link_, &QComboBox::currentIndexChanged, this, &SourcePanel::showProtocolRows);

  refreshPorts();
  showProtocolRows();
  setState(live::LinkState::Idle);
  setHealth(live::LiveHealth{});
  setReplayAvailable(false);
}

void SourcePanel::refreshPorts() {
  const QString keep = path_->text();
  ports_->clear();
  for (const QSerialPortInfo& p : QSerialPortInfo::availablePorts()) {
    const QString desc = p.description().isEmpty() ? QString() : QStringLiteral(" (%1)").arg(p.description());
    ports_->addItem(p.portName() + desc, p.systemLocation());
  }
  if (ports_->count() == 0) ports_->addItem(QStringLiteral("no serial ports found"), QString());
  if (keep.isEmpty() && !ports_->itemData(0).toString().isEmpty())
    path_->setText(ports_->itemData(0).toString());
}

live::SerialSettings SourcePanel::serial() const {
  live::SerialSettings s;
  s.port = path_->text().trimmed();
  if (s.port.isEmpty()) s.port = ports_->currentData().toString();
  s.baud = baud_->currentData().toInt();
  s.rate_range_deg_s = rate_range_->value();
  s.accel_range_g = accel_range_->value();
  return s;
}

bool SourcePanel::textProtocol() const { return protocol_->currentData() != QStringLiteral("dmu"); }

live::TextSettings SourcePanel::text() const {
  live::TextSettings t;
  t.protocol = protocol_->currentData().toString().toStdString();
  t.transport = link_->currentIndex() == 1 ? live::TextSettings::Transport::Udp : live::TextSettings::Transport::Serial;
  t.port = serial().port;
  t.baud = baud_->currentData().toInt();
  t.udp_port = static_cast<quint16>(udp_port_->value());
  t.columns = columns_->text().trimmed().toStdString();
  t.sample_rate_hz = sample_rate_->value();
  return t;
}

void SourcePanel::showProtocolRows() {
  const bool text = textProtocol();
  const bool udp = text && link_->currentIndex() == 1;
  const bool vectornav = protocol_->currentData() == QStringLiteral("vectornav");
  if (!text && link_->currentIndex() != 0) link_->setCurrentIndex(0);  // a DMU speaks serial only
  device_form_->setRowVisible(link_, text);
  device_form_->setRowVisible(udp_port_, udp);
  device_form_->setRowVisible(columns_, text && !vectornav);
  device_form_->setRowVisible(sample_rate_, text);
  device_form_->setRowVisible(path_, !udp);
  device_form_->setRowVisible(baud_, !udp);
  device_form_->setRowVisible(rate_range_, !text);
  device_form_->setRowVisible(accel_range_, !text);
  for (int i = 0; i < device_form_->rowCount(); ++i) {
    // The port list row is a layout, not a widget: hide it with the path.
    QLayoutItem* field = device_form_->itemAt(i, QFormLayout::FieldRole);
    if (field && field->layout() && field->layout()->indexOf(ports_) >= 0) device_form_->setRowVisible(i, !udp);
  }
}

double SourcePanel::speed() const {
  return speed_->currentData().toDouble();
}

void SourcePanel::setState(live::LinkState state) {
  state_value_ = state;
  using live::LinkState;
  QString text, colour;
  switch (state) {
    case LinkState::Idle:
    case LinkState::Finished:
      text = QStringLiteral("idle");
      colour = QStringLiteral("#888888");
      break;
    case LinkState::Connecting:
      text = QStringLiteral("connecting");
      colour = QStringLiteral("#c08000");
      break;
    case LinkState::Streaming:
      text = QStringLiteral("live");
      colour = QStringLiteral("#2a9d3a");
      break;
    case LinkState::LinkLost:
      text = QStringLiteral("link lost");
      colour = QStringLiteral("#d63c32");
      break;
    case LinkState::Replaying:
      text = QStringLiteral("replay");
      colour = QStringLiteral("#286edc");
      break;
    case LinkState::Paused:
      text = QStringLiteral("replay paused");
      colour = QStringLiteral("#286edc");
      break;
  }
  const QString style =
      QStringLiteral("font-weight: bold; padding: 1px 8px; color: white; background: %1;").arg(colour);
  state_->setText(text);
  state_->setStyleSheet(style);
  Q_EMIT stateShown(text, style);
  const bool serial_session =
      state == LinkState::Connecting || state == LinkState::Streaming || state == LinkState::LinkLost;
  disconnect_->setEnabled(serial_session);
  connect_->setEnabled(!serial_session);
}

void SourcePanel::showReplayFinished() {
  setState(live::LinkState::Finished);
  const QString style = QStringLiteral("font-weight: bold; padding: 1px 8px; color: white; background: #5a6b80;");
  state_->setText(QStringLiteral("replay finished"));
  state_->setStyleSheet(style);
  Q_EMIT stateShown(state_->text(), style);
}

QString SourcePanel::stateText() const {
  return state_->text();
}

QLabel* SourcePanel::messageLabel() const { return message_; }

void SourcePanel::setHealth(const live::LiveHealth& h) {
  auto row = [](const QString& k, const QString& v) {
    return QStringLiteral("<tr><td>%1</td><td align=right>&nbsp;&nbsp;%2</td></tr>").arg(k, v);
  };
  // "-" until a session has produced something to count: a 0 before Connect would read as a measurement.
  const bool none = h.samples == 0 && h.bytes == 0 &&
                    (h.state == live::LinkState::Idle || h.state == live::LinkState::Connecting);
  auto count = [none](std::uint64_t v) { return none ? QStringLiteral("-") : QString::number(v); };
  QString t = QStringLiteral("<table width=\"100%\" cellspacing=0 cellpadding=1>");
  t += row(QStringLiteral("rate (measured / nominal)"),
           none || h.samples == 0 ? QStringLiteral("- / %1").arg(h.nominal_rate_hz > 0.0 ? QString::number(h.nominal_rate_hz, 'f', 0) + QStringLiteral(" Hz") : QStringLiteral("-"))
                                  : QStringLiteral("%1 / %2 Hz").arg(h.measured_rate_hz, 0, 'f', 1).arg(h.nominal_rate_hz, 0, 'f', 0));
  t += row(QStringLiteral("samples"), count(h.samples));
  t += row(QStringLiteral("lost packets"), count(h.lost_packets));
  t += row(QStringLiteral("checksum failures"), count(h.checksum_failures));
  t += row(QStringLiteral("resyncs"), count(h.resyncs));
  t += row(QStringLiteral("timestamp anomalies"), count(h.timestamp_anomalies));
  t += row(QStringLiteral("link losses"), count(h.link_losses));
  t += row(QStringLiteral("bad lines"), count(h.bad_lines));
  t += row(QStringLiteral("gaps"), count(h.gaps));
  t += QStringLiteral("</table>");
  health_->setText(t);
  // The last event on one elided line (the whole text in its tooltip): a long link-lost message must
  // not widen the dock and push Disconnect and the counters out of view.
  message_->setText(QString::fromStdString(h.message));
}

void SourcePanel::setReplaySpan(double start_s, double end_s) {
  span_start_s_ = start_s;
  span_end_s_ = std::max(start_s, end_s);
}

void SourcePanel::setReplayPosition(double t_s) {
  if (seek_->isSliderDown()) return;
  const double span = span_end_s_ - span_start_s_;
  const double f = span > 0.0 ? std::clamp((t_s - span_start_s_) / span, 0.0, 1.0) : 0.0;
  const QSignalBlocker block(seek_);
  seek_->setValue(static_cast<int>(std::lround(f * kSeekSteps)));
  seek_label_->setText(QStringLiteral("%1 s").arg(t_s, 0, 'f', 1));
}

void SourcePanel::setReplayAvailable(bool available) {
  play_->setEnabled(available);
  pause_->setEnabled(available);
  seek_->setEnabled(available);
}

double SourcePanel::sliderTime(int v) const {
  return span_start_s_ + (span_end_s_ - span_start_s_) * static_cast<double>(v) / kSeekSteps;
}

}  // namespace sd::ui
