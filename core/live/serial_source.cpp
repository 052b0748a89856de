#include "core/live/serial_source.hpp"

#include <QFileInfo>
#include <QSerialPortInfo>

#include "core/nav/axes_map.hpp"

namespace sd::live {

namespace {
DmuDecoder::Options decoderOptions(const SerialSettings& s) {
  DmuDecoder::Options o;
  o.rate_range_deg_s = s.rate_range_deg_s;
  o.accel_range_g = s.accel_range_g;
  o.negate_accel = s.negate_accel;
  o.nominal_rate_hz = s.nominal_rate_hz;
  o.source_name = s.port.toStdString();
  std::string error;  // a bad SPEC is refused before the source starts (LiveWorker::start)
  if (!s.axes.empty()) o.C_body_sensor = parseAxesSpec(s.axes, error);
  return o;
}

// Quiet time that confirms a one-byte acknowledgement (a packet's bytes arrive within ~5 ms).
constexpr int kAckQuietMs = 30;

bool isLinkError(QSerialPort::SerialPortError e) {
  return e == QSerialPort::ReadError || e == QSerialPort::ResourceError || e == QSerialPort::PermissionError ||
         e == QSerialPort::NotOpenError || e == QSerialPort::WriteError;
}
}  // namespace

SerialSource::SerialSource(SampleSink& sink, const SerialSettings& settings, QObject* parent)
    : QObject(parent),
      sink_(sink),
      settings_(settings),
      port_(this),
      handshake_timer_(this),
      retry_timer_(this),
      silence_timer_(this),
      poll_timer_(this),
      confirm_timer_(this),
      first_packet_timer_(this),
      decoder_(decoderOptions(settings)) {
  origin_ns_ = steadyNowNs();
  handshake_timer_.setSingleShot(true);
  retry_timer_.setSingleShot(true);
  silence_timer_.setSingleShot(true);
  poll_timer_.setSingleShot(true);
  confirm_timer_.setSingleShot(true);
  first_packet_timer_.setSingleShot(true);
  connect(&confirm_timer_, &QTimer::timeout, this, &SerialSource::acceptAcknowledgement);
  connect(&first_packet_timer_, &QTimer::timeout, this, &SerialSource::onNoValidPacket);
  connect(&port_, &QSerialPort::readyRead, this, &SerialSource::onReadyRead);
  connect(&port_, &QSerialPort::errorOccurred, this, &SerialSource::onError);
  connect(&handshake_timer_, &QTimer::timeout, this, &SerialSource::onHandshakeTimeout);
  connect(&retry_timer_, &QTimer::timeout, this, &SerialSource::openAndHandshake);
  connect(&silence_timer_, &QTimer::timeout, this, [this] {
    linkLost(QStringLiteral("no data for %1 ms").arg(settings_.silence_timeout_ms));
  });
  // Polled mode: one 'G' per packet; re-ask if a reply went missing.
  connect(&poll_timer_, &QTimer::timeout, this, [this] {
    if (phase_ == Phase::Streaming) send(dmu::cmd::kGet);
    poll_timer_.start(100);
  });
}

SerialSource::~SerialSource() { stop(); }

double SerialSource::hostNowS() const { return static_cast<double>(steadyNowNs() - origin_ns_) * 1e-9; }

SourceCounters SerialSource::counters() const {
  const auto& d = decoder_.counters();
  SourceCounters c;
  c.bytes = d.bytes;
  c.lost_packets = d.lost_packets;
  c.checksum_failures = d.checksum_failures;
  c.resyncs = d.resyncs;
  c.timestamp_anomalies = d.timestamp_anomalies;
  c.link_losses = link_losses_;
  return c;
}

void SerialSource::start() {
  sink_.onSourceState(LinkState::Connecting);
  openAndHandshake();
}

QString SerialSource::resolvePortLocation() {
  const QString& p = settings_.port;
  QString location = p.contains(QLatin1Char('/')) ? p : QStringLiteral("/dev/") + p;
  if (QFileInfo::exists(location) || serial_number_.isEmpty()) return location;
  // The remembered device may have come back under another name.
  const auto ports = QSerialPortInfo::availablePorts();
  for (const QSerialPortInfo& info : ports) {
    if (info.serialNumber() == serial_number_ &&
        (vid_pid_.isEmpty() || QStringLiteral("%1:%2").arg(info.vendorIdentifier(), 4, 16, QLatin1Char('0'))
                                       .arg(info.productIdentifier(), 4, 16, QLatin1Char('0')) == vid_pid_)) {
      if (info.systemLocation() != location_) {
        sink_.onSourceEvent("device_moved", "device " + serial_number_.toStdString() + " is now at " +
                                                info.systemLocation().toStdString());
      }
      return info.systemLocation();
    }
  }
  return location;
}

void SerialSource::openAndHandshake() {
  location_ = resolvePortLocation();
  port_.setPortName(location_);
  if (!port_.open(QIODevice::ReadWrite)) {
    const QString why = port_.errorString();
    if (!ever_streamed_) {
      fatal(QStringLiteral("%1: cannot open: %2").arg(location_, why));
      return;
    }
    if (!reported_waiting_) {
      reported_waiting_ = true;
      sink_.onSourceEvent("waiting", "cannot open " + location_.toStdString() + " (" + why.toStdString() +
                                         "); retrying every " + std::to_string(settings_.retry_interval_ms) + " ms");
    }
    retry_timer_.start(settings_.retry_interval_ms);
    return;
  }
  port_.setBaudRate(settings_.baud);
  port_.setDataBits(QSerialPort::Data8);
  port_.setParity(QSerialPort::NoParity);
  port_.setStopBits(QSerialPort::OneStop);
  port_.setFlowControl(QSerialPort::NoFlowControl);
  port_.setDataTerminalReady(true);
  port_.clear();
  if (serial_number_.isEmpty()) {
    const QSerialPortInfo info(port_);
    serial_number_ = info.serialNumber();
    if (info.hasVendorIdentifier() && info.hasProductIdentifier()) {
      vid_pid_ = QStringLiteral("%1:%2")
                     .arg(info.vendorIdentifier(), 4, 16, QLatin1Char('0'))
                     .arg(info.productIdentifier(), 4, 16, QLatin1Char('0'));
    }
  }
  phase_ = Phase::Pinging;
  tries_ = 1;
  handshake_bytes_.clear();
  send(dmu::cmd::kReset);
  handshake_timer_.start(settings_.handshake_timeout_ms);
}

void SerialSource::send(char command) {
  if (port_.isOpen()) port_.write(&command, 1);
}

void SerialSource::acceptAcknowledgement() {
  handshake_timer_.stop();
  if (phase_ == Phase::Pinging) {
    phase_ = Phase::SettingMode;
    tries_ = 1;
    handshake_bytes_.clear();
    send(dmu::cmd::kScaled);
    handshake_timer_.start(settings_.handshake_timeout_ms);
    return;
  }
  if (phase_ != Phase::SettingMode) return;
  phase_ = Phase::Streaming;
  if (settings_.polled) {
    send(dmu::cmd::kPolled);
    send(dmu::cmd::kGet);
    poll_timer_.start(100);
  } else {
    send(dmu::cmd::kContinuous);
  }
  sink_.onSourceEvent(ever_streamed_ ? "reconnected" : "streaming",
                      location_.toStdString() + " at " + std::to_string(settings_.baud) + " baud" +
                          (serial_number_.isEmpty() ? "" : ", serial " + serial_number_.toStdString()));
  reported_waiting_ = false;
  sink_.onSourceState(LinkState::Streaming);
  silence_timer_.start(settings_.silence_timeout_ms);
  first_packet_timer_.start(settings_.silence_timeout_ms);
}

void SerialSource::onNoValidPacket() {
  if (phase_ != Phase::Streaming) return;
  const QString reason = QStringLiteral("%1: no valid packet within %2 ms of 'C' at %3 baud (%4 bytes, %5 checksum "
                                        "failures): wrong baud rate, ranges or protocol?")
                             .arg(location_)
                             .arg(settings_.silence_timeout_ms)
                             .arg(settings_.baud)
                             .arg(decoder_.counters().bytes)
                             .arg(decoder_.counters().checksum_failures);
  if (!ever_streamed_) {
    fatal(reason);
  } else {
    linkLost(reason);
  }
}

void SerialSource::onHandshakeTimeout() {
  if (confirm_timer_.isActive()) {  // the acknowledgement is being confirmed: give it its quiet time
    handshake_timer_.start(kAckQuietMs * 2);
    return;
  }
  const bool pinging = phase_ == Phase::Pinging;
  if (!pinging && phase_ != Phase::SettingMode) return;
  const int limit = pinging ? settings_.ping_tries : settings_.mode_tries;
  if (tries_ < limit) {
    ++tries_;
    handshake_bytes_.clear();
    send(pinging ? dmu::cmd::kReset : dmu::cmd::kScaled);
    handshake_timer_.start(settings_.handshake_timeout_ms);
    return;
  }
  const QString what = pinging ? QStringLiteral("no reply 'H' to 'R'") : QStringLiteral("no reply 'C' to 'c'");
  const QString got = handshake_bytes_.isEmpty()
                          ? QStringLiteral("nothing")
                          : QStringLiteral("%1 unexpected bytes").arg(handshake_bytes_.size());
  const QString reason = QStringLiteral("%1: %2 after %3 tries at %4 baud (received %5): wrong baud rate, or not a "
                                        "Crossbow DMU?")
                             .arg(location_, what)
                             .arg(limit)
                             .arg(settings_.baud)
                             .arg(got);
  if (!ever_streamed_) {
    fatal(reason);
    return;
  }
  // Reconnecting: the device may still be booting; close and keep trying.
  port_.close();
  phase_ = Phase::WaitingRetry;
  retry_timer_.start(settings_.retry_interval_ms);
}

void SerialSource::onReadyRead() {
  const QByteArray data = port_.readAll();
  if (data.isEmpty()) return;
  if (phase_ == Phase::Pinging || phase_ == Phase::SettingMode) {
    handshake_bytes_ += data;
    // An acknowledgement is the last byte before silence: a stream being stopped may precede it (its
    // bytes can hold the same letter), and a unit at the wrong baud rate sends noise that never goes
    // quiet. So wait kAckQuietMs after the expected byte; any further byte cancels.
    const char expected = phase_ == Phase::Pinging ? 'H' : 'C';
    if (handshake_bytes_.back() == expected) {
      confirm_timer_.start(kAckQuietMs);
    } else {
      confirm_timer_.stop();
    }
    return;
  }
  if (phase_ != Phase::Streaming) return;
  silence_timer_.start(settings_.silence_timeout_ms);
  const std::int64_t arrival = steadyNowNs();
  const double host = hostNowS();
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.constData());
  const auto n = static_cast<std::size_t>(data.size());
  // A read that returns many packets at once (this thread was busy, the kernel buffered them) must not
  // look like a long gap to the decoder's host-time check: byte j of an n-byte read was on the wire at
  // least (n - 1 - j) byte times (10 bits / baud) before the read. Feed packet-sized pieces with that
  // latest-possible arrival time, never earlier than the previous piece. raw_chunks.csv records the same
  // pieces, so re-decoding the run stays exact.
  const double byte_s = static_cast<double>(dmu::kBitsPerByte) / settings_.baud;
  ImuSample s;
  bool any = false;
  for (std::size_t begin = 0; begin < n; begin += dmu::kPacketSize) {
    const std::size_t len = std::min(dmu::kPacketSize, n - begin);
    const double piece_host = std::max(last_fed_host_s_, host - static_cast<double>(n - begin - len) * byte_s);
    last_fed_host_s_ = piece_host;
    sink_.onRawBytes(bytes + begin, len, piece_host);
    decoder_.feed(bytes + begin, len, piece_host);
    while (decoder_.next(s)) {
      sink_.onSample(s, piece_host, arrival);
      any = true;
    }
  }
  if (any) {
    ever_streamed_ = true;
    first_packet_timer_.stop();
  }
  if (any && settings_.polled) {
    send(dmu::cmd::kGet);
    poll_timer_.start(100);
  }
}

