// Fuzzes the live text-line decoder: the first byte picks the protocol, a chunk size, UDP datagram
// framing and a link loss midway; the rest is the byte stream. Whatever arrives, delivered samples
// are in time order with a positive interval and finite values, and every line is either data or
// counted.
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/io/text_stream_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  sd::TextStreamDecoder::Options o;
  const bool vectornav = (data[0] & 0x80) != 0;
  o.protocol = vectornav ? sd::TextStreamDecoder::Protocol::VectorNav : sd::TextStreamDecoder::Protocol::Text;
  o.datagram_ends_line = (data[0] & 0x40) != 0;
  const bool gap = (data[0] & 0x20) != 0;
  const std::size_t chunk = 1 + (data[0] & 0x1F) * 3;
  o.max_line_bytes = 200;
  o.sample_rate_hz = vectornav || (data[0] & 0x01) ? 100.0 : 0.0;
  if (!vectornav && (data[0] & 0x02)) o.columns = "gx [deg/s],gy [deg/s],gz [deg/s],ax [g],ay [g],az [g]";
  sd::TextStreamDecoder d(o);
  if (!d.ok()) return 0;
  double host_s = 0.0, last_time = -std::numeric_limits<double>::infinity();
  sd::ImuSample s;
  std::uint64_t out = 0;
  auto drain = [&] {
    while (d.next(s)) {
      if (!(s.dt_s > 0.0) || !std::isfinite(s.dt_s) || !(s.time_s > last_time)) __builtin_trap();
      if (!s.dtheta_rad.allFinite() || !s.dvel_m_s.allFinite()) __builtin_trap();
      last_time = s.time_s;
      ++out;
    }
  };
  for (std::size_t i = 1; i < size; i += chunk) {
    const std::size_t n = std::min(chunk, size - i);
    d.feed(data + i, n, host_s);
    d.endDatagram(host_s);
    host_s += (data[i] & 0x80) ? 0.7 : 0.003;
    if (gap && i > size / 2 && i <= size / 2 + chunk) d.markGap();
    drain();
  }
  d.finish(host_s);
  drain();
  if (out != d.counters().samples) __builtin_trap();
  for (const auto& p : d.problems().kept()) (void)p.message();
  (void)d.mapping();
  return 0;
}
