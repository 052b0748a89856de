#pragma once
// strapdown emulate --protocol text | vectornav: a device that streams lines, fed from any supported
// file, on a pseudo-terminal (like a USB serial adapter) or to a UDP port. Text: a header line
// (time_s, rates in rad/s, specific force in m/s^2, temperature in C), then one row per sample.
// VectorNav: $VNIMU sentences with their 8-bit checksum; the input has no magnetometer or barometer,
// so those fields are sent as 0 (the readers ignore them). Test options inject what real links do:
// garbage lines (non-UTF-8 noise), lines cut short, any line ending.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <cstdio>
#include <random>
#include <string>

#include "core/io/reader_factory.hpp"
#include "core/io/vectornav.hpp"

namespace sd::cli::emulate_text {

struct Options {
  bool vectornav = false;
  bool header = true;        // text: send the header line first (and after each --loop restart)
  std::string line_end;      // "\n" (text) or "\r\n" (vectornav) unless given
  long garbage_every = 0;    // after every Nth line, one line of noise
  long cut_every = 0;        // every Nth data line is sent cut in half (that sample is lost)
  bool loop = false;
  double max_seconds = 0.0;
  double start_after_s = 0.0;  // silence before the first line (a device booting; lets the host open first)
  double wire_byte_s = 0.0;  // pty: 10 bits / baud a byte; 0 for UDP
};

struct Stats {
  std::uint64_t lines = 0, samples = 0, garbage = 0, cut = 0, dropped_bytes = 0;
};

// The text of one sample as a line (without its end).
inline std::string sampleLine(const ImuSample& s, bool vectornav) {
  const Eigen::Vector3d gyro = s.has(sample_flags::kHasRates) || s.dt_s <= 0.0 ? s.gyro_rad_s : s.dtheta_rad / s.dt_s;
  const Eigen::Vector3d accel = s.has(sample_flags::kHasRates) || s.dt_s <= 0.0 ? s.accel_m_s2 : s.dvel_m_s / s.dt_s;
  const double temp = std::isnan(s.temperature_c) ? 20.0 : s.temperature_c;
  if (vectornav) {
    std::string l = vectornav::formatImu(Eigen::Vector3d::Zero(), accel, gyro, temp, 0.0);
    return l.substr(0, l.size() - 2);
  }
  char buf[320];
  std::snprintf(buf, sizeof buf, "%.9f,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.3f", s.time_s, gyro.x(), gyro.y(),
                gyro.z(), accel.x(), accel.y(), accel.z(), temp);
  return buf;
}

inline constexpr const char* kHeader =
    "time_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,temperature_c";

// Streams the input to `send` (which returns false when the link drops bytes) at the file's pace.
template <class Send>
int run(const std::string& input, const ReaderOptions& ro, const Options& o, const std::atomic<bool>& stop,
        Send&& send, Stats& st, std::string& error) {
  using Clock = std::chrono::steady_clock;
  const std::string eol = !o.line_end.empty() ? o.line_end : (o.vectornav ? "\r\n" : "\n");
  std::mt19937 rng(17);
  for (double waited = 0.0; waited < o.start_after_s && !stop; waited += 0.01) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto start = Clock::now();
  auto next_due = start;
  double offset_s = 0.0, last_end_s = 0.0;
  for (bool first_pass = true; first_pass || o.loop; first_pass = false) {
    auto reader = openReader(input, ro, error);
    if (!reader) return 1;
    if (!o.vectornav && o.header) send(std::string(kHeader) + eol);
    ImuSample s;
    double start_s = 0.0;
    bool first = true;
    std::uint64_t in_pass = 0;
    while (!stop && reader->next(s)) {
      if (o.max_seconds > 0 && Clock::now() - start >= std::chrono::duration<double>(o.max_seconds)) return 0;
      if (first) {
        start_s = s.time_s - s.dt_s;
        first = false;
      }
      ++in_pass;
      ImuSample out = s;
      out.time_s = offset_s + (s.time_s - start_s);  // a loop continues the device's clock
      last_end_s = out.time_s;
      std::string line = sampleLine(out, o.vectornav);
      ++st.samples;
      ++st.lines;
      if (o.cut_every > 0 && st.lines % static_cast<std::uint64_t>(o.cut_every) == 0) {
        line.resize(line.size() / 2);
        ++st.cut;
      }
      std::string bytes = line + eol;
      if (o.garbage_every > 0 && st.lines % static_cast<std::uint64_t>(o.garbage_every) == 0) {
        std::string g;
        for (int i = 0; i < 24; ++i) g += static_cast<char>(0x80 + rng() % 0x7F);  // never a line end
        bytes += g + eol;
        ++st.garbage;
      }
      const std::size_t n = bytes.size();
      if (!send(bytes)) st.dropped_bytes += n;
      const double period_s = std::max(o.wire_byte_s * static_cast<double>(n), s.dt_s);
      next_due += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
      if (Clock::now() - next_due > std::chrono::seconds(1)) next_due = Clock::now();  // no burst after a stall
      std::this_thread::sleep_until(next_due);
    }
    if (stop || in_pass == 0) break;
    offset_s = last_end_s;
  }
  return 0;
}

}  // namespace sd::cli::emulate_text
