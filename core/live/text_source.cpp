#include "core/live/text_source.hpp"

#include <QNetworkDatagram>
#include <cstdio>

namespace sd::live {

namespace {
bool isLinkError(QSerialPort::SerialPortError e) {
  return e == QSerialPort::ReadError || e == QSerialPort::ResourceError || e == QSerialPort::PermissionError ||
         e == QSerialPort::NotOpenError || e == QSerialPort::WriteError;
}
// Bad lines are events in the run: the first ones each, then one in a thousand, so a unit at the wrong
// baud rate cannot flood events.csv (the counters hold the totals).
bool worthAnEvent(std::uint64_t n) { return n <= 20 || n % 1000 == 0; }

std::string jsonText(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}
}  // namespace

TextStreamDecoder::Options textDecoderOptions(const TextSettings& t) {
  TextStreamDecoder::Options o;
  o.protocol = t.protocol == "vectornav" ? TextStreamDecoder::Protocol::VectorNav : TextStreamDecoder::Protocol::Text;
  o.columns = t.columns;
  o.units = {t.time_unit, t.gyro_unit, t.accel_unit};
  o.g_m_s2 = t.g_m_s2;
  o.negate_accel = t.negate_accel;
  o.sample_rate_hz = t.sample_rate_hz;
  o.max_line_bytes = static_cast<std::size_t>(std::max(16, t.max_line_bytes));
  o.datagram_ends_line = t.transport == TextSettings::Transport::Udp;
  o.source_name = textSourceName(t);
  o.axes = t.axes;
  return o;
}

std::string textSourceName(const TextSettings& t) {
  return t.transport == TextSettings::Transport::Udp ? "udp:" + std::to_string(t.udp_port) : t.port.toStdString();
}

TextSource::TextSource(SampleSink& sink, const TextSettings& settings, QObject* parent)
    : QObject(parent),
      sink_(sink),
      settings_(settings),
      retry_timer_(this),
      silence_timer_(this),
      first_row_timer_(this),
      decoder_(textDecoderOptions(settings)) {
  origin_ns_ = steadyNowNs();
  retry_timer_.setSingleShot(true);
  silence_timer_.setSingleShot(true);
  first_row_timer_.setSingleShot(true);
  connect(&retry_timer_, &QTimer::timeout, this, &TextSource::openSerial);
  connect(&silence_timer_, &QTimer::timeout, this, &TextSource::onSilence);
  connect(&first_row_timer_, &QTimer::timeout, this, [this] {
    if (ever_streamed_) return;
    const auto& c = decoder_.counters();
    QString last;
    if (!decoder_.problems().kept().empty()) {
      last = QStringLiteral("; last: ") + QString::fromStdString(decoder_.problems().kept().back().reason);
    }
    fatal(QStringLiteral("%1: no valid %2 within %3 ms of the first byte (%4 bytes, %5 bad lines%6): wrong baud "
                         "rate, columns or protocol?")
              .arg(where(), settings_.protocol == "vectornav" ? QStringLiteral("sentence") : QStringLiteral("row"))
              .arg(settings_.silence_timeout_ms)
              .arg(c.bytes)
              .arg(c.bad_lines)
              .arg(last));
  });
}

TextSource::~TextSource() { stop(); }

double TextSource::hostNowS() const { return static_cast<double>(steadyNowNs() - origin_ns_) * 1e-9; }

QString TextSource::where() const {
  if (settings_.transport == TextSettings::Transport::Udp) return QStringLiteral("UDP port %1").arg(settings_.udp_port);
  return QStringLiteral("%1 at %2 baud").arg(settings_.port).arg(settings_.baud);
}

std::string TextSource::sectionJson() const {
  const auto& c = decoder_.counters();
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.17g", settings_.sample_rate_hz);
  auto n = [](std::uint64_t v) { return std::to_string(v); };
  return "{\"protocol\": " + jsonText(settings_.protocol) + ", \"columns\": " + jsonText(decoder_.mapping()) +
         ", \"columns_from\": " + jsonText(decoder_.mappingSource()) + ", \"operator_columns\": " +
         jsonText(settings_.columns) + ", \"time_unit\": " + jsonText(settings_.time_unit) + ", \"gyro_unit\": " +
         jsonText(settings_.gyro_unit) + ", \"accel_unit\": " + jsonText(settings_.accel_unit) +
         ", \"negate_accel\": " + (settings_.negate_accel ? "true" : "false") + ", \"axes\": " +
         jsonText(settings_.axes.empty() ? "x,y,z" : settings_.axes) + ", \"sample_rate_hz\": " + rate +
         ", \"lines\": " + n(c.lines) + ", \"bad_lines\": " + n(c.bad_lines) + ", \"non_text_lines\": " +
         n(c.non_text_lines) + ", \"overlong_lines\": " + n(c.overlong_lines) + ", \"cut_lines\": " +
         n(c.cut_lines) + ", \"unmapped_lines\": " + n(c.unmapped_lines) + ", \"checksum_failures\": " +
         n(c.checksum_failures) + ", \"time_anomalies\": " + n(c.time_anomalies) + ", \"implausible_lines\": " +
         n(c.implausible_lines) + ", \"header_lines\": " +
         n(c.header_lines) + ", \"lost_samples\": " + n(c.lost_samples) + "}";
}

SourceCounters TextSource::counters() const {
  const auto& d = decoder_.counters();
  SourceCounters c;
  c.bytes = d.bytes;
  c.lost_packets = d.lost_samples;
  c.checksum_failures = d.checksum_failures;
  c.resyncs = d.resyncs;
  c.timestamp_anomalies = d.time_anomalies;
  c.link_losses = link_losses_;
  c.bad_lines = d.bad_lines;
  return c;
}

void TextSource::start() {
  if (!decoder_.ok()) {
    fatal(QString::fromStdString(decoder_.error()));
    return;
  }
  sink_.onSourceState(LinkState::Connecting);
  decoder_.mappingChanged();  // the operator's mapping is in the run from the start (sectionJson)
  if (settings_.transport == TextSettings::Transport::Udp) {
    udp_ = std::make_unique<QUdpSocket>(this);
    connect(udp_.get(), &QUdpSocket::readyRead, this, &TextSource::onDatagrams);
    if (!udp_->bind(QHostAddress::AnyIPv4, settings_.udp_port)) {
      fatal(QStringLiteral("%1: cannot listen: %2").arg(where(), udp_->errorString()));
      return;
    }
    open_ = true;
    sink_.onSourceEvent("listening", "waiting for datagrams on " + where().toStdString());
    return;
  }
  serial_ = std::make_unique<QSerialPort>(this);
  connect(serial_.get(), &QSerialPort::readyRead, this, &TextSource::onSerialReadyRead);
  connect(serial_.get(), &QSerialPort::errorOccurred, this, &TextSource::onSerialError);
  openSerial();
}

void TextSource::openSerial() {
  const QString& p = settings_.port;
  serial_->setPortName(p.contains(QLatin1Char('/')) ? p : QStringLiteral("/dev/") + p);
  if (!serial_->open(QIODevice::ReadWrite)) {
    const QString why = serial_->errorString();
    if (!ever_streamed_) {
      fatal(QStringLiteral("%1: cannot open: %2").arg(where(), why));
      return;
    }
    if (!reported_waiting_) {
      reported_waiting_ = true;
      sink_.onSourceEvent("waiting", "cannot open " + settings_.port.toStdString() + " (" + why.toStdString() +
                                         "); retrying every " + std::to_string(settings_.retry_interval_ms) + " ms");
    }
    retry_timer_.start(settings_.retry_interval_ms);
    return;
  }
  serial_->setBaudRate(settings_.baud);
  serial_->setDataBits(QSerialPort::Data8);
  serial_->setParity(QSerialPort::NoParity);
  serial_->setStopBits(QSerialPort::OneStop);
  serial_->setFlowControl(QSerialPort::NoFlowControl);
  serial_->setDataTerminalReady(true);
  // No clear(): lines a device sent before the port opened are data like any other (a DMU's stale
  // bytes could fake a handshake; a text stream has none).
  open_ = true;
  reported_waiting_ = false;
  if (!ever_streamed_) sink_.onSourceEvent("opened", where().toStdString());
  // A silent serial device is a fault too (unplugged adapter, wrong port); UDP may wait for its sender.
  silence_timer_.start(settings_.silence_timeout_ms);
}

void TextSource::onSerialReadyRead() {
  if (!serial_ || !open_) return;
  const QByteArray data = serial_->readAll();
  if (!data.isEmpty()) consume(data, false);
}

void TextSource::onDatagrams() {
  while (udp_ && udp_->hasPendingDatagrams()) {
    const QNetworkDatagram d = udp_->receiveDatagram();
    if (d.isValid() && !d.data().isEmpty()) consume(d.data(), true);
  }
}

void TextSource::consume(const QByteArray& data, bool datagram) {
  const std::int64_t arrival = steadyNowNs();
  const double host = hostNowS();
  silence_timer_.start(settings_.silence_timeout_ms);
  if (!streaming_) {
    streaming_ = true;
    if (ever_streamed_) {
      sink_.onSourceEvent("reconnected", where().toStdString());
      sink_.onSourceState(LinkState::Streaming);
    } else {
      first_row_timer_.start(settings_.silence_timeout_ms);
    }
  }
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.constData());
  const auto n = static_cast<std::size_t>(data.size());
  sink_.onRawBytes(bytes, n, host);
  decoder_.feed(bytes, n, host);
  if (datagram) decoder_.endDatagram(host);
  ImuSample s;
  bool any = false;
  while (decoder_.next(s)) {
    sink_.onSample(s, host, arrival);
    any = true;
  }
  if (any && !ever_streamed_) {
    ever_streamed_ = true;
    first_row_timer_.stop();
    sink_.onSourceEvent("streaming", where().toStdString() + ", columns " + decoder_.mapping() + " (" +
                                         decoder_.mappingSource() + ")");
    sink_.onSourceState(LinkState::Streaming);
  }
  reportNews();
}