void SerialSource::onError(QSerialPort::SerialPortError error) {
  if (error == QSerialPort::NoError || !isLinkError(error)) return;
  if (phase_ == Phase::Closed || phase_ == Phase::WaitingRetry) return;  // already handled: close once
  if (!ever_streamed_) {
    fatal(QStringLiteral("%1: %2").arg(location_, port_.errorString()));
    return;
  }
  linkLost(port_.errorString());
}

void SerialSource::linkLost(const QString& reason) {
  if (phase_ == Phase::WaitingRetry || phase_ == Phase::Closed) return;
  handshake_timer_.stop();
  silence_timer_.stop();
  poll_timer_.stop();
  confirm_timer_.stop();
  first_packet_timer_.stop();
  phase_ = Phase::WaitingRetry;
  port_.close();  // once; stops the ReadError flood
  decoder_.markGap();
  ++link_losses_;
  sink_.onSourceEvent("link_lost", location_.toStdString() + ": " + reason.toStdString());
  sink_.onSourceState(LinkState::LinkLost);
  retry_timer_.start(settings_.retry_interval_ms);
}

void SerialSource::fatal(const QString& reason) {
  handshake_timer_.stop();
  retry_timer_.stop();
  silence_timer_.stop();
  poll_timer_.stop();
  confirm_timer_.stop();
  first_packet_timer_.stop();
  if (port_.isOpen()) port_.close();
  phase_ = Phase::Closed;
  sink_.onSourceFinished(reason.toStdString());
}

void SerialSource::stop() {
  handshake_timer_.stop();
  retry_timer_.stop();
  silence_timer_.stop();
  poll_timer_.stop();
  confirm_timer_.stop();
  first_packet_timer_.stop();
  if (port_.isOpen()) {
    if (phase_ == Phase::Streaming) {
      send(dmu::cmd::kGet);  // stops a continuous stream
      port_.waitForBytesWritten(100);
    }
    port_.close();
  }
  phase_ = Phase::Closed;
}

}  // namespace sd::live
