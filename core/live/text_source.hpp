#pragma once
// The text-line source: a device that prints lines of numbers (or VectorNav sentences) over a serial
// port (QSerialPort) or to a local UDP port (QUdpSocket). Created and used on the worker thread only.
// Bytes go to the recorder exactly as read (raw.bin; one raw_chunks.csv row per read or datagram) and
// to TextStreamDecoder, which owns the line rules, the column mapping (the file readers') and the
// counting of bad lines (core/io/text_stream_decoder.hpp).
//
// No handshake: the link is up when the port opens (serial) or the socket is bound (UDP). The first
// connection fails clearly when no valid row arrives within silence_timeout_ms of the first byte
// (wrong baud rate, mapping or protocol) or, on a serial port, when nothing arrives at all. Once rows
// have arrived, port errors or silence are link loss: the decoder drops the cut line and marks a gap,
// the serial port is closed once and reopened every retry_interval_ms (the UDP socket stays bound and
// the next datagram resumes the stream), exactly as the DMU source does.

#include <QByteArray>
#include <QObject>
#include <QSerialPort>
#include <QTimer>
#include <QUdpSocket>
#include <memory>

#include "core/io/text_stream_decoder.hpp"
#include "core/live/sample_sink.hpp"

namespace sd::live {

// The decoder options a session's TextSettings mean (also used by `strapdown record` to check them
// before it starts).
TextStreamDecoder::Options textDecoderOptions(const TextSettings& t);
// "udp:PORT" or the serial port: the source name in messages and in the run.
std::string textSourceName(const TextSettings& t);

class TextSource : public QObject {
  Q_OBJECT
 public:
  TextSource(SampleSink& sink, const TextSettings& settings, QObject* parent = nullptr);
  ~TextSource() override;

  void setHostOrigin(std::int64_t origin_ns) { origin_ns_ = origin_ns; }
  void start();
  void stop();
  SourceCounters counters() const;
  // The run.json section "text_source": protocol, the mapping in use and where it came from, the
  // operator's options, and the line counters.
  std::string sectionJson() const;

 private:
  void openSerial();
  void onSerialReadyRead();
  void onSerialError(QSerialPort::SerialPortError error);
  void onDatagrams();
  void consume(const QByteArray& data, bool datagram);
  void onSilence();
  void linkLost(const QString& reason);
  void fatal(const QString& reason);
  void reportNews();
  double hostNowS() const;
  QString where() const;

  SampleSink& sink_;
  TextSettings settings_;
  std::unique_ptr<QSerialPort> serial_;
  std::unique_ptr<QUdpSocket> udp_;
  QTimer retry_timer_, silence_timer_, first_row_timer_;
  TextStreamDecoder decoder_;
  bool open_ = false;
  bool streaming_ = false;      // bytes flowing since the last (re)connection
  bool ever_streamed_ = false;  // a valid row arrived at least once in this session
  bool reported_waiting_ = false;
  std::uint64_t link_losses_ = 0;
  std::uint64_t reported_problems_ = 0, reported_warnings_ = 0;
  std::int64_t origin_ns_ = 0;
};

}  // namespace sd::live