void TextSource::reportNews() {
  const auto& problems = decoder_.problems();
  while (reported_problems_ < problems.count()) {
    ++reported_problems_;
    if (!worthAnEvent(reported_problems_)) continue;
    if (reported_problems_ <= problems.kept().size()) {
      sink_.onSourceEvent("bad_line", problems.kept()[reported_problems_ - 1].message());
    } else {
      sink_.onSourceEvent("bad_line", std::to_string(reported_problems_) + " bad lines so far");
    }
  }
  const auto& warnings = decoder_.warnings();
  for (; reported_warnings_ < warnings.kept().size(); ++reported_warnings_) {
    sink_.onSourceEvent("warning", warnings.kept()[reported_warnings_].message());
  }
  if (decoder_.mappingChanged()) {
    sink_.onSourceEvent("mapping", "columns " + decoder_.mapping() + " (from the " + decoder_.mappingSource() + ")");
  }
}

void TextSource::onSerialError(QSerialPort::SerialPortError error) {
  if (error == QSerialPort::NoError || !isLinkError(error) || !open_) return;
  if (!ever_streamed_) {
    fatal(QStringLiteral("%1: %2").arg(where(), serial_->errorString()));
    return;
  }
  linkLost(serial_->errorString());
}

void TextSource::onSilence() {
  if (!ever_streamed_) {
    if (settings_.transport == TextSettings::Transport::Serial) {
      fatal(QStringLiteral("%1: nothing received within %2 ms (device off, wrong port, or not streaming?)")
                .arg(where())
                .arg(settings_.silence_timeout_ms));
    }
    return;
  }
  linkLost(QStringLiteral("no data for %1 ms").arg(settings_.silence_timeout_ms));
}

void TextSource::linkLost(const QString& reason) {
  silence_timer_.stop();
  const bool was_streaming = streaming_;
  streaming_ = false;
  // Counted once per outage: a reopened port that stays silent is the same outage, retried quietly.
  if (was_streaming) {
    decoder_.markGap();
    ++link_losses_;
    reportNews();
    sink_.onSourceEvent("link_lost", where().toStdString() + ": " + reason.toStdString());
    sink_.onSourceState(LinkState::LinkLost);
  }
  if (serial_ && open_) {
    open_ = false;
    serial_->close();  // once; stops a pseudo-terminal's ReadError flood
    retry_timer_.start(settings_.retry_interval_ms);
  }
}

void TextSource::fatal(const QString& reason) {
  retry_timer_.stop();
  silence_timer_.stop();
  first_row_timer_.stop();
  if (serial_ && serial_->isOpen()) serial_->close();
  if (udp_) udp_->close();
  open_ = false;
  sink_.onSourceFinished(reason.toStdString());
}

void TextSource::stop() {
  retry_timer_.stop();
  silence_timer_.stop();
  first_row_timer_.stop();
  if (serial_ && serial_->isOpen()) serial_->close();
  if (udp_) udp_->close();
  open_ = false;
}

}  // namespace sd::live
